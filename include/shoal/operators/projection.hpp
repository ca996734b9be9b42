#pragma once
/// \file
/// \brief The projection's discrete gradient and divergence (the paper's eqs. 6-7) and their
/// pair weights.
///
/// One phase (Shao & Lo 2003): \f$ G_i = \sum_j m_j (P_i/\rho_i^2 + P_j/\rho_j^2)\nabla_i W_{ij} \f$
/// and \f$ \nabla\cdot u_i = -\sum_j (m_j/\rho_i)(u_i - u_j)\cdot\nabla_i W_{ij} \f$.
/// Several phases: the same sums in the number density \f$ \sigma = \rho/\rho_{0} \f$ and the
/// reference volume \f$ V_{0,j} = m_j/\rho_{0,j} \f$, with Hu & Adams's inter-particle pressure
/// (J. Comput. Phys. 213, 2006) \f$ \tilde P_{ij} = (\rho_{0,i} P_j/\sigma_j^2 + \rho_{0,j} P_i/\sigma_i^2)
/// /(\rho_{0,i} + \rho_{0,j}) \f$ in \f$ G_i = \sum_j (2 V_{0,j}/\rho_{0,i}) \tilde P_{ij} \nabla_i W_{ij} \f$
/// (for one phase the symmetric form above) and the divergence adjoint to it, weight
/// \f$ (V_{0,j}/\sigma_i)\, 2\rho_{0,j}/(\rho_{0,i} + \rho_{0,j}) \f$. A pressure difference across
/// a pair then acts through the pair's mean density, as in the PPE's Morris rows, so a layered
/// hydrostatic column is in balance on the rows next to an interface too; a wall pairs with the
/// density of the fluid it bounds. The volume forms \f$ m_j (P_i + P_j)/(\rho_i\rho_j) \f$ that WCSPH
/// uses let a still ISPH tank drift.

#include <cstddef>
#include <span>
#include <vector>

#include "shoal/core/fields.hpp"
#include "shoal/core/vec.hpp"

namespace shoal {

/// \brief Per-particle densities of the projection and the pair weights built on them: fluid
/// particles carry rho*, walls their reference density (they are not corrected). The inverse
/// density and its square are kept per particle, so that a pair weight costs no division.
template <int Dim, class Scalar, bool Multiphase>
struct ProjectionWeights {
    static constexpr bool multiphase = Multiphase;
    std::vector<unsigned char> is_fluid;
    std::vector<Scalar> rho0;       ///< the particle's phase density (walls: the solver's rho0)
    std::vector<Scalar> rho_force;  ///< rho* for fluid, rho0 for walls
    std::vector<Scalar> inverse_density, inverse_density_squared;  ///< 1/rho (one phase) or 1/sigma
    std::span<const Scalar> mass;

    void resize(std::size_t n) {
        if (is_fluid.size() == n && rho_force.size() == n) return;
        is_fluid.assign(n, 0);
        rho0.assign(n, Scalar(0));
        rho_force.assign(n, Scalar(0));
        inverse_density.assign(n, Scalar(0));
        inverse_density_squared.assign(n, Scalar(0));
    }

    /// \brief Fluid flags and reference densities; `phase_rho0(phase)` gives a phase's density.
    template <class Hood, class P, class PhaseDensity>
    void classify(const P& particles, PhaseDensity&& phase_rho0, double wall_rho0) {
        const auto kind = particles[field::kind];
        const auto phase = particles[field::phase];
        mass = particles[field::mass];
        Hood::parallel_for(particles.size(), [&](std::size_t i) {
            is_fluid[i] = kind[i] == ParticleKind::fluid;
            rho0[i] = static_cast<Scalar>(is_fluid[i] ? phase_rho0(phase[i]) : wall_rho0);
        });
    }

    /// \brief rho_force from the particles' densities `rho`, and the inverses of the pair weights.
    template <class Hood>
    void set_densities(std::span<const Scalar> rho) {
        Hood::parallel_for(rho.size(), [&](std::size_t i) {
            rho_force[i] = is_fluid[i] ? rho[i] : rho0[i];
            const Scalar inverse = Multiphase ? rho0[i] / rho_force[i] : Scalar(1) / rho_force[i];
            inverse_density[i] = inverse;
            inverse_density_squared[i] = inverse * inverse;
        });
    }

    /// \brief Weight of P_of in G_i's pair (i, j): of = j (`grad_weight`) or of = i (`grad_self_weight`).
    [[nodiscard]] Scalar pressure_weight(std::size_t i, std::size_t j, std::size_t of) const {
        if constexpr (Multiphase)
            return mass[j] / (rho0[j] * rho0[i]) * pair_share(i, j, of == i) * inverse_density_squared[of];
        else
            return mass[j] * inverse_density_squared[of];
    }
    [[nodiscard]] Scalar grad_weight(std::size_t i, std::size_t j) const { return pressure_weight(i, j, j); }
    [[nodiscard]] Scalar grad_self_weight(std::size_t i, std::size_t j) const { return pressure_weight(i, j, i); }
    /// \brief Weight of (u_i - u_j).grad W_ij in the divergence at i: m_j/rho_i, or with several
    /// phases V0_j/sigma_i times j's share 2 rho0_j/(rho0_i + rho0_j) (the gradient's adjoint).
    [[nodiscard]] Scalar div_weight(std::size_t i, std::size_t j) const {
        if constexpr (Multiphase)
            return mass[j] / rho0[j] * inverse_density[i] * pair_share(i, j, true);
        else
            return mass[j] * inverse_density[i];
    }

private:
    /// \brief The inter-particle pressure's share in the pair (i, j): 2 rho0_j/(rho0_i + rho0_j)
    /// (`of_partner`: P_i's share, and the divergence's weight) or 2 rho0_i/(rho0_i + rho0_j) (P_j's);
    /// 1 within a phase. A wall j pairs with the density of the fluid i it bounds.
    [[nodiscard]] Scalar pair_share(std::size_t i, std::size_t j, bool of_partner) const {
        const Scalar rho0_pair = is_fluid[j] ? rho0[j] : rho0[i];
        return (of_partner ? rho0_pair : rho0[i]) * Scalar(2) / (rho0[i] + rho0_pair);
    }
};

/// \brief out_i = G_i (the paper's eq. 7 without dt) for fluid i, zero for walls, at the
/// neighbourhood's current positions.
template <class Hood, class Weights, int Dim, class Scalar>
void pressure_gradient(const Hood& hood, const Weights& w, std::span<const Scalar> P, std::vector<Vec<Scalar, Dim>>& out) {
    using vec_type = Vec<Scalar, Dim>;
    out.resize(P.size());
    Hood::parallel_for(P.size(), [&](std::size_t i) {
        vec_type grad = vec_type::Zero();
        if (w.is_fluid[i])
            hood.for_each_neighbour_gradient(i, [&](std::size_t j, const vec_type&, const vec_type& g) {
                grad += (w.grad_self_weight(i, j) * P[i] + w.grad_weight(i, j) * P[j]) * g;
            });
        out[i] = grad;
    });
}

/// \brief out_i = div V** at fluid i (zero for walls). A wall enters a row with its own velocity
/// where `own_wall_velocity[i]` is set, and otherwise with `v_then + g dt` (its velocity at the
/// step's start plus the step's body force): Morris rows carry the wall-normal motion in the
/// wall rows' Neumann data rho (g - a_w).n already, so they must see only the fluid's motion
/// relative to the wall at time t; a consistent row differentiates the correction itself.
template <class Hood, class Weights, int Dim, class Scalar>
void velocity_divergence(const Hood& hood, const Weights& w, std::span<const Vec<Scalar, Dim>> v,
                         std::span<const Vec<Scalar, Dim>> v_then, const Vec<Scalar, Dim>& gravity_dt,
                         std::span<const unsigned char> own_wall_velocity, std::span<Scalar> out) {
    using vec_type = Vec<Scalar, Dim>;
    Hood::parallel_for(v.size(), [&](std::size_t i) {
        if (!w.is_fluid[i]) return;
        Scalar div = 0;
        const bool consistent = own_wall_velocity[i] != 0;
        hood.for_each_neighbour_gradient(i, [&](std::size_t j, const vec_type&, const vec_type& g) {
            const vec_type vj = w.is_fluid[j] || consistent ? v[j] : vec_type(v_then[j] + gravity_dt);
            div -= w.div_weight(i, j) * (v[i] - vj).dot(g);
        });
        out[i] = div;
    });
}

}  // namespace shoal
