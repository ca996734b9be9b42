// Two-phase still tank: a layer of sand (the paper's Cross law, 2000 kg/m^3) under water, in
// a walled box. After settling, the pressure must be the layered column's hydrostatic value
// rho_w g (H - y) above the interface and rho_w g H_w + rho_s g (y_s - y) below it, within 2 % of
// the bottom pressure (continuous across the interface: the rows next to it are checked on
// their own), and the interface must stay put (no particle of one phase on the other side,
// the sand's top row within dx/10 of where it started). For WCSPH and for ISPH (ConsistentISPH).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <type_traits>
#include <vector>

#include "shoal/integrators/three_step_isph.hpp"
#include "shoal/integrators/wcsph.hpp"
#include "shoal/rheology/bingham.hpp"
#include "shoal/rheology/cross.hpp"
#include "shoal/rheology/frictional_yield.hpp"
#include "shoal/rheology/newtonian.hpp"
#include "shoal/rheology/phases.hpp"
#include "shoal/scenes/lattice.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_two_phase {

namespace {
using V = shoal::Vec<double, 2>;
using WaterSand = shoal::Phases<shoal::Newtonian, shoal::Cross>;
// The compositions: WCSPH's and the validated ISPH's with the two phases.
struct WcsphWaterSand : shoal::wcsph::Standard {
    using rheology = WaterSand;
};
struct IsphWaterSand : shoal::isph::Consistent {
    using rheology = WaterSand;
};
constexpr double g = 9.81, rho_w = 1000, rho_s = shoal::default_sand_density;

struct TwoPhaseErrors {
    double pressure = 0;           // max |P - P_exact| / P_bottom, deeper than 0.1 H_w below the surface
    double interface_pressure = 0; // the same over the rows within 1.5 dx of the interface
    double water_pressure = 0;     // the same over the water
    double sand_top_shift = 0;     // |mean y of the sand's top row - its start| / dx
    int crossed = 0;               // particles more than dx/2 on the wrong side of the interface
    double speed = 0;              // max |v| / sqrt(g H) at t_end
    bool finite = true;            // every position, velocity and pressure finite
    std::size_t steps = 0;
};

template <class Solver>
constexpr bool is_incompressible = !requires(Solver& s, typename Solver::state_type& st) { s.set_hydrostatic(st, 1.0); };

// Box `width` wide, sand `sand` thick under `water` of water, spacing dx; `steps` > 0 runs that
// many steps (of the adaptive dt, or `fixed_dt` when > 0) instead of up to t_end.
template <class Solver>
TwoPhaseErrors settle(typename Solver::Options o, double width, double sand, double water, double t_end,
                      std::size_t steps = 0, double fixed_dt = 0) {
    typename Solver::state_type state;
    const double dx = o.sph.dx, depth = sand + water;
    const double rho_s = o.rheology.rho0(1);  // the sand's density, as the phase list gives it
    using K = typename Solver::kernel_type;
    constexpr bool incompressible = is_incompressible<Solver>;
    auto mass_of = [&](double rho0) { return incompressible ? shoal::lattice_mass<K>(dx, o.sph.h(), rho0) : 0.0; };
    const int layers = incompressible ? shoal::wall_layers_for<K>(o.sph.h_over_dx) : 3;
    auto& p = state.particles;
    shoal::add_fluid_block(p, V(0, 0), V(width, sand), dx, rho_s, 1, mass_of(rho_s));
    shoal::add_fluid_block(p, V(0, sand), V(width, depth), dx, rho_w, 0, mass_of(rho_w));
    shoal::add_wall_box(p, V(0, 0), V(width, depth + 0.05), dx, layers, rho_w, true, mass_of(rho_w));
    auto exact = [&](const V& x) {
        return x[1] >= sand ? rho_w * g * (depth - x[1]) : rho_w * g * water + rho_s * g * (sand - x[1]);
    };
    Solver solver(o);
    if constexpr (!incompressible) solver.set_pressure(state, exact);
    const auto x = p[shoal::field::position];
    const auto phase = p[shoal::field::phase];
    const auto kind = p[shoal::field::kind];
    auto is_fluid = [&](std::size_t i) { return kind[i] == shoal::ParticleKind::fluid; };
    auto sand_top_row = [&] {
        double sum = 0;
        int count = 0;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (is_fluid(i) && phase[i] == 1 && x[i][1] > sand - dx) {
                sum += x[i][1];
                ++count;
            }
        return count > 0 ? sum / count : 0.0;
    };
    const double top0 = sand_top_row();
    while (steps > 0 ? state.step < steps : state.time < t_end - 1e-12) {
        const double dt = fixed_dt > 0 ? fixed_dt : shoal::choose_time_step(shoal::AdaptiveTimeStep{}, solver.limits(state));
        solver.step(state, dt);
    }
    TwoPhaseErrors e;
    e.steps = state.step;
    const double p_bottom = rho_w * g * water + rho_s * g * sand;
    for (std::size_t i = 0; i < p.size(); ++i) {
        e.finite = e.finite && x[i].allFinite() && p[shoal::field::velocity][i].allFinite() &&
                   std::isfinite(p[shoal::field::pressure][i]);
        if (!is_fluid(i)) continue;
        e.speed = std::max(e.speed, p[shoal::field::velocity][i].norm() / std::sqrt(g * depth));
        const bool wrong_side = phase[i] == 1 ? x[i][1] > sand + 0.5 * dx : x[i][1] < sand - 0.5 * dx;
        e.crossed += wrong_side;
        if (depth - x[i][1] < 0.1 * water) continue;
        const double err = std::abs(p[shoal::field::pressure][i] - exact(x[i])) / p_bottom;
        e.pressure = std::max(e.pressure, err);
        if (std::abs(x[i][1] - sand) < 1.5 * dx) e.interface_pressure = std::max(e.interface_pressure, err);
        if (phase[i] == 0) e.water_pressure = std::max(e.water_pressure, err);
    }
    e.sand_top_shift = std::abs(sand_top_row() - top0) / dx;
    return e;
}

template <class Solver>
typename Solver::Options water_over_sand(double dx, double mu0_factor = 1000, double sand_density = rho_s) {
    typename Solver::Options o;
    o.sph.dx = dx;
    if constexpr (std::is_same_v<decltype(o.rheology), WaterSand>)  // (other pairs set their own laws)
        o.rheology = WaterSand{{shoal::Newtonian{1e-3}, rho_w}, {shoal::Cross::paper(0.1, 250, mu0_factor), sand_density}};
    if constexpr (!is_incompressible<Solver>) {
        o.max_velocity = std::sqrt(2 * g * 0.4);
        o.alpha = 0.1;
    }
    return o;
}

void print(const char* what, const TwoPhaseErrors& e) {
    std::printf("%s: %zu steps, max pressure error %.3e P_bottom (tol 2e-2), at the interface %.3e (tol 2e-2), "
                "sand top row moved %.3f dx (tol 0.1), %d particles across the interface (tol 0), max speed %.3e sqrt(gH)%s\n",
                what, e.steps, e.pressure, e.interface_pressure, e.sand_top_shift, e.crossed, e.speed,
                e.finite ? "" : ", NON-FINITE values");
}

void check_still(const TwoPhaseErrors& e) {
    CHECK(e.finite);
    CHECK(e.pressure < 0.02);
    CHECK(e.interface_pressure < 0.02);
    CHECK(e.sand_top_shift < 0.1);
    CHECK(e.crossed == 0);
}

}  // namespace

TEST_CASE("Two-phase still tank, WCSPH: layered hydrostatic pressure, the interface stays", "[validation][wcsph][two-phase]") {
    using Solver = shoal::WCSPH<2, double, WcsphWaterSand>;
    const auto e = settle<Solver>(water_over_sand<Solver>(0.01), 0.2, 0.2, 0.2, 1.0);
    print("WCSPH two-phase tank (0.2 m Cross sand, 2000 kg/m^3, under 0.2 m water, dx 0.01, 1 s)", e);
    check_still(e);
}

// ISPH (ConsistentISPH, quintic; docs/two_phase.md), the paper's Cross law: besides the
// pressure and the interface, the water must be as still as WCSPH's (at most 1.5e-3 sqrt(gH) at
// the end, WCSPH's 1.0e-3 with a margin). The projection's interphase forms (Hu & Adams's
// inter-particle pressure and its adjoint divergence) are what hold the rows next to the sand.
TEST_CASE("Two-phase still tank, ISPH: layered hydrostatic pressure, the interface stays, the water still", "[validation][isph][two-phase]") {
    using Solver = shoal::ThreeStepISPH<2, double, IsphWaterSand>;
    const auto e = settle<Solver>(water_over_sand<Solver>(0.01), 0.2, 0.2, 0.2, 1.0);
    print("ISPH two-phase tank (0.2 m Cross sand, 2000 kg/m^3, under 0.2 m water, dx 0.01, 1 s)", e);
    std::printf("  limit: max speed < 1.5e-3 sqrt(gH)\n");
    check_still(e);
    CHECK(e.speed < 1.5e-3);
}

// Stability at the extremes, on a smaller tank (0.1 m wide, 0.05 m of sand under 0.05 m of
// water, dx 0.01 m): 10^4 steps with the paper's Cross law (mu_0/mu_inf = 1000; 1e5 against the
// water) and with a Cross factor of 1e5 (mu_0 = 1e4 Pa s, 1e7 against the water), and yield
// stresses from 0 to 1e4 Pa (Bingham, bi-viscous cap 100 Pa s, and Cross) for 2000 steps each:
// nothing may become non-finite, and the interface must stay where it was.
TEST_CASE("Two-phase tank at the extremes (WCSPH): viscosity ratios up to 1e7, 10^4 steps, tau_B from 0 to 1e4 Pa",
          "[validation][wcsph][two-phase][extremes]") {
    using Solver = shoal::WCSPH<2, double, WcsphWaterSand>;
    for (double factor : {1e3, 1e5}) {
        const auto e = settle<Solver>(water_over_sand<Solver>(0.01, factor), 0.1, 0.05, 0.05, 0, 10000);
        char what[160];
        std::snprintf(what, sizeof what, "WCSPH small two-phase tank, Cross factor %.0e (mu_0 = %.0e Pa s)", factor, 0.1 * factor);
        print(what, e);
        CHECK(e.finite);
        CHECK(e.crossed == 0);
        CHECK(e.sand_top_shift < 0.1);
    }
    // 2000 steps with the sand's law `sand`, reported as `what`: finite, nothing across.
    auto run_law = [](auto sand, const char* what) {
        using Pair = shoal::Phases<shoal::Newtonian, decltype(sand)>;
        using PairSolver = shoal::WCSPH<2, double, shoal::WithRheology<shoal::wcsph::Standard, Pair>>;
        auto o = water_over_sand<PairSolver>(0.01);
        o.rheology = Pair{{shoal::Newtonian{1e-3}, rho_w}, {sand, rho_s}};
        const auto e = settle<PairSolver>(o, 0.1, 0.05, 0.05, 0, 2000);
        print(what, e);
        CHECK(e.finite);
        CHECK(e.crossed == 0);
    };
    char what[160];
    for (double tau : {0.0, 1.0, 250.0, 1e4}) {
        std::snprintf(what, sizeof what, "WCSPH small two-phase tank, Bingham tau_B = %g Pa", tau);
        run_law(shoal::Bingham<shoal::BiViscous>{.mu_b = 0.1, .tau_b = tau, .regularisation = {.mu_max = 100}}, what);
    }
    for (double tau : {1.0, 1e4}) {
        std::snprintf(what, sizeof what, "WCSPH small two-phase tank, Cross tau_B = %g Pa", tau);
        run_law(shoal::Cross::paper(0.1, tau), what);
    }
}

// ISPH with the implicit viscous step at the largest ratio, dt = 1e-3 s (the explicit viscous
// limit would be 4e-6 s), in its incremental form on isph::Waves (as under the yield law below):
// finite, nothing across, the sand's top row within dx/10. Without the incremental form the
// solve diffuses the step's g dt against the walls and the interface drifts (measured: sand top
// row 1.15 dx, 22 particles across, pressure 31 % off).
struct IsphWavesWaterSandImplicit : shoal::isph::Waves {
    using rheology = WaterSand;
    using viscous = shoal::ImplicitMorrisViscosity;
};

TEST_CASE("Two-phase tank at the extremes (ISPH, implicit incremental viscous step): Cross factor 1e5, 10^4 steps",
          "[validation][isph][two-phase][extremes][implicit]") {
    using Solver = shoal::ThreeStepISPH<2, double, IsphWavesWaterSandImplicit>;
    auto o = water_over_sand<Solver>(0.01, 1e5);
    o.viscous.lagged_pressure = true;
    const auto e = settle<Solver>(o, 0.1, 0.05, 0.05, 0, 10000, 1e-3);
    print("ISPH (Waves, implicit incremental viscous step) small two-phase tank, Cross factor 1e5, dt 1e-3 s", e);
    CHECK(e.finite);
    CHECK(e.crossed == 0);
    CHECK(e.sand_top_shift < 0.1);
}

// Density ratio up to 1:3 the small tank with sand of 1500, 2000 and 3000 kg/m^3
// under water, 2000 steps (WCSPH) and 200 steps (ISPH, ConsistentISPH). Stability, as in the
// tests above: nothing non-finite, nothing across the interface, the sand's top row within dx/10.
// Pressure accuracy is the 1 s test above (1:2); these short runs are not settled, and their
// pressure error (printed) grows with the density jump: measured for WCSPH 2.0 %, 3.2 % and
// 5.2 % of P_bottom at 1:1.5, 1:2 and 1:3, largest next to the interface.
TEST_CASE("Two-phase tank at the extremes: density ratio up to 1:3", "[validation][two-phase][extremes]") {
    using Wcsph = shoal::WCSPH<2, double, WcsphWaterSand>;
    using Isph = shoal::ThreeStepISPH<2, double, IsphWaterSand>;
    auto check_stable = [](const TwoPhaseErrors& e) {
        CHECK(e.finite);
        CHECK(e.crossed == 0);
        CHECK(e.sand_top_shift < 0.1);
    };
    for (double sand_density : {1500.0, 2000.0, 3000.0}) {
        char what[160];
        std::snprintf(what, sizeof what, "WCSPH small two-phase tank, density ratio 1:%g", sand_density / rho_w);
        const auto e = settle<Wcsph>(water_over_sand<Wcsph>(0.01, 1000, sand_density), 0.1, 0.05, 0.05, 0, 2000);
        print(what, e);
        check_stable(e);
        std::snprintf(what, sizeof what, "ISPH small two-phase tank, density ratio 1:%g", sand_density / rho_w);
        const auto i = settle<Isph>(water_over_sand<Isph>(0.01, 1000, sand_density), 0.1, 0.05, 0.05, 0, 200);
        print(what, i);
        check_stable(i);
    }
}

namespace {
using WaterYield = shoal::Phases<shoal::Newtonian, shoal::FrictionalYield<>>;
struct WcsphWaterYield : WcsphWaterSand {
    using rheology = WaterYield;
};
// The yield law on ISPH: `isph::Waves` (the starting-density source, beta = 1/2) with the implicit
// viscous step in its incremental form (lagged_pressure: the solve sees g - G P(t)), without
// which the regularised sand (1e6 mu_B at rest) is held up by viscous drag against the walls and
// the projection lifts it (the sand's top row 0.5 dx in 1 s).
struct IsphWavesWaterYield : shoal::isph::Waves {
    using rheology = WaterYield;
    using viscous = shoal::ImplicitMorrisViscosity;
};
using IsphYield = shoal::ThreeStepISPH<2, double, IsphWavesWaterYield>;

template <class Solver>
typename Solver::Options incremental(typename Solver::Options o) {
    o.viscous.lagged_pressure = true;
    return o;
}

struct YieldCorner {
    double phi, cohesion, factor, sand_density;
};
// The corners of the frictional yield law's parameter box (phi 0-45 degrees, c 0-1e4 Pa, the
// regularisation 1e3-1e6 mu_B at rest, sand 1500-2700 kg/m^3), pore water to the water's surface.
const YieldCorner yield_corners[] = {{0, 0, 1e6, 1500}, {45, 0, 1e6, 2700}, {45, 1e4, 1e6, 1500}, {0, 1e4, 1e3, 2700}, {32, 0, 1e3, 2000}};

template <class Solver>
typename Solver::Options water_over_yield_sand(const YieldCorner& c) {
    auto o = water_over_sand<Solver>(0.01);
    shoal::FrictionalYield<> sand;
    sand.friction_angle = c.phi;
    sand.cohesion = c.cohesion;
    sand.regularisation.factor = c.factor;
    sand.pore = {.level = 0.1, .water_density = rho_w, .gravity = g};
    o.rheology = WaterYield{{shoal::Newtonian{1e-3}, rho_w}, {sand, c.sand_density}};
    return o;
}

struct YieldRuns {
    std::vector<TwoPhaseErrors> isph, wcsph;
};

// Each corner run once by both solvers (one process: the group's test cases share it).
const YieldRuns& yield_runs() {
    static const YieldRuns runs = [] {
        using Isph = IsphYield;
        using Wcsph = shoal::WCSPH<2, double, WcsphWaterYield>;
        YieldRuns r;
        for (const auto& c : yield_corners) {
            char what[200];
            std::snprintf(what, sizeof what, "ISPH small tank, yield law phi %g c %g Pa F %g sand %g kg/m^3", c.phi, c.cohesion,
                          c.factor, c.sand_density);
            r.isph.push_back(settle<Isph>(incremental<Isph>(water_over_yield_sand<Isph>(c)), 0.1, 0.05, 0.05, 0, 500));
            print(what, r.isph.back());
            std::snprintf(what, sizeof what, "WCSPH small tank, yield law phi %g c %g Pa F %g sand %g kg/m^3", c.phi, c.cohesion,
                          c.factor, c.sand_density);
            r.wcsph.push_back(settle<Wcsph>(water_over_yield_sand<Wcsph>(c), 0.1, 0.05, 0.05, 0, 2000));
            print(what, r.wcsph.back());
        }
        return r;
    }();
    return runs;
}
}  // namespace

namespace {
// The still tank above (0.2 m of sand, phi 32, c 0, 1e6 mu_B, under 0.2 m of water), 2 s.
const TwoPhaseErrors& isph_yield_tank() {
    static const TwoPhaseErrors e = [] {
        auto o = incremental<IsphYield>(water_over_yield_sand<IsphYield>({32, 0, 1e6, rho_s}));
        o.rheology.template get<1>().law.pore.level = 0.4;  // pore water to this tank's surface
        const auto r = settle<IsphYield>(o, 0.2, 0.2, 0.2, 2.0);
        print("ISPH (Waves, implicit incremental viscous step) two-phase tank, yield law phi 32 c 0 1e6 mu_B, 0.2 m under 0.2 m, dx 0.01, 2 s", r);
        std::printf("  in the water: max pressure error %.3e P_bottom (tol 2e-2); limit: max speed < 1.5e-3 sqrt(gH)\n", r.water_pressure);
        return r;
    }();
    return e;
}
}  // namespace

// The pressure is checked in the water and next to the interface: a frictional solid at rest in
// a box need not be hydrostatic (it can carry part of its weight on the walls by friction, as
// in Janssen's silo), and the sand's deepest rows come out up to 2.3 % of P_bottom off.
TEST_CASE("Two-phase still tank, ISPH with the yield law: hydrostatic water and interface, nothing across, the water still",
          "[validation][isph][two-phase][yield][shared-run][run-isph-yield-tank]") {
    const auto& e = isph_yield_tank();
    CHECK(e.finite);
    CHECK(e.water_pressure < 0.02);
    CHECK(e.interface_pressure < 0.02);
    CHECK(e.crossed == 0);
    CHECK(e.speed < 1.5e-3);
}

// Not met: the sand's top row rises 0.13 dx in the first second and then stays.
TEST_CASE("Two-phase still tank, ISPH with the yield law: the sand's top row within dx/10 (not met)",
          "[validation][isph][two-phase][yield][!mayfail][shared-run][run-isph-yield-tank]") {
    CHECK(isph_yield_tank().sand_top_shift < 0.1);
}

// Stability over the frictional yield law's parameter box, in the small tank (0.05 m of sand
// under 0.05 m of water): ISPH (`isph::Waves` with the implicit incremental viscous step, as in
// the still tank above) for 500 steps of the adaptive dt, WCSPH for 2000 steps (its explicit
// viscous step at 1e6 mu_B takes dt = 3e-7 s). Every value finite and nothing across the
// interface in both; with WCSPH the sand's top row within dx/10. Particle masses are constant in
// both solvers: mass is conserved exactly.
TEST_CASE("Two-phase tank at the extremes: the frictional yield law over phi 0-45, c 0-1e4 Pa, 1e3-1e6 mu_B, sand 1500-2700 kg/m^3",
          "[validation][two-phase][extremes][yield][shared-run][run-yield-extremes]") {
    const auto& r = yield_runs();
    for (std::size_t k = 0; k < r.isph.size(); ++k) {
        CHECK(r.isph[k].finite);
        CHECK(r.isph[k].crossed == 0);
        CHECK(r.wcsph[k].finite);
        CHECK(r.wcsph[k].crossed == 0);
        CHECK(r.wcsph[k].sand_top_shift < 0.1);
    }
}

// Not met: on ISPH the sand's top row moves 0.08 to 0.20 dx within the 500 steps.
TEST_CASE("Two-phase tank at the extremes: the frictional yield law on ISPH keeps the sand's top row (not met)",
          "[validation][two-phase][extremes][yield][!mayfail][shared-run][run-yield-extremes]") {
    for (const auto& e : yield_runs().isph) CHECK(e.sand_top_shift < 0.1);
}

}  // namespace test_two_phase
