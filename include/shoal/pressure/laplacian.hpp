#pragma once
/// \file
/// \brief Discretisations of the PPE operator \f$ \nabla\cdot(\nabla P/\rho) \f$ (policies of ThreeStepISPH).

#include "shoal/core/errors.hpp"

namespace shoal {

/// \brief The paper's Laplacian, in the Morris / Cummins-Rudman form (Cummins & Rudman 1999,
/// J. Comput. Phys. 152, eq. 26; Shao & Lo 2003):
/// \f$ \nabla\cdot(\nabla P/\rho)_i \approx \sum_j \frac{8 m_j}{(\rho_i+\rho_j)^2}\frac{(P_i-P_j)\,r_{ij}\cdot\nabla_i W_{ij}}{r_{ij}^2+\eta^2} \f$.
/// One ring of neighbours per row; second-order for smooth fields in a full support. It is not
/// the divergence of the symmetric pressure gradient used for the correction, so the projection
/// leaves a residual velocity where the two differ (at the free surface, about half the body
/// force on the P = 0 layer: see docs/isph_status.md).
struct MorrisLaplacian {
    static constexpr bool consistent = false;
    static constexpr const char* name = "morris";
    void validate() const {}
};

/// \brief The exact discrete divergence of the discrete pressure gradient (the "consistent"
/// operator of implicit incompressible SPH, Ihmsen et al. 2014, IEEE TVCG 20, eqs. 6-9):
/// \f$ \nabla\cdot(\nabla P/\rho)_i \approx -\frac{1}{\rho_i}\sum_j m_j (G_i - G_j)\cdot\nabla_i W_{ij} \f$ with
/// \f$ G_i = \sum_k m_k (P_i/\rho_i^2 + P_k/\rho_k^2)\nabla_i W_{ik} \f$ (the paper's eq. 7) and
/// G = 0 on walls (they are not corrected). The velocity correction then makes the discrete
/// divergence (or density change) exactly what the PPE asked for, free surface included. Rows
/// reach two rings of neighbours: about four times the non-zeros of MorrisLaplacian in 2D.
struct ConsistentLaplacian {
    static constexpr bool consistent = true;
    static constexpr const char* name = "consistent";
    /// Weight lambda of the compact Morris operator blended in, (1 - lambda) D(G) + lambda L_Morris:
    /// D(G) does not see particle-scale (odd-even) modes, which otherwise grow unchecked.
    double morris_blend = 0.0;
    /// Use the consistent rows only on flagged free-surface particles and their neighbours (where
    /// Morris's operator fails); elsewhere Morris's compact rows, which see the odd-even pressure
    /// modes that the consistent operator does not (those grow in a still tank otherwise).
    bool only_near_surface = true;
    /// With only_near_surface: the band of consistent rows grows from the flagged particles
    /// whose support is truncated, where the position divergence
    /// \f$ \nabla\cdot r_i = -\sum_j V_j\, r_{ij}\cdot\nabla_i W_{ij} \f$ (Dim in a full support; Lee et al.
    /// 2008, J. Comput. Phys. 227, as `PositionDivergenceSurface`) is below band_divergence x Dim,
    /// and from the flagged particles in reach of those. A
    /// density-ratio flag (rho*/rho0 < 0.98) also marks fluid that has expanded inside the bulk,
    /// far from any surface, whose full support Morris's rows handle: in the dam break's splash
    /// (dx = 0.02 m, t = 0.7-0.9 s) such flags spread the band over 87-94 % of the fluid rows and
    /// the preconditioner's sparse LU over the whole matrix, against 16-26 % with the seeds
    /// restricted to the surface (0.95). 0: every flagged particle seeds the band.
    double band_divergence = 0.95;
    /// A fluid cluster of fewer than this many particles out of reach of other fluid and of the
    /// walls (a splash droplet) takes the ambient P = 0 instead of PPE rows: its consistent rows
    /// are empty (one particle) or singular or nearly so (two: G_i and G_j see only P_i + P_j; a
    /// tight clump of four: singular to round-off), and a droplet in free fall is at ambient
    /// pressure anyway. 0 keeps every fluid particle an unknown.
    int droplet_size = 8;
    /// A fluid particle with this many neighbours or fewer (fluid and wall, within the kernel
    /// support) is a splash particle and takes the ambient P = 0 too, even where a chain of
    /// neighbours links it to the bulk (so the droplet rule above does not apply): a particle
    /// whose only neighbour is j sees P_i + P_j alone in its gradient, and the pair's difference
    /// mode is then nearly free. Measured: a pair 1.8 dx apart at the tip of a jet (dam break
    /// under a lid, dx = 0.02 m, t = 0.8805 s), linked to the jet through one of its members,
    /// took P = +-9.5e12 Pa in a converged solve. A particle at a flat free surface has 12 or more
    /// neighbours with the usual h/dx, at a convex corner 8 or more. -1 keeps them unknowns.
    int splash_neighbours = 2;
    void validate() const {
        require_in_range("laplacian morris_blend", morris_blend, 0.0, 1.0);
        require_in_range("laplacian band_divergence", band_divergence, 0.0, 1.0);
        require_in_range("laplacian droplet_size", droplet_size, 0, 1000);
        require_in_range("laplacian splash_neighbours", splash_neighbours, -1, 1000);
    }
};

}  // namespace shoal
