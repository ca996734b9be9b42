#pragma once
/// \file
/// \brief Bingham plastic (the seed paper's eq. 10) with a regularisation policy.
///
/// Ideal law: \f$ \mu_{eff} = \mu_B + \tau_B/\dot\gamma \f$ (Bingham 1922), infinite at rest. Two
/// regularisations keep it finite:
/// - BiViscous: \f$ \mu_{eff} = \min(\mu_B + \tau_B/\dot\gamma,\ \mu_{max}) \f$ (O'Donovan & Tanner 1984);
/// - Papanastasiou: \f$ \mu_{eff} = \mu_B + \tau_B\,(1 - e^{-m\dot\gamma})/\dot\gamma \f$ (Papanastasiou
///   1987, J. Rheol. 31), which tends to \f$ \mu_B + m\,\tau_B \f$ at rest;
/// - CrossForm: the seed paper's eq. 12, \f$ \mu_{eff} = \mu_B + (F\mu_B - \mu_B)/(1 + F\mu_B\dot\gamma/\tau_B) \f$,
///   a Cross law (rheology/cross.hpp) with mu_0 = F mu_B and K = mu_0/tau_B, which tends to
///   \f$ \mu_B + \tau_B/\dot\gamma \f$ at high shear.

#include <cmath>

#include "shoal/core/errors.hpp"

namespace shoal {

/// \brief Bi-viscous cap: the viscosity never exceeds mu_max.
struct BiViscous {
    double mu_max = 100.0;  ///< Pa s (1000 mu_B for the paper's mu_B = 0.1)
    void validate(double mu_b) const {
        if (!(std::isfinite(mu_max) && mu_max >= mu_b))
            throw_invalid("mu_max", mu_max, "finite and >= mu_B = " + detail::to_text(mu_b));
    }
    template <class S>
    [[nodiscard]] S viscosity(S mu_b, S tau_b, S gamma_dot) const {
        const auto cap = static_cast<S>(mu_max);
        if (tau_b == S(0)) return mu_b;  // no yield stress: Newtonian, at rest too
        // mu_B + tau_B / gamma_dot >= cap  <=>  tau_B >= (cap - mu_B) gamma_dot (no division at 0).
        if (tau_b >= (cap - mu_b) * gamma_dot) return cap;
        return mu_b + tau_b / gamma_dot;
    }
    [[nodiscard]] double max_viscosity(double /*mu_b*/, double /*tau_b*/) const { return mu_max; }
};

/// \brief Papanastasiou's exponential regularisation with growth parameter m (s).
struct Papanastasiou {
    double m = 100.0;  ///< s; larger m is closer to the ideal law
    void validate(double /*mu_b*/) const { require_positive("papanastasiou m", m); }
    template <class S>
    [[nodiscard]] S viscosity(S mu_b, S tau_b, S gamma_dot) const {
        const auto mm = static_cast<S>(m);
        const S x = mm * gamma_dot;
        // (1 - exp(-x)) / gamma_dot = m (1 - exp(-x)) / x, with (1 - exp(-x))/x -> 1 at x = 0.
        const S factor = x > S(0) ? -std::expm1(-x) / x : S(1);
        return mu_b + tau_b * mm * factor;
    }
    [[nodiscard]] double max_viscosity(double mu_b, double tau_b) const { return mu_b + tau_b * m; }
};

/// \brief The seed paper's Cross form of the Bingham law (eq. 12) with zero-shear viscosity F mu_B.
struct CrossForm {
    double factor = 1000.0;  ///< F: mu_0 = F mu_B (the paper: 1000)
    void validate(double /*mu_b*/) const {
        if (!(std::isfinite(factor) && factor >= 1)) throw_invalid("cross factor", factor, "finite and >= 1");
    }
    template <class S>
    [[nodiscard]] S viscosity(S mu_b, S tau_b, S gamma_dot) const {
        if (tau_b == S(0)) return mu_b;  // no yield stress: Newtonian, at rest too
        const S mu0 = static_cast<S>(factor) * mu_b, k = mu0 / tau_b;  // Cross::paper's K = mu_0 / tau_B
        return mu_b + (mu0 - mu_b) / (S(1) + k * gamma_dot);
    }
    [[nodiscard]] double max_viscosity(double mu_b, double /*tau_b*/) const { return factor * mu_b; }
};

/// \brief Bingham law with plastic viscosity mu_B and yield stress tau_B, regularised by `Reg`.
template <class Reg = BiViscous>
struct Bingham {
    static constexpr bool is_newtonian = false;
    double mu_b = 0.1;     ///< plastic viscosity mu_B, Pa s (the paper: 0.1)
    double tau_b = 250.0;  ///< yield stress tau_B, Pa (the paper: 250 rippled, 750 smooth)
    Reg regularisation{};

    template <class S>
    [[nodiscard]] S viscosity(S gamma_dot) const {
        return regularisation.viscosity(static_cast<S>(mu_b), static_cast<S>(tau_b), gamma_dot);
    }
    [[nodiscard]] double max_viscosity() const { return regularisation.max_viscosity(mu_b, tau_b); }
    void validate() const {
        require_positive("mu_B", mu_b);
        require_non_negative("tau_B", tau_b);
        regularisation.validate(mu_b);
    }
};

}  // namespace shoal
