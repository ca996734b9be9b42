#pragma once
/// \file
/// \brief SPH velocity gradient, rate of strain and shear rate (the paper's stress path).
///
/// \f$ (\nabla v)_i = \Big[\sum_j \frac{m_j}{\rho_j}(v_j - v_i)\otimes\nabla_i W_{ij}\Big] L_i \f$, with
/// \f$ L_i = I \f$ (NoGradientCorrection) or the kernel-gradient correction of Bonet & Lok 1999
/// (Comput. Methods Appl. Mech. Eng. 180): \f$ L_i = \big[\sum_j \frac{m_j}{\rho_j}(x_j - x_i)\otimes\nabla_i W_{ij}\big]^{-1} \f$,
/// which makes the gradient exact for every linear field, on any particle arrangement with a
/// non-degenerate neighbourhood. Then \f$ D = (\nabla v + \nabla v^T)/2 \f$ and
/// \f$ \dot\gamma = \sqrt{2\,D:D} \f$ (simple shear v = (S y, 0): gamma_dot = |S|).

#include <Eigen/LU>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "shoal/core/vec.hpp"

namespace shoal {

/// \brief Plain SPH gradient (the paper's).
struct NoGradientCorrection {
    static constexpr bool enabled = false;
};

/// \brief Bonet & Lok kernel-gradient correction; falls back to the plain gradient where the
/// moment matrix is nearly singular (|det| below `min_determinant`, e.g. a lone particle).
struct KernelGradientCorrection {
    static constexpr bool enabled = true;
    double min_determinant = 1e-3;
};

/// \brief grad L with L = moment^-1 (KernelGradientCorrection, where |det moment| is above its
/// `min_determinant`), else grad.
template <class Correction, class S, int Dim>
[[nodiscard]] Mat<S, Dim> corrected(const Mat<S, Dim>& grad, const Mat<S, Dim>& moment, const Correction& correction) {
    if constexpr (Correction::enabled) {
        if (std::abs(moment.determinant()) > static_cast<S>(correction.min_determinant)) return grad * moment.inverse();
    }
    return grad;
}

/// \brief Velocity gradient \f$ (\partial v_a/\partial x_b) \f$ of particle i over neighbours j with
/// `takes_part(j)`; v may hold ghost velocities for walls.
template <class Correction, class Hood, class S, int Dim, class TakesPart>
[[nodiscard]] Mat<S, Dim> velocity_gradient(const Hood& hood, std::size_t i, std::span<const S> mass,
                                            std::span<const Vec<S, Dim>> v, std::span<const S> rho,
                                            TakesPart&& takes_part, const Correction& correction = {}) {
    using M = Mat<S, Dim>;
    M grad = M::Zero(), moment = M::Zero();
    hood.for_each_neighbour(i, [&](std::size_t j, const Vec<S, Dim>& rij, S, const Vec<S, Dim>& g) {
        if (!takes_part(j)) return;
        const S volume = mass[j] / rho[j];
        grad += volume * (v[j] - v[i]) * g.transpose();
        if constexpr (Correction::enabled) moment -= volume * rij * g.transpose();
    });
    return corrected(grad, moment, correction);
}

/// \brief The velocity gradients of all particles at once, the same sums as velocity_gradient
/// but each pair visited once (`Hood::for_each_pair_in_parallel`) and added to both particles:
/// with \f$ \nabla_j W_{ji} = -\nabla_i W_{ij} \f$ and \f$ x_{ji} = -x_{ij} \f$ the pair's
/// outer products \f$ (v_j - v_i)\otimes\nabla_i W_{ij} \f$ and \f$ x_{ij}\otimes\nabla_i W_{ij} \f$ are
/// the same from either side, weighted by the other particle's volume. A pair counts when both
/// particles have `takes_part`; `grad[i]` of a particle without it is left unspecified.
/// `moment` is scratch for the correction.
template <class Correction, class Hood, class S, int Dim, class TakesPart>
void velocity_gradients(const Hood& hood, std::span<const S> mass, std::span<const Vec<S, Dim>> v, std::span<const S> rho,
                        TakesPart&& takes_part, const Correction& correction, std::vector<Mat<S, Dim>>& grad,
                        std::vector<Mat<S, Dim>>& moment) {
    using M = Mat<S, Dim>;
    const std::size_t n = mass.size();
    grad.assign(n, M::Zero());
    if constexpr (Correction::enabled) moment.assign(n, M::Zero());
    const auto& kernel = hood.kernel();
    const S h = hood.h();
    hood.for_each_pair_in_parallel([&](std::size_t i, std::size_t j, const Vec<S, Dim>& rij, S r2) {
        if (!takes_part(i) || !takes_part(j)) return;
        const Vec<S, Dim> g = kernel.gradW(rij, std::sqrt(r2), h);
        const S volume_i = mass[i] / rho[i], volume_j = mass[j] / rho[j];
        const M dv_g = (v[j] - v[i]) * g.transpose();
        grad[i] += volume_j * dv_g;
        grad[j] += volume_i * dv_g;
        if constexpr (Correction::enabled) {
            const M r_g = rij * g.transpose();
            moment[i] -= volume_j * r_g;
            moment[j] -= volume_i * r_g;
        }
    });
    if constexpr (Correction::enabled) {
        Hood::parallel_for(n, [&](std::size_t i) { grad[i] = corrected(grad[i], moment[i], correction); });
    }
}

/// \brief Rate of strain \f$ D = (\nabla v + \nabla v^T)/2 \f$.
template <class S, int Dim>
[[nodiscard]] Mat<S, Dim> strain_rate(const Mat<S, Dim>& grad) {
    return S(0.5) * (grad + grad.transpose());
}

/// \brief Shear rate \f$ \dot\gamma = \sqrt{2\,D:D} \f$.
template <class S, int Dim>
[[nodiscard]] S shear_rate(const Mat<S, Dim>& D) {
    return std::sqrt(S(2) * (D.array() * D.array()).sum());
}

}  // namespace shoal
