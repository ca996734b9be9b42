#pragma once
/// \file
/// \brief Algebraic multigrid preconditioners for the assembled pressure system.
///
/// `AggregationAMG`: smoothed-aggregation algebraic multigrid (Vanek, Mandel & Brezina 1996,
/// Computing 56:179-196), one V-cycle per application, damped Jacobi smoothing. It works on
/// Z-matrices (positive diagonal, non-positive off-diagonals) such as the Morris PPE Laplacian
/// and the walls' pressure-extrapolation rows.
///
/// `SurfaceBlockAMG`: the preconditioner for PPE systems that are Z-matrices except in a band
/// of rows, as `ConsistentLaplacian`'s two-ring rows next to the free surface (positive
/// off-diagonals, diagonal as small as 0.07 of the off-diagonal sum). On such rows Jacobi
/// smoothing does not converge and multigrid alone fails (measured on the dam break, a/dx = 50,
/// 5,529 unknowns: the V-cycle as an iteration grows the residual by 1.4x per cycle; as a
/// BiCGSTAB preconditioner 150-190 iterations, no better than Jacobi's 344). So it splits the
/// work (a multiplicative Schwarz combination): AMG on the Z-matrix surrogate M of A (each row's
/// positive off-diagonals lumped onto its diagonal, the diagonal then raised where needed to
/// make the row weakly diagonally dominant: see `surrogate`), then an exact
/// sparse LU solve of A restricted to the block B of non-Z rows and their neighbours, then AMG
/// again:  z1 = M_amg^-1 r,  z2 = z1 + E_B A_BB^-1 E_B^T (r - A z1),  z = z2 + M_amg^-1 (r - A z2).
/// Dam break (ConsistentISPH, BiCGSTAB to 1e-6, one thread; two Jacobi sweeps, as measured in
/// session 10): a/dx = 50 2-3 iterations and
/// 84 ms per solve against IncompleteLUT's 4 and 288 ms; a/dx = 100 (21,022 unknowns) 3 and
/// 280 ms against 11 and 1,077 ms. The AMG set-up and the block's LU run side by side on two
/// threads. Both are deterministic: the result does not depend on the thread count. A system of
/// at most the coarsest level's size (`AggregationAMG::coarse_size`, 400) is preconditioned by
/// its own sparse LU instead (one BiCGSTAB iteration; the small two-phase tank of the stability
/// tests, about 200 unknowns: 10^4 ISPH steps in 64 s instead of 106 s).
/// Where the fluid is a thin layer or a splash nearly every row is a two-ring row, the block is
/// the whole matrix and this is a sparse LU of it (dam break after the wall impact;
/// docs/benchmarks.md, "Time to solution"); the multigrid set-up is then skipped.
///
/// `SurfaceRowsAMG`: the same with the non-Z rows alone in the block, and their weak entries
/// lumped in the surrogate; ConsistentISPH's choice in 3D (see `BasicSurfaceBlockAMG`).

#include <Eigen/Dense>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "shoal/core/parallel.hpp"
#include "shoal/pressure/csr.hpp"
#include "shoal/pressure/symmetric_pattern_lu.hpp"

namespace shoal {

namespace detail {
/// f(begin, end) over [0, n) in chunks of `chunk`, each an OpenMP task: inside a parallel region
/// the chunks go to whichever of its threads are free (a thread busy with another task joins in
/// when it is done); outside one they run in order. Returns when every chunk is done.
template <class F>
void for_chunks(Eigen::Index n, Eigen::Index chunk, F&& f) {
    const auto chunks = static_cast<std::size_t>((n + chunk - 1) / chunk);
    auto* task = &f;
    SHOAL_OMP(taskloop grainsize(1) firstprivate(task))
    for (std::size_t c = 0; c < chunks; ++c) {
        const Eigen::Index begin = static_cast<Eigen::Index>(c) * chunk;
        (*task)(begin, std::min(n, begin + chunk));
    }
}

/// Rows per task in `build_rows` and the set-up's other chunked loops.
inline constexpr Eigen::Index rows_per_chunk = 512;

/// Builds Z (rows x cols, row-major) in chunks of rows through `for_chunks`: fill(begin, end,
/// emit) emits the entries of rows begin..end-1, row after row, as emit(i, j, value) (each row's
/// in increasing column order, as Eigen wants, unless Z is only to be iterated over). Each chunk
/// has its own output, copied into place in row order: Z does not depend on the threads.
template <class S, class Fill>
void build_rows(Eigen::Index rows, Eigen::Index cols, Fill&& fill, Eigen::SparseMatrix<S, Eigen::RowMajor, int>& Z) {
    std::vector<EntryBuffer<S>> entries(static_cast<std::size_t>((rows + rows_per_chunk - 1) / rows_per_chunk));
    std::vector<int> count(static_cast<std::size_t>(rows) + 1, 0);
    for_chunks(rows, rows_per_chunk, [&](Eigen::Index begin, Eigen::Index end) {
        auto& out = entries[static_cast<std::size_t>(begin / rows_per_chunk)];
        out.reserve(static_cast<std::size_t>(end - begin) * 16);  // a guess; the multigrid's rows hold 5-25
        fill(begin, end, [&](Eigen::Index i, int j, S value) {
            out.push(j, value);
            ++count[static_cast<std::size_t>(i) + 1];
        });
    });
    gather_chunks<S>(rows, cols, static_cast<std::size_t>(rows_per_chunk), entries, entries.size(), count, Z);
}

/// Z = X Y for row-major sparse matrices (Gustavson 1978, ACM Trans. Math. Softw. 4:250-269):
/// row i of Z sums x_ik (row k of Y) over the k of row i of X, in column order, into a dense
/// accumulator (one per chunk of rows); its columns are then sorted, unless `sorted` is false.
/// An unsorted Z is only for iterating over (the left factor of a next product: each entry of
/// that product sums its terms in the same order either way); Eigen's lookups want sorted rows.
template <class S>
void sparse_product(const Eigen::SparseMatrix<S, Eigen::RowMajor, int>& X, const Eigen::SparseMatrix<S, Eigen::RowMajor, int>& Y,
                    Eigen::SparseMatrix<S, Eigen::RowMajor, int>& Z, bool sorted = true) {
    using Matrix = Eigen::SparseMatrix<S, Eigen::RowMajor, int>;
    eigen_assert(Y.isCompressed());
    const auto cols = static_cast<std::size_t>(Y.cols());
    // Y's rows as raw arrays (Y is compressed: built by build_rows or assembled so).
    const int* y_start = Y.outerIndexPtr();
    const int* y_column = Y.innerIndexPtr();
    const S* y_value = Y.valuePtr();
    auto fill = [&](Eigen::Index begin, Eigen::Index end, auto&& emit) {
        std::vector<unsigned char> seen(cols, 0);
        std::vector<int> columns(cols);
        std::vector<S> sum(cols);
        for (Eigen::Index i = begin; i < end; ++i) {
            std::size_t found = 0;
            for (typename Matrix::InnerIterator x(X, i); x; ++x) {
                const S x_ik = x.value();
                const auto k = static_cast<std::size_t>(x.col());
                for (int at = y_start[k]; at < y_start[k + 1]; ++at) {
                    const auto j = static_cast<std::size_t>(y_column[at]);
                    const S term = x_ik * y_value[at];
                    if (!seen[j]) {
                        seen[j] = 1;
                        columns[found++] = static_cast<int>(j);
                        sum[j] = term;
                    } else {
                        sum[j] += term;
                    }
                }
            }
            if (sorted) std::sort(columns.begin(), columns.begin() + static_cast<std::ptrdiff_t>(found));
            for (std::size_t c = 0; c < found; ++c) {
                const auto j = static_cast<std::size_t>(columns[c]);
                emit(i, static_cast<int>(j), sum[j]);
                seen[j] = 0;
            }
        }
    };
    build_rows<S>(X.rows(), Y.cols(), fill, Z);
}
}  // namespace detail

/// \brief Smoothed-aggregation AMG (Vanek, Mandel & Brezina 1996) as an Eigen preconditioner.
///
/// Set-up per level: strong couplings |a_ij| >= theta sqrt(|a_ii a_jj|) (theta = `strength`,
/// halved on each coarser level), greedy aggregation of a node with its strong neighbours,
/// piecewise-constant tentative prolongator P0, smoothed P = (I - omega D^-1 A) P0 with
/// omega = 4 / (3 lambda_max(D^-1 A)) (on the finest level lambda_max is bounded by Gershgorin's
/// theorem, elsewhere estimated), restriction R = P^T, coarse operator R A P; the coarsest
/// level (at most `coarse_size` unknowns) is solved by a direct LU (sparse; dense where the
/// sparse one would need pivoting). Application: one V-cycle with `sweeps` damped-Jacobi sweeps
/// before and after each coarse correction, from a zero guess (a fixed linear operator, as a
/// Krylov preconditioner must be).
template <class S>
class AggregationAMG {
public:
    using matrix_type = Eigen::SparseMatrix<S, Eigen::RowMajor, int>;
    using vector_type = Eigen::Matrix<S, Eigen::Dynamic, 1>;

    double strength = 0.02;  ///< theta on the finest level
    int coarse_size = 400;   ///< direct solve at or below this many unknowns
    /// Jacobi sweeps before and after each coarse correction. One: on the dam break's PPE
    /// (ConsistentISPH, a/dx = 50 to 200) BiCGSTAB then takes 3-4 iterations instead of 2-3, but
    /// each V-cycle costs two fine-level products instead of four: the step is 8-17 % faster.
    int sweeps = 1;
    int max_levels = 12;

    AggregationAMG& compute(const matrix_type& A) {
        matrix_type copy = A;
        return compute(std::move(copy));
    }
    /// The same, taking the matrix over as the finest level's (no copy of it; A is left empty).
    AggregationAMG& compute(matrix_type&& A) {
        if (set_finest(std::move(A))) {
            aggregate_finest();
            finish();
            set_finest_lambda(finest_lambda());
        }
        return *this;
    }

    /// `compute` in parts, for a caller that runs the finest level's spectral estimate beside the
    /// rest of the set-up (`BasicSurfaceBlockAMG`): `set_finest(A)`; then `aggregate_finest()` and
    /// `finish()`, and beside them `finest_lambda()` (it only reads the finest level's matrix and
    /// diagonal, which they leave as they are); then `set_finest_lambda(lambda)`, before any
    /// `solve`. The hierarchy is the one `compute` builds, bit for bit. `set_finest` returns false
    /// (info() NumericalIssue) when a diagonal entry is zero.
    /// (Eigen 3.4's SparseMatrix has no move constructor or move assignment: `std::move` of one
    /// copies it, so the levels are built in place and matrices change hands by `swap`.)
    bool set_finest(matrix_type&& A) {
        levels_.clear();
        levels_.reserve(static_cast<std::size_t>(max_levels));  // no reallocation: a Level's copy is deep
        finest_agg_.clear();
        finest_aggregates_ = 0;
        info_ = Eigen::Success;
        Level& finest = levels_.emplace_back();
        finest.A.swap(A);
        return invert_diagonal(finest);
    }
    void aggregate_finest() {
        const matrix_type& A = levels_.front().A;
        if (A.rows() > coarse_size && max_levels > 1) finest_agg_ = aggregate(A, strength, finest_aggregates_);
    }
    /// lambda_max(D^-1 A) of the finest level, as `set_finest_lambda` wants it.
    S finest_lambda() const { return lambda_max(levels_.front().A, levels_.front().inv_diag); }
    /// The finest level's smoother weight, omega = 4 / (3 lambda) (none without a coarser level).
    void set_finest_lambda(S lambda) {
        if (levels_.size() > 1) levels_.front().omega = S(4) / (S(3) * lambda);
    }
    void finish() {
        if (info_ != Eigen::Success) return;
        std::vector<int> agg = std::move(finest_agg_);
        int aggregates = finest_aggregates_;
        double theta = strength;
        for (std::size_t l = 0; coarsens(levels_[l], agg, aggregates); ++l) {
            Level& level = levels_[l];
            if (l > 0) level.omega = S(4) / (S(3) * lambda_max(level.A, level.inv_diag));  // the finest's: set_finest_lambda
            // The finest prolongator is smoothed with omega from an upper bound of lambda_max
            // (Gershgorin's), as Vanek, Mandel & Brezina's analysis assumes; the power estimate is
            // low there, and an over-relaxed P spoils every coarser level (see gershgorin_bound).
            const S prolongator_omega = l == 0 ? S(4) / (S(3) * gershgorin_bound(level.A, level.inv_diag)) : level.omega;
            smoothed_prolongator(level, prolongator_omega, agg, aggregates, level.P);
            level.R = level.P.transpose();
            Level& coarse = levels_.emplace_back();
            matrix_type AP;
            detail::sparse_product(level.A, level.P, AP, /*sorted=*/false);  // only iterated over
            detail::sparse_product(level.R, AP, coarse.A);
            if (!invert_diagonal(coarse)) return;
            theta *= 0.5;
            agg.clear();
            aggregates = 0;
            if (coarse.A.rows() > coarse_size && levels_.size() < static_cast<std::size_t>(max_levels))
                agg = aggregate(coarse.A, theta, aggregates);
        }
        // The coarsest level: a direct solve, by a sparse LU without pivoting where every pivot
        // passes (SymmetricPatternLU's test), by a dense LU with partial pivoting otherwise. On the
        // dam break's PPE (243 coarsest unknowns, 5,465 non-zeros) the dense factorisation took
        // 0.65 ms at the end of a new hierarchy's set-up, and each V-cycle's solve 13 us
        // (docs/benchmarks.md, session 30).
        coarse_sparse_ = coarse_lu_.compute(Eigen::SparseMatrix<S>(levels_.back().A), &levels_.back().A);
        if (!coarse_sparse_) coarse_.compute(Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>(levels_.back().A));
    }

    /// Keeps the hierarchy (prolongators, coarse operators, coarse LU, the finest smoother's
    /// weight) and replaces only the finest level's matrix, which the smoothing and the
    /// fine-level residual use; unknown k of A is unknown k of the matrix before. Returns false,
    /// changing nothing, when there is no hierarchy to keep or A has another size.
    bool refresh_finest(matrix_type&& A) {
        if (levels_.size() < 2 || info_ != Eigen::Success || A.rows() != levels_.front().A.rows()) return false;
        return replace_finest(A);
    }
    /// The same for unknowns that have been renumbered, added and removed: unknown k of A is
    /// unknown previous[k] of the matrix before, or new where previous[k] < 0 (the ISPH solver's
    /// unknowns, which follow the particles as they leave the system and return). Row k of the
    /// finest prolongator becomes that unknown's old row (empty for a new one, which the
    /// smoothing alone then reaches). Returns false, changing nothing, when there is no hierarchy,
    /// `previous` does not have one entry per row of A, or fewer than `least_continued` of the
    /// unknowns continue an old one.
    bool refresh_finest(matrix_type&& A, std::span<const int> previous) {
        if (levels_.size() < 2 || info_ != Eigen::Success || static_cast<Eigen::Index>(previous.size()) != A.rows()) return false;
        Level& finest = levels_.front();
        auto continues = [rows = finest.P.rows()](int old) { return old >= 0 && old < rows; };
        const auto continued = std::count_if(previous.begin(), previous.end(), continues);
        if (static_cast<double>(continued) < least_continued * static_cast<double>(A.rows())) return false;
        matrix_type P(A.rows(), finest.P.cols());
        P.reserve(finest.P.nonZeros() + A.rows());
        for (Eigen::Index k = 0; k < A.rows(); ++k) {
            P.startVec(k);
            const int old = previous[static_cast<std::size_t>(k)];
            if (!continues(old)) continue;
            for (typename matrix_type::InnerIterator it(finest.P, old); it; ++it) P.insertBack(k, it.col()) = it.value();
        }
        P.finalize();
        if (!replace_finest(A)) return false;
        finest.P.swap(P);
        finest.R = finest.P.transpose();
        return true;
    }
    /// The share of the unknowns that must continue old ones for `refresh_finest` to keep the hierarchy.
    static constexpr double least_continued = 0.9;

    /// One V-cycle from a zero guess. Not reentrant: it works in the instance's own storage.
    vector_type solve(const vector_type& b) const {
        vector_type x;
        if (work_.size() != levels_.size()) work_.resize(levels_.size());
        cycle(0, b, x);
        return x;
    }
    Eigen::ComputationInfo info() const { return info_; }
    std::size_t level_count() const { return levels_.size(); }

private:
    struct Level {
        matrix_type A, P, R;
        vector_type inv_diag;
        S omega = 0;
    };

    // Power iteration on D^-1 A (a deterministic start vector), 12 steps. Each product goes in
    // chunks of rows (`for_chunks`), so that in `BasicSurfaceBlockAMG`'s set-up, where this is a
    // task beside the hierarchy's, a thread free of its own task shares it. (As a task it ran
    // Eigen's product on one thread: 4.3 ms of a new 12.9 ms set-up, and the other thread
    // idled for the last 6 ms; docs/benchmarks.md, session 30.)
    static S lambda_max(const matrix_type& A, const vector_type& inv_diag) {
        const Eigen::Index rows = A.rows();
        vector_type v(rows), w(rows);
        for (Eigen::Index k = 0; k < v.size(); ++k) v[k] = S(1) + S(0.1) * std::sin(static_cast<S>(k));
        S lambda = 1;
        for (int it = 0; it < 12; ++it) {
            detail::for_chunks(rows, detail::rows_per_chunk, [&](Eigen::Index begin, Eigen::Index end) {
                for (Eigen::Index i = begin; i < end; ++i) w[i] = inv_diag[i] * detail::row_times(A, i, v);
            });
            const S norm_w = w.norm(), norm_v = v.norm();
            if (!(norm_w > S(0))) break;
            lambda = norm_w / norm_v;
            v = w / norm_w;
        }
        return std::max(lambda, S(1e-12));
    }

    // max_i sum_j |a_ij| / |a_ii| >= lambda_max(D^-1 A) (Gershgorin's circle theorem): a bound,
    // which a power iteration's estimate, always from below, is not. On the dam break's PPE the
    // finest level's top eigenvector sits where the walls' pressure-extrapolation rows meet in a
    // corner: lambda = 1.59 at a/dx = 100 and 200, which 12 power iterations put at 1.32-1.37;
    // the bound is 2.04. Measured (docs/isph_status.md, session 26): before the ISPH solver scaled
    // its wall rows, the cubic-spline PPE at a/dx = 200 did not converge in 400 GMRES applications
    // with the prolongator smoothed at 4 / (3 x 1.32) (nor with converged estimates on every
    // level), and took 10 with the bound. With the wall rows scaled, on nine captured PPEs (cubic and quintic, a/dx = 100
    // and 200) the bound takes as many applications or one fewer (6-10). The smoothers keep the
    // power estimate: with the bound's smaller omega (before the scaling) they took 11 applications, not 8.
    static S gershgorin_bound(const matrix_type& A, const vector_type& inv_diag) {
        const Eigen::Index rows = A.rows();
        std::vector<S> bound(static_cast<std::size_t>((rows + detail::rows_per_chunk - 1) / detail::rows_per_chunk), S(0));
        detail::for_chunks(rows, detail::rows_per_chunk, [&](Eigen::Index begin, Eigen::Index end) {
            S chunk_bound = 0;  // stored once: the chunks' slots share cache lines
            for (Eigen::Index i = begin; i < end; ++i) {
                S row = 0;
                for (typename matrix_type::InnerIterator it(A, i); it; ++it) row += std::abs(it.value());
                chunk_bound = std::max(chunk_bound, row * std::abs(inv_diag[i]));
            }
            bound[static_cast<std::size_t>(begin / detail::rows_per_chunk)] = chunk_bound;
        });
        S largest = S(1e-12);
        for (const S b : bound) largest = std::max(largest, b);
        return largest;
    }

    // Greedy aggregation over the symmetrised strong-coupling graph: (1) a node none of whose
    // strong neighbours is taken roots an aggregate with all of them; (2) a node left over joins
    // the aggregate from (1) of its lowest-numbered strong neighbour in one; (3) the rest group
    // with their free neighbours. Returns agg[i] and the number of aggregates. No step depends
    // on the order in which a node's neighbours are listed, or on repeats, so the lists are
    // left as filled (an entry strong both ways appears twice).
    static std::vector<int> aggregate(const matrix_type& A, double theta, int& count) {
        const int n = static_cast<int>(A.rows());
        const vector_type root = A.diagonal().cwiseAbs().cwiseSqrt();  // |a_ij| >= theta sqrt|a_ii| sqrt|a_jj|: no root per entry
        // Each entry's strength, once; then the symmetrised graph in CSR (both directions).
        std::vector<unsigned char> is_strong(static_cast<std::size_t>(A.nonZeros()));
        std::vector<int> start(static_cast<std::size_t>(n) + 1, 0);
        std::size_t e = 0;
        for (int i = 0; i < n; ++i)
            for (typename matrix_type::InnerIterator it(A, i); it; ++it, ++e) {
                const int j = static_cast<int>(it.col());
                is_strong[e] = j != i && std::abs(it.value()) >= theta * root[i] * root[j];
                if (is_strong[e]) {
                    ++start[static_cast<std::size_t>(i) + 1];
                    ++start[static_cast<std::size_t>(j) + 1];
                }
            }
        for (int i = 0; i < n; ++i) start[i + 1] += start[i];
        std::vector<int> fill(start.begin(), start.end() - 1), neighbours(static_cast<std::size_t>(start[n]));
        e = 0;
        for (int i = 0; i < n; ++i)
            for (typename matrix_type::InnerIterator it(A, i); it; ++it, ++e)
                if (is_strong[e]) {
                    const int j = static_cast<int>(it.col());
                    neighbours[static_cast<std::size_t>(fill[i]++)] = j;
                    neighbours[static_cast<std::size_t>(fill[j]++)] = i;
                }
        auto strong = [&](int i, auto&& f) {
            for (int k = start[i]; k < start[i + 1]; ++k) f(neighbours[static_cast<std::size_t>(k)]);
        };
        std::vector<int> agg(static_cast<std::size_t>(n), -1);
        count = 0;
        for (int i = 0; i < n; ++i) {
            if (agg[i] >= 0) continue;
            bool free = true;
            strong(i, [&](int j) { free = free && agg[j] < 0; });
            if (!free) continue;
            agg[i] = count;
            strong(i, [&](int j) { agg[j] = count; });
            ++count;
        }
        const std::vector<int> first = agg;
        for (int i = 0; i < n; ++i) {
            if (agg[i] >= 0) continue;
            int lowest = n;
            strong(i, [&](int j) {
                if (first[j] >= 0) lowest = std::min(lowest, j);
            });
            if (lowest < n) agg[i] = first[lowest];
        }
        for (int i = 0; i < n; ++i) {
            if (agg[i] >= 0) continue;
            agg[i] = count;
            strong(i, [&](int j) {
                if (agg[j] < 0) agg[j] = count;
            });
            ++count;
        }
        return agg;
    }

    // P = P0 - omega D^-1 (A P0), row by row: row i of A P0 holds, for each aggregate a, the sum
    // of a_ij over the j in row i with agg[j] = a (summed in column order, as Eigen's product of
    // the two would). Exact zeros are dropped.
    static void smoothed_prolongator(const Level& level, S omega, const std::vector<int>& agg, int aggregates, matrix_type& P) {
        const matrix_type& A = level.A;
        auto fill = [&](Eigen::Index begin, Eigen::Index end, auto&& emit) {
            std::vector<int> slot(static_cast<std::size_t>(aggregates), -1), columns;
            std::vector<S> sums;
            for (Eigen::Index i = begin; i < end; ++i) {
                columns.clear();
                sums.clear();
                for (typename matrix_type::InnerIterator it(A, i); it; ++it) {
                    const int a = agg[static_cast<std::size_t>(it.col())];
                    int& at = slot[static_cast<std::size_t>(a)];
                    if (at < 0) {
                        at = static_cast<int>(columns.size());
                        columns.push_back(a);
                        sums.push_back(it.value());
                    } else {
                        sums[static_cast<std::size_t>(at)] += it.value();
                    }
                }
                const int own = agg[static_cast<std::size_t>(i)];
                if (slot[static_cast<std::size_t>(own)] < 0) {  // a row that does not reach its own aggregate
                    slot[static_cast<std::size_t>(own)] = static_cast<int>(columns.size());
                    columns.push_back(own);
                    sums.push_back(S(0));
                }
                const S scale = omega * level.inv_diag[i];
                std::sort(columns.begin(), columns.end());
                for (const int a : columns) {
                    int& at = slot[static_cast<std::size_t>(a)];
                    const S value = (a == own ? S(1) : S(0)) - scale * sums[static_cast<std::size_t>(at)];
                    at = -1;
                    if (value != S(0)) emit(i, a, value);
                }
            }
        };
        detail::build_rows<S>(A.rows(), aggregates, fill, P);
    }

    // The V-cycle, each step one pass over the rows (in parallel where the matrix has more than
    // detail::parallel_nonzeros entries, as Eigen's products) in the instance's storage: the
    // Eigen expressions x = omega D^-1 b; r = b - A x; b_c = R r; x += P x_c;
    // x += omega D^-1 (b - A x) without their temporaries, each row product in `row_times`'s
    // four partial sums (equal to Eigen's to round-off, whatever the thread count). Measured on captured dam-break PPEs (cubic spline, dx = 0.01 m, 2 threads;
    // docs/benchmarks.md, session 27), one SurfaceBlockAMG application: 1.20-1.26 ms -> 0.93-0.98
    // ms in step 5, 2.5-3.0 -> 2.0 ms in step 800 (a block of 6,759 unknowns).
    void cycle(std::size_t l, const vector_type& b, vector_type& x) const {
        const Level& L = levels_[l];
        if (l + 1 == levels_.size()) {
            x = coarse_sparse_ ? coarse_lu_.solve(b) : vector_type(coarse_.solve(b));
            return;
        }
        const Eigen::Index n = L.A.rows();
        const bool parallel = L.A.nonZeros() > detail::parallel_nonzeros;
        vector_type& r = work_[l].residual;
        x.resize(n);
        r.resize(n);
        detail::for_rows(n, parallel, [&](Eigen::Index i) { x[i] = L.omega * (L.inv_diag[i] * b[i]); });
        for (int s = 1; s < sweeps; ++s) jacobi_sweep(L, b, x, r, parallel);
        detail::for_rows(n, parallel, [&](Eigen::Index i) { r[i] = b[i] - detail::row_times(L.A, i, x); });
        Work& coarse = work_[l + 1];
        coarse.rhs.resize(L.R.rows());
        detail::for_rows(L.R.rows(), L.R.nonZeros() > detail::parallel_nonzeros,
                         [&](Eigen::Index k) { coarse.rhs[k] = detail::row_times(L.R, k, r); });
        cycle(l + 1, coarse.rhs, coarse.x);
        detail::for_rows(n, parallel, [&](Eigen::Index i) { x[i] += detail::row_times(L.P, i, coarse.x); });
        for (int s = 0; s < sweeps; ++s) jacobi_sweep(L, b, x, r, parallel);
    }
    // x += omega D^-1 (b - A x), every row from the old x (into `scratch`, which then swaps with x).
    void jacobi_sweep(const Level& L, const vector_type& b, vector_type& x, vector_type& scratch, bool parallel) const {
        detail::for_rows(L.A.rows(), parallel, [&](Eigen::Index i) {
            scratch[i] = x[i] + L.omega * (L.inv_diag[i] * (b[i] - detail::row_times(L.A, i, x)));
        });
        x.swap(scratch);
    }

    // A level is coarsened when it was aggregated (it is larger than coarse_size) and the
    // aggregates are fewer than 9/10 of its unknowns.
    static bool coarsens(const Level& level, const std::vector<int>& agg, int aggregates) {
        return !agg.empty() && aggregates < level.A.rows() * 9 / 10;
    }
    // The finest level's matrix and inverse diagonal become A's (false, changing nothing, for a zero diagonal entry).
    bool replace_finest(matrix_type& A) {
        vector_type inv_diag = A.diagonal().cwiseInverse();
        if (!inv_diag.allFinite()) return false;
        levels_.front().A.swap(A);
        levels_.front().inv_diag.swap(inv_diag);
        return true;
    }
    bool invert_diagonal(Level& level) {
        level.inv_diag = level.A.diagonal().cwiseInverse();
        if (!level.inv_diag.allFinite()) info_ = Eigen::NumericalIssue;
        return info_ == Eigen::Success;
    }

    // A level's storage for the V-cycle: its right-hand side and solution (coarse levels), and
    // its residual.
    struct Work {
        vector_type rhs, x, residual;
    };

    std::vector<Level> levels_;
    mutable std::vector<Work> work_;  // one per level, sized by solve
    std::vector<int> finest_agg_;  // aggregate_finest's result, for finish
    int finest_aggregates_ = 0;
    Eigen::PartialPivLU<Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>> coarse_;
    SymmetricPatternLU<S> coarse_lu_;  // the coarsest level's sparse LU, used where coarse_sparse_
    bool coarse_sparse_ = false;
    Eigen::ComputationInfo info_ = Eigen::Success;
};

/// \brief Fill-reducing column ordering for Eigen's SparseLU: approximate minimum degree on the
/// pattern of A + A^T (Amestoy, Davis & Duff 1996, SIAM J. Matrix Anal. Appl. 17:886-905), in
/// the convention SparseLU reads.
///
/// Eigen's `AMDOrdering` returns the inverse permutation (new index -> old, the convention of
/// its Cholesky solvers, which invert it before use), while SparseLU reads its column
/// permutation as old -> new; handed to SparseLU directly, AMD's ordering is scrambled (a
/// dam-break PPE block of 5,693 unknowns: 24 M non-zeros in L + U and 34 s to factorise,
/// against 1.2 M and 0.25 s with COLAMD). Inverted, it is the cheapest good ordering Eigen has
/// for these nearly symmetric patterns. Measured, one thread (docs/benchmarks.md, session 16):
/// the splash-phase block above, COLAMD 0.18 s ordering + 0.25 s factorisation against AMD
/// 0.03 s + 0.13 s (with `PatternReusingLU`'s pivoting); a 20,000-unknown two-ring lattice
/// 2.9 s + 7.3 s against 0.1 s + 2.2 s.
template <class StorageIndex>
struct SymmetricAMDOrdering {
    using PermutationType = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, StorageIndex>;
    template <class MatrixType>
    void operator()(const MatrixType& A, PermutationType& permutation) const {
        PermutationType new_to_old;
        Eigen::AMDOrdering<StorageIndex>()(A, new_to_old);  // symmetrises the pattern itself
        permutation = new_to_old.inverse();
    }
};

/// \brief The sparse LU of the PPE's free-surface block (and of a whole small or splashing
/// system): `SymmetricPatternLU` where its diagonal pivots pass the pivoting threshold, else
/// Eigen's SparseLU in the same elimination order; the ordering and the symbolic analysis are
/// kept while the matrix keeps its pattern, as the PPE of a still tank does from step to step.
///
/// Ordering and pivoting: approximate minimum degree on A + A^T (`SymmetricAMDOrdering`), or
/// an order the caller gives; SparseLU in its symmetric mode (the diagonal is the preferred
/// pivot while it is at least `pivot_threshold` times the largest entry of its column, otherwise
/// partial pivoting; Eigen's default, 1, is plain partial pivoting). The PPE rows are diagonally
/// dominant except near the free surface, where the diagonal is down to 0.07 of the row's
/// off-diagonal sum: the threshold keeps the ordering's pivots there and falls back to pivoting
/// only where a diagonal is really small. Where SparseLU would keep every diagonal pivot,
/// `SymmetricPatternLU` computes the same factors 3x faster (one thread, the dam break's
/// collapse, a block of 2,084 unknowns: 0.9 ms against 2.6 ms; its analysis, given the order,
/// 0.45 ms against 2.3 ms), so it goes first. A factorisation it refuses costs that attempt on
/// top of SparseLU's: in the dam break's splash (t = 0.8-0.9 s at dx = 0.01 m) 71 of 125 blocks
/// need pivoting, so `SurfaceBlockAMG` sends a block whose order it carried from a pivoted one
/// to `compute_pivoting` at once (docs/benchmarks.md, session 29).
template <class S>
class PatternReusingLU {
public:
    using matrix_type = Eigen::SparseMatrix<S>;
    using vector_type = Eigen::Matrix<S, Eigen::Dynamic, 1>;
    static constexpr double pivot_threshold = SymmetricPatternLU<S>::pivot_threshold;
    /// The fill that the SparseLU factors' first allocation is sized for: nnz(L + U) <=
    /// fill_estimate x nnz(A) (beyond it SparseLU grows its storage by 1.5x at a time).
    static constexpr int fill_estimate = 4;

    /// Eigen's SparseLU with its first allocation for the factors sized by `fill_estimate`
    /// instead of Eigen's 20. The PPE blocks fill little: nnz(L + U) / nnz(A) = 1.6 / 1.8 / 2.5 on
    /// blocks of 2,084 / 3,495 / 6,759 unknowns (the cubic-spline dam break at dx = 0.01 m, steps
    /// 5, 400 and 800), and Eigen's 20x made the numerical factorisation about twice as slow:
    /// 6.1 / 12.3 / 30.5 ms against 2.5 / 6.0 / 15.8 ms with 4, one thread, the same factors
    /// (docs/benchmarks.md, session 27).
    using eigen_lu_type = Eigen::SparseLU<matrix_type, SymmetricAMDOrdering<int>>;
    class lu_type : public eigen_lu_type {
    public:
        lu_type() { this->m_perfv.fillfactor = fill_estimate; }
        /// SparseLU's analyzePattern with the elimination order given instead of its ordering's
        /// (order[k]: the column eliminated k-th), in the symmetric mode, which does not
        /// postorder the elimination tree (Eigen 3.4's SparseLU::analyzePattern, step by step).
        void analyze_in_order(const matrix_type& A, std::span<const int> order) {
            eigen_assert(this->m_symmetricmode && A.isCompressed());
            const auto n = static_cast<Eigen::Index>(order.size());
            this->m_perm_c.resize(n);
            for (Eigen::Index k = 0; k < n; ++k) this->m_perm_c.indices()[order[static_cast<std::size_t>(k)]] = static_cast<int>(k);
            this->m_mat = A;
            this->m_mat.uncompress();
            for (Eigen::Index i = 0; i < n; ++i) {  // permute the column pointers only
                this->m_mat.outerIndexPtr()[this->m_perm_c.indices()[i]] = A.outerIndexPtr()[i];
                this->m_mat.innerNonZeroPtr()[this->m_perm_c.indices()[i]] = A.outerIndexPtr()[i + 1] - A.outerIndexPtr()[i];
            }
            typename eigen_lu_type::IndexVector first_row_element;
            Eigen::internal::coletree(this->m_mat, this->m_etree, first_row_element);
            this->m_analysisIsOk = true;
        }
    };

    PatternReusingLU() { configure(pivoting_); }
    /// Sets `lu` up as this class factorises (a fresh solver to compare with, in tests).
    static void configure(eigen_lu_type& lu) {
        lu.isSymmetric(true);
        lu.setPivotThreshold(static_cast<S>(pivot_threshold));
    }

    using row_matrix_type = typename SymmetricPatternLU<S>::row_matrix_type;
    /// Factorises A in the AMD order of A + A^T; true when it succeeded and is usable (see
    /// `factorised`). A_rows: A stored by rows, or null (see `SymmetricPatternLU::compute`).
    bool compute(const matrix_type& A, const row_matrix_type* A_rows = nullptr) {
        pivoted_ = !direct_.compute(A, A_rows);
        return !pivoted_ || pivot_in_order(A, direct_.ordering());
    }
    /// The same in the order given (see `SymmetricPatternLU::compute(A, order)`).
    bool compute(const matrix_type& A, std::span<const int> order, const row_matrix_type* A_rows = nullptr) {
        pivoted_ = !direct_.compute(A, order, A_rows);
        return !pivoted_ || pivot_in_order(A, direct_.ordering());
    }
    /// The same with SparseLU's pivoting at once, not trying without it first (for a matrix
    /// like one that needed pivoting before).
    bool compute_pivoting(const matrix_type& A, std::span<const int> order) {
        pivoted_ = true;
        return pivot_in_order(A, order);
    }
    vector_type solve(const vector_type& b) const { return pivoted_ ? vector_type(pivoting_.solve(b)) : direct_.solve(b); }
    /// SparseLU flags only exactly zero pivots; a near-singular matrix (a splash clump whose
    /// symmetric-gradient rows nearly cancel) overflows instead, so the determinant is checked too.
    bool factorised() const {
        return pivoted_ ? pivoting_.info() == Eigen::Success && std::isfinite(pivoting_.logAbsDeterminant()) : direct_.factorised();
    }
    /// The elimination order of the last factorisation.
    std::span<const int> ordering() const { return pivoted_ ? std::span<const int>(pivoting_order_) : direct_.ordering(); }
    /// Whether the last factorisation needed SparseLU's pivoting.
    bool pivoted() const { return pivoted_; }
    /// How many symbolic analyses the factorisations so far took (both kinds).
    std::size_t analyses() const { return direct_.analyses() + pivoting_analyses_; }

private:
    // SparseLU in the order the direct attempt used (its analysis kept while the pattern and the
    // order stay the same).
    bool pivot_in_order(const matrix_type& A, std::span<const int> order) {
        if (!A.isCompressed()) {  // the analysis reads the column starts of a compressed matrix
            matrix_type compressed = A;
            compressed.makeCompressed();
            return pivot_in_order(compressed, order);
        }
        if (!std::equal(order.begin(), order.end(), pivoting_order_.begin(), pivoting_order_.end()) || !pivoting_pattern_.matches(A)) {
            pivoting_.analyze_in_order(A, order);
            ++pivoting_analyses_;
            pivoting_order_.assign(order.begin(), order.end());
            pivoting_pattern_.store(A);
        }
        pivoting_.factorize(A);
        return factorised();
    }

    SymmetricPatternLU<S> direct_;
    lu_type pivoting_;
    bool pivoted_ = false;
    std::size_t pivoting_analyses_ = 0;
    std::vector<int> pivoting_order_;
    detail::StoredPattern pivoting_pattern_;  // the pattern of pivoting_'s analysis
};

/// \brief AMG on the Z-matrix part, sparse LU on the block of non-Z rows (see the file comment).
/// \tparam WithNeighbours  true: the block is the non-Z rows and every unknown they reach
///                         (`SurfaceBlockAMG`); false: the non-Z rows alone (`SurfaceRowsAMG`).
///
/// The neighbours put the coupling between the band and the rest into the exact solve, at the
/// price of a block 2.2-2.5x larger in 2D and 3.0-3.3x in 3D, where a sparse LU's fill grows
/// faster with the block (nested-dissection separators: n^(1/2) unknowns in 2D, n^(2/3) in 3D).
/// Measured (ConsistentISPH, cubic spline, surrogate_drop 0): the 2D dam break at dx = 0.02 m, 1 s,
/// 2 threads, takes 27.8 s and 4.1 BiCGSTAB iterations per step with the neighbours, 31.8 s and 7.3
/// without; a 3D column (24 x 24 x 48 particles, 91,260 with the walls), one thread, 3.6 s per step
/// and 6 iterations with, 1.8 s and 8 without. ConsistentISPH therefore uses `SurfaceBlockAMG` in
/// 2D, `SurfaceRowsAMG` in 3D (docs/isph_status.md, session 22).
template <class S, bool WithNeighbours>
class BasicSurfaceBlockAMG {
public:
    using matrix_type = Eigen::SparseMatrix<S, Eigen::RowMajor, int>;
    using vector_type = Eigen::Matrix<S, Eigen::Dynamic, 1>;

    /// In the multigrid's surrogate, a non-Z row's negative off-diagonals smaller than this
    /// fraction of the row's largest off-diagonal are lumped onto its diagonal too, as smoothed
    /// aggregation lumps weak connections (Vanek, Mandel & Brezina 1996, the filtered matrix).
    /// A two-ring row's many small far entries otherwise widen the prolongator and the coarse
    /// operators; the exact block solves those rows anyway. Measured (ConsistentISPH, one
    /// thread, per step; 0 lumps the positive entries only): a 3D column at 16 across, quintic,
    /// 4.5 s at 0, 2.5 s at 0.02, 2.3 s at 0.05, the same 9 BiCGSTAB iterations; at 0.1 143
    /// iterations. 24 across, cubic: 1.77 / 1.29 / 1.22 s, 8 iterations. The 2D dam-break
    /// column (a/dx = 100, quintic): 163-164 ms at 0, 159-160 ms at 0.02, 3.75 iterations both.
    /// Default 0.02 in 3D (`SurfaceRowsAMG`) and 0 in 2D (`SurfaceBlockAMG`): in 2D it saved
    /// nothing measurable. (A blow-up of the dam break at dx = 0.01 m with 0.02 in 2D was the run
    /// loop's sliver step before an output time, fixed in session 23; with the fix that run
    /// passes t = 0.6 s, beyond the old failure at 0.42 s.)
    double surrogate_drop = WithNeighbours ? 0.0 : 0.02;
    /// Set-ups one multigrid hierarchy serves. The particles move a fraction of dx per step, so
    /// the coarse levels of one step's surrogate still precondition the next steps' well: a
    /// `compute` within this many of the last full set-up, with the same number of unknowns
    /// (`compute(A)`) or with most unknowns continuing old ones (`compute(A, previous)`), replaces
    /// only the finest level's matrix and, when mapped, its prolongator's rows
    /// (`AggregationAMG::refresh_finest`); the block's LU is new every time. The ISPH solver maps
    /// the unknowns through the particles (KrylovSolver::hierarchy_reuse, default 4 there; in the
    /// bench's dam-break step 11-23 % faster, over the dam-break second no change: docs/benchmarks.md,
    /// session 28). Measured with the unmapped reuse (ConsistentISPH dam break, session 23):
    /// at dx = 0.01 m, one thread, the first 0.15 s take 8.5-10.7 s with 4 against 12.1-13.8 s
    /// with 1 (4.41 against 4.40 iterations per step); over the whole second the number of
    /// unknowns changes nearly every step after the impact (flagged surface, removed particles)
    /// and the gain is gone (dx = 0.02 m, one thread: 39.1 against 40.3 s; dx = 0.01 m, two
    /// threads: 214 against 205 s); index-matched on the splash (from t = 0.8 s at dx = 0.01 m)
    /// the kept hierarchies took 41.9 GMRES applications per step instead of 9.9 (session 28).
    /// 1: a new hierarchy every set-up.
    int hierarchy_reuse = 1;

    /// Sets up for A. Within `hierarchy_reuse` set-ups of the last full one, and with as many
    /// unknowns, it keeps the multigrid hierarchy for A's unknowns as numbered (the caller's
    /// promise that unknown k is the same as before).
    BasicSurfaceBlockAMG& compute(const matrix_type& A) { return set_up(A, nullptr); }
    /// The same for unknowns that follow something that moves: unknown k of A is unknown
    /// previous[k] of the last set-up's matrix (-1: new; see `AggregationAMG::refresh_finest`).
    /// An empty `previous` (no relation to the last set-up) builds a new hierarchy.
    BasicSurfaceBlockAMG& compute(const matrix_type& A, std::span<const int> previous) { return set_up(A, &previous); }

    vector_type solve(const vector_type& r) const {
        if (direct_) return lu_.solve(r);
        vector_type z = amg_.solve(r);
        if (block_.empty()) return z;
        // The residual r - A z on the block's rows only (the rest is not used), then on all rows
        // (in the instance's storage: this is not reentrant either).
        const auto size = static_cast<Eigen::Index>(block_.size());
        local_.resize(size);
        const Eigen::Index block_nonzeros = size * (A_.nonZeros() / std::max<Eigen::Index>(A_.rows(), 1));
        detail::for_rows(size, block_nonzeros > detail::parallel_nonzeros, [&](Eigen::Index k) {
            const int i = block_[static_cast<std::size_t>(k)];
            local_[k] = r[i] - detail::row_times(A_, i, z);
        });
        correction_ = lu_.solve(local_);
        for (Eigen::Index k = 0; k < size; ++k) z[block_[static_cast<std::size_t>(k)]] += correction_[k];
        residual_.resize(A_.rows());
        detail::for_rows(A_.rows(), A_.nonZeros() > detail::parallel_nonzeros,
                         [&](Eigen::Index i) { residual_[i] = r[i] - detail::row_times(A_, i, z); });
        z += amg_.solve(residual_);
        return z;
    }
    Eigen::ComputationInfo info() const { return info_; }
    std::size_t block_size() const { return block_.size(); }
    /// Whether the last `compute` kept an earlier multigrid hierarchy (see `hierarchy_reuse`).
    bool hierarchy_kept() const { return hierarchy_kept_; }
    /// Whether the last `compute` factorised the block in the order carried from the set-up
    /// before (see `carried_order`) rather than in a new one.
    bool order_carried() const { return order_carried_; }

private:
    // compute's work; previous: null for the numbered unknowns of compute(A).
    BasicSurfaceBlockAMG& set_up(const matrix_type& A, const std::span<const int>* previous) {
        const auto n = static_cast<int>(A.rows());
        // The block: the non-Z rows (a positive off-diagonal) and, WithNeighbours, every unknown
        // their rows reach.
        std::vector<unsigned char> in_block(static_cast<std::size_t>(n), 0);
        detail::for_rows(n, A.nonZeros() > detail::parallel_nonzeros, [&](Eigen::Index i) {
            bool diagonal = false, positive = false;
            for (typename matrix_type::InnerIterator it(A, i); it; ++it) {
                diagonal = diagonal || it.col() == i;
                positive = positive || (it.col() != i && it.value() > S(0));
            }
            in_block[static_cast<std::size_t>(i)] = diagonal && positive;
        });
        std::vector<unsigned char> member = in_block;
        if constexpr (WithNeighbours)
            for (int i = 0; i < n; ++i)
                if (in_block[static_cast<std::size_t>(i)])
                    for (typename matrix_type::InnerIterator it(A, i); it; ++it) member[static_cast<std::size_t>(it.col())] = 1;
        // A system no larger than the multigrid's coarsest level (a small tank), or one whose
        // block is every unknown (a splash, a thin layer): its sparse LU is the preconditioner,
        // exact, and cheaper than the dense LU that multigrid would take of the whole surrogate
        // plus the block's sparse LU, or than a multigrid hierarchy the block solve overrides.
        direct_ = n <= amg_.coarse_size || std::all_of(member.begin(), member.end(), [](unsigned char m) { return m != 0; });
        if (direct_) {
            block_.clear();
            rank_.clear();
            order_carried_ = false;
            hierarchy_age_ = hierarchy_reuse;  // the hierarchy, if any, is out of date: rebuild it next time
            hierarchy_kept_ = false;
            info_ = lu_.compute(Eigen::SparseMatrix<S>(A), &A) ? Eigen::Success : Eigen::NumericalIssue;
            return *this;
        }
        block_.clear();
        std::vector<int> position(static_cast<std::size_t>(n), -1);
        for (int i = 0; i < n; ++i)
            if (member[static_cast<std::size_t>(i)]) {
                position[static_cast<std::size_t>(i)] = static_cast<int>(block_.size());
                block_.push_back(i);
            }
        // The set-up as OpenMP tasks on up to two threads. One takes the block's matrix and LU.
        // The other builds the surrogate, copies A for `solve` and keeps or rebuilds the
        // multigrid hierarchy; a new hierarchy's finest spectral estimate is a task of its own,
        // and the row loops (the prolongator, the Galerkin products, Gershgorin's bound, the
        // power iteration) go in chunks that a thread done with its task joins. Each chunk writes its own rows: the
        // result does not depend on the threads. The LU's elimination order is carried from the
        // last set-up while the hierarchy is kept (see `carried_order`). Measured on the PPE of
        // step 5 of the dam break (cubic spline, a/dx = 100, 2 threads; docs/benchmarks.md,
        // session 29), against session 28's set-up (the surrogate first, then SparseLU beside the
        // hierarchy): 4.4-5.2 ms instead of 7.5-7.7 ms where the hierarchy is kept, 13.5 instead
        // of 15.8 ms for a new one.
        const std::vector<int> order = carried_order(A, position, previous);
        // A block carried from one that needed pivoting goes to SparseLU's pivoting at once (in
        // the dam break's splash 71 of 125 blocks do; a new order always tries without).
        const bool pivoted_before = !order.empty() && lu_.pivoted();
        matrix_type M;
        Eigen::SparseMatrix<S> B;
        S lambda = 1;
        bool block_ok = true, keep = false, fresh = false;
        SHOAL_OMP(parallel num_threads(std::min(2, max_threads())))
        SHOAL_OMP(single)
        {
            if (!block_.empty()) {
                SHOAL_OMP(task shared(A, B, block_ok, order, position, pivoted_before))
                {
                    block_matrix(A, position, block_rows_, B);
                    block_ok = order.empty()   ? lu_.compute(B, &block_rows_)
                               : pivoted_before ? lu_.compute_pivoting(B, order)
                                                : lu_.compute(B, order, &block_rows_);
                }
            }
            surrogate(A, in_block, M);
            A_ = A;
            keep = hierarchy_age_ < hierarchy_reuse &&
                   (previous ? amg_.refresh_finest(std::move(M), *previous) : amg_.refresh_finest(std::move(M)));
            fresh = !keep && amg_.set_finest(std::move(M));
            if (fresh) {
                SHOAL_OMP(task shared(lambda))
                lambda = amg_.finest_lambda();
                amg_.aggregate_finest();
                amg_.finish();
            }
        }
        if (fresh) amg_.set_finest_lambda(lambda);
        hierarchy_age_ = keep ? hierarchy_age_ + 1 : 1;
        hierarchy_kept_ = keep;
        order_carried_ = !order.empty();
        rank_.assign(static_cast<std::size_t>(n), -1);
        if (block_ok && !block_.empty()) {
            const auto eliminated = lu_.ordering();
            for (std::size_t k = 0; k < eliminated.size(); ++k) rank_[static_cast<std::size_t>(block_[static_cast<std::size_t>(eliminated[k])])] = static_cast<int>(k);
        }
        info_ = amg_.info() == Eigen::Success && block_ok ? Eigen::Success : Eigen::NumericalIssue;
        return *this;
    }

    // The block's elimination order for this set-up, as positions in the block: the last
    // set-up's order carried through the unknowns' map (previous; null: unknown k is unknown k),
    // an unknown new to the block placed just before its first neighbour in the old order (after
    // the rest when it has none), while the hierarchy is kept: within hierarchy_reuse set-ups of
    // a new one, and when at least AggregationAMG::least_continued of the block's unknowns were in
    // the last block. Otherwise empty: a new approximate-minimum-degree order. A set-up that
    // builds a new hierarchy orders anew, so a run restarted there (ThreeStepISPH's
    // restart_alignment) factorises as the uninterrupted run. Measured on the dam break (cubic
    // spline, a/dx = 100, docs/benchmarks.md, session 29): the analysis in a carried order takes
    // 0.57 ms, against 2.4-2.5 ms for the AMD ordering before the analysis, and the factors are
    // 1.3 % larger (nnz(L + U) / nnz(B) 1.687 against 1.665, the collapse's first 110 set-ups;
    // in the splash, t = 0.8-0.9 s, 2.58 against 2.14).
    std::vector<int> carried_order(const matrix_type& A, const std::vector<int>& position, const std::span<const int>* previous) const {
        const auto size = block_.size();
        const bool mapped = previous && static_cast<Eigen::Index>(previous->size()) == A.rows();
        if (hierarchy_age_ >= hierarchy_reuse || rank_.empty() || size == 0 || (!mapped && (previous || static_cast<std::size_t>(A.rows()) != rank_.size())))
            return {};
        auto old_rank = [&](int unknown) {
            const int old = mapped ? (*previous)[static_cast<std::size_t>(unknown)] : unknown;
            return old >= 0 && static_cast<std::size_t>(old) < rank_.size() ? rank_[static_cast<std::size_t>(old)] : -1;
        };
        // Sort keys: 2 rank + 1 for an unknown of the old order, 2 rank for a new one placed just
        // before the lowest-ranked old neighbour (rank: its place in the old order).
        std::vector<long> key(size);
        std::size_t carried = 0;
        const long last = 2 * static_cast<long>(rank_.size()) + 2;
        for (std::size_t k = 0; k < size; ++k) {
            const int unknown = block_[k];
            if (const int r = old_rank(unknown); r >= 0) {
                key[k] = 2 * static_cast<long>(r) + 1;
                ++carried;
                continue;
            }
            key[k] = last;
            for (typename matrix_type::InnerIterator it(A, unknown); it; ++it)
                if (position[static_cast<std::size_t>(it.col())] >= 0)
                    if (const int r = old_rank(static_cast<int>(it.col())); r >= 0) key[k] = std::min(key[k], 2 * static_cast<long>(r));
        }
        if (static_cast<double>(carried) < AggregationAMG<S>::least_continued * static_cast<double>(size)) return {};
        std::vector<int> order(size);
        for (std::size_t k = 0; k < size; ++k) order[k] = static_cast<int>(k);
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)]; });
        return order;
    }

    // The surrogate M of A: each block row's positive off-diagonals, and those smaller than
    // surrogate_drop x its largest, lumped onto its diagonal, and that diagonal then raised to at
    // least the sum of the row's remaining off-diagonal magnitudes (weak diagonal dominance).
    // Lumping keeps the row sum, and a two-ring row can have a negative one. On a state of the
    // dam break at dx = 0.01 m (cubic spline, t = 0.95 s, 21,481 unknowns; reached by a run with
    // an experimental kept hierarchy, and failing the same way from a fresh solver) 792 rows did,
    // the worst at -3.1 times its diagonal; the V-cycle on that surrogate grew the residual about
    // 6x per application, and GMRES stalled at a relative residual of 0.05 after 2,000
    // applications. With the raise it converges in 9. PPEs captured from steps 5, 400 and 800 of
    // the same dam break (worst row sums -0.13 to -0.61 times the diagonal) take the same 6, 9
    // and 11 applications as without it. The block's exact solve takes those rows as they are in
    // A (docs/isph_status.md, session 28).
    // (Results are written into an argument: Eigen 3.4's SparseMatrix has no move assignment.)
    void surrogate(const matrix_type& A, const std::vector<unsigned char>& in_block, matrix_type& M) const {
        M = A;
        for (int i = 0; i < static_cast<int>(M.rows()); ++i) {
            if (!in_block[static_cast<std::size_t>(i)]) continue;
            S lumped = 0, largest = 0, negative = 0;
            S* diagonal = nullptr;
            if (surrogate_drop > 0)
                for (typename matrix_type::InnerIterator it(M, i); it; ++it)
                    if (it.col() != i) largest = std::max(largest, std::abs(it.value()));
            const S weak = static_cast<S>(surrogate_drop) * largest;
            for (typename matrix_type::InnerIterator it(M, i); it; ++it) {
                if (it.col() == i)
                    diagonal = &it.valueRef();
                else if (it.value() > S(0) || -it.value() < weak) {
                    lumped += it.value();
                    it.valueRef() = S(0);
                } else {
                    negative -= it.value();
                }
            }
            *diagonal = std::max(*diagonal + lumped, negative);
        }
        M.prune(S(0));
    }

    // The block's rows and columns of A (position: an unknown's place in the block, -1 outside),
    // by rows and by columns. Positions increase with the unknown's index, so a row of A visited
    // in column order gives the block's columns in order: the rows are written as they are read,
    // then stored by column too (the LU reads both).
    void block_matrix(const matrix_type& A, const std::vector<int>& position, matrix_type& rows, Eigen::SparseMatrix<S>& B) const {
        const auto size = static_cast<Eigen::Index>(block_.size());
        rows.resize(size, size);
        rows.reserve(A.nonZeros() * size / std::max<Eigen::Index>(A.rows(), 1) + size);
        for (std::size_t k = 0; k < block_.size(); ++k) {
            rows.startVec(static_cast<Eigen::Index>(k));
            for (typename matrix_type::InnerIterator it(A, block_[k]); it; ++it)
                if (const int at = position[static_cast<std::size_t>(it.col())]; at >= 0) rows.insertBack(static_cast<Eigen::Index>(k), at) = it.value();
        }
        rows.finalize();
        B = rows;
    }

    matrix_type A_;  // a copy: a reused preconditioner must not point at a matrix gone out of scope
    matrix_type block_rows_;  // the block's rows for the LU's factorisation (see block_matrix); storage kept between set-ups
    mutable vector_type local_, correction_, residual_;  // solve's storage
    AggregationAMG<S> amg_;
    PatternReusingLU<S> lu_;
    std::vector<int> block_;
    std::vector<int> rank_;  // each unknown's place in the block's elimination order (-1: not in the block)
    bool direct_ = false;
    int hierarchy_age_ = 0;  // set-ups served by the current hierarchy
    bool hierarchy_kept_ = false;
    bool order_carried_ = false;
    Eigen::ComputationInfo info_ = Eigen::Success;
};

/// The block: the non-Z rows and every unknown they reach (the 2D default; see above).
template <class S>
using SurfaceBlockAMG = BasicSurfaceBlockAMG<S, true>;
/// The block: the non-Z rows alone (the 3D default; see above).
template <class S>
using SurfaceRowsAMG = BasicSurfaceBlockAMG<S, false>;

}  // namespace shoal
