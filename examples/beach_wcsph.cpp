// The beach drivers' WCSPH solvers (beach_solvers.hpp).
#include "beach_solvers.hpp"

namespace beach {

template <class Composition>
using Wcsph = shoal::WCSPH<2, double, Composition>;

int simulate_wcsph(const char* program, const Options& opt, const std::optional<ControlProfiles>& control) {
    return simulate_choosing<Wcsph, shoal::wcsph::Standard>(program, opt, control);
}

}  // namespace beach
