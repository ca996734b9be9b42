// Restarted GMRES with right preconditioning (pressure/gmres.hpp) and the pressure solver's
// Krylov method switch (KrylovSolver::method, pressure/eigen_solver.hpp).
#include <catch2/catch.hpp>

#include <cstdio>
#include <vector>

#include "shoal/pressure/eigen_solver.hpp"
#include "shoal/pressure/gmres.hpp"
#include "shoal/pressure/multigrid.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_gmres {

namespace {

using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
using Vector = Eigen::VectorXd;

// A nonsymmetric 2D convection-diffusion matrix on an m x m grid (upwind convection of
// strength `wind` along x, Dirichlet sides): diagonally dominant, not symmetric.
Matrix convection_diffusion(int m, double wind) {
    std::vector<Eigen::Triplet<double>> t;
    auto id = [m](int i, int j) { return i * m + j; };
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
            t.emplace_back(id(i, j), id(i, j), 4.0 + wind);
            if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), -1.0);
            if (i + 1 < m) t.emplace_back(id(i, j), id(i + 1, j), -1.0);
            if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), -1.0 - wind);
            if (j + 1 < m) t.emplace_back(id(i, j), id(i, j + 1), -1.0);
        }
    Matrix A(m * m, m * m);
    A.setFromTriplets(t.begin(), t.end());
    return A;
}

struct Identity {
    Vector solve(const Vector& v) const { return v; }
};

}  // namespace

TEST_CASE("gmres: the true residual meets the tolerance, with and without restarts, from any guess", "[pressure][gmres]") {
    const Matrix A = convection_diffusion(30, 2.0);
    const Vector b = Vector::LinSpaced(A.rows(), 1.0, 2.0);
    Eigen::DiagonalPreconditioner<double> jacobi;
    jacobi.compute(A);
    for (const int restart : {5, 30, 200}) {
        for (const double start : {0.0, 1.0}) {
            Vector x = Vector::Constant(A.rows(), start);
            double estimate = 1;
            const int applications = shoal::gmres(A, b, x, jacobi, 1e-10, 2000, restart, estimate);
            const double residual = (b - A * x).norm() / b.norm();
            std::printf("gmres(%d) from %g: %d applications, estimate %.2e, true residual %.2e (tol 1e-10, bound 1e-9)\n", restart, start,
                        applications, estimate, residual);
            CHECK(estimate <= 1e-10);
            CHECK(residual <= 1e-9);  // the estimate and the true residual agree to round-off
            CHECK(applications < 2000);
        }
    }
}

TEST_CASE("gmres: an exact preconditioner converges in one application, and b = 0 gives x = 0", "[pressure][gmres]") {
    const Matrix A = convection_diffusion(12, 1.0);
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(Eigen::SparseMatrix<double>(A));
    struct Exact {
        const Eigen::SparseLU<Eigen::SparseMatrix<double>>* lu;
        Vector solve(const Vector& v) const { return lu->solve(v); }
    };
    const Vector b = Vector::Ones(A.rows());
    Vector x = Vector::Zero(A.rows());
    double estimate = 1;
    CHECK(shoal::gmres(A, b, x, Exact{&lu}, 1e-12, 100, 30, estimate) == 1);
    CHECK((b - A * x).norm() / b.norm() <= 1e-12);
    Vector y = Vector::Ones(A.rows());
    CHECK(shoal::gmres(A, Vector(Vector::Zero(A.rows())), y, Identity{}, 1e-8, 100, 30, estimate) == 0);
    CHECK(y.isZero(0.0));
    CHECK(estimate == 0.0);
}

TEST_CASE("KrylovSolver: GMRES and BiCGSTAB give the same pressure to the tolerance, GMRES with fewer applications with multigrid",
          "[pressure][gmres]") {
    const Matrix A = convection_diffusion(60, 0.5);
    auto row = [&](std::size_t k, auto&& emit) {
        for (Matrix::InnerIterator it(A, static_cast<Eigen::Index>(k)); it; ++it) emit(static_cast<std::size_t>(it.col()), it.value());
    };
    const Vector b = Vector::Ones(A.rows());
    shoal::RestartedGMRES<shoal::AggregationAMG> gmres;
    shoal::EigenBiCGSTAB<shoal::AggregationAMG> bicgstab;
    CHECK(gmres.method == shoal::Krylov::gmres);
    CHECK(bicgstab.method == shoal::Krylov::bicgstab);
    gmres.tolerance = bicgstab.tolerance = 1e-8;
    Vector x_gmres = Vector::Zero(A.rows()), x_bicgstab = Vector::Zero(A.rows());
    const auto r_gmres = gmres.solve<double>(static_cast<std::size_t>(A.rows()), row, b, x_gmres);
    const auto r_bicgstab = bicgstab.solve<double>(static_cast<std::size_t>(A.rows()), row, b, x_bicgstab);
    const double difference = (x_gmres - x_bicgstab).norm() / x_bicgstab.norm();
    std::printf("3600 unknowns, AggregationAMG: GMRES %d applications, BiCGSTAB %d iterations (%d applications); solutions differ by "
                "%.2e (bound 1e-6)\n",
                r_gmres.iterations, r_bicgstab.iterations, 2 * r_bicgstab.iterations, difference);
    CHECK(r_gmres.converged);
    CHECK(r_bicgstab.converged);
    CHECK(difference <= 1e-6);
    CHECK(r_gmres.iterations < 2 * r_bicgstab.iterations);
    // The method can be switched at run time.
    gmres.method = shoal::Krylov::bicgstab;
    Vector x = Vector::Zero(A.rows());
    CHECK(gmres.solve<double>(static_cast<std::size_t>(A.rows()), row, b, x).iterations == r_bicgstab.iterations);
}

TEST_CASE("KrylovSolver: a restart below 1 is refused, naming the parameter", "[pressure][gmres]") {
    shoal::RestartedGMRES<> solver;
    solver.restart = 0;
    CHECK_THROWS_WITH(solver.validate(), Catch::Contains("restart") && Catch::Contains("0"));
}

}  // namespace test_gmres
