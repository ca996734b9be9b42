#pragma once
/// \file
/// \brief Assembled pressure solve with an Eigen Krylov method (BiCGSTAB by default).
///
/// Why BiCGSTAB: the system is not symmetric. Fluid rows are the PPE Laplacian (symmetric only
/// for equal masses), wall rows are the pressure-extrapolation condition of the wall model, so
/// CG does not apply. Preconditioner: with Jacobi (diagonal, cheap and parallel) BiCGSTAB needs
/// 50-170 iterations on a still tank and breaks down in the dam break (relative residual 18
/// after 124 iterations at t = 0.1 s, dx = 0.05 m); with `Eigen::IncompleteLUT` it needs 2-4
/// iterations and runs the dam break to wall impact, at the price of a serial factorisation
/// every step. The ISPH solver therefore defaults to IncompleteLUT; this template's own
/// default stays the diagonal one.

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "shoal/core/errors.hpp"
#include "shoal/core/parallel.hpp"
#include "shoal/pressure/concepts.hpp"

namespace shoal {

/// \brief Assembles the sparse matrix (CSR, row-major) from a row visitor, in parallel.
template <class S, class RowVisitor>
void assemble_csr(std::size_t n, RowVisitor&& row, Eigen::SparseMatrix<S, Eigen::RowMajor, int>& A) {
    std::vector<int> count(n + 1, 0);
    const auto rows = static_cast<std::ptrdiff_t>(n);
    SHOAL_OMP(parallel for schedule(static))
    for (std::ptrdiff_t k = 0; k < rows; ++k) {
        int c = 0;
        row(static_cast<std::size_t>(k), [&](std::size_t, S) { ++c; });
        count[static_cast<std::size_t>(k) + 1] = c;
    }
    for (std::size_t k = 0; k < n; ++k) count[k + 1] += count[k];
    A.resize(static_cast<int>(n), static_cast<int>(n));
    A.resizeNonZeros(count[n]);
    std::copy(count.begin(), count.end(), A.outerIndexPtr());
    int* inner = A.innerIndexPtr();
    S* value = A.valuePtr();
    SHOAL_OMP(parallel for schedule(static))
    for (std::ptrdiff_t k = 0; k < rows; ++k) {
        const int begin = count[static_cast<std::size_t>(k)];
        int at = begin;
        row(static_cast<std::size_t>(k), [&](std::size_t col, S v) {
            inner[at] = static_cast<int>(col);
            value[at] = v;
            ++at;
        });
        // Eigen wants sorted column indices within a row (insertion sort: rows are short).
        for (int a = begin + 1; a < at; ++a)
            for (int b = a; b > begin && inner[b - 1] > inner[b]; --b) {
                std::swap(inner[b - 1], inner[b]);
                std::swap(value[b - 1], value[b]);
            }
    }
}

/// \brief Pressure solver: assemble, then Eigen's BiCGSTAB with preconditioner `Precond`.
/// \tparam Precond an Eigen preconditioner template (DiagonalPreconditioner, IncompleteLUT)
template <template <class...> class Precond = Eigen::DiagonalPreconditioner>
struct EigenBiCGSTAB {
    static constexpr bool is_iterative_krylov = true;
    double tolerance = 1e-6;     ///< relative residual |b - A p| / |b|
    int max_iterations = 2000;

    void validate() const {
        require_in_range("tolerance", tolerance, 1e-14, 0.5);
        if (max_iterations < 1) throw_invalid("max_iterations", max_iterations, "integer >= 1");
    }

    template <class S, class RowVisitor>
    SolveReport solve(std::size_t n, RowVisitor&& row, const Eigen::Matrix<S, Eigen::Dynamic, 1>& b,
                      Eigen::Matrix<S, Eigen::Dynamic, 1>& x) {
        SolveReport report;
        report.unknowns = n;
        if (n == 0) return report;
        Eigen::SparseMatrix<S, Eigen::RowMajor, int> A;
        assemble_csr<S>(n, row, A);
        Eigen::BiCGSTAB<Eigen::SparseMatrix<S, Eigen::RowMajor, int>, Precond<S>> solver;
        solver.setTolerance(static_cast<S>(tolerance));
        solver.setMaxIterations(max_iterations);
        solver.compute(A);
        if (solver.info() != Eigen::Success) {
            report.converged = false;
            report.residual = 1.0;
            return report;
        }
        x = solver.solveWithGuess(b, x);
        report.iterations = static_cast<int>(solver.iterations());
        const S bnorm = b.norm();
        report.residual = bnorm > S(0) ? static_cast<double>((b - A * x).norm() / bnorm) : 0.0;
        report.converged = solver.info() == Eigen::Success && report.residual <= 10 * tolerance && x.allFinite();
        return report;
    }
};

}  // namespace shoal
