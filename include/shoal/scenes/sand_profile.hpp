#pragma once
/// \file
/// \brief The sand surface along a 2D flume and how it changed: the bed profile, eroded and
/// deposited areas, the largest erosion depth, the shoreline and the RMS profile change.
///
/// The bed height of a column of width w centred at x_k is the sand area assigned to it divided by
/// w, \f$ y_k = \sum_i A\,\phi_k(x_i) / w \f$, each sand particle of area A (its starting lattice
/// area dx^2) shared between the two nearest column centres by linear (cloud-in-cell) weights
/// \f$ \phi_k \f$. Because those weights sum to one, a lattice row translating along x keeps its
/// profile exactly (plain counting would flicker by a whole particle height as rows shear past
/// column edges); the starting lattice gives the geometric bed; a grain thrown into the water
/// counts as its own area instead of raising the bed to its height; and the profile's integral
/// is the sand area, so erosion and deposition balance to round-off while no sand leaves the
/// profiled range (mass conservation shows in the metrics).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "shoal/core/errors.hpp"
#include "shoal/core/fields.hpp"

namespace shoal {

/// \brief A bed profile: column k spans [x_begin + k w, x_begin + (k+1) w), height y[k] above y = 0.
struct SandProfile {
    double x_begin = 0, width = 0;
    std::vector<double> y;

    [[nodiscard]] std::size_t size() const { return y.size(); }
    [[nodiscard]] double x(std::size_t k) const { return x_begin + (static_cast<double>(k) + 0.5) * width; }

    /// \brief Seaward-most point where the bed reaches `level` (the still-water line for
    /// level = depth), linearly interpolated between column centres; NaN if it never does.
    [[nodiscard]] double crossing(double level) const {
        for (std::size_t k = 0; k < y.size(); ++k) {
            if (y[k] < level) continue;
            if (k == 0) return x(0);
            const double f = (level - y[k - 1]) / (y[k] - y[k - 1]);
            return x(k - 1) + f * width;
        }
        return std::numeric_limits<double>::quiet_NaN();
    }
};

/// \brief The bed of the particles of phase `sand_phase` on [x_begin, x_end) in columns of width
/// `column_width`, each particle of area `particle_area` (one area for all, or a callable giving
/// particle i's; see the file comment), standing on a rigid base of height `base(x)` (x the
/// column centre; a sand layer over a rigid slope). With the water's phase and areas it gives the
/// water's mean depth per column the same way.
template <class P, class Area, class Base>
SandProfile sand_profile(const P& particles, double x_begin, double x_end, double column_width, const Area& particle_area,
                         Base&& base, int sand_phase = 1) {
    static_assert(P::dim == 2, "shoal: a bed profile is 2D");
    require_positive("column_width", column_width);
    const auto area_of = [&](std::size_t i) {
        if constexpr (std::is_invocable_v<const Area&, std::size_t>)
            return static_cast<double>(particle_area(i));
        else
            return static_cast<double>(particle_area);
    };
    if constexpr (!std::is_invocable_v<const Area&, std::size_t>) require_positive("particle_area", static_cast<double>(particle_area));
    if (!(x_end > x_begin)) throw_invalid("x_end", x_end, "> x_begin = " + detail::to_text(x_begin));
    SandProfile profile;
    profile.x_begin = x_begin;
    profile.width = column_width;
    profile.y.assign(static_cast<std::size_t>(std::ceil((x_end - x_begin) / column_width - 1e-9)), 0.0);
    const auto x = particles[field::position];
    const auto kind = particles[field::kind];
    const auto phase = particles[field::phase];
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (kind[i] != ParticleKind::fluid || phase[i] != sand_phase) continue;
        const double per_particle = area_of(i) / column_width;
        const double s = (static_cast<double>(x[i][0]) - x_begin) / column_width - 0.5;  // in column centres
        const double last = static_cast<double>(profile.size() - 1);
        if (s < -0.5 || s >= last + 0.5) continue;  // outside the profiled range
        if (s <= 0 || s >= last) {                  // the outer half columns
            profile.y[static_cast<std::size_t>(s <= 0 ? 0.0 : last)] += per_particle;
            continue;
        }
        const double k = std::floor(s), f = s - k;
        profile.y[static_cast<std::size_t>(k)] += (1 - f) * per_particle;
        profile.y[static_cast<std::size_t>(k) + 1] += f * per_particle;
    }
    for (std::size_t k = 0; k < profile.size(); ++k) profile.y[k] += base(profile.x(k));
    return profile;
}

/// \brief The bed of sand that reaches down to y = 0.
template <class P>
SandProfile sand_profile(const P& particles, double x_begin, double x_end, double column_width, double particle_area) {
    return sand_profile(particles, x_begin, x_end, column_width, particle_area, [](double) { return 0.0; });
}

/// \brief How a bed changed from `before` to `after` (same columns): areas in m^2 (per metre of
/// flume width), depths in m; over the columns whose centres lie in [x_from, x_to) (default: all).
struct ProfileChange {
    double eroded_area = 0;        ///< sum of max(0, before - after) w
    double deposited_area = 0;     ///< sum of max(0, after - before) w
    double max_erosion_depth = 0;  ///< max of before - after (0 if nowhere lowered)
    double max_change = 0;         ///< max of |after - before|, the largest local change
    double rms_change = 0;         ///< sqrt(mean((after - before)^2)) over the columns
    std::size_t columns = 0;       ///< columns compared
};

inline ProfileChange compare_profiles(const SandProfile& before, const SandProfile& after,
                                      double x_from = -std::numeric_limits<double>::infinity(),
                                      double x_to = std::numeric_limits<double>::infinity()) {
    if (before.size() != after.size() || before.width != after.width || before.x_begin != after.x_begin)
        throw_invalid("profile columns", static_cast<double>(after.size()),
                      "the same columns as the reference profile (" + std::to_string(before.size()) + ")");
    ProfileChange c;
    double sum_sq = 0;
    for (std::size_t k = 0; k < before.size(); ++k) {
        if (!(before.x(k) >= x_from && before.x(k) < x_to)) continue;
        const double d = after.y[k] - before.y[k];
        (d < 0 ? c.eroded_area : c.deposited_area) += std::abs(d) * before.width;
        c.max_erosion_depth = std::max(c.max_erosion_depth, -d);
        c.max_change = std::max(c.max_change, std::abs(d));
        sum_sq += d * d;
        ++c.columns;
    }
    c.rms_change = c.columns ? std::sqrt(sum_sq / static_cast<double>(c.columns)) : 0.0;
    return c;
}

}  // namespace shoal
