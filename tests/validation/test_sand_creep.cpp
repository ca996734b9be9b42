// The seed paper's Cross law (eq. 12: mu_0 = 1000 mu_B, mu_B = 0.1 Pa s, tau_B = 250 Pa) has no
// yield surface, so a sand layer on a slope creeps as a viscous layer does. A uniform submerged
// layer d = 0.24 m thick (the beach's) on a 6 % slope, periodic along the slope, free surface
// on top: the pore water's hydrostatic pressure carries the water's share of the weight, so the
// layer is driven by its buoyant weight, rho' g S with rho' = rho_s - rho_w = 1000 kg/m^3, here
// as a body force (rho' / rho_s) g along the slope on the sand alone (rho_s = 2000 kg/m^3).
// Steady state: tau(y) = rho' g S (d - y) and u(d) = int_0^d gamma_dot(tau(y)) dy, gamma_dot(tau)
// the inverse of tau = mu(gamma_dot) gamma_dot; for a constant mu this is rho' g S d^2 / (2 mu).
// Threshold fixed before the run: the surface velocity within 10 % of that integral.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "shoal/integrators/three_step_isph.hpp"
#include "shoal/rheology/cross.hpp"
#include "shoal/scenes/lattice.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_sand_creep {

namespace {
using V = shoal::Vec<double, 2>;
struct Composition : shoal::isph::Consistent {
    using rheology = shoal::Cross;
    using viscous = shoal::ImplicitMorrisViscosity;
};
using Solver = shoal::ThreeStepISPH<2, double, Composition>;
constexpr double d = 0.24, slope = 0.06, rho_s = 2000, rho_w = 1000, g = 9.81, dx = 0.02, length = 0.2, t_end = 6.0;

// gamma_dot with mu(gamma_dot) gamma_dot = tau (monotone for the Cross law), by bisection.
double shear_rate_at(const shoal::Cross& law, double tau) {
    double lo = 0, hi = tau / law.mu_inf;
    for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (law.viscosity(mid) * mid < tau ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

// The steady velocity at height y above the bed: int_0^y gamma_dot(tau(s)) ds (Simpson).
double steady_velocity(const shoal::Cross& law, double y, double drive) {
    const int n = 2000;
    const double step = y / n;
    double sum = 0;
    for (int k = 0; k <= n; ++k) {
        const double weight = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
        sum += weight * shear_rate_at(law, drive * (d - k * step));
    }
    return sum * step / 3;
}
}  // namespace

TEST_CASE("the paper's Cross law creeps as a viscous layer: a submerged 0.24 m sand layer on a 6 % slope",
          "[validation][rheology][cross][creep]") {
    const auto law = shoal::Cross::paper(0.1, 250, 1000);
    const double theta = std::atan(slope), g_buoyant = (rho_s - rho_w) / rho_s * g;
    Solver::Options o;
    o.sph.dx = dx;
    o.sph.rho0 = rho_s;
    o.rheology = law;
    o.sph.gravity = V(g_buoyant * std::sin(theta), -g_buoyant * std::cos(theta));
    Solver::state_type state;
    auto& p = state.particles;
    const double mass = shoal::lattice_mass<Solver::kernel_type>(dx, o.sph.h(), rho_s);
    const int layers = shoal::wall_layers_for<Solver::kernel_type>(o.sph.h_over_dx);
    shoal::add_fluid_block(p, V(0, 0), V(length, d), dx, rho_s, 0, mass);
    const std::size_t fluid = p.size();
    for (std::size_t i = 0; i < fluid; ++i)
        p[shoal::field::pressure][i] = rho_s * g_buoyant * std::cos(theta) * (d - p[shoal::field::position][i][1]);
    shoal::add_block(p, V(0, -layers * dx), V(length, 0), dx, rho_s, shoal::ParticleKind::wall, 0, mass);
    const shoal::Domain<2, double> domain{V(0, -layers * dx), V(length, d + 0.1), {shoal::Boundary::periodic, shoal::Boundary::open}};
    Solver solver(o, domain);
    while (state.time < t_end - 1e-12) {
        const auto limits = solver.limits(state);
        solver.step(state, std::min({limits.smallest(), 0.01, t_end - state.time}));
    }
    // The top layer of particles against the steady profile at their height.
    double measured = 0, expected = 0, worst_profile = 0;
    int top = 0;
    const double drive = (rho_s - rho_w) * g * std::sin(theta);
    for (std::size_t i = 0; i < fluid; ++i) {
        const V x = p[shoal::field::position][i];
        const double u = p[shoal::field::velocity][i][0];
        const double exact = steady_velocity(law, std::clamp(x[1], 0.0, d), drive);
        worst_profile = std::max(worst_profile, std::abs(u - exact));
        if (x[1] > d - dx) {
            measured += u;
            expected += exact;
            ++top;
        }
    }
    measured /= top;
    expected /= top;
    const double surface = steady_velocity(law, d, drive);
    const double tau_bed = drive * d;
    const double mu_bed = law.viscosity(shear_rate_at(law, tau_bed));
    const double error = std::abs(measured / expected - 1);
    std::printf("paper's Cross law, submerged layer d = %.2f m on slope %.2f (dx %.2f m, t = %.0f s): top-layer velocity %.4f m/s "
                "against the steady solution %.4f m/s there (error %.2f %%, limit 10 %%); surface %.4f m/s; largest profile error "
                "%.4f m/s; rho' g S d^2 / (2 mu) with mu at the bed stress (%.0f Pa, mu %.1f Pa s) %.4f m/s, with mu_0 %.4f m/s\n",
                d, slope, dx, t_end, measured, expected, 100 * error, surface, worst_profile, tau_bed, mu_bed,
                tau_bed * d / (2 * mu_bed), tau_bed * d / (2 * law.mu0));
    CHECK(error <= 0.10);
}

}  // namespace test_sand_creep
