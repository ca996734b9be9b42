#pragma once
/// \file
/// \brief The pressure-solver contract and its report.
///
/// A pressure solver solves A p = b for the unknown pressures of one step. It never sees
/// particles: the integrator hands it the number of unknowns, a *row visitor*
/// `row(k, emit)` that calls `emit(column, value)` for every non-zero of row k (diagonal
/// included, any order), the right-hand side b and the initial guess (the previous pressure).
/// An assembling solver builds a sparse matrix from the visitor; a matrix-free one calls it
/// during its sweeps.

#include <cmath>
#include <cstddef>
#include <string>

namespace shoal {

/// \brief What a pressure solve did.
struct SolveReport {
    int iterations = 0;       ///< Krylov iterations (GMRES: preconditioner applications) or relaxation sweeps
    double residual = 0.0;    ///< final |b - A p| / |b| (0 when b = 0)
    bool converged = true;    ///< residual below the solver's tolerance (always true for fixed sweeps)
    std::size_t unknowns = 0;
    bool refactorised = false;  ///< IncompleteLUT: the cheap factor failed and the near-exact one was used
    bool factorised = true;     ///< the preconditioner was built for this solve (false: an earlier one reused)
    bool hierarchy_kept = false;  ///< multigrid preconditioners: the set-up kept an earlier hierarchy (EigenBiCGSTAB::hierarchy_reuse)
    double seconds = 0.0;     ///< wall time of the pressure step (assembly + solve), set by the ISPH solver
    std::ptrdiff_t worst_unknown = -1;  ///< not converged: the unknown with the largest |b - A p| (or a non-finite one); else -1
};

/// \brief The index of the largest |r_k|, or of the first non-finite r_k (-1 for an empty r).
template <class Vector>
std::ptrdiff_t worst_entry(const Vector& r) {
    std::ptrdiff_t worst = -1;
    double largest = -1;
    for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(r.size()); ++k) {
        const double a = std::abs(static_cast<double>(r[k]));
        if (!std::isfinite(a)) return k;
        if (a > largest) {
            largest = a;
            worst = k;
        }
    }
    return worst;
}

}  // namespace shoal
