#pragma once
// The beach's compositions: water over the beach's sand (the paper's Cross law or the yield law,
// shoal::BeachSand), with the explicit or the implicit viscous step (--viscous-step) and the
// cubic or the quintic spline (--kernel); each solver runs `simulate` (beach_driver.hpp).
#include <type_traits>

#include <shoal/kernels/cubic_spline.hpp>
#include <shoal/kernels/quintic_spline.hpp>
#include <shoal/operators/implicit_viscosity.hpp>

#include "beach_driver.hpp"

namespace beach {

template <class Base, template <int, class> class Kernel, class Viscous>
struct BeachComposition : Base {
    template <int Dim, class Scalar>
    using kernel = Kernel<Dim, Scalar>;
    using rheology = shoal::WaterSand;
    using viscous = Viscous;
};

// The solver `Solver<Composition>` for --kernel and --viscous-step; --kernel auto takes the
// base composition's own kernel (WCSPH: cubic, ISPH: quintic).
template <template <class> class Solver, class Base>
int simulate_choosing(const char* program, const Options& opt, const std::optional<ControlProfiles>& control) {
    const bool implicit = implicit_viscous_step(opt);
    const bool quintic = opt.kernel == "quintic" ||
                         (opt.kernel == "auto" && std::is_same_v<typename Base::template kernel<2, double>, shoal::QuinticSpline<2, double>>);
    if (quintic && implicit)
        return simulate<Solver<BeachComposition<Base, shoal::QuinticSpline, shoal::ImplicitMorrisViscosity>>>(program, opt, control);
    if (quintic) return simulate<Solver<BeachComposition<Base, shoal::QuinticSpline, shoal::MorrisViscosity>>>(program, opt, control);
    if (implicit)
        return simulate<Solver<BeachComposition<Base, shoal::CubicSpline, shoal::ImplicitMorrisViscosity>>>(program, opt, control);
    return simulate<Solver<BeachComposition<Base, shoal::CubicSpline, shoal::MorrisViscosity>>>(program, opt, control);
}

}  // namespace beach
