#pragma once
// The solver composition whose checkpoints the fuzz target reads and the seed generator writes.
#include <shoal/integrators/wcsph.hpp>

namespace fuzz {
using Solver = shoal::WCSPH<2, double>;
}
