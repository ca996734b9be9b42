#pragma once
/// \file
/// \brief Fixed-size small vectors and matrices used for positions, velocities and tensors.

#include <Eigen/Core>

namespace shoal {

/// \brief A `Dim`-vector of `Scalar` (position, velocity, displacement). Order mirrors Eigen's.
template <class Scalar, int Dim>
using Vec = Eigen::Matrix<Scalar, Dim, 1>;

/// \brief A `Dim` x `Dim` matrix of `Scalar` (velocity gradient, stress, kernel moments).
template <class Scalar, int Dim>
using Mat = Eigen::Matrix<Scalar, Dim, Dim>;

/// \brief True for the spatial dimensions shoal supports.
template <int Dim>
inline constexpr bool is_supported_dimension = (Dim >= 1 && Dim <= 3);

}  // namespace shoal
