#pragma once
/// \file
/// \brief Source terms of the pressure Poisson equation \f$ \nabla\cdot(\nabla P/\rho^*) = s_i \f$.
/// Each is called as s(rho*, rho0, rho_start, div V**, dt): rho_start is the particle's summation
/// density at the start of the run (carried only for a source that `needs_starting_density`;
/// rho0 otherwise).

#include "shoal/core/errors.hpp"

namespace shoal {

/// \brief The paper's density-invariant source \f$ s_i = (\rho_0 - \rho^*_i)/(\rho_0\,\Delta t^2) \f$
/// (Shao & Lo 2003, Adv. Water Resour. 26, eq. 17): pushes the summation density back to rho0.
struct DensityInvariantSource {
    static constexpr bool needs_velocity_divergence = false;
    static constexpr bool needs_starting_density = false;
    static constexpr const char* name = "density-invariant";
    void validate() const {}
    template <class S>
    [[nodiscard]] S operator()(S rho_star, S rho0, S /*rho_start*/, S /*div_v*/, S dt) const {
        return (rho0 - rho_star) / (rho0 * dt * dt);
    }
};

/// \brief Divergence-free source \f$ s_i = \nabla\cdot V^{**}_i / \Delta t \f$ (Cummins & Rudman
/// 1999, J. Comput. Phys. 152; Lind et al. 2012, J. Comput. Phys. 231): a smoother pressure,
/// density error left to drift (pair it with particle shifting).
struct DivergenceFreeSource {
    static constexpr bool needs_velocity_divergence = true;
    static constexpr bool needs_starting_density = false;
    static constexpr const char* name = "divergence-free";
    void validate() const {}
    template <class S>
    [[nodiscard]] S operator()(S /*rho_star*/, S /*rho0*/, S /*rho_start*/, S div_v, S dt) const {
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
    static constexpr bool needs_starting_density = false;
    static constexpr const char* name = "stabilised";
    double relaxation = 0.01;  ///< gamma
    bool compression_only = true;
    void validate() const { require_in_range("stabilised source relaxation", relaxation, 0.0, 1.0); }
    template <class S>
    [[nodiscard]] S operator()(S rho_star, S rho0, S /*rho_start*/, S div_v, S dt) const {
        S excess = rho0 - rho_star;
        if (compression_only && excess > S(0)) excess = S(0);
        return div_v / dt + static_cast<S>(relaxation) * excess / (rho0 * dt * dt);
    }
};

/// \brief The stabilised source with a density term that also undoes expansion, measured against
/// each particle's own starting density rho_start,i (its summation density in the scene as built,
/// at most rho0): \f$ s_i = \nabla\cdot V^{**}_i/\Delta t + \gamma\,e_i/(\rho_0\,\Delta t^2) \f$ with
/// e_i = rho0 - rho*_i where rho*_i > rho0, rho_start,i - rho*_i where rho*_i < rho_start,i, else 0.
/// Compression-only, the density term rectifies the zero-mean density fluctuations of a moving
/// lattice into a steady expansion, and the free-surface flags spread down (docs/wave_flume.md,
/// "ISPH's volume"); against rho0 both ways it reads the kernel's truncation below the surface
/// as expansion. A particle's starting density holds that
/// truncation, and in a wave that does not break particles keep their depth under the surface
/// (to first order in the steepness), so the two-sided term sees only the expansion. Where
/// particles change their depth (a dam break, a breaking wave), fluid from the interior that
/// reaches the surface reads as expanded until it is flagged; use StabilisedSource there.
struct StartingDensitySource {
    static constexpr bool needs_velocity_divergence = true;
    static constexpr bool needs_starting_density = true;
    static constexpr const char* name = "starting-density";
    double relaxation = 0.01;  ///< gamma
    void validate() const { require_in_range("stabilised source relaxation", relaxation, 0.0, 1.0); }
    template <class S>
    [[nodiscard]] S operator()(S rho_star, S rho0, S rho_start, S div_v, S dt) const {
        S excess = S(0);
        if (rho_star > rho0)
            excess = rho0 - rho_star;
        else if (rho_star < rho_start)
            excess = rho_start - rho_star;
        return div_v / dt + static_cast<S>(relaxation) * excess / (rho0 * dt * dt);
    }
};

}  // namespace shoal
