#pragma once
/// \file
/// \brief Wave gauges for a 2D flume: the free-surface elevation at a station, the dominant
/// period of a record, and the incident and reflected wave amplitudes from two gauges.

#include <algorithm>
#include <cmath>
#include <complex>
#include <concepts>
#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

#include "shoal/boundary/wave_maker.hpp"
#include "shoal/core/errors.hpp"
#include "shoal/core/fields.hpp"

namespace shoal {

/// \brief Free-surface elevation above still water at station x_gauge: the fluid area (all
/// fluid phases, each particle of area `particle_area`) in a column at x_gauge, weighted by the
/// hat function max(0, 1 - |x - x_gauge| / width), divided by the width, minus `still_level`
/// (the fluid depth there at rest). A mass gauge: exact on a lattice of spacing dx at any
/// station when width is a multiple of dx (the hat weights of a row sum to width/dx), insensitive
/// to a single splashed particle; a column with an overturning wave or air pockets reads as its
/// fluid content.
/// `particle_area` is either one area for every particle or a callable giving particle i's area
/// (a scene whose particles differ in volume, e.g. m_i / rho0 of its phase).
template <class P, class Area>
    requires std::invocable<const Area&, std::size_t>
double surface_elevation(const P& particles, double x_gauge, double width, const Area& particle_area, double still_level) {
    static_assert(P::dim == 2, "shoal: a wave gauge is 2D");
    require_positive("gauge width", width);
    const auto x = particles[field::position];
    const auto kind = particles[field::kind];
    double area = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (kind[i] == ParticleKind::fluid)
            area += particle_area(i) * std::max(0.0, 1 - std::abs(static_cast<double>(x[i][0]) - x_gauge) / width);
    return area / width - still_level;
}
template <class P>
double surface_elevation(const P& particles, double x_gauge, double width, double particle_area, double still_level) {
    return surface_elevation(particles, x_gauge, width, [particle_area](std::size_t) { return particle_area; }, still_level);
}

/// \brief The x of every fluid particle, in order: a scene's starting positions, from which its
/// gauges' rest readings come (rest_reading).
template <class P>
std::vector<double> fluid_x_positions(const P& particles) {
    std::vector<double> x;
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (particles[field::kind][i] == ParticleKind::fluid) x.push_back(static_cast<double>(particles[field::position][i][0]));
    return x;
}

/// \brief What a gauge at x_gauge (surface_elevation's hat of `width`) reads of the fluid at
/// rest, from its starting x positions (and, where particles differ in volume, their areas):
/// the still level to subtract, so that a gauge reads 0 at rest whatever the lattice made of
/// the still-water line.
inline double rest_reading(std::span<const double> still_x, std::span<const double> still_area, double x_gauge, double width) {
    double area = 0;
    for (std::size_t k = 0; k < still_x.size(); ++k) area += still_area[k] * std::max(0.0, 1 - std::abs(still_x[k] - x_gauge) / width);
    return area / width;
}
inline double rest_reading(std::span<const double> still_x, double x_gauge, double width, double particle_area) {
    double weight = 0;
    for (const double xi : still_x) weight += std::max(0.0, 1 - std::abs(xi - x_gauge) / width);
    return weight * particle_area / width;
}

/// \brief The mean x of the particles `indices` (a piston's face position, up to its offset).
template <class P>
double mean_x(const P& particles, std::span<const std::size_t> indices) {
    double sum = 0;
    for (const std::size_t i : indices) sum += static_cast<double>(particles[field::position][i][0]);
    return indices.empty() ? 0.0 : sum / static_cast<double>(indices.size());
}

namespace detail {
/// Complex Fourier coefficient (2/N) sum_n (v_n - mean) e^{-i omega t_n} of a record.
inline std::complex<double> fourier_coefficient(std::span<const double> t, std::span<const double> v, double omega) {
    double mean = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    std::complex<double> c = 0;
    for (std::size_t n = 0; n < v.size(); ++n) c += (v[n] - mean) * std::polar(1.0, -omega * t[n]);
    return 2.0 * c / static_cast<double>(v.size());
}
inline void check_record(std::span<const double> t, std::span<const double> v) {
    if (t.size() != v.size()) throw_invalid("record length", static_cast<double>(v.size()), "the number of times, " + std::to_string(t.size()));
    if (t.size() < 8) throw_invalid("record length", static_cast<double>(t.size()), ">= 8 samples");
    if (!(t.back() > t.front())) throw_invalid("record duration", t.back() - t.front(), "> 0 s");
}
}  // namespace detail

/// \brief The period (s) of the largest peak of the record's periodogram |c(f)|^2 between
/// `min_period` and `max_period`, found on a frequency grid 16 times finer than 1/duration and
/// refined by a parabola through the peak and its neighbours.
inline double dominant_period(std::span<const double> t, std::span<const double> v, double min_period, double max_period) {
    detail::check_record(t, v);
    require_positive("min_period", min_period);
    if (!(max_period > min_period)) throw_invalid("max_period", max_period, "> min_period = " + detail::to_text(min_period));
    const double df = 1.0 / (16.0 * (t.back() - t.front()));
    const double f_lo = 1.0 / max_period, f_hi = 1.0 / min_period;
    std::vector<double> power;
    for (double f = f_lo; f <= f_hi; f += df)
        power.push_back(std::norm(detail::fourier_coefficient(t, v, 2 * std::numbers::pi * f)));
    const auto peak = static_cast<std::size_t>(std::max_element(power.begin(), power.end()) - power.begin());
    double shift = 0;
    if (peak > 0 && peak + 1 < power.size()) {
        const double a = power[peak - 1], b = power[peak], c = power[peak + 1];
        const double curvature = a - 2 * b + c;
        if (curvature < 0) shift = 0.5 * (a - c) / curvature;
    }
    return 1.0 / (f_lo + (static_cast<double>(peak) + shift) * df);
}

/// \brief Wave number k of linear waves of angular frequency omega on depth d:
/// omega^2 = g k tanh(k d) (waves::wave_number).
inline double linear_wave_number(double omega, double depth, double gravity = 9.81) {
    require_positive("omega", omega);
    return waves::wave_number(omega, depth, gravity);
}

/// \brief Amplitudes of the incident (travelling to +x) and reflected wave at one period.
struct IncidentReflected {
    double incident = 0, reflected = 0;  ///< m
    [[nodiscard]] double reflection_coefficient() const { return incident > 0 ? reflected / incident : 0.0; }
};

/// \brief Goda & Suzuki (1976, Proc. 15th Coastal Eng. Conf.) two-gauge separation at one
/// period: with eta(x, t) = Re[(a_I e^{-ikx} + a_R e^{ikx}) e^{i omega t}] and the records'
/// Fourier coefficients c_1, c_2 at gauges x_1, x_2 (same times),
/// a_I = (c_1 e^{ikx_2} - c_2 e^{ikx_1}) / (2i sin k(x_2 - x_1)),
/// a_R = (c_2 e^{-ikx_1} - c_1 e^{-ikx_2}) / (2i sin k(x_2 - x_1)),
/// k from linear theory on `depth`. The gauge spacing must not be near a multiple of half a
/// wavelength (|sin k dx| >= 0.1), where the separation is singular.
inline IncidentReflected separate_incident_reflected(std::span<const double> t, std::span<const double> eta1,
                                                     std::span<const double> eta2, double x1, double x2, double period,
                                                     double depth, double gravity = 9.81) {
    detail::check_record(t, eta1);
    detail::check_record(t, eta2);
    require_positive("period", period);
    const double omega = 2 * std::numbers::pi / period;
    const double k = linear_wave_number(omega, depth, gravity);
    const double s = std::sin(k * (x2 - x1));
    if (std::abs(s) < 0.1)
        throw_invalid("gauge spacing", x2 - x1, "not near a multiple of half a wavelength (" +
                                                     detail::to_text(std::numbers::pi / k) + " m): |sin k dx| >= 0.1");
    const auto c1 = detail::fourier_coefficient(t, eta1, omega), c2 = detail::fourier_coefficient(t, eta2, omega);
    const std::complex<double> denominator(0, 2 * s);
    const auto a_i = (c1 * std::polar(1.0, k * x2) - c2 * std::polar(1.0, k * x1)) / denominator;
    const auto a_r = (c2 * std::polar(1.0, -k * x1) - c1 * std::polar(1.0, -k * x2)) / denominator;
    return {std::abs(a_i), std::abs(a_r)};
}

}  // namespace shoal
