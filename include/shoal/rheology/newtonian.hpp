#pragma once
/// \file
/// \brief The Newtonian law: constant dynamic viscosity.

#include "shoal/core/errors.hpp"

namespace shoal {

/// \brief Newtonian fluid, \f$ \mu_{eff}(\dot\gamma) = \mu \f$ (water: 1e-3 Pa s).
struct Newtonian {
    static constexpr bool is_newtonian = true;
    double mu = 1.0e-3;  ///< dynamic viscosity, Pa s

    template <class S>
    [[nodiscard]] S viscosity(S /*gamma_dot*/) const {
        return static_cast<S>(mu);
    }
    [[nodiscard]] double max_viscosity() const { return mu; }
    void validate() const { require_non_negative("mu", mu); }
};

}  // namespace shoal
