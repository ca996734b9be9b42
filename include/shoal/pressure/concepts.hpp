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

#include <cstddef>
#include <string>

namespace shoal {

/// \brief What a pressure solve did.
struct SolveReport {
    int iterations = 0;       ///< Krylov iterations or relaxation sweeps
    double residual = 0.0;    ///< final |b - A p| / |b| (0 when b = 0)
    bool converged = true;    ///< residual below the solver's tolerance (always true for fixed sweeps)
    std::size_t unknowns = 0;
    bool refactorised = false;  ///< IncompleteLUT: the cheap factor failed and the near-exact one was used
    double seconds = 0.0;     ///< wall time of the pressure step (assembly + solve), set by the ISPH solver
};

}  // namespace shoal
