// A progressive linear wave in a channel periodic in x and one wavelength long (h = 0.6 m,
// L = 2.12 m, kh = 1.78, T = 1.2 s, H = 0.05 m: case A of docs/wave_flume.md), started from
// linear theory's particle displacements and velocities, with no paddle, damping zone or gauge:
// what the solver alone does to a wave. The wave's complex amplitude is the first Fourier
// mode of the horizontal velocity, weighted by cosh(k y) (the depth profile of linear theory).
// Over the time in which the wave's energy travels three wavelengths (3 L / c_g, 5.1 periods):
// - isph::Consistent (the paper's beta = 1) loses what its amplification factor
//   sqrt(1 - (beta - 1/2)(omega dt)^2) predicts, within 25 %: the loss is the time step's;
// - isph::Waves (beta = 1/2, whose factor is 1) loses less than half of what beta = 1 loses, and
//   its frequency is within 1 % of the dispersion relation. What it loses is the spatial
//   discretisation's, at H/dx = 1.25 here; the wave flume's goal, at most 5 % over three
//   wavelengths at 60 particles per depth, is printed against. (With the compression-only source
//   this wave kept its amplitude, and gained some after five periods: the fluid's expansion fed
//   it energy; see the volume test below.)
// - WCSPH (the wave_flume driver's settings: c0 = 10 sqrt(g h), alpha 0.01, delta 0.1) with the
//   quintic spline loses less than half of what it loses with the cubic spline. The wave flume's
//   goal for WCSPH, at most 10 % over three wavelengths, is printed against; not met at this dx.
// And over six periods of a steeper wave (case B's, H = 0.12 m), isph::Waves keeps its volume:
// the deep fluid's mean density within 0.3 % of rho0 and the free-surface flags at most 2.5 rows
// deep, where the compression-only source lets the fluid expand (the deep fluid below 0.995 rho0).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "shoal/integrators/composition.hpp"
#include "shoal/integrators/three_step_isph.hpp"
#include "shoal/integrators/wcsph.hpp"
#include "shoal/kernels/quintic_spline.hpp"
#include "shoal/integrators/time_step.hpp"
#include "shoal/scenes/progressive_wave.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_progressive_wave {

namespace {

struct Propagation {
    double amplitude_ratio;  // |C(t_end)| / |C(0)|
    double predicted_ratio;  // product of the step's amplification factors
    double frequency_ratio;  // the mode's mean angular frequency over the dispersion relation's
    double deep_density;     // mean rho* / rho0 of the fluid more than 4 h below the still surface
    double flag_rows;        // free-surface flags per lattice column (ISPH; 0 for WCSPH)
};

// The channel's wave over `periods` periods (0: over 3 L / c_g).
template <class Solver>
Propagation propagate(double dx, double height, double periods = 0) {
    constexpr double depth = 0.6, g = 9.81;
    typename Solver::Options o;
    o.sph.dx = dx;
    if constexpr (requires { o.sound_speed; }) {
        o.max_velocity = std::sqrt(g * depth);
        o.sound_speed = 10 * o.max_velocity;
        o.alpha = 0.01;
        o.delta = 0.1;
    }
    double beta = 0.5;  // WCSPH: no predictor, no factor
    if constexpr (requires { o.predictor_fraction; }) beta = o.predictor_fraction;
    typename Solver::state_type state;
    const auto channel = shoal::build_periodic_wave<Solver>(state, o, {.height = height, .period = 1.2, .depth = depth});
    Solver solver(o, channel.domain);
    shoal::WaveMode mode(channel, state.particles);
    const double omega = channel.omega;
    const double t_end = periods > 0 ? periods * 2 * std::numbers::pi / omega : channel.three_wavelengths_time();
    double log_lambda = 0;
    while (state.time < t_end) {
        const double dt = shoal::choose_time_step(shoal::AdaptiveTimeStep{}, solver.limits(state));
        log_lambda += 0.5 * std::log(1 - (beta - 0.5) * omega * omega * dt * dt);
        solver.step(state, dt);
        mode.observe(state.particles);
    }
    const auto& p = state.particles;
    double deep = 0;
    std::size_t n_deep = 0, flags = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p[shoal::field::kind][i] != shoal::ParticleKind::fluid) continue;
        if constexpr (Solver::particles_type::has(shoal::field::free_surface)) flags += p[shoal::field::free_surface][i] != 0;
        if (p[shoal::field::position][i][1] < depth - 4 * o.sph.h()) {
            deep += p[shoal::field::density][i] / o.sph.rho0;
            ++n_deep;
        }
    }
    return {mode.amplitude_ratio(), std::exp(log_lambda), mode.frequency_ratio(state.time), deep / static_cast<double>(n_deep),
            static_cast<double>(flags) / (channel.length / dx)};
}

// isph::Waves with the validated composition's compression-only source.
struct CompressionOnlyWaves : shoal::isph::Waves {
    using source = shoal::StabilisedSource;
};

}  // namespace

TEST_CASE("ISPH progressive wave in a periodic channel: isph::Waves keeps its volume over six periods, the compression-only "
          "source lets it expand",
          "[validation][isph][waves]") {
    const Propagation waves = propagate<shoal::ThreeStepISPH<2, double, shoal::isph::Waves>>(0.04, 0.12, 6);
    const Propagation compression_only = propagate<shoal::ThreeStepISPH<2, double, CompressionOnlyWaves>>(0.04, 0.12, 6);
    std::printf("ISPH progressive wave (dx = 0.04 m, H = 0.12 m) after 6 periods: isph::Waves (starting-density source) deep fluid "
                "at %.4f rho0 (limit 1 +- 0.003), free-surface flags %.2f rows deep (limit 2.5); compression-only source %.4f rho0 "
                "(expanded: below 0.995), %.2f rows\n",
                waves.deep_density, waves.flag_rows, compression_only.deep_density, compression_only.flag_rows);
    CHECK(std::abs(waves.deep_density - 1) <= 0.003);
    CHECK(waves.flag_rows <= 2.5);
    CHECK(compression_only.deep_density < 0.995);
}

TEST_CASE("ISPH progressive wave in a periodic channel: isph::Waves loses less than half of beta = 1's loss over three "
          "wavelengths, the paper's beta = 1 damps it as its amplification factor predicts",
          "[validation][isph][waves]") {
    const Propagation waves = propagate<shoal::ThreeStepISPH<2, double, shoal::isph::Waves>>(0.04, 0.05);
    const Propagation paper = propagate<shoal::ThreeStepISPH<2, double, shoal::isph::Consistent>>(0.04, 0.05);
    const double waves_loss = 1 - waves.amplitude_ratio, paper_loss = 1 - paper.amplitude_ratio, predicted_loss = 1 - paper.predicted_ratio;
    std::printf("ISPH progressive wave (dx = 0.04 m, H = 0.05 m, T = 1.2 s, h = 0.6 m) over 3 L / c_g: isph::Waves loses %.2f %% "
                "(limit: half of beta = 1's, %.2f %%; the flume's goal of 5 %% %s at this dx), frequency error %.2f %% (limit 1 %%); "
                "isph::Consistent (beta = 1) loses %.2f %% against %.2f %% predicted by its amplification factor (error %.0f %%, "
                "limit 25 %%)\n",
                100 * waves_loss, 50 * paper_loss, waves_loss <= 0.05 ? "met" : "not met", 100 * (waves.frequency_ratio - 1),
                100 * paper_loss, 100 * predicted_loss, 100 * std::abs(paper_loss / predicted_loss - 1));
    CHECK(waves_loss < 0.5 * paper_loss);
    CHECK(std::abs(waves.frequency_ratio - 1) <= 0.01);
    CHECK(std::abs(paper_loss / predicted_loss - 1) <= 0.25);
}

TEST_CASE("WCSPH progressive wave in a periodic channel: the quintic spline loses less than half of the cubic spline's loss",
          "[validation][wcsph][waves]") {
    const Propagation cubic = propagate<shoal::WCSPH<2>>(0.04, 0.05);
    const Propagation quintic = propagate<shoal::WCSPH<2, double, shoal::WithKernel<shoal::wcsph::Standard, shoal::QuinticSpline>>>(0.04, 0.05);
    const double cubic_loss = 1 - cubic.amplitude_ratio, quintic_loss = 1 - quintic.amplitude_ratio;
    std::printf("WCSPH progressive wave (dx = 0.04 m, H = 0.05 m, alpha 0.01, delta 0.1) over 3 L / c_g: cubic spline loses %.2f %% "
                "(frequency error %.2f %%), quintic spline %.2f %% (frequency error %.2f %%; limit: half the cubic's; the flume's goal "
                "of 10 %% %s)\n",
                100 * cubic_loss, 100 * (cubic.frequency_ratio - 1), 100 * quintic_loss, 100 * (quintic.frequency_ratio - 1),
                quintic_loss <= 0.10 ? "met" : "not met");
    CHECK(quintic_loss <= 0.5 * cubic_loss);
}

}  // namespace test_progressive_wave
