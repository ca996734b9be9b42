#pragma once
/// \file
/// \brief Umbrella header: everything in shoal.

#include "shoal/version.hpp"
#include "shoal/core/domain.hpp"
#include "shoal/core/errors.hpp"
#include "shoal/core/fields.hpp"
#include "shoal/core/parallel.hpp"
#include "shoal/core/particles.hpp"
#include "shoal/core/vec.hpp"
#include "shoal/kernels/concepts.hpp"
#include "shoal/kernels/cubic_spline.hpp"
#include "shoal/kernels/quintic_spline.hpp"
#include "shoal/kernels/wendland.hpp"
#include "shoal/neighbours/all_pairs.hpp"
#include "shoal/neighbours/cell_list.hpp"
#include "shoal/neighbours/concepts.hpp"
#include "shoal/operators/kernel_moments.hpp"
