#pragma once
/// \file
/// \brief Wendland C2 and C4 kernels (Wendland 1995; Dehnen & Aly 2012), support 2h.
///
/// With s = q/2: in 2D and 3D, C2 is \f$ (1-s)_+^4 (1+4s) \f$ and C4 is
/// \f$ (1-s)_+^6 (1 + 6s + \tfrac{35}{3}s^2) \f$; in 1D, C2 is \f$ (1-s)_+^3 (1+3s) \f$ and C4 is
/// \f$ (1-s)_+^5 (1 + 5s + 8s^2) \f$ (Wendland 1995, Adv. Comput. Math. 4, functions
/// psi_{D,k} of smoothness 2k; Dehnen & Aly 2012, MNRAS 425, Table 1).

#include <numbers>

#include "shoal/kernels/radial_kernel.hpp"

namespace shoal {

/// \brief Wendland C2 shape in `Dim` dimensions, written in q = r/h with support q = 2.
/// \f$ \sigma_1 = 5/8,\ \sigma_2 = 7/(4\pi),\ \sigma_3 = 21/(16\pi) \f$.
template <int Dim>
struct WendlandC2Shape {
    static constexpr int dim = Dim;
    static constexpr double support = 2.0;
    static constexpr double sigma = Dim == 1   ? 5.0 / 8.0
                                    : Dim == 2 ? 7.0 / (4.0 * std::numbers::pi)
                                               : 21.0 / (16.0 * std::numbers::pi);

    template <class S>
    static S f(S q) {
        const S t = detail::positive_part(S(1) - S(0.5) * q);
        if constexpr (Dim == 1)
            return t * t * t * (S(1.5) * q + S(1));
        else
            return t * t * t * t * (S(2) * q + S(1));
    }
    template <class S>
    static S df(S q) {
        const S t = detail::positive_part(S(1) - S(0.5) * q);
        if constexpr (Dim == 1)
            return S(-3) * q * t * t;
        else
            return S(-5) * q * t * t * t;
    }
};

/// \brief Wendland C4 shape in `Dim` dimensions, q = r/h, support q = 2.
/// \f$ \sigma_1 = 3/4,\ \sigma_2 = 9/(4\pi),\ \sigma_3 = 495/(256\pi) \f$.
template <int Dim>
struct WendlandC4Shape {
    static constexpr int dim = Dim;
    static constexpr double support = 2.0;
    static constexpr double sigma = Dim == 1   ? 3.0 / 4.0
                                    : Dim == 2 ? 9.0 / (4.0 * std::numbers::pi)
                                               : 495.0 / (256.0 * std::numbers::pi);

    template <class S>
    static S f(S q) {
        const S t = detail::positive_part(S(1) - S(0.5) * q);
        if constexpr (Dim == 1)
            return detail::pow_int(t, 5) * (S(2) * q * q + S(2.5) * q + S(1));
        else
            return detail::pow_int(t, 6) * (S(35.0 / 12.0) * q * q + S(3) * q + S(1));
    }
    template <class S>
    static S df(S q) {
        const S t = detail::positive_part(S(1) - S(0.5) * q);
        if constexpr (Dim == 1)
            return S(-3.5) * q * (S(1) + S(2) * q) * detail::pow_int(t, 4);
        else
            return S(-14.0 / 3.0) * q * (S(1) + S(2.5) * q) * detail::pow_int(t, 5);
    }
};

/// \brief The Wendland C2 kernel policy in `Dim` dimensions.
template <int Dim, class Scalar = double>
using WendlandC2 = RadialKernel<WendlandC2Shape<Dim>, Scalar>;

/// \brief The Wendland C4 kernel policy in `Dim` dimensions.
template <int Dim, class Scalar = double>
using WendlandC4 = RadialKernel<WendlandC4Shape<Dim>, Scalar>;

}  // namespace shoal
