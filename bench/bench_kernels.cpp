// Kernel throughput: evaluations of W and of grad W per second, for every kernel, in 2D and 3D,
// in double and float. Run: build/bench/bench_kernels
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "shoal/kernels/cubic_spline.hpp"
#include "shoal/kernels/quintic_spline.hpp"
#include "shoal/kernels/wendland.hpp"

namespace {

constexpr std::size_t batch = 4096;

template <class K>
struct Samples {
    using S = typename K::scalar_type;
    std::vector<S> r;
    std::vector<shoal::Vec<S, K::dim>> rij;
    S h = S(0.013);
    Samples() {
        std::mt19937 rng(42);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        const double reach = K::support * static_cast<double>(h);
        while (r.size() < batch) {
            shoal::Vec<double, K::dim> d;
            for (int k = 0; k < K::dim; ++k) d[k] = reach * u(rng);
            if (d.norm() >= reach) continue;
            rij.push_back(d.template cast<S>());
            r.push_back(static_cast<S>(d.norm()));
        }
    }
};

template <class K>
void BM_KernelW(benchmark::State& state) {
    const Samples<K> s;
    const K kernel{};
    for (auto _ : state) {
        typename K::scalar_type sum = 0;
        for (std::size_t n = 0; n < batch; ++n) sum += kernel.W(s.r[n], s.h);
        benchmark::DoNotOptimize(sum);
    }
    state.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(state.iterations() * batch), benchmark::Counter::kIsRate);
}

template <class K>
void BM_KernelGradW(benchmark::State& state) {
    const Samples<K> s;
    const K kernel{};
    for (auto _ : state) {
        shoal::Vec<typename K::scalar_type, K::dim> sum = shoal::Vec<typename K::scalar_type, K::dim>::Zero();
        for (std::size_t n = 0; n < batch; ++n) sum += kernel.gradW(s.rij[n], s.r[n], s.h);
        benchmark::DoNotOptimize(sum);
    }
    state.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(state.iterations() * batch), benchmark::Counter::kIsRate);
}

#define SHOAL_KERNEL_BENCH(...)               \
    BENCHMARK_TEMPLATE(BM_KernelW, __VA_ARGS__); \
    BENCHMARK_TEMPLATE(BM_KernelGradW, __VA_ARGS__)

SHOAL_KERNEL_BENCH(shoal::CubicSpline<2>);
SHOAL_KERNEL_BENCH(shoal::CubicSpline<3>);
SHOAL_KERNEL_BENCH(shoal::CubicSpline<2, float>);
SHOAL_KERNEL_BENCH(shoal::CubicSpline<3, float>);
SHOAL_KERNEL_BENCH(shoal::WendlandC2<2>);
SHOAL_KERNEL_BENCH(shoal::WendlandC2<3>);
SHOAL_KERNEL_BENCH(shoal::WendlandC2<2, float>);
SHOAL_KERNEL_BENCH(shoal::WendlandC2<3, float>);
SHOAL_KERNEL_BENCH(shoal::WendlandC4<2>);
SHOAL_KERNEL_BENCH(shoal::WendlandC4<3>);
SHOAL_KERNEL_BENCH(shoal::WendlandC4<2, float>);
SHOAL_KERNEL_BENCH(shoal::WendlandC4<3, float>);
SHOAL_KERNEL_BENCH(shoal::QuinticSpline<2>);
SHOAL_KERNEL_BENCH(shoal::QuinticSpline<3>);
SHOAL_KERNEL_BENCH(shoal::QuinticSpline<2, float>);
SHOAL_KERNEL_BENCH(shoal::QuinticSpline<3, float>);

}  // namespace
