#pragma once
/// \file
/// \brief Regular-wave analysis of gauge records, as in a laboratory flume: wave height and
/// period by zero up-crossing, celerity from the phase lag between two gauges, and the window
/// of a record that the steady wave train fills before any reflection returns.

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <functional>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

#include "shoal/boundary/wave_maker.hpp"
#include "shoal/core/errors.hpp"
#include "shoal/scenes/wave_gauge.hpp"

namespace shoal {

namespace detail {
/// The end of the window [t0, t1] trimmed to a whole number of periods (at least one).
inline double whole_periods_end(double t0, double t1, double period) {
    require_positive("period", period);
    const double periods = std::floor((t1 - t0) / period);
    if (periods < 1) throw_invalid("wave analysis window", t1 - t0, ">= one period, " + detail::to_text(period) + " s");
    return t0 + periods * period;
}
/// The samples of (t, eta) with t0 <= t < t1.
inline std::pair<std::vector<double>, std::vector<double>> samples_between(std::span<const double> t, std::span<const double> eta,
                                                                           double t0, double t1) {
    std::pair<std::vector<double>, std::vector<double>> out;
    for (std::size_t n = 0; n < t.size() && n < eta.size(); ++n)
        if (t[n] >= t0 && t[n] < t1) {
            out.first.push_back(t[n]);
            out.second.push_back(eta[n]);
        }
    return out;
}
}  // namespace detail

/// \brief Mean height and period of the waves of a record.
struct WaveStatistics {
    double height = 0;   ///< mean crest-to-trough height, m
    double period = 0;   ///< mean zero up-crossing period, s
    std::size_t waves = 0;  ///< complete waves in the window
};

/// \brief Zero up-crossing analysis (IAHR 1989 list of sea-state parameters) of the samples of
/// (t, eta) with t0 <= t <= t1: the mean is removed, up-crossings are found by linear
/// interpolation, and each wave between two successive up-crossings gives a height (its maximum
/// less its minimum) and a period; the figures are their means. Fewer than two waves: throws.
inline WaveStatistics zero_crossing_statistics(std::span<const double> t, std::span<const double> eta, double t0, double t1) {
    if (t.size() != eta.size()) throw_invalid("record length", static_cast<double>(eta.size()), "the number of times, " + std::to_string(t.size()));
    std::vector<double> tw, ew;
    for (std::size_t n = 0; n < t.size(); ++n)
        if (t[n] >= t0 && t[n] <= t1) {
            tw.push_back(t[n]);
            ew.push_back(eta[n]);
        }
    if (tw.size() < 8) throw_invalid("wave analysis window", t1 - t0, "a window with >= 8 samples (has " + std::to_string(tw.size()) + ")");
    double mean = 0;
    for (double e : ew) mean += e;
    mean /= static_cast<double>(ew.size());
    for (double& e : ew) e -= mean;
    std::vector<double> crossing;       // up-crossing times
    std::vector<std::size_t> after;     // the first sample after each
    for (std::size_t n = 1; n < ew.size(); ++n)
        if (ew[n - 1] < 0 && ew[n] >= 0) {
            crossing.push_back(tw[n - 1] + (tw[n] - tw[n - 1]) * (-ew[n - 1]) / (ew[n] - ew[n - 1]));
            after.push_back(n);
        }
    if (crossing.size() < 3)
        throw_invalid("wave analysis window", t1 - t0, "a window holding >= 2 complete waves (has " +
                                                          std::to_string(crossing.size() > 0 ? crossing.size() - 1 : 0) + ")");
    WaveStatistics s;
    for (std::size_t w = 0; w + 1 < crossing.size(); ++w) {
        const auto lo = ew.begin() + static_cast<std::ptrdiff_t>(after[w]), hi = ew.begin() + static_cast<std::ptrdiff_t>(after[w + 1]);
        const auto [mn, mx] = std::minmax_element(lo, hi);
        s.height += *mx - *mn;
    }
    s.waves = crossing.size() - 1;
    s.height /= static_cast<double>(s.waves);
    s.period = (crossing.back() - crossing.front()) / static_cast<double>(s.waves);
    return s;
}

/// \brief The time by which the record at x2 lags the one at x1 (s), from the phases of their
/// Fourier coefficients at the period `period` over t0 <= t <= t1 (trimmed to a whole number of
/// periods): lag = (arg c_1 - arg c_2) / omega + m T, the branch m nearest `expected_lag` (the
/// phase fixes the lag only to a whole period; a lag off by a period would be a celerity error
/// of T / lag, far beyond any scheme's).
inline double phase_lag(std::span<const double> t, std::span<const double> eta1, std::span<const double> eta2, double t0, double t1,
                        double period, double expected_lag) {
    if (eta1.size() != t.size() || eta2.size() != t.size())
        throw_invalid("record length", static_cast<double>(std::min(eta1.size(), eta2.size())), "the number of times, " + std::to_string(t.size()));
    const double end = detail::whole_periods_end(t0, t1, period);
    const auto [tw, e1] = detail::samples_between(t, eta1, t0, end);
    const auto e2 = detail::samples_between(t, eta2, t0, end).second;
    detail::check_record(tw, e1);
    const double omega = 2 * std::numbers::pi / period;
    const double dphi = std::arg(detail::fourier_coefficient(tw, e1, omega)) - std::arg(detail::fourier_coefficient(tw, e2, omega));
    const double lag = dphi / omega;
    return lag + period * std::round((expected_lag - lag) / period);
}

/// \brief The analysis window of a flume's gauge records: from the time the fully ramped wave
/// train, travelling at the group velocity, has passed the farthest gauge by one period, to the
/// time the first reflection, from `reflector` (the far wall, or the toe of a beach), returns to
/// the nearest gauge: [(N_ramp + 1) T + x_max / c_g + T, (2 x_reflector - x_min) / c_g].
struct AnalysisWindow {
    double start = 0, end = 0;  ///< s
    [[nodiscard]] double duration() const { return end - start; }
};
inline AnalysisWindow analysis_window(const waves::LinearWave& wave, double ramp_periods, double x_min, double x_max, double reflector) {
    wave.validate();
    const double cg = wave.group_velocity(), T = wave.period;
    return {(ramp_periods + 2) * T + x_max / cg, (2 * reflector - x_min) / cg};
}

/// \brief Linear shoaling: the height of a wave of height `wave.height` on depth `wave.depth`
/// where the still depth is `depth`, by conservation of the energy flux, H = H_0 sqrt(c_g0 / c_g).
inline double shoaled_height(const waves::LinearWave& wave, double depth) {
    waves::LinearWave local = wave;
    local.depth = depth;
    return wave.height * std::sqrt(wave.group_velocity() / local.group_velocity());
}

/// \brief One gauge's record: its station and the samples (t, eta).
struct GaugeRecord {
    double x = 0;  ///< m from the paddle's rest face
    std::vector<double> t, eta;
};

/// \brief A gauge's waves against theory (a row of the wave flume's waves.csv).
struct GaugeWaves {
    double x = 0;
    double height = NAN, period = NAN, celerity = NAN;  ///< measured; NaN where the window holds too little
    double harmonic_height = NAN;  ///< twice the first-harmonic amplitude at the wave's period (insensitive to noise)
    double theory_height = 0, theory_period = 0, theory_celerity = 0;
};

/// \brief |c(omega)|, the amplitude of a record's harmonic at `period` over `window` trimmed to a
/// whole number of periods (wave_gauge.hpp's Fourier coefficient): a crest-to-trough height
/// free of the noise that a zero-crossing height picks up, a little below it for a Stokes wave.
inline double first_harmonic_amplitude(const GaugeRecord& r, double period, const AnalysisWindow& window) {
    const auto [t, eta] = detail::samples_between(r.t, r.eta, window.start, detail::whole_periods_end(window.start, window.end, period));
    detail::check_record(t, eta);
    return std::abs(detail::fourier_coefficient(t, eta, 2 * std::numbers::pi / period));
}

namespace detail {
/// The gauges (a, b), a < b, whose lag gives gauge k's celerity (see analyse_gauges).
inline std::pair<std::size_t, std::size_t> celerity_pair(std::span<const GaugeRecord> records, std::size_t k, double min_span) {
    for (std::size_t b = k + 1; b < records.size(); ++b)
        if (records[b].x - records[k].x >= min_span) return {k, b};
    for (std::size_t a = k; a-- > 0;)
        if (records[k].x - records[a].x >= min_span) return {a, k};
    return k + 1 < records.size() ? std::pair{k, k + 1} : std::pair{k - 1, k};
}
}  // namespace detail

/// \brief The regular-wave analysis of a flume's gauges over `window`: height and period by zero
/// up-crossing; celerity from the phase lag to the next gauge at least half a wavelength further
/// (where there is none, from the last one at least half a wavelength before; failing both, the
/// nearest gauge), so that the noise of a gauge is a small part of the lag; theory: `wave`'s height shoaled to the local still depth
/// (`still_depth(x)`, shoaled_height), its period, and the celerity of linear dispersion over the
/// pair, (x_b - x_a) / lag with lag = (x_b - x_a)(1/c_a + 1/c_b)/2. Records in order of x.
inline std::vector<GaugeWaves> analyse_gauges(const waves::LinearWave& wave, const std::function<double(double)>& still_depth,
                                              std::span<const GaugeRecord> records, const AnalysisWindow& window) {
    const auto local = [&](double x) {
        auto l = wave;
        l.depth = std::max(still_depth(x), 1e-3 * wave.depth);
        return l;
    };
    std::vector<GaugeWaves> rows;
    for (std::size_t k = 0; k < records.size(); ++k) {
        const auto& r = records[k];
        GaugeWaves row{.x = r.x, .theory_height = shoaled_height(wave, local(r.x).depth), .theory_period = wave.period};
        try {
            const auto s = zero_crossing_statistics(r.t, r.eta, window.start, window.end);
            row.height = s.height;
            row.period = s.period;
            row.harmonic_height = 2 * first_harmonic_amplitude(r, wave.period, window);
        } catch (const invalid_argument&) {  // fewer than two waves in the window: NaN
        }
        if (records.size() >= 2) {
            const auto [a, b] = detail::celerity_pair(records, k, 0.5 * wave.length());
            const double span = records[b].x - records[a].x;
            const double expected = 0.5 * span * (1 / local(records[a].x).celerity() + 1 / local(records[b].x).celerity());
            row.theory_celerity = span / expected;
            if (records[a].t.size() == records[b].t.size()) try {
                    row.celerity = span / phase_lag(records[a].t, records[a].eta, records[b].eta, window.start, window.end, wave.period, expected);
                } catch (const invalid_argument&) {
                }
        } else {
            row.theory_celerity = local(r.x).celerity();
        }
        rows.push_back(row);
    }
    return rows;
}

/// \brief Incident and reflected amplitudes from two gauges' records over `window`, trimmed to a
/// whole number of periods (Goda & Suzuki, separate_incident_reflected, at `wave`'s period and
/// depth). Throws where the gauges stand near a multiple of half a wavelength apart.
inline IncidentReflected incident_reflected(const waves::LinearWave& wave, const GaugeRecord& a, const GaugeRecord& b,
                                            const AnalysisWindow& window) {
    const double end = detail::whole_periods_end(window.start, window.end, wave.period);
    const auto [t, ea] = detail::samples_between(a.t, a.eta, window.start, end);
    const auto eb = detail::samples_between(b.t, b.eta, window.start, end).second;
    return separate_incident_reflected(t, ea, eb, a.x, b.x, wave.period, wave.depth, wave.g);
}

/// \brief The reflection coefficient a_R / a_I of incident_reflected; NaN where it throws.
inline double reflection_coefficient(const waves::LinearWave& wave, const GaugeRecord& a, const GaugeRecord& b, const AnalysisWindow& window) {
    try {
        return incident_reflected(wave, a, b, window).reflection_coefficient();
    } catch (const invalid_argument&) {
        return NAN;
    }
}

/// \brief Where waves break on a beach: the gauge with the largest zero-crossing height H_b, the
/// still depth h_b there, and the breaker index gamma_b = H_b / h_b (regular waves on plane
/// beaches measure 0.6-1.1, growing with the beach slope: Battjes 1974, Coastal Eng. Proc. 14;
/// McCowan's solitary-wave limit is 0.78). Gauges in water shallower than `min_depth` are left
/// out (a gauge at the shoreline divides by nothing). NaN fields when no gauge has a height.
struct BreakerPoint {
    double x = NAN, height = NAN, depth = NAN, index = NAN;
};

inline BreakerPoint breaker_point(std::span<const GaugeWaves> rows, const std::function<double(double)>& still_depth, double min_depth) {
    BreakerPoint b;
    for (const auto& r : rows) {
        const double h = still_depth(r.x);
        if (!(h >= min_depth) || !(r.height > 0)) continue;
        if (std::isnan(b.height) || r.height > b.height) b = {.x = r.x, .height = r.height, .depth = h, .index = r.height / h};
    }
    return b;
}

}  // namespace shoal
