// Hydrostatic tank (2D, 40 particles deep): after settling, pressure against rho g (H - y)
// within 2 % of rho g H away from the surface, maximum speed below 1e-3 sqrt(g H), and no
// fluid particle inside a wall. WCSPH only for now: the ISPH scheme does not settle yet (see
// docs/isph_status.md), so no ISPH case is claimed here.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "shoal/integrators/wcsph.hpp"
#include "shoal/scenes/lattice.hpp"

namespace {
using V = shoal::Vec<double, 2>;

struct HydrostaticErrors {
    double pressure;      // max |P - rho g (H - y)| / (rho g H), deeper than 0.1 H
    double speed;         // max |v| / sqrt(g H)
    double penetration;   // how far the deepest fluid particle is inside a wall (<= 0: none), m
};

template <class Solver>
HydrostaticErrors settle(typename Solver::Options o, double width, double depth, double t_end) {
    typename Solver::state_type state;
    const double dx = o.sph.dx;
    shoal::add_fluid_block(state.particles, V(0, 0), V(width, depth), dx, o.sph.rho0);
    shoal::add_wall_box(state.particles, V(0, 0), V(width, depth + 0.1), dx, 3, o.sph.rho0);
    Solver solver(o);
    solver.set_hydrostatic(state, depth);
    while (state.time < t_end) solver.step(state, shoal::choose_time_step(shoal::AdaptiveTimeStep{}, solver.limits(state)));
    const double g = 9.81, rho0 = o.sph.rho0;
    HydrostaticErrors e{0, 0, -1};
    const auto& p = state.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p[shoal::field::kind][i] != shoal::ParticleKind::fluid) continue;
        const V x = p[shoal::field::position][i];
        e.speed = std::max(e.speed, p[shoal::field::velocity][i].norm() / std::sqrt(g * depth));
        e.penetration = std::max({e.penetration, -x[0], x[0] - width, -x[1]});
        if (depth - x[1] < 0.1 * depth) continue;
        e.pressure = std::max(e.pressure, std::abs(p[shoal::field::pressure][i] - rho0 * g * (depth - x[1])) / (rho0 * g * depth));
    }
    return e;
}

}  // namespace

// One settling run (about 16,000 steps), shared by the two test cases below.
const HydrostaticErrors& wcsph_tank() {
    static const HydrostaticErrors errors = [] {
        using Solver = shoal::WCSPH<2>;
        Solver::Options o;
        o.sph.dx = 0.01;
        const double depth = 0.4, width = 0.2;
        o.max_velocity = std::sqrt(2 * 9.81 * depth);
        o.alpha = 0.1;
        o.delta = 0.1;
        const auto e = settle<Solver>(o, width, depth, 1.5);
        std::printf("WCSPH hydrostatic, 40 particles deep, t = 1.5 s: max pressure error %.3e rho g H (tol 2e-2), "
                    "max speed %.3e sqrt(gH) (target 1e-3), deepest wall penetration %.3e m (tol 0)\n",
                    e.pressure, e.speed, e.penetration);
        return e;
    }();
    return errors;
}

TEST_CASE("WCSPH hydrostatic tank: pressure is rho g (H - y) and no particle enters a wall", "[validation][wcsph]") {
    const auto& e = wcsph_tank();
    CHECK(e.pressure < 0.02);
    CHECK(e.penetration <= 0.0);
}

// Not met yet: the speed falls to 4e-4 sqrt(gH) by t = 0.6 s, then a slow rearrangement of the
// square lattice near the bottom (the same with delta = 0 and with mu = 0) brings it back to
// about 3e-3 sqrt(gH) by t = 1.5 s. Kept visible, allowed to fail, until it is fixed.
TEST_CASE("WCSPH hydrostatic tank: speed below 1e-3 sqrt(gH) (target not yet met)", "[validation][wcsph][!mayfail]") {
    CHECK(wcsph_tank().speed < 1e-3);
}
