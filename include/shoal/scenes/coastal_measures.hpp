#pragma once
/// \file
/// \brief What a coastal engineer reads off a beach run, as in a laboratory flume: the wave
/// envelope along the flume (wave height and mean water level at a row of stations), where the
/// waves break, the wave set-up near the shoreline, the run-up and its 2 % exceedance, bars,
/// troughs and berms in the bed change, the scour at a seawall's toe and the water that
/// overtops the wall.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "shoal/boundary/wave_maker.hpp"
#include "shoal/core/errors.hpp"
#include "shoal/core/fields.hpp"
#include "shoal/scenes/sand_profile.hpp"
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

/// \brief The run-up at one instant: the landward-most point the water reaches on the bed, x and
/// its elevation z above still water. `at_wall`: the water reached a vertical wall, and z is the
/// top of the water against it.
struct RunUp {
    double x = NAN, z = NAN;
    bool at_wall = false;
};

/// \brief The run-up from the bed and the water's mean depth per column (`water`: the same
/// columns as `bed`, the water's area per column width, sand_profile of the water phase).
/// From the column at `x_start` (in water that never falls dry) it walks landward through the
/// wet columns (water at least `wet_depth` deep; one dry column between wet ones is a gap in a
/// thin swash, not its end). At the last wet column c the water surface stands at
/// s = bed_c + water_c; the run-up is where the bed, followed landward, rises to s (the contact
/// of the surface extended horizontally over the film the particles cannot resolve; exact at
/// rest, where it is the still shoreline), and z = s - level. Where the walk reaches `wall_x` (a
/// wall's seaward face; NaN: none) the run-up is on the wall: x = wall_x and z =
/// `wall_water_top` - level, the top of the water against it.
inline RunUp run_up(const SandProfile& bed, const SandProfile& water, double level, double x_start, double wet_depth,
                    double wall_x = NAN, double wall_water_top = NAN) {
    if (bed.size() != water.size() || bed.size() < 2 || bed.width != water.width || bed.x_begin != water.x_begin)
        throw_invalid("run-up columns", static_cast<double>(water.size()), "the bed's columns (>= 2)");
    require_positive("wet_depth", wet_depth);
    const double w = bed.width;
    auto column_of = [&](double x) {
        return static_cast<std::size_t>(std::clamp(std::floor((x - bed.x_begin) / w), 0.0, static_cast<double>(bed.size() - 1)));
    };
    const bool wall = !std::isnan(wall_x);
    // With a wall, the last column whose centre lies seaward of its face.
    const std::size_t last =
        wall ? static_cast<std::size_t>(std::clamp(std::ceil((wall_x - bed.x_begin) / w - 0.5) - 1, 0.0, static_cast<double>(bed.size() - 1)))
             : bed.size() - 1;
    auto wet = [&](std::size_t k) { return water.y[k] >= wet_depth; };
    std::size_t c = column_of(x_start);
    while (c + 1 <= last && (wet(c + 1) || (c + 2 <= last && wet(c + 2)))) c += wet(c + 1) ? 1 : 2;
    if (wall && c == last && !std::isnan(wall_water_top)) return {.x = wall_x, .z = wall_water_top - level, .at_wall = true};
    const double surface = bed.y[c] + water.y[c];
    for (std::size_t k = c + 1; k <= last; ++k)
        if (bed.y[k] >= surface) {
            const double f = (surface - bed.y[k - 1]) / (bed.y[k] - bed.y[k - 1]);
            return {.x = bed.x(k - 1) + std::clamp(f, 0.0, 1.0) * w, .z = surface - level, .at_wall = false};
        }
    return {.x = wall ? wall_x : bed.x(c), .z = surface - level, .at_wall = false};
}

/// \brief Run-up statistics of a record (t, z) from `start`: the highest run-up in each whole
/// period after it (one run-up event per wave), their largest, and R2%, the level exceeded by 2 %
/// of the events (the k-th highest of N exceeded with probability k / N, interpolated linearly
/// in that probability; with fewer than 50 events the highest).
struct RunUpStatistics {
    std::size_t events = 0;
    double r2 = NAN, max = NAN;  ///< m above still water
};

inline RunUpStatistics run_up_statistics(std::span<const double> t, std::span<const double> z, double start, double period) {
    require_positive("period", period);
    if (t.size() != z.size()) throw_invalid("run-up record length", static_cast<double>(z.size()), "the number of times, " + std::to_string(t.size()));
    std::vector<double> peaks;
    if (t.empty()) return {};
    const double end = t.back();
    for (double t0 = start; t0 + period <= end + 1e-9 * period; t0 += period) {
        double peak = -std::numeric_limits<double>::infinity();
        for (std::size_t n = 0; n < t.size(); ++n)
            if (t[n] >= t0 && t[n] < t0 + period && !std::isnan(z[n])) peak = std::max(peak, z[n]);
        if (std::isfinite(peak)) peaks.push_back(peak);
    }
    RunUpStatistics s;
    s.events = peaks.size();
    if (peaks.empty()) return s;
    std::sort(peaks.begin(), peaks.end(), std::greater<>());
    s.max = peaks.front();
    const double n = static_cast<double>(peaks.size());
    const double rank = 0.02 * n;  // the k-th highest is exceeded with probability k / n
    if (rank <= 1) {
        s.r2 = peaks.front();
    } else {
        const auto k = static_cast<std::size_t>(std::floor(rank));
        const double f = rank - static_cast<double>(k);
        s.r2 = peaks[k - 1] + f * (k < peaks.size() ? peaks[k] - peaks[k - 1] : 0.0);
    }
    return s;
}

/// \brief A bed feature in the profile change: a bar (a ridge of deposition seaward of the
/// still-water shoreline), a berm (one landward of it) or a trough (a hollow of erosion, either
/// side).
enum class FeatureKind { bar, berm, trough };
inline const char* feature_name(FeatureKind k) {
    switch (k) {
        case FeatureKind::bar: return "bar";
        case FeatureKind::berm: return "berm";
        case FeatureKind::trough: return "trough";
    }
    return "?";
}
struct ProfileFeature {
    FeatureKind kind = FeatureKind::bar;
    double x = 0;       ///< m, the column of the extremum
    double height = 0;  ///< the bed change there, m (> 0 for bars and berms, < 0 for troughs)
};

/// \brief The bars, berms and troughs of the change from `before` to `after` over [x_from, x_to):
/// the change d_k = after - before smoothed by a three-column running mean; each local maximum
/// with d >= `threshold` and each local minimum with d <= -`threshold` whose prominence (its
/// height above the higher of the lowest points between it and a higher point on either side,
/// the topographic definition, as in scipy.signal.peak_prominences; minima likewise on -d) is at
/// least `threshold` too: a feature is a change of its own, not the unchanged bed between two.
/// Maxima seaward of `shoreline_x` are bars, landward berms. In order of x.
inline std::vector<ProfileFeature> profile_features(const SandProfile& before, const SandProfile& after, double shoreline_x,
                                                    double threshold, double x_from = -std::numeric_limits<double>::infinity(),
                                                    double x_to = std::numeric_limits<double>::infinity()) {
    if (before.size() != after.size() || before.width != after.width || before.x_begin != after.x_begin)
        throw_invalid("profile columns", static_cast<double>(after.size()), "the same columns as the reference profile (" + std::to_string(before.size()) + ")");
    require_positive("feature threshold", threshold);
    std::vector<std::size_t> column;
    for (std::size_t k = 0; k < before.size(); ++k)
        if (before.x(k) >= x_from && before.x(k) < x_to) column.push_back(k);
    const std::size_t n = column.size();
    std::vector<double> d(n);
    for (std::size_t j = 0; j < n; ++j) {
        double sum = 0;
        int count = 0;
        for (std::size_t m = (j == 0 ? 0 : j - 1); m <= std::min(n - 1, j + 1); ++m) {
            sum += after.y[column[m]] - before.y[column[m]];
            ++count;
        }
        d[j] = sum / count;
    }
    // Prominence of the extremum at j of the series sign * d.
    auto prominence = [&](std::size_t j, double sign) {
        const double top = sign * d[j];
        double left = top, right = top;
        for (std::size_t m = j; m-- > 0;) {
            if (sign * d[m] > top) break;
            left = std::min(left, sign * d[m]);
        }
        for (std::size_t m = j + 1; m < n; ++m) {
            if (sign * d[m] > top) break;
            right = std::min(right, sign * d[m]);
        }
        return top - std::max(left, right);
    };
    std::vector<ProfileFeature> found;
    for (std::size_t j = 0; j < n; ++j) {
        for (const double sign : {1.0, -1.0}) {
            const double v = sign * d[j];
            if (!(v >= threshold)) continue;
            // A local extremum; on a plateau, its first column.
            const bool left_lower = j == 0 || sign * d[j - 1] < v;
            std::size_t r = j + 1;
            while (r < n && sign * d[r] == v) ++r;
            const bool right_lower = r == n || sign * d[r] < v;
            if (!left_lower || !right_lower || prominence(j, sign) < threshold) continue;
            const double x = before.x(column[j]);
            const FeatureKind kind = sign < 0 ? FeatureKind::trough : (x < shoreline_x ? FeatureKind::bar : FeatureKind::berm);
            found.push_back({.kind = kind, .x = x, .height = d[j]});
        }
    }
    return found;
}

/// \brief The scour in front of a seawall: the bed lowering l = before - after over the columns
/// within `window` seaward of the wall's face `wall_x`; its largest depth, where, and the extent
/// of the lowered stretch (l >= `threshold`) around it (0 where nothing is lowered that much).
struct ToeScour {
    double max_depth = 0, x_of_max = NAN, extent = 0;  ///< m
};

inline ToeScour toe_scour(const SandProfile& before, const SandProfile& after, double wall_x, double window, double threshold) {
    if (before.size() != after.size() || before.width != after.width || before.x_begin != after.x_begin)
        throw_invalid("profile columns", static_cast<double>(after.size()), "the same columns as the reference profile (" + std::to_string(before.size()) + ")");
    require_positive("scour window", window);
    require_positive("scour threshold", threshold);
    std::vector<std::size_t> column;
    for (std::size_t k = 0; k < before.size(); ++k)
        if (before.x(k) < wall_x && before.x(k) >= wall_x - window) column.push_back(k);
    ToeScour s;
    std::size_t at = 0;
    bool any = false;
    for (std::size_t j = 0; j < column.size(); ++j) {
        const double l = before.y[column[j]] - after.y[column[j]];
        if (l > s.max_depth) {
            s.max_depth = l;
            s.x_of_max = before.x(column[j]);
            at = j;
            any = true;
        }
    }
    if (!any || s.max_depth < threshold) return s;
    auto lowered = [&](std::size_t j) { return before.y[column[j]] - after.y[column[j]] >= threshold; };
    std::size_t lo = at, hi = at;
    while (lo > 0 && lowered(lo - 1)) --lo;
    while (hi + 1 < column.size() && lowered(hi + 1)) ++hi;
    s.extent = static_cast<double>(hi - lo + 1) * before.width;
    return s;
}

/// \brief The water that has overtopped a wall: the cumulative area (m^3 per metre of wall) of
/// the water particles that have passed `landward_x` (the wall's landward face), each counted
/// once, when first seen beyond it. Particles keep their indices (a closed flume).
class OvertoppingMeter {
public:
    explicit OvertoppingMeter(double landward_x) : landward_x_(landward_x) {}

    /// \brief Counts the water particles (phase `water_phase`) beyond the wall now; returns the
    /// cumulative volume.
    template <class P, class Area>
    double update(const P& particles, const Area& particle_area, int water_phase = 0) {
        passed_.resize(particles.size(), 0);
        const auto x = particles[field::position];
        for (std::size_t i = 0; i < particles.size(); ++i) {
            if (passed_[i] || particles[field::kind][i] != ParticleKind::fluid || particles[field::phase][i] != water_phase) continue;
            if (static_cast<double>(x[i][0]) > landward_x_) {
                passed_[i] = 1;
                volume_ += static_cast<double>(particle_area(i));
            }
        }
        return volume_;
    }
    /// \brief Continues a run from a checkpoint: the volume counted before it, and the water
    /// beyond the wall now taken as counted in it.
    template <class P>
    void resume(const P& particles, double volume, int water_phase = 0) {
        passed_.assign(particles.size(), 0);
        for (std::size_t i = 0; i < particles.size(); ++i)
            passed_[i] = particles[field::kind][i] == ParticleKind::fluid && particles[field::phase][i] == water_phase &&
                         static_cast<double>(particles[field::position][i][0]) > landward_x_;
        volume_ = volume;
    }
    [[nodiscard]] double volume() const { return volume_; }

private:
    double landward_x_;
    std::vector<char> passed_;
    double volume_ = 0;
};

}  // namespace shoal
