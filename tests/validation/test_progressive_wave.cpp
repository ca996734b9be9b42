// A progressive linear wave in a channel periodic in x and one wavelength long (h = 0.6 m,
// L = 2.12 m, kh = 1.78, T = 1.2 s, H = 0.05 m: case A of docs/wave_flume.md), started from
// linear theory's particle displacements and velocities, with no paddle, damping zone or gauge:
// what the solver alone does to a wave. The wave's complex amplitude is the first Fourier
// mode of the horizontal velocity, weighted by cosh(k y) (the depth profile of linear theory).
// Over the time in which the wave's energy travels three wavelengths (3 L / c_g, 5.1 periods):
// - isph::Waves (beta = 1/2) loses at most 5 % of the amplitude, the wave flume's
//   threshold over three wavelengths, and its frequency is within 1 % of the dispersion relation;
// - isph::Consistent (the paper's beta = 1) loses what its amplification factor
//   sqrt(1 - (beta - 1/2)(omega dt)^2) predicts, within 25 %: the loss is the time step's;
// - WCSPH (the wave_flume driver's settings: c0 = 10 sqrt(g h), alpha 0.01, delta 0.1) with the
//   quintic spline loses less than half of what it loses with the cubic spline. The wave flume's
//   goal for WCSPH, at most 10 % over three wavelengths, is printed against; not met at this dx.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "shoal/boundary/wave_maker.hpp"
#include "shoal/integrators/composition.hpp"
#include "shoal/integrators/three_step_isph.hpp"
#include "shoal/integrators/wcsph.hpp"
#include "shoal/kernels/quintic_spline.hpp"
#include "shoal/integrators/time_step.hpp"
#include "shoal/scenes/lattice.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_progressive_wave {

namespace {

using V = shoal::Vec<double, 2>;
using Complex = std::complex<double>;

struct Propagation {
    double amplitude_ratio;  // |C(t_end)| / |C(0)|
    double predicted_ratio;  // product of the step's amplification factors
    double frequency_ratio;  // the mode's mean angular frequency over the dispersion relation's
};

template <class Solver>
Propagation propagate(double dx, double height) {
    constexpr double depth = 0.6, g = 9.81;
    const shoal::waves::LinearWave wave{.height = height, .period = 1.2, .depth = depth};
    // The channel holds a whole number of columns; the wave fits it exactly.
    const double L = std::round(wave.length() / dx) * dx;
    const double k = 2 * std::numbers::pi / L, omega = std::sqrt(g * k * std::tanh(k * depth));
    const double c_g = shoal::waves::LinearWave{.height = height, .period = 2 * std::numbers::pi / omega, .depth = depth}.group_velocity();
    const double t_end = 3 * L / c_g;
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
    const shoal::Domain<2> domain{.lo = {0, -1}, .hi = {L, 0}, .boundary = {shoal::Boundary::periodic, shoal::Boundary::open}};
    typename Solver::state_type state;
    using K = typename Solver::kernel_type;
    const double mass = shoal::lattice_mass<K>(dx, o.sph.h(), o.sph.rho0);
    const int layers = shoal::wall_layers_for<K>(o.sph.h_over_dx);
    shoal::add_fluid_block(state.particles, V(0, 0), V(L, depth), dx, o.sph.rho0, 0, mass);
    shoal::add_block(state.particles, V(0, -layers * dx), V(L, 0), dx, o.sph.rho0, shoal::ParticleKind::wall, 0, mass);
    // Linear theory, phase k x - omega t, y from the bed: displacement
    // (-a cosh(k y)/sinh(k h) sin(k x), a sinh(k y)/sinh(k h) cos(k x)) (divergence-free, so the
    // density stays rho0 to first order) and its time derivative as the velocity.
    auto& p = state.particles;
    const double a = height / 2, s = std::sinh(k * depth);
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p[shoal::field::kind][i] != shoal::ParticleKind::fluid) continue;
        const V x0 = p[shoal::field::position][i];
        const double ch = std::cosh(k * x0[1]) / s, sh = std::sinh(k * x0[1]) / s;
        p[shoal::field::position][i] = domain.wrap(V(x0[0] - a * ch * std::sin(k * x0[0]), x0[1] + a * sh * std::cos(k * x0[0])));
        p[shoal::field::velocity][i] = V(a * omega * ch * std::cos(k * x0[0]), a * omega * sh * std::sin(k * x0[0]));
    }
    Solver solver(o, domain);
    auto mode = [&] {
        Complex c = 0;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (p[shoal::field::kind][i] == shoal::ParticleKind::fluid) {
                const V x = p[shoal::field::position][i];
                c += p[shoal::field::mass][i] * std::cosh(k * x[1]) * p[shoal::field::velocity][i][0] * std::exp(Complex(0, -k * x[0]));
            }
        return c;
    };
    const Complex start = mode();
    double phase = std::arg(start), turned = 0, log_lambda = 0;
    while (state.time < t_end) {
        const double dt = shoal::choose_time_step(shoal::AdaptiveTimeStep{}, solver.limits(state));
        log_lambda += 0.5 * std::log(1 - (beta - 0.5) * omega * omega * dt * dt);
        solver.step(state, dt);
        const double next = std::arg(mode());
        turned += std::remainder(next - phase, 2 * std::numbers::pi);
        phase = next;
    }
    return {std::abs(mode()) / std::abs(start), std::exp(log_lambda), -turned / state.time / omega};
}

}  // namespace

TEST_CASE("ISPH progressive wave in a periodic channel: isph::Waves carries it over three wavelengths within 5 %, "
          "the paper's beta = 1 damps it as its amplification factor predicts",
          "[validation][isph][waves]") {
    const Propagation waves = propagate<shoal::ThreeStepISPH<2, double, shoal::isph::Waves>>(0.04, 0.05);
    const Propagation paper = propagate<shoal::ThreeStepISPH<2, double, shoal::isph::Consistent>>(0.04, 0.05);
    const double waves_loss = 1 - waves.amplitude_ratio, paper_loss = 1 - paper.amplitude_ratio, predicted_loss = 1 - paper.predicted_ratio;
    std::printf("ISPH progressive wave (dx = 0.04 m, H = 0.05 m, T = 1.2 s, h = 0.6 m) over 3 L / c_g: isph::Waves loses %.2f %% "
                "(limit 5 %%), frequency error %.2f %% (limit 1 %%); isph::Consistent (beta = 1) loses %.2f %% against %.2f %% "
                "predicted by its amplification factor (error %.0f %%, limit 25 %%)\n",
                100 * waves_loss, 100 * (waves.frequency_ratio - 1), 100 * paper_loss, 100 * predicted_loss,
                100 * std::abs(paper_loss / predicted_loss - 1));
    CHECK(waves_loss <= 0.05);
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
