// A standing wave in a closed tank (mode 1: 1 m wide, 0.6 m deep, amplitude 0.03 m, dx = 0.04 m)
// measures the ISPH step's numerical damping. The step reads the pressure, and so the wave's
// restoring force, at r* = r + beta dt V**, and moves particles by the trapezoidal rule; for an
// oscillator of frequency omega that gives the amplification factor
// |lambda| = sqrt(1 - (beta - 1/2) (omega dt)^2) per step (ThreeStepISPH::Options::predictor_fraction).
// The test compares the decay of the mode's horizontal momentum over the first 4 periods with the
// product of |lambda| over the steps taken. Tolerance: the measured loss per period within 25 % of
// the predicted one at the paper's beta = 1, and at beta = 0.6 (predicted: a fifth of it) at most
// 40 % of the loss measured at beta = 1.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "shoal/integrators/three_step_isph.hpp"
#include "shoal/integrators/time_step.hpp"
#include "shoal/scenes/lattice.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_standing_wave {

namespace {

using Solver = shoal::ConsistentISPH<2>;
using V = shoal::Vec<double, 2>;

struct Decay {
    double measured;   // amplitude factor per period, from the momentum
    double predicted;  // product of |lambda| over the steps, per period
    double mean_dt;
};

// Mode 1, phi = A cosh(k y) cos(k x) cos(omega t) with y from the bottom, started at zero
// elevation and largest velocity; the momentum sum_i m_i u_i follows cos(omega t) (mode 2 adds
// nothing to it). Its amplitude in period n is half its range there.
Decay standing_wave(double beta, double periods) {
    constexpr double width = 1.0, depth = 0.6, amplitude = 0.03, g = 9.81, dx = 0.04;
    const double k = std::numbers::pi / width, omega = std::sqrt(g * k * std::tanh(k * depth)), T = 2 * std::numbers::pi / omega;
    Solver::Options o;
    o.sph.dx = dx;
    o.predictor_fraction = beta;
    Solver::state_type state;
    using K = Solver::kernel_type;
    const double mass = shoal::lattice_mass<K>(dx, o.sph.h(), o.sph.rho0);
    shoal::add_fluid_block(state.particles, V(0, 0), V(width, depth), dx, o.sph.rho0, 0, mass);
    shoal::add_wall_box(state.particles, V(0, 0), V(width, depth + 0.3), dx, shoal::wall_layers_for<K>(o.sph.h_over_dx), o.sph.rho0, true,
                        mass);
    Solver solver(o);
    auto& p = state.particles;
    const double A = amplitude * g / (omega * std::cosh(k * depth));
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p[shoal::field::kind][i] != shoal::ParticleKind::fluid) continue;
        const V x = p[shoal::field::position][i];
        p[shoal::field::velocity][i] = V(-A * k * std::cosh(k * x[1]) * std::sin(k * x[0]), A * k * std::sinh(k * x[1]) * std::cos(k * x[0]));
    }
    auto momentum = [&] {
        double sum = 0;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (p[shoal::field::kind][i] == shoal::ParticleKind::fluid) sum += p[shoal::field::mass][i] * p[shoal::field::velocity][i][0];
        return sum;
    };
    std::vector<double> low(static_cast<std::size_t>(periods) + 1, 1e300), high(low.size(), -1e300);
    double log_lambda = 0;
    std::size_t steps = 0;
    while (state.time < periods * T) {
        const auto n = static_cast<std::size_t>(state.time / T);
        const double m = momentum();
        low[n] = std::min(low[n], m);
        high[n] = std::max(high[n], m);
        const double dt = shoal::choose_time_step(shoal::AdaptiveTimeStep{}, solver.limits(state));
        log_lambda += 0.5 * std::log(1 - (beta - 0.5) * omega * omega * dt * dt);
        solver.step(state, dt);
        ++steps;
    }
    const auto last = static_cast<std::size_t>(periods) - 1;
    const double measured = std::pow((high[last] - low[last]) / (high[0] - low[0]), 1.0 / static_cast<double>(last));
    // The prediction over the same span: periods 0 and `last` are centred last periods apart.
    const double predicted = std::exp(log_lambda / periods);
    return {measured, predicted, state.time / static_cast<double>(steps)};
}

}  // namespace

TEST_CASE("ISPH standing wave: the step damps it as its amplification factor predicts and beta = 0.6 takes most of the loss away",
          "[validation][isph][waves]") {
    const Decay paper = standing_wave(1.0, 5);
    const Decay reduced = standing_wave(0.6, 5);
    const double paper_loss = 1 - paper.measured, predicted_loss = 1 - paper.predicted, reduced_loss = 1 - reduced.measured;
    std::printf("ISPH standing wave (dx = 0.04 m, mode 1 of a 1 m x 0.6 m tank): amplitude lost per period at beta = 1 %.2f %% "
                "(predicted %.2f %% from mean dt %.3g s; error %.0f %%, limit 25 %%), at beta = 0.6 %.2f %% (predicted %.2f %%; "
                "limit 40 %% of beta = 1's)\n",
                100 * paper_loss, 100 * predicted_loss, paper.mean_dt, 100 * std::abs(paper_loss / predicted_loss - 1), 100 * reduced_loss,
                100 * (1 - reduced.predicted));
    CHECK(std::abs(paper_loss / predicted_loss - 1) <= 0.25);
    CHECK(reduced_loss <= 0.4 * paper_loss);
}

}  // namespace test_standing_wave
