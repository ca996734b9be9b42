#pragma once
/// \file
/// \brief Field tags: each names one per-particle array and its value type.
///
/// A field tag is an empty type with a `name` and a `value_type<Scalar, Dim>` alias. Policies
/// declare the fields they need as a `FieldList`; a solver stores the union of those lists, so a
/// scene that never uses a field never allocates it (see particles.hpp).

#include <cstdint>
#include <string_view>
#include <type_traits>

#include "shoal/core/vec.hpp"

namespace shoal {

/// \brief What a particle is: fluid moves with the flow, walls are fixed or prescribed.
enum class ParticleKind : std::uint8_t { fluid = 0, wall = 1 };

/// \brief A compile-time list of field tags.
template <class... Fields>
struct FieldList {};

namespace field {

/// \brief Defines field tag `Tag` (and its value `instance`) named `text`, whose per-particle
/// value type is the trailing argument (it may use `Scalar` and `Dim`). Later modules and users
/// define their own fields with it, e.g. `SHOAL_DEFINE_FIELD(ShearRate, shear_rate, "shear_rate", Scalar);`.
#define SHOAL_DEFINE_FIELD(Tag, instance, text, ...)      \
    struct Tag {                                          \
        static constexpr std::string_view name = text;    \
        template <class Scalar, int Dim>                  \
        using value_type = __VA_ARGS__;                   \
    };                                                    \
    inline constexpr Tag instance {}

SHOAL_DEFINE_FIELD(Position, position, "position", Vec<Scalar, Dim>);
SHOAL_DEFINE_FIELD(Velocity, velocity, "velocity", Vec<Scalar, Dim>);
SHOAL_DEFINE_FIELD(Mass, mass, "mass", Scalar);
SHOAL_DEFINE_FIELD(Density, density, "density", Scalar);
SHOAL_DEFINE_FIELD(Pressure, pressure, "pressure", Scalar);
SHOAL_DEFINE_FIELD(Kind, kind, "kind", ParticleKind);
SHOAL_DEFINE_FIELD(Phase, phase, "phase", std::uint8_t);
// Fields that solvers add (each solver lists the ones it needs).
SHOAL_DEFINE_FIELD(PositionOld, position_old, "position_old", Vec<Scalar, Dim>);
SHOAL_DEFINE_FIELD(VelocityOld, velocity_old, "velocity_old", Vec<Scalar, Dim>);
SHOAL_DEFINE_FIELD(DensityOld, density_old, "density_old", Scalar);
SHOAL_DEFINE_FIELD(Acceleration, acceleration, "acceleration", Vec<Scalar, Dim>);
SHOAL_DEFINE_FIELD(DensityRate, density_rate, "density_rate", Scalar);
SHOAL_DEFINE_FIELD(FreeSurface, free_surface, "free_surface", std::uint8_t);
SHOAL_DEFINE_FIELD(StartingDensity, starting_density, "starting_density", Scalar);

}  // namespace field

/// \brief The fields every SPH scene carries.
using CoreFields = FieldList<field::Position, field::Velocity, field::Mass, field::Density,
                             field::Pressure, field::Kind, field::Phase>;

namespace detail {

template <class F, class List>
struct list_contains;
template <class F, class... Fs>
struct list_contains<F, FieldList<Fs...>> : std::bool_constant<(std::is_same_v<F, Fs> || ...)> {};

template <class Acc, class... Rest>
struct append_unique {
    using type = Acc;
};
template <class... Acc, class F, class... Rest>
struct append_unique<FieldList<Acc...>, F, Rest...> {
    using type = typename std::conditional_t<list_contains<F, FieldList<Acc...>>::value,
                                             append_unique<FieldList<Acc...>, Rest...>,
                                             append_unique<FieldList<Acc..., F>, Rest...>>::type;
};

template <class... Lists>
struct concat_lists {
    using type = FieldList<>;
};
template <class... Fs>
struct concat_lists<FieldList<Fs...>> {
    using type = FieldList<Fs...>;
};
template <class... A, class... B, class... Rest>
struct concat_lists<FieldList<A...>, FieldList<B...>, Rest...> {
    using type = typename concat_lists<FieldList<A..., B...>, Rest...>::type;
};

template <class List>
struct unique_list;
template <class... Fs>
struct unique_list<FieldList<Fs...>> {
    using type = typename append_unique<FieldList<>, Fs...>::type;
};

}  // namespace detail

/// \brief True when field tag `F` is in `FieldList` `List`.
template <class F, class List>
inline constexpr bool contains_field = detail::list_contains<F, List>::value;

/// \brief The union of several field lists, first occurrence order kept, no duplicates.
template <class... Lists>
using field_union_t = typename detail::unique_list<typename detail::concat_lists<Lists...>::type>::type;

}  // namespace shoal
