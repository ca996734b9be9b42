#pragma once
/// \file
/// \brief What a beach run shows at the shore and in the bed: the run-up and its 2 %
/// exceedance, the bars, berms and troughs of the bed change, the scour at a seawall's toe and
/// the water that overtops the wall.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "shoal/core/errors.hpp"
#include "shoal/core/fields.hpp"
#include "shoal/scenes/sand_profile.hpp"

namespace shoal {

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
