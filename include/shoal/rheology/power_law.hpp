#pragma once
/// \file
/// \brief Power-law (Ostwald-de Waele) and Herschel-Bulkley fluids.
///
/// Power law: \f$ \mu_{eff} = \min(k\,\dot\gamma^{\,n-1},\ \mu_{max}) \f$ (Ostwald 1925). For n < 1 the
/// ideal law is infinite at rest; the cap mu_max keeps it finite and continuous (for n > 1 it
/// bounds the shear-thickening growth, so the viscous time-step limit stays finite).
///
/// Herschel-Bulkley (Herschel & Bulkley 1926) with Papanastasiou's regularisation of the yield
/// term (Mitsoulis 2007): \f$ \mu_{eff} = \min(k\,\dot\gamma^{\,n-1}, \mu_{max}) + \tau_y (1 - e^{-m\dot\gamma})/\dot\gamma \f$.
/// With tau_y = 0 it is the power law; with n = 1 it is the Papanastasiou-Bingham law; with both
/// it is Newtonian with mu = k.

#include <cmath>
#include <limits>

#include "shoal/core/errors.hpp"
#include "shoal/rheology/bingham.hpp"

namespace shoal {

struct PowerLaw {
    static constexpr bool is_newtonian = false;
    double k = 1.0;         ///< consistency, Pa s^n
    double n = 0.5;         ///< flow index (< 1 thinning, > 1 thickening)
    double mu_max = 1.0e3;  ///< cap, Pa s

    template <class S>
    [[nodiscard]] S viscosity(S gamma_dot) const {
        const auto cap = static_cast<S>(mu_max);
        if (gamma_dot <= S(0)) return n < 1.0 ? cap : n == 1.0 ? std::min(static_cast<S>(k), cap) : S(0);
        return std::min(static_cast<S>(k) * std::pow(gamma_dot, static_cast<S>(n - 1.0)), cap);
    }
    [[nodiscard]] double max_viscosity() const { return mu_max; }
    void validate() const {
        require_positive("power-law k", k);
        require_in_range("power-law n", n, 1e-3, 10.0);
        require_positive("mu_max", mu_max);
        if (!std::isfinite(mu_max)) throw_invalid("mu_max", mu_max, "finite and > 0");
    }
};

struct HerschelBulkley {
    static constexpr bool is_newtonian = false;
    double tau_y = 10.0;    ///< yield stress, Pa
    double k = 1.0;         ///< consistency, Pa s^n
    double n = 0.5;         ///< flow index
    double m = 100.0;       ///< Papanastasiou growth parameter, s
    double mu_max = 1.0e3;  ///< cap of the power-law part, Pa s

    template <class S>
    [[nodiscard]] S viscosity(S gamma_dot) const {
        const PowerLaw power{.k = k, .n = n, .mu_max = mu_max};
        const Papanastasiou yield{.m = m};
        return power.viscosity(gamma_dot) + yield.viscosity(S(0), static_cast<S>(tau_y), gamma_dot);
    }
    [[nodiscard]] double max_viscosity() const { return mu_max + tau_y * m; }
    void validate() const {
        require_non_negative("tau_y", tau_y);
        PowerLaw{.k = k, .n = n, .mu_max = mu_max}.validate();
        require_positive("papanastasiou m", m);
    }
};

}  // namespace shoal
