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
///
/// The three policy families of the pressure step, as concepts checked where a solver is composed:
/// - `PressureSolver`: `validate()`, `is_iterative_krylov` (false for a relaxation that needs
///   diagonally dominant rows) and `solve<double>(n, row, b, x) -> SolveReport`, optionally with a
///   fifth argument, the previous solve's index of each unknown (`std::span<const int>`);
/// - `PressureSource`: `validate()`, `needs_velocity_divergence`, `needs_starting_density`, and
///   `s(rho*, rho0, rho_start, div V**, dt)`, the right-hand side s_i of
///   \f$ \nabla\cdot(\nabla P/\rho^*) = s_i \f$;
/// - `PpeLaplacian`: `validate()`, `consistent`, `name`, and a nested `Rows<Dim, Scalar>` that builds the
///   fluid rows (see pressure/ppe_system.hpp for the order in which they are called).

#include <Eigen/Core>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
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

namespace detail {
/// A row visitor with one entry per row (the identity), to state the solver contract.
struct IdentityRows {
    template <class Emit>
    void operator()(std::size_t k, Emit&& emit) const {
        emit(k, 1.0);
    }
};
}  // namespace detail

/// \brief A pressure-solver policy (see the file comment).
template <class S>
concept PressureSolver = requires(S solver, const S& cs, std::size_t n, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    cs.validate();
    { S::is_iterative_krylov } -> std::convertible_to<bool>;
    { solver.template solve<double>(n, detail::IdentityRows{}, b, x) } -> std::same_as<SolveReport>;
};

/// \brief A source policy of the pressure Poisson equation (see the file comment).
template <class S>
concept PressureSource = requires(const S& source, double value) {
    source.validate();
    { S::needs_velocity_divergence } -> std::convertible_to<bool>;
    { S::needs_starting_density } -> std::convertible_to<bool>;
    { source(value, value, value, value, value) } -> std::convertible_to<double>;
};

/// \brief A PPE operator policy (see the file comment and pressure/laplacian.hpp).
template <class L>
concept PpeLaplacian = requires(const L& laplacian, const typename L::template Rows<2, double>& rows, std::size_t i,
                                std::span<const unsigned char> flags) {
    laplacian.validate();
    { L::consistent } -> std::convertible_to<bool>;
    { L::name } -> std::convertible_to<const char*>;
    { L::template Rows<2, double>::releases_walls } -> std::convertible_to<bool>;
    { rows.dirichlet(i, flags) } -> std::convertible_to<bool>;
    { rows.consistent_rows() } -> std::convertible_to<std::span<const unsigned char>>;
};

}  // namespace shoal
