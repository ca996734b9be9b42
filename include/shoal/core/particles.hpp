#pragma once
/// \file
/// \brief Structure-of-arrays particle storage whose fields are chosen at compile time.
///
/// `Particles<Dim, Scalar, FieldList<...>>` owns one contiguous array per field tag. A solver
/// builds its storage from the union of the field lists its policies declare
/// (`field_union_t<CoreFields, Rheology::fields, ...>`), so a Newtonian scene carries no
/// viscosity or shear-rate arrays at all. Access is by tag: `p[field::position]` is a
/// `std::span` over all positions.

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "shoal/core/errors.hpp"
#include "shoal/core/fields.hpp"
#include "shoal/core/vec.hpp"

namespace shoal {

template <int Dim, class Scalar, class Fields>
class Particles;

/// \brief SoA particle storage: one `std::vector` per field in `FieldList<Fields...>`.
/// \tparam Dim    spatial dimension (1, 2 or 3)
/// \tparam Scalar floating-point type of positions and of scalar fields
template <int Dim, class Scalar, class... Fields>
class Particles<Dim, Scalar, FieldList<Fields...>> {
    static_assert(is_supported_dimension<Dim>, "shoal: Dim must be 1, 2 or 3");
    static_assert(std::is_floating_point_v<Scalar>, "shoal: Scalar must be a floating-point type");

public:
    static constexpr int dim = Dim;
    using scalar_type = Scalar;
    using fields = FieldList<Fields...>;
    using vec_type = Vec<Scalar, Dim>;

    /// \brief The value type stored for field tag `F`.
    template <class F>
    using value_t = typename F::template value_type<Scalar, Dim>;

    /// \brief Whether this storage carries field `F`.
    template <class F>
    static constexpr bool has(F = {}) {
        return contains_field<F, fields>;
    }

    Particles() = default;
    explicit Particles(std::size_t n) { resize(n); }

    [[nodiscard]] std::size_t size() const { return size_; }
    [[nodiscard]] bool empty() const { return size_ == 0; }

    /// \brief Resizes every field to `n`; new entries are value-initialised (zero).
    void resize(std::size_t n) {
        std::apply([n](auto&... a) { (a.resize(n, zero_of(a)), ...); }, arrays_);
        size_ = n;
    }

    /// \brief Appends `count` zero-initialised particles and returns the index of the first.
    std::size_t append(std::size_t count = 1) {
        const std::size_t first = size_;
        resize(size_ + count);
        return first;
    }

    /// \brief All values of field `F`, e.g. `p[field::velocity]`.
    template <class F>
    std::span<value_t<F>> operator[](F) {
        static_assert(has<F>(), "shoal: this Particles type does not carry the requested field");
        return std::span<value_t<F>>(std::get<index_of<F>()>(arrays_));
    }
    template <class F>
    std::span<const value_t<F>> operator[](F) const {
        static_assert(has<F>(), "shoal: this Particles type does not carry the requested field");
        return std::span<const value_t<F>>(std::get<index_of<F>()>(arrays_));
    }

    /// \brief Reorders every field: afterwards particle `k` holds what particle `order[k]` held.
    /// `order` must be a permutation of 0..size()-1 (as a neighbour search's space-filling order is).
    /// Data move in place, so spans obtained before stay valid (`resize`/`append` invalidate them).
    void permute(std::span<const std::size_t> order) {
        check_permutation(order);
        std::apply([&](auto&... a) { (permute_one(a, order), ...); }, arrays_);
    }

    /// \brief Keeps only the particles `kept` lists, in that order: afterwards particle `k` holds
    /// what particle `kept[k]` held and size() is kept.size(). `kept` must be strictly ascending
    /// (so the survivors keep their relative order); spans obtained before are invalidated.
    void keep(std::span<const std::size_t> kept) {
        for (std::size_t k = 0; k < kept.size(); ++k)
            if (kept[k] >= size_ || (k > 0 && kept[k] <= kept[k - 1]))
                throw_invalid("kept[" + std::to_string(k) + "]", kept[k],
                              "strictly ascending indices below the particle count " + std::to_string(size_));
        std::apply([&](auto&... a) { (keep_one(a, kept), ...); }, arrays_);
        size_ = kept.size();
    }

private:
    template <class T>
    static void keep_one(std::vector<T>& a, std::span<const std::size_t> kept) {
        for (std::size_t k = 0; k < kept.size(); ++k) a[k] = a[kept[k]];  // kept[k] >= k: a forward copy is safe
        a.resize(kept.size());
    }

    template <class T>
    static T zero_of(const std::vector<T>&) {
        if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>)
            return T::Zero();
        else
            return T{};
    }

    template <class F>
    static constexpr std::size_t index_of() {
        constexpr bool matches[] = {std::is_same_v<F, Fields>...};
        for (std::size_t k = 0; k < sizeof...(Fields); ++k)
            if (matches[k]) return k;
        return sizeof...(Fields);
    }

    void check_permutation(std::span<const std::size_t> order) const {
        if (order.size() != size_)
            throw_invalid("order.size()", order.size(), "equal to the particle count " + std::to_string(size_));
        std::vector<bool> seen(size_, false);
        for (std::size_t k = 0; k < order.size(); ++k) {
            if (order[k] >= size_ || seen[order[k]])
                throw_invalid("order[" + std::to_string(k) + "]", order[k],
                              "a permutation of 0.." + std::to_string(size_ == 0 ? 0 : size_ - 1));
            seen[order[k]] = true;
        }
    }

    template <class T>
    static void permute_one(std::vector<T>& a, std::span<const std::size_t> order) {
        std::vector<T> reordered(a.size());
        for (std::size_t k = 0; k < order.size(); ++k) reordered[k] = a[order[k]];
        std::copy(reordered.begin(), reordered.end(), a.begin());  // in place: spans stay valid
    }

    std::tuple<std::vector<typename Fields::template value_type<Scalar, Dim>>...> arrays_;
    std::size_t size_ = 0;
};

/// \brief The particle storage for a solver whose policies need the fields in `Lists...`.
template <int Dim, class Scalar, class... Lists>
using ParticlesFor = Particles<Dim, Scalar, field_union_t<CoreFields, Lists...>>;

}  // namespace shoal
