// Reproducibility: the same inputs give bit-identical particle data run after run and for 1
// and 2 OpenMP threads (every loop writes per-particle results; no order-dependent reductions).
// WCSPH and ISPH (ConsistentISPH) on a coarse dam break, 30 steps of a fixed dt.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "shoal/core/parallel.hpp"
#include "shoal/integrators/three_step_isph.hpp"
#include "shoal/integrators/wcsph.hpp"
#include "shoal/scenes/dam_break.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_reproducibility {

namespace {

// Positions, velocities, pressures and densities after the run, as raw doubles.
template <class Solver>
std::vector<double> run_dam_break(int threads, typename Solver::Options o, double dt) {
    shoal::set_threads(threads);
    const double dx = 0.1;
    o.sph.dx = dx;
    typename Solver::state_type state;
    const shoal::DamBreakGeometry geometry{};
    shoal::build_dam_break(state.particles, geometry, dx, o.sph.rho0,
                           shoal::wall_layers_for<typename Solver::kernel_type>(o.sph.h_over_dx));
    Solver solver(o);
    for (int k = 0; k < 30; ++k) solver.step(state, dt);
    std::vector<double> out;
    const auto& p = state.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (int d = 0; d < 2; ++d) {
            out.push_back(p[shoal::field::position][i][d]);
            out.push_back(p[shoal::field::velocity][i][d]);
        }
        out.push_back(p[shoal::field::pressure][i]);
        out.push_back(p[shoal::field::density][i]);
    }
    return out;
}

bool bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

template <class Solver>
void check_reproducible(const char* name, typename Solver::Options o, double dt) {
    const int before = shoal::max_threads();
    const auto one = run_dam_break<Solver>(1, o, dt);
    const auto one_again = run_dam_break<Solver>(1, o, dt);
    const auto two = run_dam_break<Solver>(2, o, dt);
    shoal::set_threads(before);
    std::printf("%s: %zu values after 30 steps; 1 thread twice %s, 1 vs 2 threads %s (OpenMP %s)\n", name, one.size(),
                bit_identical(one, one_again) ? "identical" : "DIFFERENT", bit_identical(one, two) ? "identical" : "DIFFERENT",
                shoal::has_openmp ? "on" : "off");
    CHECK(bit_identical(one, one_again));
    CHECK(bit_identical(one, two));
}

}  // namespace

TEST_CASE("WCSPH is bit-identical run after run and for 1 and 2 threads", "[reproducibility]") {
    shoal::WCSPH<2>::Options o;
    o.max_velocity = 2 * std::sqrt(9.81 * 2.0);
    check_reproducible<shoal::WCSPH<2>>("WCSPH dam break", o, 2e-4);
}

TEST_CASE("ISPH is bit-identical run after run and for 1 and 2 threads", "[reproducibility]") {
    check_reproducible<shoal::ConsistentISPH<2>>("ISPH dam break", {}, 2e-3);
}

}  // namespace test_reproducibility
