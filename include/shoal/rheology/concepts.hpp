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

#include <concepts>

namespace shoal {

template <class L>
concept Rheology = requires(const L law, double gamma_dot) {
    { law.viscosity(gamma_dot) } -> std::convertible_to<double>;
    { law.max_viscosity() } -> std::convertible_to<double>;
    law.validate();
    { L::is_newtonian } -> std::convertible_to<bool>;
};

}  // namespace shoal
