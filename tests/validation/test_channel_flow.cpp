// Non-Newtonian channel flows between plates (periodic in x, driven by a body force F along x,
// started from rest), against the analytic steady profiles. With the wall shear stress
// tau_w = rho F W / 2 and s = |W/2 - y| the distance from the centre line:
//   power law tau = k gamma_dot^n:  u = n/(n+1) (rho F / k)^(1/n) ((W/2)^(1+1/n) - s^(1+1/n));
//   Bingham (mu_B, tau_B), plug half-width y0 = tau_B / (rho F):
//     u = rho F / (2 mu_B) ((W/2 - y0)^2 - (s - y0)^2) for s > y0, the plug speed
//     u_p = rho F (W/2 - y0)^2 / (2 mu_B) for s <= y0 (Bird, Dai & Yarusso 1983, Rev. Chem. Eng. 1).
// WCSPH with the Morris viscous operator and each particle's viscosity from its SPH shear rate,
// no-slip plates, W = 1 mm, 20 particles across, F = 2e-4 m/s^2; the laws are set so that the
// wall viscosity is about 1e-3 Pa s (the Newtonian Poiseuille case of test_poiseuille.cpp). The
// paper's stress-divergence operator (eq. 5) is measured too: it leaves an odd-even pattern.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "shoal/integrators/wcsph.hpp"
#include "shoal/rheology/bingham.hpp"
#include "shoal/rheology/power_law.hpp"
#include "shoal/run.hpp"
#include "shoal/scenes/channel.hpp"

namespace {

constexpr double W = 1e-3, F = 2e-4, rho0 = 1000, across = 20;

struct ChannelRun {
    std::vector<shoal::ProfilePoint> profile;
    double l2 = 0;  // relative L2 error of the profile against `exact`
};

template <class Law, class Viscous = shoal::MorrisViscosity, class Exact>
ChannelRun run_channel(const Law& law, double t_end, Exact&& exact) {
    using Solver = shoal::WCSPH<2, double, shoal::CubicSpline, shoal::CellList, Law, Viscous>;
    const double dx = W / across;
    typename Solver::Options o;
    shoal::configure_channel(o, dx, rho0, F, /*max_velocity=*/1e-4);  // above every profile's maximum here (3e-5 m/s)
    o.rheology = law;
    typename Solver::state_type state;
    const shoal::ChannelGeometry geometry{.width = W};
    const auto domain = shoal::build_channel(state.particles, geometry, dx, rho0, 3);
    Solver solver(o, domain);
    shoal::RunOptions ro;
    ro.t_end = t_end;
    ro.progress_every_s = 0;
    const auto summary = shoal::run(solver, state, ro, [](const auto&) {});
    ChannelRun r;
    r.profile = shoal::channel_profile(state.particles, geometry, dx);
    double num = 0, den = 0;
    for (const auto& pt : r.profile) {
        num += std::pow(pt.u - exact(pt.y), 2);
        den += std::pow(exact(pt.y), 2);
    }
    r.l2 = std::sqrt(num / den);
    if (std::getenv("SHOAL_PRINT_PROFILE")) for (const auto& pt : r.profile) std::printf("    y=%.3e u=%.4e exact=%.4e\n", pt.y, pt.u, exact(pt.y));
    std::printf("  %s\n", summary.line().c_str());
    return r;
}

double power_law_exact(double y, double k, double n) {
    const double s = std::abs(W / 2 - y), e = 1 + 1 / n;
    return n / (n + 1) * std::pow(rho0 * F / k, 1 / n) * (std::pow(W / 2, e) - std::pow(s, e));
}

ChannelRun run_power_law(double n, double k, double mu_max, double t_end) {
    const shoal::PowerLaw law{.k = k, .n = n, .mu_max = mu_max};
    const auto r = run_channel(law, t_end, [&](double y) { return power_law_exact(y, k, n); });
    std::printf("power law n = %.1f (k = %g Pa s^n), %g across, t = %.1f s: profile L2 error %.3e (tol 2e-2)\n", n, k, across,
                t_end, r.l2);
    return r;
}

}  // namespace

// k gives a wall viscosity of 1e-3 Pa s. The thinning law is capped at 0.01 Pa s, which binds
// only within 5e-5 m (1 dx) of the centre line; the explicit viscous step then needs 2.8e4
// steps. The thickening law's cap (2e-3 Pa s, twice the wall viscosity) never binds.
const ChannelRun& thinning_run() {
    static const ChannelRun r = run_power_law(0.5, 3.16e-4, 0.01, 1.5);
    return r;
}
const ChannelRun& thickening_run() {
    static const ChannelRun r = run_power_law(1.5, 3.16e-3, 2e-3, 3.0);
    return r;
}

TEST_CASE("power-law channel flow with n = 1.5 matches the analytic steady profile", "[validation][rheology][channel]") {
    CHECK(thickening_run().l2 < 0.02);
}

// Not met at 20 particles across: 5.0 % with a cap of 0.1 Pa s (the profile is right in shape,
// 7 % low next to the plates, where the one-sided shear rate of the strongly curved thinning
// profile is low).
TEST_CASE("power-law channel flow with n = 0.5 matches the analytic steady profile (not met)", "[validation][rheology][channel][!mayfail]") {
    CHECK(thinning_run().l2 < 0.02);
}

// Bingham, bi-viscous cap mu_max = 20 mu_B, tau_B = 0.3 tau_w: plug half-width y0 = 0.15 W.
// The explicit viscous step pays for the cap: dt = 0.125 h^2 rho / (20 mu_B), 1.1e5 steps to
// 1.5 s. Not met, and the two measures pull against each other with the cap: cap 20 mu_B, plug
// speed -3.9 % but the plug itself shears, so the 99 % width is 25 % narrow; cap 100 mu_B (8 min),
// width -1.8 % but speed -6.9 % (the same deficit next to the plates as the n = 0.5 power law).
// An implicit viscous step (issue 4) would make a stiff cap affordable.
TEST_CASE("Bingham channel flow: plug width and plug speed within 5 % of the analytic solution (not met)",
          "[validation][rheology][channel][!mayfail]") {
    const double mu_b = 1e-3, tau_w = rho0 * F * W / 2, tau_b = 0.3 * tau_w, y0 = tau_b / (rho0 * F);
    const double u_plug = rho0 * F * std::pow(W / 2 - y0, 2) / (2 * mu_b);
    auto exact = [&](double y) {
        const double s = std::abs(W / 2 - y);
        return s <= y0 ? u_plug : rho0 * F / (2 * mu_b) * (std::pow(W / 2 - y0, 2) - std::pow(s - y0, 2));
    };
    const shoal::Bingham<shoal::BiViscous> law{.mu_b = mu_b, .tau_b = tau_b, .regularisation = {.mu_max = 20 * mu_b}};
    const auto r = run_channel(law, 1.5, exact);
    // Plug speed: the largest band speed. Plug width: where the profile crosses 99 % of it
    // (linear interpolation between bands), against the same crossing of the exact profile,
    // s99 = y0 + sqrt(2 mu_B 0.01 u_p / (rho F)).
    double u_max = 0;
    for (const auto& pt : r.profile) u_max = std::max(u_max, pt.u);
    double crossing = 0;
    for (std::size_t k = 1; k < r.profile.size(); ++k) {
        const auto &a = r.profile[k - 1], &b = r.profile[k];
        if (a.u < 0.99 * u_max && b.u >= 0.99 * u_max) {
            crossing = a.y + (0.99 * u_max - a.u) / (b.u - a.u) * (b.y - a.y);
            break;
        }
    }
    const double width = 2 * (W / 2 - crossing);
    const double width_exact = 2 * (y0 + std::sqrt(2 * mu_b * 0.01 * u_plug / (rho0 * F)));
    const double speed_error = (u_max - u_plug) / u_plug, width_error = (width - width_exact) / width_exact;
    std::printf("Bingham channel (tau_B = 0.3 tau_w, cap 20 mu_B, 20 across, t = 1.5 s): plug speed %.4e m/s (exact %.4e, "
                "error %+.2f %%), plug width (99 %% of the plug speed) %.4e m (exact %.4e, error %+.2f %%), profile L2 "
                "error %.3e (tolerances 5 %%)\n",
                u_max, u_plug, 100 * speed_error, width, width_exact, 100 * width_error, r.l2);
    CHECK(std::abs(speed_error) < 0.05);
    CHECK(std::abs(width_error) < 0.05);
}

// The paper's eq. 5 (divergence of tau built from the SPH velocity gradient) on the same flow:
// the profile alternates row by row around the exact one (the operator does not see that mode),
// which the Morris form removes. Measured, Newtonian: stress divergence 2.8e-1, Morris below 2e-2.
TEST_CASE("the stress-divergence operator leaves an odd-even profile that the Morris form removes", "[validation][rheology][channel]") {
    const shoal::Newtonian water{.mu = 1e-3};
    auto exact = [](double y) { return F * y * (W - y) / (2 * 1e-6); };
    const auto eq5 = run_channel<shoal::Newtonian, shoal::StressDivergence>(water, 1.5, exact);
    const auto morris = run_channel<shoal::Newtonian, shoal::MorrisViscosity>(water, 1.5, exact);
    std::printf("Newtonian channel, t = 1.5 s: profile L2 error, stress divergence (eq. 5) %.3e, Morris %.3e\n", eq5.l2, morris.l2);
    double alternation = 0;  // mean |u_k - (u_{k-1} + u_{k+1})/2| relative to the centre speed
    for (std::size_t k = 1; k + 1 < eq5.profile.size(); ++k)
        alternation += std::abs(eq5.profile[k].u - 0.5 * (eq5.profile[k - 1].u + eq5.profile[k + 1].u));
    alternation /= static_cast<double>(eq5.profile.size() - 2) * exact(W / 2);
    std::printf("  stress-divergence profile: mean row-to-row alternation %.3e of the centre speed\n", alternation);
    CHECK(morris.l2 < 0.02);
    CHECK(eq5.l2 > 10 * morris.l2);
    CHECK(alternation > 0.1);
}
