// Wave-maker theory (boundary/wave_maker.hpp): the dispersion relation against an independent
// bisection, its deep- and shallow-water limits, Biésel's transfer functions and their limits,
// the paper's piston law in wave-height terms, the piston's displacement and velocity with the
// ramp, Madsen's second-order term, second-order Stokes elevation and the absorbing velocity.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "shoal/boundary/wave_maker.hpp"

// One namespace per test file, as in the unity-built suites.
namespace test_wave_maker {

using namespace shoal::waves;
constexpr double g = standard_gravity;

// k from omega^2 = g k tanh(k h) by bisection (an independent solver for the check).
double wave_number_by_bisection(double omega, double h) {
    double lo = 1e-12, hi = 1e6;
    for (int k = 0; k < 400; ++k) {
        const double mid = 0.5 * (lo + hi);
        (g * mid * std::tanh(mid * h) < omega * omega ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

TEST_CASE("the dispersion relation is solved to round-off for kh from 0.01 to 30", "[waves]") {
    double worst = 0;
    for (double h : {0.05, 0.6, 5.0})
        for (double T : {0.3, 0.7, 1.0, 1.2, 2.0, 5.0, 20.0, 60.0}) {
            const double omega = 2 * std::numbers::pi / T;
            const double k = wave_number(omega, h);
            worst = std::max(worst, std::abs(k - wave_number_by_bisection(omega, h)) / k);
            CHECK(std::abs(g * k * std::tanh(k * h) - omega * omega) <= 1e-12 * omega * omega);
        }
    std::printf("dispersion relation: largest relative difference from bisection %.2e (tolerance 1e-12)\n", worst);
    CHECK(worst < 1e-12);
    // Deep water: k = omega^2 / g; shallow water: k = omega / sqrt(g h) (to O((kh)^2)).
    const double deep = 2 * std::numbers::pi / 0.5;
    CHECK(wave_number(deep, 100.0) == Approx(deep * deep / g).epsilon(1e-12));
    const double shallow = 2 * std::numbers::pi / 100.0;
    CHECK(wave_number(shallow, 0.1) == Approx(shallow / std::sqrt(g * 0.1)).epsilon(1e-4));
    CHECK_THROWS_AS(wave_number(0.0, 1.0), shoal::invalid_argument);
    CHECK_THROWS_AS(wave_number(1.0, -1.0), shoal::invalid_argument);
}

TEST_CASE("the flume's waves: T = 1.2 s in 0.6 m is about 2.1 m long, celerity and group velocity by linear theory", "[waves]") {
    const LinearWave w{.height = 0.05, .period = 1.2, .depth = 0.6};
    std::printf("T = 1.2 s, h = 0.6 m: L = %.4f m, c = %.4f m/s, c_g = %.4f m/s, H/L = %.4f\n", w.length(), w.celerity(),
                w.group_velocity(), w.steepness());
    CHECK(w.length() > 2.0);
    CHECK(w.length() < 2.2);
    CHECK(w.celerity() == Approx(w.length() / w.period).epsilon(1e-12));
    CHECK(w.group_velocity() < w.celerity());
    CHECK(w.group_velocity() > 0.5 * w.celerity());
}

TEST_CASE("Biésel's transfer functions: kh and kh/2 in shallow water, 2 in deep water, the piston above the flap", "[waves]") {
    CHECK(piston_height_over_stroke(1e-3) / 1e-3 == Approx(1).epsilon(1e-5));
    CHECK(flap_height_over_stroke(1e-3) / 0.5e-3 == Approx(1).epsilon(1e-5));
    CHECK(piston_height_over_stroke(30) == Approx(2).epsilon(1e-12));
    CHECK(flap_height_over_stroke(30) == Approx(2).epsilon(0.05));  // 2 - 2/kh: slower to its limit
    for (double kh = 0.05; kh < 10; kh *= 1.3) {
        CHECK(piston_height_over_stroke(kh) > flap_height_over_stroke(kh));
        CHECK(piston_height_over_stroke(kh) < 2);
    }
    CHECK_THROWS_AS(piston_height_over_stroke(0), shoal::invalid_argument);
}

TEST_CASE("the paper's piston law (1 m/s, 1 s, 0.6 m deep) asks for a 0.58 m wave, 2.7 times the steepest there is", "[waves]") {
    const double stroke = 2 * 1.0 / (2 * std::numbers::pi);  // u = A sin(wt): X = (A / w)(1 - cos wt), stroke 2 A / w
    const double H = piston_wave_height(stroke, 1.0, 0.6);
    const LinearWave w{.height = H, .period = 1.0, .depth = 0.6};
    std::printf("the paper's piston: stroke %.4f m, linear wave height %.4f m, Miche limit %.4f m (ratio %.2f)\n", stroke, H,
                w.miche_limit(), H / w.miche_limit());
    CHECK(stroke == Approx(0.318).margin(5e-4));
    CHECK(H == Approx(0.58).margin(0.01));
    CHECK(H / w.miche_limit() == Approx(2.7).margin(0.1));
    // And the stroke for a target height inverts it.
    CHECK(piston_stroke(w) == Approx(stroke).epsilon(1e-12));
}

TEST_CASE("a piston wave-maker: velocity is the displacement's derivative, the ramp starts it from rest smoothly", "[waves]") {
    for (auto theory : {WaveTheory::linear, WaveTheory::second_order}) {
        const PistonWaveMaker p{.wave = {.height = 0.12, .period = 1.2, .depth = 0.6}, .theory = theory, .ramp = {.periods = 2}};
        CHECK(p.displacement(0) == 0);
        CHECK(p.velocity(0) == 0);
        double worst = 0;
        for (double t = 0.013; t < 5; t += 0.0617) {
            const double e = 1e-6;
            const double fd = (p.displacement(t + e) - p.displacement(t - e)) / (2 * e);
            worst = std::max(worst, std::abs(fd - p.velocity(t)));
        }
        CHECK(worst < 1e-7);
        // After the ramp the linear part has its full amplitude S/2.
        const double S = p.stroke();
        if (theory == WaveTheory::linear) CHECK(p.displacement(2.4 + 0.3) == Approx(0.5 * S).epsilon(1e-12));
        // The ramp's value and rate are continuous where it ends.
        CHECK(p.ramp.value(2.4 - 1e-9, 1.2) == Approx(1).epsilon(1e-9));
        CHECK(std::abs(p.ramp.rate(2.4 - 1e-9, 1.2)) < 1e-6);
    }
    const PistonWaveMaker p{};
    CHECK(p.second_order_amplitude() == 0);
}

TEST_CASE("Madsen's second-order term: -H^2/(32 h) in deep water, growing as (kh)^-3 in shallow water", "[waves]") {
    const PistonWaveMaker deep{.wave = {.height = 0.1, .period = 0.5, .depth = 50}, .theory = WaveTheory::second_order};
    CHECK(deep.second_order_amplitude() == Approx(-0.1 * 0.1 / (32 * 50)).epsilon(1e-6));
    const PistonWaveMaker shallow{.wave = {.height = 0.05, .period = 20, .depth = 0.5}, .theory = WaveTheory::second_order};
    const double kh = shallow.wave.k() * shallow.wave.depth;
    CHECK(shallow.second_order_amplitude() == Approx(3 * 0.05 * 0.05 / (32 * 0.5 * kh * kh * kh)).epsilon(0.05));
    const PistonWaveMaker flume{.wave = {.height = 0.12, .period = 1.2, .depth = 0.6}, .theory = WaveTheory::second_order};
    std::printf("case B (T = 1.2 s, H = 0.12 m, h = 0.6 m): stroke %.4f m, second-order amplitude %.5f m, Ursell %.2f\n",
                flume.stroke(), flume.second_order_amplitude(), flume.wave.ursell());
    CHECK(std::abs(flume.second_order_amplitude()) < 0.1 * flume.stroke());
}

TEST_CASE("second-order Stokes elevation: a zero mean, crests higher than the troughs are deep", "[waves]") {
    const LinearWave w{.height = 0.12, .period = 1.2, .depth = 0.6};
    double mean = 0;
    const int n = 1000;
    for (int k = 0; k < n; ++k) mean += w.elevation_second_order(0, k * w.period / n) / n;
    CHECK(std::abs(mean) < 1e-12);
    const double crest = w.elevation_second_order(0, 0), trough = w.elevation_second_order(0, 0.5 * w.period);
    CHECK(crest - trough == Approx(w.height).epsilon(1e-12));
    CHECK(crest > 0.5 * w.height);
    CHECK(w.elevation(0.3, 0.1) == Approx(0.5 * w.height * std::cos(w.k() * 0.3 - w.omega() * 0.1)));
}

TEST_CASE("active absorption: the target when the paddle sees the target, a correction against a reflected wave", "[waves]") {
    const double gain = shallow_water_absorption_gain(0.6);
    CHECK(gain == Approx(std::sqrt(g / 0.6)));
    CHECK(absorbing_velocity(0.2, 0.03, 0.03, gain) == 0.2);
    const double reflected = 0.01;
    CHECK(absorbing_velocity(0.2, 0.03, 0.03 + reflected, gain) == Approx(0.2 - std::sqrt(g / 0.6) * reflected));
    CHECK_THROWS_AS(absorbing_velocity(0, 0, 0, -1), shoal::invalid_argument);
    CHECK_THROWS_AS(shallow_water_absorption_gain(0), shoal::invalid_argument);
    // The tuned gain omega / m_1: sqrt(g/h) for a long wave; at kh = 1.78 (T = 1.2 s in 0.6 m)
    // omega / (2 tanh kh / (1 + 2kh / sinh 2kh)).
    const LinearWave long_wave{.height = 0.01, .period = 60.0, .depth = 0.6};
    CHECK(absorption_gain(long_wave) == Approx(std::sqrt(g / 0.6)).epsilon(1e-3));
    const LinearWave w{.height = 0.05, .period = 1.2, .depth = 0.6};
    const double kh = w.k() * w.depth;
    CHECK(absorption_gain(w) == Approx(w.omega() * (1 + 2 * kh / std::sinh(2 * kh)) / (2 * std::tanh(kh))).epsilon(1e-12));
    CHECK(absorption_gain(w) < 0.85 * std::sqrt(g / 0.6));
}

TEST_CASE("an absorbing piston: the target's motion while it sees the target, moving with a reflected crest", "[waves]") {
    const PistonWaveMaker target{.wave = {.height = 0.05, .period = 1.2, .depth = 0.6}};
    double reflected = 0;
    const AbsorbingPiston piston{.target = target, .measured = [&](double t) { return target.target_elevation(t) + reflected; }};
    CHECK_NOTHROW(piston.validate());
    for (double t : {0.3, 1.1, 2.7, 5.0}) CHECK(piston.velocity(t) == Approx(target.velocity(t)).margin(1e-15));
    reflected = 0.01;  // a reflected crest at the paddle: the paddle gives way to it (moves back, -x)
    CHECK(piston.velocity(3.0) == Approx(target.velocity(3.0) - absorption_gain(target.wave) * 0.01));
    CHECK_THROWS_AS((AbsorbingPiston{.target = target, .measured = {}}.validate()), shoal::invalid_argument);
}

}  // namespace test_wave_maker
