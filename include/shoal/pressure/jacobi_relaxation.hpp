#pragma once
/// \file
/// \brief Explicit, matrix-free pressure: a fixed number of Jacobi sweeps, warm-started.
///
/// One sweep from p = 0 gives \f$ p_i = b_i / A_{ii} \f$, a pressure proportional to the density
/// deviation \f$ \rho^*_i - \rho_0 \f$ with a stiffness set by the PPE diagonal: the penalty
/// pressure of fully explicit three-step schemes (Hosseini, Manzari & Hannani 2007, J.
/// Non-Newtonian Fluid Mech. 144). More sweeps, each warm-started from the previous step's
/// pressure, move it towards the PPE solution. No matrix is stored: every sweep re-evaluates the
/// rows from the neighbour lists. Cheap per step, less accurate: the trade users choose.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "shoal/core/errors.hpp"
#include "shoal/core/parallel.hpp"
#include "shoal/pressure/concepts.hpp"

namespace shoal {

/// \brief Damped Jacobi relaxation \f$ p^{k+1} = p^k + \omega (b - A p^k)/A_{ii} \f$, `sweeps` times.
struct JacobiRelaxation {
    static constexpr bool is_iterative_krylov = false;
    int sweeps = 20;
    double omega = 0.8;  ///< damping, (0, 1]

    void validate() const {
        if (sweeps < 1) throw_invalid("sweeps", sweeps, "integer >= 1");
        require_in_range("omega", omega, 1e-3, 1.0);
    }

    template <class S, class RowVisitor>
    SolveReport solve(std::size_t n, RowVisitor&& row, const Eigen::Matrix<S, Eigen::Dynamic, 1>& b,
                      Eigen::Matrix<S, Eigen::Dynamic, 1>& x) {
        SolveReport report;
        report.unknowns = n;
        Eigen::Matrix<S, Eigen::Dynamic, 1> next(static_cast<Eigen::Index>(n)), residual(static_cast<Eigen::Index>(n));
        const auto rows = static_cast<std::ptrdiff_t>(n);
        for (int sweep = 0; sweep < sweeps; ++sweep) {
            SHOAL_OMP(parallel for schedule(static))
            for (std::ptrdiff_t k = 0; k < rows; ++k) {
                S diag = 0, ax = 0;
                row(static_cast<std::size_t>(k), [&](std::size_t col, S v) {
                    if (static_cast<std::ptrdiff_t>(col) == k) diag += v;
                    ax += v * x[static_cast<Eigen::Index>(col)];
                });
                residual[k] = b[k] - ax;
                next[k] = x[k] + static_cast<S>(omega) * residual[k] / diag;
            }
            x.swap(next);
        }
        report.iterations = sweeps;
        const S bnorm = b.norm();
        report.residual = bnorm > S(0) ? static_cast<double>(residual.norm() / bnorm) : 0.0;  // before the last sweep
        report.converged = x.allFinite();
        if (!report.converged) report.worst_unknown = worst_entry(x);
        return report;
    }
};

}  // namespace shoal
