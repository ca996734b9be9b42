#pragma once
/// \file
/// \brief Source terms of the pressure Poisson equation \f$ \nabla\cdot(\nabla P/\rho^*) = s_i \f$.

#include "shoal/core/errors.hpp"

namespace shoal {

/// \brief The paper's density-invariant source \f$ s_i = (\rho_0 - \rho^*_i)/(\rho_0\,\Delta t^2) \f$
/// (Shao & Lo 2003, Adv. Water Resour. 26, eq. 17): pushes the summation density back to rho0.
struct DensityInvariantSource {
    static constexpr bool needs_velocity_divergence = false;
    static constexpr const char* name = "density-invariant";
    void validate() const {}
    template <class S>
    [[nodiscard]] S operator()(S rho_star, S rho0, S /*div_v*/, S dt) const {
        return (rho0 - rho_star) / (rho0 * dt * dt);
    }
};

/// \brief Divergence-free source \f$ s_i = \nabla\cdot V^{**}_i / \Delta t \f$ (Cummins & Rudman
/// 1999, J. Comput. Phys. 152; Lind et al. 2012, J. Comput. Phys. 231): a smoother pressure,
/// density error left to drift (pair it with particle shifting).
struct DivergenceFreeSource {
    static constexpr bool needs_velocity_divergence = true;
    static constexpr const char* name = "divergence-free";
    void validate() const {}
    template <class S>
    [[nodiscard]] S operator()(S /*rho_star*/, S /*rho0*/, S div_v, S dt) const {
        return div_v / dt;
    }
};

/// \brief Stabilised source (Asai et al. 2012, J. Appl. Mech. JSCE 15; cf. Hu & Adams 2007):
/// \f$ s_i = \nabla\cdot V^{**}_i/\Delta t + \gamma\,(\rho_0 - \rho^*_i)/(\rho_0\,\Delta t^2) \f$.
/// The divergence term gives a smooth pressure; the density term, relaxed by gamma (0 < gamma <= 1,
/// much less than 1 in practice), stops the density drifting. With `compression_only` the density
/// term acts only where rho* > rho0, so the kernel truncation below a free surface (rho* < rho0
/// there by geometry, not by expansion) is not mistaken for a density error.
struct StabilisedSource {
    static constexpr bool needs_velocity_divergence = true;
    static constexpr const char* name = "stabilised";
    double relaxation = 0.01;  ///< gamma
    bool compression_only = true;
    void validate() const { require_in_range("stabilised source relaxation", relaxation, 0.0, 1.0); }
    template <class S>
    [[nodiscard]] S operator()(S rho_star, S rho0, S div_v, S dt) const {
        S excess = rho0 - rho_star;
        if (compression_only && excess > S(0)) excess = S(0);
        return div_v / dt + static_cast<S>(relaxation) * excess / (rho0 * dt * dt);
    }
};

}  // namespace shoal
