#pragma once
/// \file
/// \brief The neighbour-search concept.
///
/// A neighbour search is built from a view of positions and a search radius, then visited:
/// - `for_each_neighbour(i, f)` calls `f(j, rij, r2)` for every j != i with |rij|^2 <= radius^2,
///   where rij = x_i - x_j (minimum image on periodic axes) and r2 = |rij|^2. Safe to call
///   concurrently for different i (a parallel gather loop).
/// - `for_each_pair(f)` calls `f(i, j, rij, r2)` once per unordered pair {i, j} within the radius.
/// - Optional: `for_each_pair_in_parallel(f)`, the same visit on all threads, where concurrent
///   calls share no particle and each particle's calls come in an order that does not depend on
///   the thread count (CellList has it; `Neighbourhood::for_each_pair_in_parallel` falls back to
///   the serial `for_each_pair` for a search without it).
/// Visits never allocate. Self-pairs are never visited; coincident particles (r2 = 0) are.

#include <concepts>
#include <cstddef>
#include <span>

#include "shoal/core/vec.hpp"

namespace shoal {

namespace detail {
template <class Scalar, int Dim>
struct NeighbourProbe {
    void operator()(std::size_t, const Vec<Scalar, Dim>&, Scalar) const {}
};
template <class Scalar, int Dim>
struct PairProbe {
    void operator()(std::size_t, std::size_t, const Vec<Scalar, Dim>&, Scalar) const {}
};
}  // namespace detail

/// \brief Contract of a neighbour-search policy (see the file comment for the visit semantics).
template <class N>
concept NeighbourSearch = requires(N& n, const N& cn, std::span<const Vec<typename N::scalar_type, N::dim>> x,
                                   typename N::scalar_type radius, std::size_t i) {
    requires is_supported_dimension<N::dim>;
    n.build(x, radius);
    n.update(x);
    { cn.size() } -> std::convertible_to<std::size_t>;
    { cn.radius() } -> std::same_as<typename N::scalar_type>;
    cn.for_each_neighbour(i, detail::NeighbourProbe<typename N::scalar_type, N::dim>{});
    cn.for_each_pair(detail::PairProbe<typename N::scalar_type, N::dim>{});
};

}  // namespace shoal
