#pragma once
/// \file
/// \brief Free-surface detection policies: which fluid particles get the Dirichlet P = 0.

#include "shoal/core/errors.hpp"

namespace shoal {

/// \brief Flags a fluid particle when \f$ \rho^*_i / \rho_0 < \beta \f$ (Shao & Lo 2003, Adv.
/// Water Resour. 26; beta = 0.98 there). Needs only the summation density.
struct DensityRatioSurface {
    static constexpr bool enabled = true;
    static constexpr bool needs_position_divergence = false;
    double beta = 0.98;
    void validate() const { require_in_range("beta", beta, 0.5, 1.0); }
    template <int Dim, class S>
    [[nodiscard]] bool is_surface(S density_ratio, S /*position_divergence*/) const {
        return density_ratio < static_cast<S>(beta);
    }
};

/// \brief Flags a fluid particle when the divergence of position
/// \f$ \nabla\cdot r_i = -\sum_j V_j\, r_{ij}\cdot\nabla_i W_{ij} \f$ is below a threshold
/// (Lee et al. 2008, J. Comput. Phys. 227; Lind et al. 2012: 1.5 in 2D, about 2.4 in 3D).
struct PositionDivergenceSurface {
    static constexpr bool enabled = true;
    static constexpr bool needs_position_divergence = true;
    double threshold = 0;  ///< 0 means the dimension's default (1.5 in 2D, 2.4 in 3D, 0.75 in 1D)
    void validate() const { require_non_negative("threshold", threshold); }
    template <int Dim, class S>
    [[nodiscard]] bool is_surface(S /*density_ratio*/, S position_divergence) const {
        const double limit = threshold > 0 ? threshold : Dim == 1 ? 0.75 : Dim == 2 ? 1.5 : 2.4;
        return position_divergence < static_cast<S>(limit);
    }
};

/// \brief No free surface (a confined flow): no particle gets P = 0.
struct NoFreeSurface {
    static constexpr bool enabled = false;
    static constexpr bool needs_position_divergence = false;
    void validate() const {}
    template <int Dim, class S>
    [[nodiscard]] bool is_surface(S, S) const {
        return false;
    }
};

}  // namespace shoal
