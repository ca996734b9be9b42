#pragma once
/// \file
/// \brief Sand that stays put until it is sheared past its strength: a pressure-dependent
/// (Mohr–Coulomb) yield stress wrapped around a viscous law for the yielded sand.
///
/// Yield stress \f$ \tau_y = c + p' \tan\varphi \f$: cohesion c, friction angle phi, and the
/// effective (intergranular) pressure \f$ p' = \max(p - p_w, 0) \f$, the total pressure p less the
/// pore water's share p_w. The effective viscosity is a Bingham law in tau_y,
/// \f$ \mu_{eff} = \min(R(\mu_y(\dot\gamma), \tau_y, \dot\gamma),\ \mu_{cap}) \f$, where mu_y is the yielded
/// sand's viscous law and R a regularisation of the unyielded region from bingham.hpp: the
/// seed paper's Cross form (CrossForm, the default, with F = 1e6: \f$ \mu_{eff} = \mu_y + (F\mu_y -
/// \mu_y)/(1 + F\mu_y\dot\gamma/\tau_y) \f$, so 1e5 Pa s at rest for mu_B = 0.1 Pa s), BiViscous
/// (\f$ \min(\mu_y + \tau_y/\dot\gamma, \mu_{max}) \f$) or Papanastasiou (which needs viscosity_cap). Below
/// yield the sand creeps at about \f$ \dot\gamma = \tau/\mu_{max} \f$; a cap that large needs the
/// implicit viscous step (ImplicitMorrisViscosity), which costs no extra time steps. With phi = 0
/// and c = tau_B the default law is the paper's eq. 12 (rheology/cross.hpp's Cross::paper).
///
/// This is the Mohr–Coulomb criterion written with the mean pressure, as SPH sediment models
/// use it (Manenti, Sibilla, Gallati, Agate & Guandalini 2012, J. Hydraul. Eng. 138; Ulrich,
/// Leonardi & Rung 2013, Ocean Eng. 64; Fourtakas & Rogers 2016, Adv. Water Resour. 92, whose
/// Drucker–Prager fit is the same form with other constants). On an infinite slope of angle
/// theta it yields where tan(theta) > tan(phi), phi being the angle of repose.
///
/// The pore pressure is a policy: HydrostaticPorePressure, the still water's
/// \f$ p_w = \rho_w g (z_{w} - z)^+ \f$ (drained sand, static pore water; no water: dry sand). Under
/// waves it counts the waves' dynamic pressure as intergranular.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

#include "shoal/core/errors.hpp"
#include "shoal/rheology/bingham.hpp"
#include "shoal/rheology/concepts.hpp"
#include "shoal/rheology/newtonian.hpp"

namespace shoal {

/// \brief Pore water at rest: \f$ p_w = \rho_w g (z_w - z) \f$ below the still-water level z_w, 0 above.
struct HydrostaticPorePressure {
    double level = -std::numeric_limits<double>::infinity();  ///< still-water level z_w, m (-inf: dry sand)
    double water_density = 1000.0;                            ///< rho_w, kg/m^3
    double gravity = 9.81;                                    ///< g, m/s^2

    /// \brief p_w at height z (the last coordinate, against gravity).
    template <class S>
    [[nodiscard]] S pressure(S height) const {
        const double depth = level - static_cast<double>(height);
        return depth > 0 ? static_cast<S>(water_density * gravity * depth) : S(0);
    }
    void validate() const {
        if (std::isnan(level) || level == std::numeric_limits<double>::infinity())
            throw_invalid("pore water level", level, "a height in m, or -inf for dry sand");
        require_positive("pore water density", water_density);
        require_non_negative("pore water gravity", gravity);
    }
};

namespace detail {
/// The unyielded region's default: 1e6 mu_B at rest (the Cross form's F, a bi-viscous cap of
/// 1e5 Pa s), else R's own default.
template <class R>
[[nodiscard]] constexpr R default_yield_regularisation() {
    if constexpr (std::is_same_v<R, CrossForm>)
        return CrossForm{.factor = 1e6};
    else if constexpr (std::is_same_v<R, BiViscous>)
        return BiViscous{.mu_max = 1e5};
    else
        return R{};
}
}  // namespace detail

/// \brief Mohr–Coulomb yield stress c + p' tan(phi) over the viscous law `Yielded`, regularised
/// by `Regularisation` below yield, p' taken against the pore pressure `Pore`.
template <Rheology Yielded = Newtonian, class Regularisation = CrossForm, class Pore = HydrostaticPorePressure>
struct FrictionalYield {
    static constexpr bool is_newtonian = false;
    Yielded yielded{0.1};                 ///< the yielded sand's viscous law (default Newtonian mu_B = 0.1 Pa s)
    double friction_angle = 32.0;         ///< phi, degrees (angle of repose)
    double cohesion = 0.0;                ///< c, Pa
    Regularisation regularisation = detail::default_yield_regularisation<Regularisation>();  ///< the unyielded region (default: Cross form, F = 1e6)
    double viscosity_cap = std::numeric_limits<double>::infinity();  ///< mu_cap, Pa s (for R without a cap)
    Pore pore{};

    /// \brief tau_y = c + max(p - p_w(z), 0) tan(phi) at total pressure p and height z.
    template <class S>
    [[nodiscard]] S yield_stress(S pressure, S height) const {
        const S effective = std::max(pressure - pore.pressure(height), S(0));
        return static_cast<S>(cohesion) + effective * static_cast<S>(friction());
    }
    /// \brief mu_eff at shear rate gamma_dot, total pressure p and height z.
    template <class S>
    [[nodiscard]] S viscosity(S gamma_dot, S pressure, S height) const {
        return capped(regularisation.viscosity(yielded.viscosity(gamma_dot), yield_stress(pressure, height), gamma_dot));
    }
    /// \brief mu_eff with no confining pressure (tau_y = c): the least the law gives at gamma_dot.
    template <class S>
    [[nodiscard]] S viscosity(S gamma_dot) const {
        return capped(regularisation.viscosity(yielded.viscosity(gamma_dot), static_cast<S>(cohesion), gamma_dot));
    }
    /// \brief Whether the pressure changes mu_eff (phi > 0): the solvers skip the pressure's
    /// Shepard mean otherwise (phi = 0 is a Bingham law in c, the paper's law among them).
    [[nodiscard]] bool reads_pressure() const { return friction_angle != 0; }
    [[nodiscard]] double max_viscosity() const {
        return std::min(viscosity_cap, regularisation.max_viscosity(yielded.max_viscosity(), std::numeric_limits<double>::infinity()));
    }
    void validate() const {
        yielded.validate();
        require_in_range("friction angle (degrees)", friction_angle, 0.0, 80.0);
        require_non_negative("cohesion", cohesion);
        regularisation.validate(yielded.max_viscosity());
        if (!(viscosity_cap > 0)) throw_invalid("viscosity cap", viscosity_cap, "> 0 Pa s");
        if (!std::isfinite(max_viscosity()))
            throw_invalid("viscosity cap", viscosity_cap, "finite (the regularisation has no cap of its own)");
        pore.validate();
    }

private:
    [[nodiscard]] double friction() const { return std::tan(friction_angle * std::numbers::pi / 180.0); }
    template <class S>
    [[nodiscard]] S capped(S mu) const {
        return std::min(mu, static_cast<S>(viscosity_cap));
    }
};

}  // namespace shoal
