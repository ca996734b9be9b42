#pragma once
/// \file
/// \brief What a rheology (viscosity-law) policy provides.
///
/// A law is a value type holding its parameters, with
/// - `viscosity(gamma_dot)`: the effective viscosity \f$ \mu_{eff}(\dot\gamma) \f$, Pa s, finite and
///   continuous for every \f$ \dot\gamma \ge 0 \f$, zero included (no NaN, no division by zero);
/// - `max_viscosity()`: an upper bound of \f$ \mu_{eff} \f$ over all shear rates (the viscous
///   time-step limit \f$ 0.125 h^2 \rho/\mu_{max} \f$ uses it);
/// - `validate()`: throws shoal::invalid_argument naming a bad parameter, its value and the range;
/// - `is_newtonian`: true only for a constant viscosity (lets solvers skip the shear rate).
///
/// A pressure-dependent law (PressureDependentRheology, e.g. FrictionalYield) also has
/// `viscosity(gamma_dot, pressure, height)`: the solvers pass each particle's pressure and its
/// last coordinate (the height against gravity); `viscosity(gamma_dot)` is then its value with
/// no confining pressure.

#include <concepts>

namespace shoal {

template <class L>
concept Rheology = requires(const L law, double gamma_dot) {
    { law.viscosity(gamma_dot) } -> std::convertible_to<double>;
    { law.max_viscosity() } -> std::convertible_to<double>;
    law.validate();
    { L::is_newtonian } -> std::convertible_to<bool>;
};

template <class L>
concept PressureDependentRheology = Rheology<L> && requires(const L law, double gamma_dot, double pressure, double height) {
    { law.viscosity(gamma_dot, pressure, height) } -> std::convertible_to<double>;
};

/// \brief Whether `law` reads the pressure with its present parameters (a pressure-dependent
/// law may say it does not, `reads_pressure()`, e.g. a friction angle of 0).
template <Rheology L>
[[nodiscard]] bool law_reads_pressure(const L& law) {
    if constexpr (!PressureDependentRheology<L>)
        return false;
    else if constexpr (requires { law.reads_pressure(); })
        return law.reads_pressure();
    else
        return true;
}

/// \brief mu_eff of `law` at a particle: with its pressure and height where the law uses them.
template <Rheology L, class S>
[[nodiscard]] S law_viscosity(const L& law, S gamma_dot, S pressure, S height) {
    if constexpr (PressureDependentRheology<L>)
        return law.viscosity(gamma_dot, pressure, height);
    else
        return law.viscosity(gamma_dot);
}

}  // namespace shoal
