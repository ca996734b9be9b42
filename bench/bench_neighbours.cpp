// Neighbour throughput: build + full sweep of all pairs within 2 dx on a jittered lattice of
// N = 1e4, 1e5, 1e6 particles, 2D and 3D, 1 and 2 threads, for shoal's cell list and, as a peer
// in the same binary, nanoflann's k-d tree (build + radius query for every particle).
// "pairs_per_s" counts unordered pairs {i, j} found per second of build + sweep, for all.
// Run: build/bench/bench_neighbours [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "shoal/core/parallel.hpp"
#include "shoal/neighbours/cell_list.hpp"

#if defined(SHOAL_BENCH_WITH_NANOFLANN)
#include <nanoflann.hpp>
#endif

namespace {

template <int D>
using Points = std::vector<shoal::Vec<double, D>>;

// Jittered lattice of about n points, spacing dx = 1, jitter +-0.1 dx, in lattice order.
template <int D>
Points<D> jittered_lattice(std::size_t n) {
    const auto side = static_cast<int>(std::ceil(std::pow(static_cast<double>(n), 1.0 / D)));
    std::mt19937 rng(2026);
    std::uniform_real_distribution<double> jitter(-0.1, 0.1);
    Points<D> x;
    x.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
        shoal::Vec<double, D> p;
        std::size_t rem = k;
        for (int d = 0; d < D; ++d, rem /= static_cast<std::size_t>(side)) p[d] = static_cast<double>(rem % side) + jitter(rng);
        x.push_back(p);
    }
    return x;
}

constexpr double radius = 2.0;  // 2 dx

void report(benchmark::State& state, std::int64_t pairs, std::size_t n) {
    state.counters["pairs"] = static_cast<double>(pairs);
    state.counters["pairs_per_s"] = benchmark::Counter(static_cast<double>(pairs) * static_cast<double>(state.iterations()),
                                                       benchmark::Counter::kIsRate);
    state.counters["particles_per_s"] =
        benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Half sweep: each unordered pair visited once (serial).
template <int D>
void BM_CellList_PairSweep(benchmark::State& state) {
    const Points<D> x = jittered_lattice<D>(static_cast<std::size_t>(state.range(0)));
    shoal::CellList<D> cells;
    cells.build(x, radius);  // first touch of the grid's memory, outside the timing (a solver rebuilds every step)
    std::int64_t pairs = 0;
    for (auto _ : state) {
        cells.build(x, radius);
        std::int64_t count = 0;
        double checksum = 0;
        cells.for_each_pair([&](std::size_t, std::size_t, const shoal::Vec<double, D>&, double r2) {
            ++count;
            checksum += r2;
        });
        benchmark::DoNotOptimize(checksum);
        pairs = count;
    }
    report(state, pairs, x.size());
}

// Gather sweep: every particle visits all its neighbours (each pair seen twice), in parallel.
template <int D>
void BM_CellList_NeighbourSweep(benchmark::State& state) {
    const Points<D> x = jittered_lattice<D>(static_cast<std::size_t>(state.range(0)));
    shoal::set_threads(static_cast<int>(state.range(1)));
    shoal::CellList<D> cells;
    cells.build(x, radius);  // first touch, outside the timing
    std::int64_t pairs = 0;
    for (auto _ : state) {
        cells.build(x, radius);
        std::int64_t count = 0;
        const auto n = static_cast<std::ptrdiff_t>(x.size());
        SHOAL_OMP(parallel for schedule(static) reduction(+ : count))
        for (std::ptrdiff_t i = 0; i < n; ++i) {
            std::int64_t mine = 0;
            cells.for_each_neighbour(static_cast<std::size_t>(i), [&](std::size_t, const shoal::Vec<double, D>&, double r2) {
                mine += r2 >= 0.0;
            });
            count += mine;
        }
        pairs = count / 2;
    }
    report(state, pairs, x.size());
}

#if defined(SHOAL_BENCH_WITH_NANOFLANN)
template <int D>
struct PointCloud {
    const Points<D>& x;
    std::size_t kdtree_get_point_count() const { return x.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return x[i][static_cast<int>(d)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
};

// A result set that only counts (nanoflann's fastest path: no storage, no sorting).
struct CountingResultSet {
    double radius_sq;
    std::size_t count = 0;
    std::size_t size() const { return count; }
    bool full() const { return true; }
    bool addPoint(double dist_sq, std::size_t) {
        if (dist_sq <= radius_sq) ++count;
        return true;
    }
    double worstDist() const { return radius_sq; }
};

template <int D>
void BM_Nanoflann_BuildAndRadiusQuery(benchmark::State& state) {
    using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud<D>>, PointCloud<D>, D>;
    const Points<D> x = jittered_lattice<D>(static_cast<std::size_t>(state.range(0)));
    shoal::set_threads(static_cast<int>(state.range(1)));
    const PointCloud<D> cloud{x};
    std::int64_t pairs = 0;
    for (auto _ : state) {
        Tree tree(D, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
        tree.buildIndex();
        std::int64_t count = 0;
        const auto n = static_cast<std::ptrdiff_t>(x.size());
        SHOAL_OMP(parallel for schedule(static) reduction(+ : count))
        for (std::ptrdiff_t i = 0; i < n; ++i) {
            CountingResultSet result{radius * radius};
            tree.findNeighbors(result, x[static_cast<std::size_t>(i)].data(), nanoflann::SearchParams(32, 0.0f, false));
            count += static_cast<std::int64_t>(result.count) - 1;  // the query point finds itself
        }
        pairs = count / 2;
    }
    report(state, pairs, x.size());
}
#endif

void sizes(benchmark::internal::Benchmark* b) {
    for (const std::int64_t n : {10'000, 100'000, 1'000'000}) b->Args({n});
    b->Unit(benchmark::kMillisecond)->UseRealTime();
}
void sizes_and_threads(benchmark::internal::Benchmark* b) {
    for (const std::int64_t threads : {1, 2})
        for (const std::int64_t n : {10'000, 100'000, 1'000'000}) b->Args({n, threads});
    b->ArgNames({"n", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK_TEMPLATE(BM_CellList_PairSweep, 2)->Apply(sizes);
BENCHMARK_TEMPLATE(BM_CellList_PairSweep, 3)->Apply(sizes);
BENCHMARK_TEMPLATE(BM_CellList_NeighbourSweep, 2)->Apply(sizes_and_threads);
BENCHMARK_TEMPLATE(BM_CellList_NeighbourSweep, 3)->Apply(sizes_and_threads);
#if defined(SHOAL_BENCH_WITH_NANOFLANN)
BENCHMARK_TEMPLATE(BM_Nanoflann_BuildAndRadiusQuery, 2)->Apply(sizes_and_threads);
BENCHMARK_TEMPLATE(BM_Nanoflann_BuildAndRadiusQuery, 3)->Apply(sizes_and_threads);
#endif

}  // namespace

BENCHMARK_MAIN();
