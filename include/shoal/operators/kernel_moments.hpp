#pragma once
/// \file
/// \brief Zeroth and first kernel moments: the consistency checks of an SPH discretisation.
///
/// On a good particle distribution the Shepard sum \f$ \sum_j V_j W_{ij} \f$ is close to 1 and the
/// gradient moment \f$ \sum_j V_j (x_j - x_i) \otimes \nabla_i W_{ij} \f$ is close to the identity
/// (Bonet & Lok 1999, Comput. Methods Appl. Mech. Eng. 180; the inverse of the latter is the
/// kernel-gradient renormalisation matrix).

#include <cmath>
#include <cstddef>
#include <span>

#include "shoal/core/vec.hpp"
#include "shoal/kernels/concepts.hpp"
#include "shoal/neighbours/concepts.hpp"

namespace shoal {

/// \brief \f$ \sum_j V_j W(|x_i - x_j|, h) \f$ including the self term j = i.
template <Kernel K, NeighbourSearch N>
typename K::scalar_type shepard_sum(const K& kernel, const N& neighbours, std::span<const typename K::scalar_type> volume,
                                    typename K::scalar_type h, std::size_t i) {
    static_assert(K::dim == N::dim, "shoal: kernel and neighbour search must have the same dimension");
    using S = typename K::scalar_type;
    S sum = volume[i] * kernel.W(S(0), h);
    neighbours.for_each_neighbour(i, [&](std::size_t j, const Vec<S, K::dim>&, S r2) {
        sum += volume[j] * kernel.W(std::sqrt(r2), h);
    });
    return sum;
}

/// \brief \f$ \sum_j V_j (x_j - x_i) \otimes \nabla_i W_{ij} \f$ (the identity for an exact gradient).
template <Kernel K, NeighbourSearch N>
Mat<typename K::scalar_type, K::dim> gradient_moment(const K& kernel, const N& neighbours,
                                                    std::span<const typename K::scalar_type> volume,
                                                    typename K::scalar_type h, std::size_t i) {
    static_assert(K::dim == N::dim, "shoal: kernel and neighbour search must have the same dimension");
    using S = typename K::scalar_type;
    Mat<S, K::dim> m = Mat<S, K::dim>::Zero();
    neighbours.for_each_neighbour(i, [&](std::size_t j, const Vec<S, K::dim>& rij, S r2) {
        m -= volume[j] * rij * kernel.gradW(rij, std::sqrt(r2), h).transpose();
    });
    return m;
}

}  // namespace shoal
