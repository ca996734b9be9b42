// The beach drivers' ISPH solvers (beach_solvers.hpp).
#include "beach_solvers.hpp"

namespace beach {

template <class Composition>
using Isph = shoal::ThreeStepISPH<2, double, Composition>;

int simulate_isph(const char* program, const Options& opt, const std::optional<ControlProfiles>& control) {
    return simulate_choosing<Isph, shoal::isph::Waves>(program, opt, control);
}

}  // namespace beach
