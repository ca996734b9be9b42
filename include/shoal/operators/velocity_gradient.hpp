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
    if constexpr (Correction::enabled) {
        if (std::abs(moment.determinant()) > static_cast<S>(correction.min_determinant)) return grad * moment.inverse();
    }
    return grad;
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
