#pragma once
/// \file
/// \brief The computational domain: per axis open, closed (bounded), outflow (bounded, leaving
/// fluid is removed) or periodic.

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>

#include "shoal/core/errors.hpp"
#include "shoal/core/vec.hpp"

namespace shoal {

/// \brief How the domain ends along one axis.
enum class Boundary : unsigned char {
    open,      ///< unbounded: neighbour grids grow to fit the particles
    closed,    ///< bounded by [lo, hi]: a particle outside is an error (`out_of_domain`)
    periodic,  ///< periodic with period hi - lo: positions live in [lo, hi)
    /// bounded by [lo, hi]; a fluid particle that a step carries outside is removed from the
    /// simulation and counted (`shoal::run`, boundary/outflow.hpp). A scene must start inside.
    outflow,
};

/// \brief Whether `Domain::check_positions` accepts positions beyond outflow bounds (a
/// neighbour search between the move and the removal does) or refuses them (a scene's start).
enum class OutflowPositions : unsigned char { refuse, accept };

/// \brief Axis-aligned domain; `lo`/`hi` matter only on closed and periodic axes.
///
/// Example: a channel periodic in x, open in y:
/// `Domain<2>{.lo = {0, 0}, .hi = {1, 0}, .boundary = {Boundary::periodic, Boundary::open}}`.
template <int Dim, class Scalar = double>
struct Domain {
    Vec<Scalar, Dim> lo = Vec<Scalar, Dim>::Zero();
    Vec<Scalar, Dim> hi = Vec<Scalar, Dim>::Zero();
    std::array<Boundary, Dim> boundary = all(Boundary::open);

    static constexpr std::array<Boundary, Dim> all(Boundary b) {
        std::array<Boundary, Dim> a{};
        a.fill(b);
        return a;
    }

    [[nodiscard]] bool is_periodic(int axis) const { return boundary[axis] == Boundary::periodic; }
    [[nodiscard]] bool any_periodic() const {
        for (int k = 0; k < Dim; ++k)
            if (is_periodic(k)) return true;
        return false;
    }
    [[nodiscard]] bool any_outflow() const {
        for (int k = 0; k < Dim; ++k)
            if (boundary[k] == Boundary::outflow) return true;
        return false;
    }
    [[nodiscard]] Scalar length(int axis) const { return hi[axis] - lo[axis]; }

    /// \brief Whether `x` lies beyond the [lo, hi] bounds of an outflow axis.
    [[nodiscard]] bool beyond_outflow(const Vec<Scalar, Dim>& x) const {
        for (int k = 0; k < Dim; ++k)
            if (boundary[k] == Boundary::outflow && (x[k] < lo[k] || x[k] > hi[k])) return true;
        return false;
    }

    /// \brief Throws `invalid_argument` unless every closed/periodic axis has finite lo < hi.
    void validate() const {
        for (int k = 0; k < Dim; ++k) {
            if (boundary[k] == Boundary::open) continue;
            const std::string axis = std::to_string(k);
            require_finite("domain.lo[" + axis + "]", lo[k]);
            require_finite("domain.hi[" + axis + "]", hi[k]);
            if (!(hi[k] > lo[k]))
                throw_invalid("domain.hi[" + axis + "]", hi[k], "> domain.lo[" + axis + "] = " + detail::to_text(lo[k]));
        }
    }

    /// \brief \f$ x_i - x_j \f$, taken as the minimum image along periodic axes.
    /// Requires both points inside [lo, hi) on periodic axes.
    [[nodiscard]] Vec<Scalar, Dim> displacement(const Vec<Scalar, Dim>& xi, const Vec<Scalar, Dim>& xj) const {
        Vec<Scalar, Dim> d = xi - xj;
        for (int k = 0; k < Dim; ++k)
            if (is_periodic(k)) d[k] = minimum_image(d[k], length(k));
        return d;
    }

    /// \brief Maps `x` into [lo, hi) along periodic axes; other axes are left alone.
    [[nodiscard]] Vec<Scalar, Dim> wrap(Vec<Scalar, Dim> x) const {
        for (int k = 0; k < Dim; ++k) {
            if (!is_periodic(k)) continue;
            const Scalar L = length(k);
            x[k] = lo[k] + (x[k] - lo[k]) - L * std::floor((x[k] - lo[k]) / L);
            if (x[k] >= hi[k]) x[k] = lo[k];  // rounding can land exactly on hi
        }
        return x;
    }

    /// \brief The axis along which `x` lies outside the closed/periodic bounds (and the outflow
    /// bounds, unless `outflow` accepts positions beyond them); Dim where a coordinate is not
    /// finite; -1 where `check_positions` accepts it.
    [[nodiscard]] int position_fault(const Vec<Scalar, Dim>& x, OutflowPositions outflow = OutflowPositions::refuse) const {
        if (!x.allFinite()) return Dim;
        const bool bound_outflow = outflow == OutflowPositions::refuse;
        for (int k = 0; k < Dim; ++k) {
            const bool bounded = boundary[k] == Boundary::closed || (bound_outflow && boundary[k] == Boundary::outflow);
            const bool outside = (bounded && (x[k] < lo[k] || x[k] > hi[k])) ||
                                 (boundary[k] == Boundary::periodic && (x[k] < lo[k] || x[k] >= hi[k]));
            if (outside) return k;
        }
        return -1;
    }

    /// \brief Throws unless every position is finite and inside the closed/periodic bounds (and
    /// the outflow bounds, unless `outflow` accepts positions beyond them).
    /// The message names the particle index and its position.
    void check_positions(std::span<const Vec<Scalar, Dim>> x, OutflowPositions outflow = OutflowPositions::refuse) const {
        for (std::size_t i = 0; i < x.size(); ++i) {
            const int k = position_fault(x[i], outflow);
            if (k < 0) continue;
            if (k == Dim)
                throw invalid_argument("shoal: particle " + std::to_string(i) + " has a non-finite position " +
                                       format(x[i]) + "; valid range: finite coordinates");
            throw out_of_domain("shoal: particle " + std::to_string(i) + " at " + format(x[i]) +
                                " is outside the domain along axis " + std::to_string(k) + "; valid range: [" +
                                detail::to_text(lo[k]) + ", " +
                                detail::to_text(hi[k]) + (boundary[k] == Boundary::periodic ? ")" : "]"));
        }
    }

    static std::string format(const Vec<Scalar, Dim>& x) {
        std::string s = "(";
        for (int k = 0; k < Dim; ++k) s += (k ? ", " : "") + detail::to_text(x[k]);
        return s + ")";
    }

private:
    static Scalar minimum_image(Scalar d, Scalar L) {
        if (d > Scalar(0.5) * L) return d - L;
        if (d < Scalar(-0.5) * L) return d + L;
        return d;
    }
};

}  // namespace shoal
