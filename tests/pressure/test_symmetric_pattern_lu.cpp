// The LU without pivoting of the PPE's free-surface block (pressure/symmetric_pattern_lu.hpp)
// and PatternReusingLU's fallback to Eigen's SparseLU where a pivot fails the threshold.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <span>
#include <vector>

#include "shoal/pressure/multigrid.hpp"
#include "shoal/pressure/symmetric_pattern_lu.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_symmetric_pattern_lu {

namespace {

using Sparse = Eigen::SparseMatrix<double>;
using Vector = Eigen::VectorXd;

// An m x m grid's 5-point Laplacian whose top `band` grid rows take a two-ring stencil (+0.15 at
// distance 2, -1.15 at distance 1, 4 on the diagonal), every row then scaled by 1 + 0.2 sin(i)
// (unsymmetric values) and one-way entries added from node i to node i + 3 m (an unsymmetric
// pattern), its unknowns numbered at random: the free-surface block's kind of matrix.
Sparse block_like(int m, int band) {
    const int n = m * m;
    std::vector<int> label(static_cast<std::size_t>(n));
    std::iota(label.begin(), label.end(), 0);
    std::mt19937 seed(11);
    std::shuffle(label.begin(), label.end(), seed);
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
            const int row = i * m + j;
            const double scale = 1.0 + 0.2 * std::sin(row);
            const bool wide = i >= m - band;
            auto add = [&](int a, int b, double v) {
                if (a >= 0 && a < m && b >= 0 && b < m)
                    t.emplace_back(label[static_cast<std::size_t>(row)], label[static_cast<std::size_t>(a * m + b)], scale * v);
            };
            add(i, j, 4.0);
            for (auto [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
                add(i + di, j + dj, wide ? -1.15 : -1.0);
                if (wide) add(i + 2 * di, j + 2 * dj, 0.15);
            }
            if (i + 3 < m && j % 4 == 0) add(i + 3, j, -0.05);
        }
    Sparse A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    A.makeCompressed();
    return A;
}

}  // namespace

// Where every diagonal pivot passes the threshold, the LU without pivoting solves as Eigen's
// SparseLU does (to round-off: the same factors, summed in another order), in its own AMD order
// and in an order given.
TEST_CASE("SymmetricPatternLU: solves as SparseLU does where no pivot fails the threshold", "[pressure][amg]") {
    const Sparse A = block_like(30, 8);
    const Vector b = Vector::LinSpaced(A.rows(), -1.0, 2.0);
    shoal::PatternReusingLU<double>::lu_type reference;
    shoal::PatternReusingLU<double>::configure(reference);
    reference.compute(A);
    REQUIRE(reference.info() == Eigen::Success);
    const Vector x_reference = reference.solve(b);

    shoal::SymmetricPatternLU<double> lu;
    REQUIRE(lu.compute(A));
    const Vector x = lu.solve(b);
    const double difference = (x - x_reference).norm() / x_reference.norm(), residual = (b - A * x).norm() / b.norm();
    std::vector<int> order(static_cast<std::size_t>(A.rows()));
    std::iota(order.begin(), order.end(), 0);
    std::mt19937 seed(5);
    std::shuffle(order.begin(), order.end(), seed);
    shoal::SymmetricPatternLU<double> given;
    REQUIRE(given.compute(A, order));
    const double residual_given = (b - A * given.solve(b)).norm() / b.norm();
    std::printf("SymmetricPatternLU, %ld unknowns: |x - x_SparseLU| / |x| = %.1e (tol 1e-12), residual %.1e (tol 1e-12); nnz(L + U) "
                "%zu in AMD order, %zu in a random order (residual %.1e, tol 1e-10)\n",
                static_cast<long>(A.rows()), difference, residual, lu.factor_nonzeros(), given.factor_nonzeros(), residual_given);
    CHECK(difference < 1e-12);
    CHECK(residual < 1e-12);
    CHECK(residual_given < 1e-10);
    CHECK(std::equal(order.begin(), order.end(), given.ordering().begin(), given.ordering().end()));
    CHECK(lu.factor_nonzeros() < given.factor_nonzeros());  // AMD keeps the fill down
    // Other values on the same pattern: no new analysis.
    Sparse B = A;
    B.coeffs() *= 1.5;
    REQUIRE(lu.compute(B));
    CHECK(lu.analyses() == 1);
    CHECK((x / 1.5 - lu.solve(b)).norm() / x.norm() < 1e-12);
}

// The matrix's rows handed over (SurfaceBlockAMG builds the block by rows) give the factorisation
// it makes by transposing the columns itself: the same solution, bit for bit.
TEST_CASE("SymmetricPatternLU: the rows given give the same factors as the rows it transposes", "[pressure][amg]") {
    const Sparse A = block_like(30, 8);
    const Eigen::SparseMatrix<double, Eigen::RowMajor, int> rows = A;
    const Vector b = Vector::LinSpaced(A.rows(), -1.0, 2.0);
    shoal::SymmetricPatternLU<double> own, given;
    REQUIRE(own.compute(A));
    REQUIRE(given.compute(A, &rows));
    const Vector x = own.solve(b);
    CHECK(x == given.solve(b));
    CHECK((b - A * x).norm() / b.norm() < 1e-12);
    shoal::PatternReusingLU<double> reusing;
    REQUIRE(reusing.compute(A, own.ordering(), &rows));
    CHECK(x == reusing.solve(b));
    const Eigen::SparseMatrix<double, Eigen::RowMajor, int> other = block_like(20, 8);
    CHECK_THROWS_AS(given.compute(A, &other), shoal::invalid_argument);  // rows of another matrix
}

// 2 x 2 blocks [[d, 1], [1, d]] on the diagonal: whichever of a pair comes first, its multiplier
// is 1 / d. With d = 0.2 (5 <= 1 / pivot_threshold) the diagonal pivots pass; with d = 0.01
// (100) threshold pivoting would swap rows, so the LU without pivoting refuses, and
// PatternReusingLU then factorises with SparseLU's pivoting in the same order.
TEST_CASE("SymmetricPatternLU: refuses a pivot that threshold pivoting would swap, and PatternReusingLU then pivots", "[pressure][amg]") {
    auto pairs = [](double d) {
        std::vector<Eigen::Triplet<double>> t;
        for (int k = 0; k < 40; k += 2) {
            t.emplace_back(k, k, d);
            t.emplace_back(k + 1, k + 1, d * (1.0 + 0.01 * k));
            t.emplace_back(k, k + 1, 1.0);
            t.emplace_back(k + 1, k, 1.0);
        }
        Sparse A(40, 40);
        A.setFromTriplets(t.begin(), t.end());
        A.makeCompressed();
        return A;
    };
    const Vector b = Vector::LinSpaced(40, 1.0, 3.0);
    for (const double d : {0.2, 0.01}) {
        const Sparse A = pairs(d);
        shoal::SymmetricPatternLU<double> lu;
        const bool accepted = lu.compute(A);
        shoal::PatternReusingLU<double> fallback;
        REQUIRE(fallback.compute(A));
        const double residual = (b - A * fallback.solve(b)).norm() / b.norm();
        std::printf("pairs with diagonal %.2f: accepted without pivoting %d (expected %d), PatternReusingLU pivoted %d, residual %.1e "
                    "(tol 1e-12)\n",
                    d, static_cast<int>(accepted), static_cast<int>(d > 0.1), static_cast<int>(fallback.pivoted()), residual);
        // Straight to the pivoting LU, in the order the first one used.
        shoal::PatternReusingLU<double> pivoting;
        REQUIRE(pivoting.compute_pivoting(A, fallback.ordering()));
        const double residual_pivoting = (b - A * pivoting.solve(b)).norm() / b.norm();
        std::printf("  compute_pivoting in that order: residual %.1e (tol 1e-12)\n", residual_pivoting);
        CHECK(accepted == (d > 0.1));
        CHECK(lu.factorised() == accepted);
        CHECK(fallback.pivoted() == !accepted);
        CHECK(residual < 1e-12);
        CHECK(pivoting.pivoted());
        CHECK(residual_pivoting < 1e-12);
    }
}

// An order that is not a permutation of the unknowns is refused, naming the parameter.
TEST_CASE("SymmetricPatternLU: an order that is not a permutation is refused", "[pressure][amg]") {
    const Sparse A = block_like(6, 2);
    std::vector<int> order(static_cast<std::size_t>(A.rows()));
    std::iota(order.begin(), order.end(), 0);
    shoal::SymmetricPatternLU<double> lu;
    std::vector<int> repeated = order;
    repeated[3] = repeated[4];
    CHECK_THROWS_WITH(lu.compute(A, repeated), Catch::Contains("'order (an entry)' = 4"));
    CHECK_THROWS_WITH(lu.compute(A, std::span<const int>(order).first(order.size() - 1)), Catch::Contains("'order (its length)'"));
    CHECK(lu.compute(A, order));
}

// A zero pivot is reported, not divided by.
TEST_CASE("SymmetricPatternLU: a singular matrix is reported", "[pressure][amg]") {
    Sparse A = block_like(8, 0);
    A.coeffs() *= 0.0;
    shoal::SymmetricPatternLU<double> lu;
    CHECK_FALSE(lu.compute(A));
    CHECK_FALSE(lu.factorised());
}

}  // namespace test_symmetric_pattern_lu
