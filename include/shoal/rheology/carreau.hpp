#pragma once
/// \file
/// \brief The Carreau-Yasuda law (Carreau 1972; Yasuda, Armstrong & Cohen 1981, Rheol. Acta 20).
///
/// \f$ \mu_{eff} = \mu_\infty + (\mu_0 - \mu_\infty)\,(1 + (\lambda\dot\gamma)^a)^{(n-1)/a} \f$; a = 2 is
/// Carreau's original law. Shear-thinning (0 < n <= 1): mu_0 at rest, falling to mu_inf.

#include <algorithm>
#include <cmath>

#include "shoal/core/errors.hpp"

namespace shoal {

struct CarreauYasuda {
    static constexpr bool is_newtonian = false;
    double mu0 = 1.0;      ///< zero-shear viscosity, Pa s
    double mu_inf = 0.0;   ///< infinite-shear viscosity, Pa s
    double lambda = 1.0;   ///< time constant, s
    double n = 0.5;        ///< flow index, (0, 1]
    double a = 2.0;        ///< Yasuda exponent (2: Carreau)

    template <class S>
    [[nodiscard]] S viscosity(S gamma_dot) const {
        const S base = S(1) + std::pow(static_cast<S>(lambda) * gamma_dot, static_cast<S>(a));
        return static_cast<S>(mu_inf) + static_cast<S>(mu0 - mu_inf) * std::pow(base, static_cast<S>((n - 1.0) / a));
    }
    [[nodiscard]] double max_viscosity() const { return std::max(mu0, mu_inf); }
    void validate() const {
        require_positive("mu0", mu0);
        require_in_range("mu_inf", mu_inf, 0.0, mu0);
        require_non_negative("carreau lambda", lambda);
        require_in_range("carreau n", n, 1e-3, 1.0);
        require_positive("carreau-yasuda a", a);
    }
};

}  // namespace shoal
