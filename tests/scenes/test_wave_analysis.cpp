// The wave flume's analysis (scenes/wave_analysis.hpp) on records with a known answer, and the
// flume's layout (scenes/wave_flume.hpp): gauges that read zero at rest, the paddle over a fixed
// bottom, and the lattice spacing fitted to the depth.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "shoal/core/particles.hpp"
#include "shoal/integrators/wcsph.hpp"
#include "shoal/scenes/wave_analysis.hpp"
#include "shoal/scenes/wave_flume.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_wave_analysis {

namespace {
namespace waves = shoal::waves;
constexpr double pi = std::numbers::pi;

// A second-order Stokes record at x, sampled every T/50 from 0 to `duration`.
shoal::GaugeRecord stokes_record(const waves::LinearWave& w, double x, double duration) {
    shoal::GaugeRecord r{.x = x, .t = {}, .eta = {}};
    for (double t = 0; t <= duration; t += w.period / 50) {
        r.t.push_back(t);
        r.eta.push_back(w.elevation_second_order(x, t));
    }
    return r;
}
}  // namespace

TEST_CASE("zero up-crossing statistics of a Stokes wave give its height and period", "[wave-analysis]") {
    const waves::LinearWave w{.height = 0.12, .period = 1.2, .depth = 0.6};
    const auto r = stokes_record(w, 1.0, 12.0);
    const auto s = shoal::zero_crossing_statistics(r.t, r.eta, 2.0, 11.0);
    std::printf("Stokes wave H = 0.12 m, T = 1.2 s: zero-crossing height %.6f m, period %.6f s over %zu waves\n", s.height, s.period, s.waves);
    CHECK(s.waves >= 6);
    CHECK(s.height == Approx(0.12).epsilon(2e-3));  // sampled at T/50: the crest within 1 - cos(pi/50) of its value
    CHECK(s.period == Approx(1.2).epsilon(1e-4));
    CHECK_THROWS_AS(shoal::zero_crossing_statistics(r.t, r.eta, 2.0, 2.5), shoal::invalid_argument);
}

TEST_CASE("the phase lag between two gauges gives the celerity of the dispersion relation", "[wave-analysis]") {
    const waves::LinearWave w{.height = 0.05, .period = 1.2, .depth = 0.6};
    const double x1 = 2.0, x2 = 5.3;  // more than a wavelength apart: the branch nearest the expected lag
    const auto a = stokes_record(w, x1, 14.0), b = stokes_record(w, x2, 14.0);
    const double exact = (x2 - x1) / w.celerity();
    const double lag = shoal::phase_lag(a.t, a.eta, b.eta, 1.0, 13.0, w.period, 1.1 * exact);
    std::printf("lag over %.1f m: %.6f s, exact %.6f s\n", x2 - x1, lag, exact);
    CHECK(lag == Approx(exact).epsilon(1e-6));
    const std::vector<shoal::GaugeRecord> records{a, b};
    const auto rows = shoal::analyse_gauges(w, [](double) { return 0.6; }, records, {1.0, 13.0});
    REQUIRE(rows.size() == 2);
    CHECK(rows[0].celerity == Approx(w.celerity()).epsilon(1e-6));
    CHECK(rows[0].theory_celerity == Approx(w.celerity()).epsilon(1e-12));
    CHECK(rows[1].height == Approx(0.05).epsilon(2e-3));
    CHECK(rows[1].harmonic_height == Approx(0.05).epsilon(1e-3));  // the second harmonic leaves it alone
    CHECK(rows[1].theory_height == Approx(0.05).epsilon(1e-12));
}

TEST_CASE("the analysis window starts after the ramped train passes and ends before the reflection returns", "[wave-analysis]") {
    const waves::LinearWave w{.height = 0.05, .period = 1.2, .depth = 0.6};
    const auto window = shoal::analysis_window(w, 2, 2.0, 8.0, 14.0);
    const double cg = w.group_velocity();
    CHECK(window.start == Approx(4 * 1.2 + 8.0 / cg));
    CHECK(window.end == Approx((28.0 - 2.0) / cg));
}

TEST_CASE("linear shoaling conserves the energy flux: Green's law in shallow water", "[wave-analysis]") {
    const waves::LinearWave w{.height = 0.01, .period = 20.0, .depth = 0.4};  // kh = 0.1: shallow
    const double h2 = 0.1;
    // Green's law H ~ h^(-1/4), to the O((kh)^2) of the group velocity.
    CHECK(shoal::shoaled_height(w, h2) == Approx(0.01 * std::pow(0.4 / h2, 0.25)).epsilon(0.01));
    CHECK(shoal::shoaled_height(w, 0.4) == Approx(0.01).epsilon(1e-12));
}

TEST_CASE("two-gauge separation of a partly standing wave over a window", "[wave-analysis]") {
    const waves::LinearWave w{.height = 0.1, .period = 1.2, .depth = 0.6};
    const double k = w.k(), omega = w.omega(), reflected = 0.3 * 0.05;
    shoal::GaugeRecord a{.x = 1.0, .t = {}, .eta = {}}, b{.x = 1.4, .t = {}, .eta = {}};
    for (double t = 0; t < 12; t += 0.01) {
        for (auto* g : {&a, &b}) {
            g->t.push_back(t);
            g->eta.push_back(0.05 * std::cos(k * g->x - omega * t) + reflected * std::cos(-k * g->x - omega * t + 0.7));
        }
    }
    const auto s = shoal::incident_reflected(w, a, b, {1.3, 10.9});
    CHECK(s.incident == Approx(0.05).epsilon(1e-3));
    CHECK(s.reflected == Approx(reflected).epsilon(1e-2));
    CHECK(shoal::reflection_coefficient(w, a, b, {1.3, 10.9}) == Approx(0.3).epsilon(1e-2));
    b.x = a.x + pi / k;  // half a wavelength apart: singular
    CHECK(std::isnan(shoal::reflection_coefficient(w, a, b, {1.3, 10.9})));
}

TEST_CASE("wave flume layout: gauges read zero at rest on a flat bed and on a beach and the paddle slides over a bottom", "[wave-analysis]") {
    using Solver = shoal::WCSPH<2, double, shoal::wcsph::Standard>;
    Solver::Options o;
    o.sph.dx = 0.05;
    o.max_velocity = 2.5;
    const waves::PistonWaveMaker paddle{.wave = {.height = 0.05, .period = 1.2, .depth = 0.6}};
    const shoal::WaveFlumeGeometry beach{.length = 8.0, .depth = 0.6, .slope = 0.1, .toe = 3.0};
    shoal::WaveFlume<Solver> flume(beach, paddle, false, o);
    for (double x : {0.5, 2.0, 3.3, 5.0, 7.5, 8.6})
        if (x < beach.length) CHECK(std::abs(flume.surface_elevation(x)) < 1e-12);
    CHECK(flume.volume_change() == Approx(0.0).margin(1e-14));
    CHECK(flume.paddle_displacement() == Approx(0.0).margin(1e-14));
    // Fixed wall particles under the paddle's travel behind x = 0, the piston above the bottom only.
    const auto& p = flume.state().particles;
    bool bottom_behind = false;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p[shoal::field::kind][i] == shoal::ParticleKind::wall && p[shoal::field::position][i][0] < -0.3 &&
            p[shoal::field::position][i][1] < 0)
            bottom_behind = true;
    CHECK(bottom_behind);
    for (std::size_t i : flume.scene().piston) CHECK(p[shoal::field::position][i][1] > 0);
    // dx must divide the depth; spacing_dividing_depth gives the nearest that does.
    CHECK(shoal::spacing_dividing_depth(0.07, 0.6) == Approx(0.6 / 9));
    o.sph.dx = 0.07;
    CHECK_THROWS_WITH((shoal::WaveFlume<Solver>(beach, paddle, false, o)), Catch::Matchers::Contains("a divisor of the depth"));
    // A damping zone needs a composition whose damping is a DampingZone.
    o.sph.dx = 0.05;
    CHECK_THROWS_WITH((shoal::WaveFlume<Solver>(shoal::WaveFlumeGeometry{.length = 8.0, .damping_zone = 2.0}, paddle, false, o)),
                      Catch::Matchers::Contains("damping zone"));
}

TEST_CASE("the breaker point: the largest height along a beach over the still depth there, gauges at the shoreline left out") {
    // A 1:20 beach from x = 4 m in 0.6 m of water: still depth 0.6 - (x - 4)/20.
    const auto depth = [](double x) { return std::max(0.0, 0.6 - std::max(0.0, x - 4.0) / 20); };
    std::vector<shoal::GaugeWaves> rows(4);
    rows[0] = {.x = 2.0, .height = 0.10};
    rows[1] = {.x = 12.0, .height = 0.14};   // h = 0.2 m
    rows[2] = {.x = 14.0, .height = 0.08};   // h = 0.1 m, broken
    rows[3] = {.x = 15.9, .height = 0.30};   // h = 0.005 m: the swash, left out below min_depth
    const auto b = shoal::breaker_point(rows, depth, 0.02);
    CHECK(b.x == 12.0);
    CHECK(b.depth == Approx(0.2));
    CHECK(b.height == 0.14);
    CHECK(b.index == Approx(0.7));
    // No height anywhere: NaN, not a made-up point.
    std::vector<shoal::GaugeWaves> none(2);
    CHECK(std::isnan(shoal::breaker_point(none, depth, 0.02).index));
}

}  // namespace test_wave_analysis
