// Bed profiles, profile change, wave gauges, the dominant period, the two-gauge separation of
// incident and reflected waves, and the coastal measures (station rows, the wave envelope, the
// breaking point, set-up, run-up and R2%, bed features, toe scour, overtopping), each against a
// case with a known answer.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <vector>

#include "shoal/core/particles.hpp"
#include "shoal/scenes/beach_measures.hpp"
#include "shoal/scenes/lattice.hpp"
#include "shoal/scenes/sand_profile.hpp"
#include "shoal/scenes/wave_envelope.hpp"
#include "shoal/scenes/wave_gauge.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_coastal_measures {

using Catch::Matchers::Contains;
using P = shoal::Particles<2, double, shoal::CoreFields>;
using V = shoal::Vec<double, 2>;

namespace {
// A column of `n` particles of phase `phase` at x, spacing dx from y = dx/2.
void add_column(P& p, double x, int n, double dx, int phase) {
    std::vector<V> points;
    for (int k = 0; k < n; ++k) points.emplace_back(x, (k + 0.5) * dx);
    shoal::detail::append_points(p, points, dx, 1.0, shoal::ParticleKind::fluid, static_cast<std::uint8_t>(phase), 0.0);
}
}  // namespace

TEST_CASE("the bed profile is exact on a lattice and keeps it while a row slides", "[scenes][profile]") {
    const double dx = 0.1;
    P p;
    for (int c = 0; c < 10; ++c) add_column(p, (c + 0.5) * dx, 1 + c % 3, dx, 1);
    add_column(p, 0.35, 4, dx, 0);  // water does not count
    const auto before = shoal::sand_profile(p, 0.0, 1.0, dx, dx * dx);
    REQUIRE(before.size() == 10);
    for (int c = 0; c < 10; ++c) CHECK(before.y[c] == Approx((1 + c % 3) * dx));
    // Slide the bottom sand row by 0.37 dx: a uniform row keeps its profile exactly (cloud-in-cell).
    P q;
    for (int c = 0; c < 10; ++c) add_column(q, (c + 0.5) * dx, 1, dx, 1);
    const auto flat = shoal::sand_profile(q, 0.0, 1.0, dx, dx * dx);
    for (std::size_t i = 0; i < q.size(); ++i) q[shoal::field::position][i][0] += 0.37 * dx;
    const auto slid = shoal::sand_profile(q, 0.0, 1.0, dx, dx * dx);
    // Every column but the first (which lost 0.37 of a particle to its neighbour) keeps exactly dx;
    // the last keeps the particle that slid past its centre (the outer half column).
    CHECK(slid.y[0] == Approx(0.63 * dx));
    for (std::size_t k = 1; k < slid.size(); ++k) CHECK(slid.y[k] == Approx(k + 1 < slid.size() ? dx : 1.37 * dx));
    CHECK(shoal::compare_profiles(flat, slid).eroded_area == Approx(0.37 * dx * dx));
}

TEST_CASE("profile change: eroded and deposited areas, depth, RMS and the shoreline", "[scenes][profile]") {
    shoal::SandProfile a{.x_begin = 0, .width = 0.5, .y = {0.0, 0.2, 0.4, 0.6, 0.8}};
    shoal::SandProfile b = a;
    b.y[1] -= 0.1;  // scour 0.1 m
    b.y[3] += 0.1;  // deposit it further up
    const auto c = shoal::compare_profiles(a, b);
    CHECK(c.eroded_area == Approx(0.05));
    CHECK(c.deposited_area == Approx(0.05));
    CHECK(c.max_erosion_depth == Approx(0.1));
    CHECK(c.rms_change == Approx(std::sqrt(2 * 0.01 / 5)));
    CHECK(a.crossing(0.5) == Approx(1.25 + 0.25));  // between centres 1.25 (0.4) and 1.75 (0.6)
    CHECK(std::isnan(a.crossing(2.0)));
    shoal::SandProfile other{.x_begin = 0, .width = 0.25, .y = {0.0}};
    CHECK_THROWS_WITH(shoal::compare_profiles(a, other), Contains("profile columns"));
    P p;
    CHECK_THROWS_WITH(shoal::sand_profile(p, 1.0, 0.5, 0.1, 0.01), Contains("x_end"));
    CHECK_THROWS_WITH(shoal::sand_profile(p, 0.0, 1.0, 0.0, 0.01), Contains("column_width"));
}

TEST_CASE("a gauge in still water reads zero anywhere, and the fluid excess when raised", "[scenes][gauge]") {
    const double dx = 0.05;
    P p;
    for (int c = 0; c < 40; ++c) add_column(p, (c + 0.5) * dx, 12, dx, 0);  // 0.6 m of water
    for (double x : {0.5, 0.512, 0.537, 1.3}) CHECK(shoal::surface_elevation(p, x, 2 * dx, dx * dx, 0.6) == Approx(0.0).margin(1e-12));
    for (int c = 18; c < 22; ++c) add_column(p, (c + 0.5) * dx, 14, dx, 0);  // 0.1 m more over [0.9, 1.1)
    // the gauge reads the column's fluid content: 0.6 + 0.7 stacked at the centre = 1.3 m
    CHECK(shoal::surface_elevation(p, 1.0, 2 * dx, dx * dx, 0.0) == Approx(1.3));
}

TEST_CASE("the dominant period of a noisy wave record", "[scenes][gauge]") {
    std::vector<double> t, v;
    for (int n = 0; n < 800; ++n) {  // 8 s at 100 Hz: a 1.07 s wave, a weaker harmonic, a drift
        const double s = 0.01 * n;
        t.push_back(s);
        v.push_back(0.1 * std::sin(2 * std::numbers::pi * s / 1.07) + 0.03 * std::sin(4 * std::numbers::pi * s / 1.07 + 0.4) +
                    0.01 * s);
    }
    const double T = shoal::dominant_period(t, v, 0.2, 5.0);
    std::printf("dominant period of a 1.07 s record: %.4f s (error %.2f %%)\n", T, 100 * (T / 1.07 - 1));
    CHECK(T == Approx(1.07).epsilon(0.01));
    CHECK_THROWS_WITH(shoal::dominant_period(t, std::vector<double>(3), 0.2, 5.0), Contains("record length"));
}

TEST_CASE("Goda-Suzuki separation recovers incident and reflected amplitudes", "[scenes][gauge]") {
    const double T = 1.0, depth = 0.6, omega = 2 * std::numbers::pi / T;
    const double k = shoal::linear_wave_number(omega, depth);
    CHECK(9.81 * k * std::tanh(k * depth) == Approx(omega * omega).epsilon(1e-12));
    const double a_i = 0.12, a_r = 0.05, x1 = 3.0, x2 = 3.4;
    std::vector<double> t, e1, e2;
    for (int n = 0; n < 1000; ++n) {  // 10 whole periods
        const double s = 0.01 * n;
        t.push_back(s);
        e1.push_back(a_i * std::cos(omega * s - k * x1) + a_r * std::cos(omega * s + k * x1 + 0.7));
        e2.push_back(a_i * std::cos(omega * s - k * x2) + a_r * std::cos(omega * s + k * x2 + 0.7));
    }
    const auto w = shoal::separate_incident_reflected(t, e1, e2, x1, x2, T, depth);
    std::printf("Goda-Suzuki: incident %.5f (0.12), reflected %.5f (0.05)\n", w.incident, w.reflected);
    CHECK(w.incident == Approx(a_i).epsilon(1e-6));
    CHECK(w.reflected == Approx(a_r).epsilon(1e-6));
    CHECK(w.reflection_coefficient() == Approx(a_r / a_i).epsilon(1e-6));
    const double half_wave = std::numbers::pi / k;
    CHECK_THROWS_WITH(shoal::separate_incident_reflected(t, e1, e2, x1, x1 + half_wave, T, depth), Contains("gauge spacing"));
}

TEST_CASE("a station row reads at every station what a gauge there reads, bit for bit", "[scenes][coastal]") {
    const double dx = 0.04;
    P p;
    for (int c = 0; c < 60; ++c) add_column(p, (c + 0.5) * dx + 0.013 * std::sin(1.7 * c), 5 + c % 4, dx, c % 2);
    const auto area = [&](std::size_t i) { return (1.0 + 0.1 * static_cast<double>(i % 3)) * dx * dx; };
    const shoal::StationRow row{.first = 0.05, .spacing = 2 * dx, .count = 29};
    const auto readings = shoal::station_readings(p, row, 2 * dx, area);
    REQUIRE(readings.size() == row.count);
    std::size_t same = 0;
    for (std::size_t k = 0; k < row.count; ++k) same += readings[k] == shoal::surface_elevation(p, row.x(k), 2 * dx, area, 0.0);
    CHECK(same == row.count);
    CHECK_THROWS_WITH(shoal::station_readings(p, shoal::StationRow{.first = 0, .spacing = 0, .count = 3}, dx, area), Contains("station spacing"));
}

TEST_CASE("travel time at the group velocity: uniform depth and a shoaling slope", "[scenes][coastal]") {
    const shoal::waves::LinearWave wave{.height = 0.1, .period = 1.0, .depth = 0.6};
    CHECK(shoal::travel_time(wave, [](double) { return 0.6; }, 5.0, 0.01) == Approx(5.0 / wave.group_velocity()).epsilon(1e-12));
    // A long wave (kh < 0.08: c_g within 0.3 % of sqrt(g h)) up a slope from 0.6 m to 0.1 m deep:
    // t = 2 (sqrt(h0) - sqrt(h1)) / (S sqrt(g)).
    const shoal::waves::LinearWave long_wave{.height = 0.01, .period = 20.0, .depth = 0.6};
    const double S = 0.05, x = 0.5 / S;
    const double t = shoal::travel_time(long_wave, [&](double at) { return 0.6 - S * at; }, x, 0.01);
    const double shallow = 2 * (std::sqrt(0.6) - std::sqrt(0.1)) / (S * std::sqrt(9.81));
    std::printf("travel time of a 20 s wave up a 1:20 slope from 0.6 to 0.1 m: %.4f s, shallow-water integral %.4f s\n", t, shallow);
    CHECK(t == Approx(shallow).epsilon(0.005));
}

namespace {
// Records at stations 0.1 m apart over 0..10 m of a regular wave of amplitude a(x) about a mean
// level m(x), sampled 50 times a period for 14 periods, on a still depth h(x) that reaches 0 at 9 m.
struct Synthetic {
    std::function<double(double)> amplitude, mean, depth = [](double x) { return std::max(0.0, 0.9 - 0.1 * x); };
    std::vector<shoal::GaugeRecord> records() const {
        std::vector<shoal::GaugeRecord> r;
        const double T = 1.0, k = 2.0;
        for (int s = 0; s <= 100; ++s) {
            shoal::GaugeRecord g{.x = 0.1 * s, .t = {}, .eta = {}};
            for (int n = 0; n < 700; ++n) {
                const double t = n * T / 50;
                g.t.push_back(t);
                // a dry station (no still depth) reads -h: nothing
                g.eta.push_back(depth(g.x) > 0 ? amplitude(g.x) * std::cos(2 * std::numbers::pi * t / T - k * g.x) + mean(g.x) : 0.0);
            }
            r.push_back(std::move(g));
        }
        return r;
    }
};
}  // namespace

TEST_CASE("wave envelope: heights, mean level and least depth, and the breaking point where the height peaks", "[scenes][coastal]") {
    Synthetic shoaling{.amplitude = [](double x) { return 0.02 + 0.06 * std::exp(-(x - 5) * (x - 5)); },
                       .mean = [](double x) { return 0.002 * (x - 3); }};
    const auto records = shoaling.records();
    const auto window = [](double) { return shoal::AnalysisWindow{2.0, 12.0}; };
    const auto rows = shoal::wave_envelope(records, shoaling.depth, 1.0, window);
    double height_error = 0, mean_error = 0, depth_error = 0;
    for (const auto& r : rows) {
        if (!(r.still_depth > 0)) continue;
        height_error = std::max(height_error, std::abs(r.wave_height / (2 * shoaling.amplitude(r.x)) - 1));
        mean_error = std::max(mean_error, std::abs(r.mean_level - shoaling.mean(r.x)));
        depth_error = std::max(depth_error, std::abs(r.min_depth - (r.still_depth + shoaling.mean(r.x) - shoaling.amplitude(r.x))));
    }
    std::printf("wave envelope of a synthetic record (50 samples a period): height within %.2e, mean level within %.1e m, "
                "least depth within %.1e m\n", height_error, mean_error, depth_error);
    CHECK(height_error < 0.005);  // the samples miss the crest by at most 1 - cos(pi / 50) = 0.2 %
    CHECK(mean_error < 1e-12);
    CHECK(depth_error < 2e-4);
    CHECK(rows.front().window_start == 2.0);
    // A window shorter than a period or than two waves leaves NaN.
    const auto short_rows = shoal::wave_envelope(records, shoaling.depth, 1.0, [](double) { return shoal::AnalysisWindow{2.0, 2.5}; });
    CHECK(std::isnan(short_rows[10].wave_height));
    CHECK(std::isnan(short_rows[10].mean_level));
    // The peak, H = 0.16 m on 0.4 m (index 0.4), reaches 0.82 of the Miche limit there
    // (0.142 L tanh kh = 0.195 m for 1 s waves).
    const auto b = shoal::breaking_point(rows, 1.0, 8.5, 0.05, 1.0);
    CHECK(b.found);
    CHECK(b.at.x == Approx(5.0).margin(1e-9));
    CHECK(b.at.height == Approx(0.16).epsilon(0.005));
    CHECK(b.at.depth == Approx(0.4));
    CHECK(b.at.index == Approx(0.4).epsilon(0.005));
    // A height that only falls from the range's seaward end breaks nowhere in it; nor does a
    // peak below half the Miche limit (a wave decaying, its noise); nor a height that only falls.
    CHECK_FALSE(shoal::breaking_point(rows, 5.0, 8.5, 0.05, 1.0).found);
    Synthetic low{.amplitude = [](double x) { return 0.02 + 0.02 * std::exp(-(x - 5) * (x - 5)); }, .mean = [](double) { return 0.0; }};
    const auto low_peak = shoal::breaking_point(shoal::wave_envelope(low.records(), low.depth, 1.0, window), 1.0, 8.5, 0.05, 1.0);
    CHECK(low_peak.at.x == Approx(5.0).margin(1e-9));
    CHECK_FALSE(low_peak.found);
    Synthetic damped{.amplitude = [](double x) { return 0.05 * std::exp(-0.1 * x); }, .mean = [](double) { return 0.0; }};
    CHECK_FALSE(shoal::breaking_point(shoal::wave_envelope(damped.records(), damped.depth, 1.0, window), 1.0, 8.5, 0.05, 1.0).found);
}

TEST_CASE("wave set-up: the mean level at the landward-most station that stays wet", "[scenes][coastal]") {
    Synthetic setup{.amplitude = [](double) { return 0.02; }, .mean = [](double x) { return x > 6 ? 0.004 * (x - 6) : -0.001; }};
    const auto rows = shoal::wave_envelope(setup.records(), setup.depth, 1.0, [](double) { return shoal::AnalysisWindow{2.0, 12.0}; });
    // still depth 0.9 - 0.1 x, least depth 0.9 - 0.1 x + m(x) - 0.02 >= 0.01 up to x = 8.81
    const auto s = shoal::wave_setup(rows, 0.01);
    REQUIRE(s.found);
    CHECK(s.x == Approx(8.8).margin(1e-9));
    CHECK(s.level == Approx(0.004 * 2.8).margin(1e-12));
    CHECK_FALSE(shoal::wave_setup(rows, 1.0).found);
}

TEST_CASE("run-up: the still shoreline at rest, the swash's tip, a gap in a thin film, the top of the water on a wall", "[scenes][coastal]") {
    // A 1:10 bed rising from 0 at x = 1 m, columns 0.05 m wide; still water 0.3 m deep: the
    // shoreline at 4 m. A column holds water where the lattice put a particle (at least dx/2 deep).
    const double w = 0.05, level = 0.3, slope = 0.1;
    shoal::SandProfile bed{.x_begin = 0, .width = w, .y = {}}, water = bed;
    for (int k = 0; k < 120; ++k) {
        const double x = (k + 0.5) * w, y = std::max(0.0, slope * (x - 1));
        bed.y.push_back(y);
        water.y.push_back(level - y >= w / 2 ? level - y : 0.0);
    }
    const auto rest = shoal::run_up(bed, water, level, 0.5, w / 4);
    CHECK(rest.x == Approx(4.0).margin(1e-9));
    CHECK(rest.z == Approx(0.0).margin(1e-12));
    CHECK_FALSE(rest.at_wall);
    // A film 0.02 m deep from the still water's edge up to the column at 5.025 m (bed 0.4025):
    // the surface 0.4225 m meets the bed 0.2 m further up; z = 0.1225 m.
    auto swash = water;
    for (int k = 70; k <= 100; ++k) swash.y[k] = std::max(swash.y[k], 0.02);
    const auto up = shoal::run_up(bed, swash, level, 0.5, w / 4);
    CHECK(up.x == Approx(5.225).margin(1e-9));
    CHECK(up.z == Approx(0.4025 + 0.02 - level).margin(1e-12));
    // One dry column in the film is a gap; two end it.
    auto gap = swash;
    gap.y[90] = 0;
    CHECK(shoal::run_up(bed, gap, level, 0.5, w / 4).x == Approx(up.x).margin(1e-9));
    gap.y[91] = 0;  // the film's tip at 4.475 m: its surface 0.3675 m meets the bed at 4.675 m
    CHECK(shoal::run_up(bed, gap, level, 0.5, w / 4).x == Approx(4.675).margin(1e-9));
    // A wall at 4.5 m: the water reaching it runs up its face to wall_water_top.
    const auto wall = shoal::run_up(bed, swash, level, 0.5, w / 4, 4.5, 0.55);
    CHECK(wall.at_wall);
    CHECK(wall.x == 4.5);
    CHECK(wall.z == Approx(0.25));
}

TEST_CASE("run-up statistics: one event per period, the largest and R2%", "[scenes][coastal]") {
    // 150 periods whose run-up peaks at 0.01 m times the period's number: R2% is the 3rd highest.
    std::vector<double> t, z;
    for (int p = 0; p < 150; ++p)
        for (int n = 0; n < 20; ++n) {
            t.push_back(p + 0.05 * n);
            z.push_back(0.01 * (p + 1) * std::sin(std::numbers::pi * 0.05 * n));
        }
    t.push_back(150.0);
    z.push_back(0.0);
    auto s = shoal::run_up_statistics(t, z, 0.0, 1.0);
    CHECK(s.events == 150);
    CHECK(s.max == Approx(1.5).epsilon(1e-12));
    CHECK(s.r2 == Approx(1.48).epsilon(1e-12));
    // Fewer than 50 events: R2% is the highest.
    s = shoal::run_up_statistics(std::span(t).first(400), std::span(z).first(400), 0.0, 1.0);
    CHECK(s.events == 19);
    CHECK(s.r2 == s.max);
    CHECK(shoal::run_up_statistics(t, z, 200.0, 1.0).events == 0);
}

TEST_CASE("bed features: a bar and a trough seaward of the shoreline, a berm landward, noise below the threshold ignored", "[scenes][coastal]") {
    shoal::SandProfile before{.x_begin = 0, .width = 0.04, .y = std::vector<double>(400, 0.2)}, after = before;
    for (std::size_t k = 0; k < after.size(); ++k) {
        const double x = after.x(k);
        after.y[k] += 0.05 * std::exp(-(x - 8) * (x - 8) / 0.1) - 0.04 * std::exp(-(x - 7) * (x - 7) / 0.1) +
                      0.03 * std::exp(-(x - 11) * (x - 11) / 0.1) + 0.003 * std::sin(37.0 * static_cast<double>(k));
    }
    // The noise (0.003 m) can move a peak's column by up to about sqrt(2 * 0.1 * 0.003 / 0.03) =
    // 0.14 m on the smallest feature's curvature: the places are checked to 0.15 m.
    const auto found = shoal::profile_features(before, after, 10.0, 0.02);
    REQUIRE(found.size() == 3);
    CHECK(found[0].kind == shoal::FeatureKind::trough);
    CHECK(found[0].x == Approx(7.0).margin(0.15));
    CHECK(found[0].height == Approx(-0.04).epsilon(0.1));
    CHECK(found[1].kind == shoal::FeatureKind::bar);
    CHECK(found[1].x == Approx(8.0).margin(0.15));
    CHECK(found[1].height == Approx(0.05).epsilon(0.1));
    CHECK(found[2].kind == shoal::FeatureKind::berm);
    CHECK(std::string(shoal::feature_name(found[2].kind)) == "berm");
    CHECK(found[2].x == Approx(11.0).margin(0.15));
    CHECK(shoal::profile_features(before, after, 10.0, 0.02, 9.0, 12.0).size() == 1);
    CHECK(shoal::profile_features(before, after, 10.0, 0.1).empty());
}

TEST_CASE("toe scour: depth, place and extent of the hole within the window in front of the wall", "[scenes][coastal]") {
    shoal::SandProfile before{.x_begin = 0, .width = 0.05, .y = std::vector<double>(200, 0.5)}, after = before;
    for (std::size_t k = 0; k < after.size(); ++k) {
        const double x = after.x(k);
        after.y[k] -= std::max(0.0, 0.1 - 0.5 * std::abs(x - 9.5));  // a hole 0.1 m deep over 9.3-9.7 m
        after.y[k] -= std::max(0.0, 0.3 - std::abs(x - 5.0));        // a deeper one outside the window
    }
    const auto s = shoal::toe_scour(before, after, 9.8, 1.0, 0.01);
    CHECK(s.max_depth == Approx(0.1 - 0.5 * 0.025));
    CHECK(s.x_of_max == Approx(9.475));
    CHECK(s.extent == Approx(0.4));  // lowered >= 0.01 m: |x - 9.5| <= 0.18, the 8 columns 9.325 to 9.675
    const auto none = shoal::toe_scour(before, before, 9.8, 1.0, 0.01);
    CHECK(none.max_depth == 0);
    CHECK(none.extent == 0);
}

TEST_CASE("overtopping: each water particle beyond the wall counts once, sand never", "[scenes][coastal]") {
    const double dx = 0.1;
    P p;
    add_column(p, 2.05, 3, dx, 0);  // water seaward of the wall's landward face at 2.1 m
    add_column(p, 2.35, 2, dx, 1);  // sand behind it
    const auto area = [&](std::size_t) { return dx * dx; };
    shoal::OvertoppingMeter meter(2.1);
    CHECK(meter.update(p, area) == 0);
    p[shoal::field::position][0][0] = 2.3;  // over the wall
    p[shoal::field::position][1][0] = 2.2;
    CHECK(meter.update(p, area) == Approx(2 * dx * dx));
    p[shoal::field::position][0][0] = 2.0;  // back again: still counted once
    p[shoal::field::position][2][0] = 2.4;
    CHECK(meter.update(p, area) == Approx(3 * dx * dx));
    CHECK(meter.update(p, area) == Approx(3 * dx * dx));
    shoal::OvertoppingMeter resumed(2.1);
    resumed.resume(p, 0.03);
    CHECK(resumed.update(p, area) == Approx(0.03));
}

}  // namespace test_coastal_measures
