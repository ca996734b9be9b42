#pragma once
/// \file
/// \brief The smoothing-kernel concept: what any kernel, shoal's or a user's, must provide.

#include <concepts>

#include "shoal/core/vec.hpp"

namespace shoal {

/// \brief A radial SPH smoothing kernel W(r, h) with compact support `support * h`.
///
/// Required members (`S = K::scalar_type`, `D = K::dim`):
/// - `static constexpr int dim`, `using scalar_type`;
/// - `static constexpr S support`: support radius in units of the smoothing length h;
/// - `S W(S r, S h) const`: kernel value, normalised so its integral over R^D is 1;
/// - `S dWdr(S r, S h) const`: radial derivative;
/// - `Vec<S, D> gradW(const Vec<S, D>& rij, S r, S h) const`: gradient with respect to x_i of
///   W(|x_i - x_j|, h), given rij = x_i - x_j and r = |rij|; exactly zero at r = 0.
template <class K>
concept Kernel = requires(const K& k, typename K::scalar_type s, const Vec<typename K::scalar_type, K::dim>& rij) {
    requires is_supported_dimension<K::dim>;
    requires std::floating_point<typename K::scalar_type>;
    { K::support } -> std::convertible_to<typename K::scalar_type>;
    { k.W(s, s) } -> std::same_as<typename K::scalar_type>;
    { k.dWdr(s, s) } -> std::same_as<typename K::scalar_type>;
    { k.gradW(rij, s, s) } -> std::same_as<Vec<typename K::scalar_type, K::dim>>;
};

/// \brief The support radius of kernel `K` for smoothing length `h`.
template <Kernel K>
constexpr typename K::scalar_type support_radius(typename K::scalar_type h) {
    return static_cast<typename K::scalar_type>(K::support) * h;
}

}  // namespace shoal
