#pragma once
/// \file
/// \brief The wave envelope along a flume, as read off a laboratory flume's row of gauges: the
/// elevation at evenly spaced stations in one pass over the particles, each station's wave
/// height, mean water level and least depth over its window of steady waves, where the waves
/// break and the wave set-up near the shoreline.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "shoal/boundary/wave_maker.hpp"
#include "shoal/core/errors.hpp"
#include "shoal/core/fields.hpp"
#include "shoal/scenes/wave_analysis.hpp"

namespace shoal {

/// \brief Evenly spaced stations x_k = first + k spacing, k < count (a row of wave gauges).
struct StationRow {
    double first = 0, spacing = 1;
    std::size_t count = 0;

    [[nodiscard]] double x(std::size_t k) const { return first + static_cast<double>(k) * spacing; }
    void validate() const {
        require_positive("station spacing", spacing);
        if (count < 1) throw_invalid("station count", static_cast<double>(count), ">= 1");
    }
};

/// \brief surface_elevation's column reading (the hat-weighted area over `width`, before the still
/// level is subtracted) at every station of `row`, in one pass over the points: `for_each(visit)`
/// calls visit(x, area) for each point. Each station's sum runs over the points in the order
/// given, as surface_elevation's does, so a station reads what a gauge there reads.
template <class ForEach>
std::vector<double> station_readings(const StationRow& row, double width, ForEach&& for_each) {
    row.validate();
    require_positive("gauge width", width);
    std::vector<double> sum(row.count, 0.0);
    const double last = static_cast<double>(row.count - 1);
    for_each([&](double x, double area) {
        const double lo = std::max(0.0, std::ceil((x - width - row.first) / row.spacing));
        const double hi = std::min(last, std::floor((x + width - row.first) / row.spacing));
        for (double k = lo; k <= hi; ++k) {
            const auto s = static_cast<std::size_t>(k);
            sum[s] += area * std::max(0.0, 1 - std::abs(x - row.x(s)) / width);
        }
    });
    for (double& s : sum) s /= width;
    return sum;
}

/// \brief The fluid's station readings (every fluid particle, of area `particle_area(i)`).
template <class P, class Area>
std::vector<double> station_readings(const P& particles, const StationRow& row, double width, const Area& particle_area) {
    static_assert(P::dim == 2, "shoal: a wave gauge is 2D");
    const auto x = particles[field::position];
    const auto kind = particles[field::kind];
    return station_readings(row, width, [&](auto&& visit) {
        for (std::size_t i = 0; i < particles.size(); ++i)
            if (kind[i] == ParticleKind::fluid) visit(static_cast<double>(x[i][0]), static_cast<double>(particle_area(i)));
    });
}

/// \brief The travel time of a wave of `wave`'s period from the paddle (x = 0) to x over the
/// still depth h(x) = `still_depth(x)` at the linear group velocity c_g(h), by the midpoint rule
/// on `steps` intervals; the depth is floored at `min_depth` (the shoreline, where c_g goes to 0).
inline double travel_time(const waves::LinearWave& wave, const std::function<double(double)>& still_depth, double x,
                          double min_depth, int steps = 400) {
    wave.validate();
    require_positive("min_depth", min_depth);
    if (!(x >= 0)) throw_invalid("travel distance", x, ">= 0 m");
    double t = 0;
    const double dx = x / steps;
    for (int k = 0; k < steps; ++k) {
        waves::LinearWave local = wave;
        local.depth = std::max(min_depth, still_depth((k + 0.5) * dx));
        t += dx / local.group_velocity();
    }
    return t;
}

/// \brief A station's waves over its analysis window.
struct EnvelopeRow {
    double x = 0;            ///< m from the paddle's rest face
    double still_depth = 0;  ///< m
    double wave_height = NAN;  ///< mean zero up-crossing height (zero_crossing_statistics), m; NaN under two waves
    double mean_level = NAN;   ///< the mean elevation over whole periods of the window, m (set-up > 0, set-down < 0)
    double min_depth = NAN;    ///< the least water depth, still depth + eta (at most 0: the station fell dry)
    double window_start = NAN;  ///< s
};

/// \brief The wave envelope: each record's wave height, mean level and least depth over its
/// window, `window(x)` (the mean over the window trimmed to a whole number of periods; a station
/// further along a beach sees the steady waves later). Records in order of x.
inline std::vector<EnvelopeRow> wave_envelope(std::span<const GaugeRecord> records, const std::function<double(double)>& still_depth,
                                              double period, const std::function<AnalysisWindow(double)>& window) {
    std::vector<EnvelopeRow> rows;
    for (const auto& r : records) {
        const AnalysisWindow w = window(r.x);
        EnvelopeRow row{.x = r.x, .still_depth = still_depth(r.x), .window_start = w.start};
        try {
            row.wave_height = zero_crossing_statistics(r.t, r.eta, w.start, w.end).height;
        } catch (const invalid_argument&) {  // fewer than two waves: NaN
        }
        try {
            const auto [t, eta] = detail::samples_between(r.t, r.eta, w.start, detail::whole_periods_end(w.start, w.end, period));
            if (!eta.empty()) {
                double sum = 0, least = std::numeric_limits<double>::infinity();
                for (double e : eta) {
                    sum += e;
                    least = std::min(least, row.still_depth + e);
                }
                row.mean_level = sum / static_cast<double>(eta.size());
                row.min_depth = least;
            }
        } catch (const invalid_argument&) {  // the window is shorter than a period: NaN
        }
        rows.push_back(row);
    }
    return rows;
}

/// \brief The window in which the steady waves stand at x on a flume: from one period after the
/// fully ramped train (`ramp_periods` + 1 periods after the start) has reached x at the group
/// velocity (travel_time over `still_depth`, floored at `min_depth`), as analysis_window, to `end`.
inline AnalysisWindow steady_window(const waves::LinearWave& wave, double ramp_periods, const std::function<double(double)>& still_depth,
                                    double x, double min_depth, double end) {
    return {(ramp_periods + 2) * wave.period + travel_time(wave, still_depth, x, min_depth), end};
}

/// \brief Where the waves break: the station of the largest wave height between x_from and x_to
/// in water at least `min_depth` deep (breaker_point: H_b, h_b and the breaker index H_b / h_b),
/// the laboratory convention that the height grows by shoaling up to the breaking point and
/// falls in the surf zone after it (e.g. Ting & Kirby 1994, Coastal Eng. 24, 51-80). `found`
/// only where that largest height is a peak inside the range and reaches at least half the Miche
/// limit at its depth, H_b >= 0.5 x 0.142 L tanh(k h_b) for waves of `period` (in shallow water
/// 0.45 h_b): breakers on plane beaches measure 0.6-1.2 h_b (Battjes 1974), so a lower peak is a
/// wave decaying, not breaking, and a height that falls from the range's seaward end breaks
/// nowhere in it.
/// The least share of the Miche limit a peak of the envelope reaches to count as breaking.
inline constexpr double breaking_fraction_of_miche = 0.5;

struct BreakingPoint {
    bool found = false;
    BreakerPoint at;  ///< the largest height's station (NaN fields where no station has a height)
};

inline BreakingPoint breaking_point(std::span<const EnvelopeRow> rows, double x_from, double x_to, double min_depth, double period,
                                    double gravity = waves::standard_gravity) {
    std::vector<GaugeWaves> waves;
    for (const auto& r : rows)
        if (r.x >= x_from && r.x <= x_to && r.still_depth >= min_depth) waves.push_back({.x = r.x, .height = r.wave_height});
    auto depth_at = [&](double x) {
        for (const auto& r : rows)
            if (r.x == x) return r.still_depth;
        return 0.0;
    };
    BreakingPoint b{.found = false, .at = breaker_point(waves, depth_at, min_depth)};
    if (waves.size() < 3 || std::isnan(b.at.height)) return b;
    const waves::LinearWave local{.height = b.at.height, .period = period, .depth = b.at.depth, .g = gravity};
    b.found = b.at.x > waves.front().x && b.at.x < waves.back().x && b.at.height >= breaking_fraction_of_miche * local.miche_limit();
    return b;
}
/// \brief The wave set-up near the shoreline: the mean level at the landward-most station that
/// stays wet through the window (its least depth at least `min_depth`), and where that is.
struct SetUp {
    bool found = false;
    double x = NAN, level = NAN;  ///< m; level above still water
};

inline SetUp wave_setup(std::span<const EnvelopeRow> rows, double min_depth) {
    SetUp s;
    for (const auto& r : rows)
        if (r.still_depth > 0 && r.min_depth >= min_depth && !std::isnan(r.mean_level) && (!s.found || r.x > s.x))
            s = {.found = true, .x = r.x, .level = r.mean_level};
    return s;
}

}  // namespace shoal
