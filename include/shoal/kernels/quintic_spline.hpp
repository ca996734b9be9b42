#pragma once
/// \file
/// \brief The quintic B-spline kernel (Schoenberg 1946; Morris, Fox & Zhu 1997).

#include <numbers>

#include "shoal/kernels/radial_kernel.hpp"

namespace shoal {

/// \brief Quintic spline shape, support 3h:
/// \f$ f(q) = (3-q)_+^5 - 6(2-q)_+^5 + 15(1-q)_+^5 \f$;
/// \f$ \sigma_1 = 1/120,\ \sigma_2 = 7/(478\pi),\ \sigma_3 = 1/(120\pi) \f$
/// (Morris, Fox & Zhu 1997, J. Comput. Phys. 136; sigma_3 from direct integration).
template <int Dim>
struct QuinticSplineShape {
    static constexpr int dim = Dim;
    static constexpr double support = 3.0;
    static constexpr double sigma = Dim == 1   ? 1.0 / 120.0
                                    : Dim == 2 ? 7.0 / (478.0 * std::numbers::pi)
                                               : 1.0 / (120.0 * std::numbers::pi);

    // For q < 1 the expanded form 66 - 60 q^2 + 30 q^4 - 10 q^5 avoids the cancellation of the
    // truncated powers (243 - 192 + 15) that would cost float several ulps near q = 0.
    template <class S>
    static S f(S q) {
        using detail::pow_int, detail::positive_part;
        if (q < S(1)) {
            const S q2 = q * q;
            return S(66) + q2 * (S(-60) + q2 * (S(30) - S(10) * q));
        }
        return pow_int(positive_part(S(3) - q), 5) - S(6) * pow_int(positive_part(S(2) - q), 5);
    }
    template <class S>
    static S df(S q) {
        using detail::pow_int, detail::positive_part;
        if (q < S(1)) return q * (S(-120) + q * q * (S(120) - S(50) * q));
        return S(-5) * (pow_int(positive_part(S(3) - q), 4) - S(6) * pow_int(positive_part(S(2) - q), 4));
    }
};

/// \brief The quintic-spline kernel policy in `Dim` dimensions.
template <int Dim, class Scalar = double>
using QuinticSpline = RadialKernel<QuinticSplineShape<Dim>, Scalar>;

}  // namespace shoal
