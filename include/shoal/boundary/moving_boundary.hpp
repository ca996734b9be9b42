#pragma once
/// \file
/// \brief Walls with a prescribed motion, such as a piston wave-maker.
///
/// A moving boundary is a set of wall particles that move rigidly with a velocity law u(t).
/// Fixed walls are wall particles that belong to no moving boundary; they never move.

#include <cmath>
#include <cstddef>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "shoal/core/errors.hpp"
#include "shoal/core/vec.hpp"

namespace shoal {

/// \brief u(t) = amplitude sin(2 pi t / period) along `direction` (the paper's wave-maker with
/// amplitude 1 m/s, period 1 s, direction +x).
template <int Dim, class Scalar = double>
struct SineVelocity {
    Scalar amplitude = 1;  ///< m/s
    Scalar period = 1;     ///< s
    Vec<Scalar, Dim> direction = Vec<Scalar, Dim>::UnitX();

    void validate() const {
        require_finite("wave amplitude", amplitude);
        require_positive("wave period", period);
        if (!(direction.allFinite() && direction.norm() > Scalar(0)))
            throw_invalid("direction.norm()", direction.norm(), "finite and > 0");
    }
    Vec<Scalar, Dim> operator()(double t) const {
        return amplitude * static_cast<Scalar>(std::sin(2.0 * std::numbers::pi * t / static_cast<double>(period))) *
               direction.normalized();
    }
};

/// \brief A rigid set of wall particles moving with a prescribed velocity law u(t).
template <int Dim, class Scalar = double>
struct MovingBoundary {
    std::string name = "moving boundary";
    std::vector<std::size_t> particles;                      ///< indices of its wall particles
    std::function<Vec<Scalar, Dim>(double)> velocity;        ///< u(t), m/s

    /// \brief du/dt by a central difference (enters the wall-pressure condition).
    [[nodiscard]] Vec<Scalar, Dim> acceleration(double t, double dt) const {
        const double e = std::max(1e-9, 1e-3 * dt);
        return (velocity(t + e) - velocity(t - e)) / static_cast<Scalar>(2 * e);
    }
};

}  // namespace shoal
