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
    /// A fluid cluster of fewer than this many particles out of reach of other fluid and of the
    /// walls (a splash droplet) takes the ambient P = 0 instead of PPE rows: its consistent rows
    /// are empty (one particle) or singular or nearly so (two: G_i and G_j see only P_i + P_j; a
    /// tight clump of four: singular to round-off), and a droplet in free fall is at ambient
    /// pressure anyway. 0 keeps every fluid particle an unknown.
    int droplet_size = 8;
    void validate() const {
        require_in_range("laplacian morris_blend", morris_blend, 0.0, 1.0);
        require_in_range("laplacian droplet_size", droplet_size, 0, 1000);
    }
};

}  // namespace shoal
