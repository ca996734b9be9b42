#pragma once
/// \file
/// \brief Source terms of the pressure Poisson equation \f$ \nabla\cdot(\nabla P/\rho^*) = s_i \f$.

namespace shoal {

/// \brief The paper's density-invariant source \f$ s_i = (\rho_0 - \rho^*_i)/(\rho_0\,\Delta t^2) \f$
/// (Shao & Lo 2003, Adv. Water Resour. 26, eq. 17): pushes the summation density back to rho0.
struct DensityInvariantSource {
    static constexpr bool needs_velocity_divergence = false;
    static constexpr const char* name = "density-invariant";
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
    template <class S>
    [[nodiscard]] S operator()(S /*rho_star*/, S /*rho0*/, S div_v, S dt) const {
        return div_v / dt;
    }
};

}  // namespace shoal
