#pragma once
/// \file
/// \brief The Cross law (Cross 1965, J. Colloid Sci. 20; the seed paper's eqs. 11-12).
///
/// \f$ \mu_{eff} = \mu_\infty + (\mu_0 - \mu_\infty)/(1 + (K\dot\gamma)^m) \f$: mu_0 at rest, mu_inf at
/// high shear. The paper's sand (eq. 12) is the case mu_0 = F mu_B, mu_inf = mu_B,
/// K = mu_0/tau_B, m = 1, with F = 1000:
/// \f$ \mu_{eff} = F(\mu_B + \mu_B^2\dot\gamma/\tau_B)/(1 + F\mu_B\dot\gamma/\tau_B) \f$, which tends to the
/// Bingham law \f$ \mu_B + \tau_B/\dot\gamma \f$ at high shear.

#include <algorithm>
#include <cmath>

#include "shoal/core/errors.hpp"

namespace shoal {

struct Cross {
    static constexpr bool is_newtonian = false;
    double mu0 = 100.0;    ///< zero-shear viscosity mu_0, Pa s
    double mu_inf = 0.1;   ///< infinite-shear viscosity mu_inf, Pa s
    double k = 0.4;        ///< time constant K, s
    double m = 1.0;        ///< rate exponent

    /// \brief The paper's eq. 12: mu_0 = factor mu_B, mu_inf = mu_B, K = mu_0/tau_B, m = 1
    /// (defaults mu_B = 0.1 Pa s, tau_B = 250 Pa, factor 1000).
    [[nodiscard]] static Cross paper(double mu_b = 0.1, double tau_b = 250.0, double factor = 1000.0) {
        require_positive("mu_B", mu_b);
        require_positive("tau_B", tau_b);
        if (!(std::isfinite(factor) && factor >= 1)) throw_invalid("mu0 factor", factor, "finite and >= 1");
        const double mu0 = factor * mu_b;
        return Cross{.mu0 = mu0, .mu_inf = mu_b, .k = mu0 / tau_b, .m = 1.0};
    }

    template <class S>
    [[nodiscard]] S viscosity(S gamma_dot) const {
        const S kg = static_cast<S>(k) * gamma_dot;
        const S power = m == 1.0 ? kg : std::pow(kg, static_cast<S>(m));
        return static_cast<S>(mu_inf) + static_cast<S>(mu0 - mu_inf) / (S(1) + power);
    }
    [[nodiscard]] double max_viscosity() const { return std::max(mu0, mu_inf); }
    void validate() const {
        require_positive("mu0", mu0);
        require_non_negative("mu_inf", mu_inf);
        require_non_negative("cross K", k);
        require_positive("cross m", m);
    }
};

}  // namespace shoal
