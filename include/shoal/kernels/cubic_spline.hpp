#pragma once
/// \file
/// \brief The cubic B-spline kernel (Monaghan & Lattanzio 1985; Monaghan 1992), the paper's kernel.

#include <numbers>

#include "shoal/kernels/radial_kernel.hpp"

namespace shoal {

/// \brief Cubic B-spline shape, support 2h:
/// \f$ f(q) = \tfrac14 (2-q)_+^3 - (1-q)_+^3 \f$, i.e. \f$ 1 - \tfrac32 q^2 + \tfrac34 q^3 \f$ for q < 1;
/// \f$ \sigma_1 = 2/3,\ \sigma_2 = 10/(7\pi),\ \sigma_3 = 1/\pi \f$ (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30).
template <int Dim>
struct CubicSplineShape {
    static constexpr int dim = Dim;
    static constexpr double support = 2.0;
    static constexpr double sigma = Dim == 1 ? 2.0 / 3.0 : Dim == 2 ? 10.0 / (7.0 * std::numbers::pi) : 1.0 / std::numbers::pi;

    // Piecewise Horner forms: no cancellation near q = 0, so float stays accurate there.
    template <class S>
    static S f(S q) {
        if (q < S(1)) return S(1) + q * q * (S(-1.5) + S(0.75) * q);
        const S a = detail::positive_part(S(2) - q);
        return S(0.25) * a * a * a;
    }
    template <class S>
    static S df(S q) {
        if (q < S(1)) return q * (S(-3) + S(2.25) * q);
        const S a = detail::positive_part(S(2) - q);
        return S(-0.75) * a * a;
    }
};

/// \brief The cubic-spline kernel policy in `Dim` dimensions.
template <int Dim, class Scalar = double>
using CubicSpline = RadialKernel<CubicSplineShape<Dim>, Scalar>;

}  // namespace shoal
