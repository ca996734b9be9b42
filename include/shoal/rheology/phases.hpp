#pragma once
/// \file
/// \brief Several materials in one scene: `Phases<Laws...>`, one viscosity law and one
/// reference density per phase, chosen at compile time.
///
/// A solver's `Rheology` parameter is either one law (a one-phase scene: every fluid particle
/// has phase 0 and density `sph.rho0`) or a `Phases<...>` list, e.g. the seed paper's beach,
/// `Phases<Newtonian, Cross>{{Newtonian{1e-3}, 1000.0}, {Cross::paper(), 2000.0}}`: water is
/// phase 0, sand phase 1. A particle's phase is its `field::phase` value. The solvers use the
/// two-phase forms of their sums only when there are two phases or more
/// (`phase_count_v<Rheology> > 1`), so a one-phase scene compiles to the one-phase code.
///
/// Interphase means (docs/two_phase.md):
/// - density by number density, \f$ \rho_i = m_i \sum_j W_{ij} \f$ (Hu & Adams 2006, J. Comput.
///   Phys. 213), which keeps each phase's density sharp at an interface;
/// - pressure gradient \f$ \sum_j \frac{m_j}{\rho_i\rho_j}(P_i + P_j)\nabla_i W_{ij} \f$ and velocity
///   divergence \f$ \sum_j (m_j/\rho_j)(v_j - v_i)\cdot\nabla_i W_{ij} \f$ (volume-weighted, as in
///   Colagrossi & Landrini 2003, J. Comput. Phys. 191): a pressure continuous across the interface
///   gives the same force per volume on either side, so layered hydrostatics hold;
/// - PPE Laplacian \f$ \sum_j \frac{m_j}{\rho_j}\frac{4}{\rho_i+\rho_j}\frac{(P_i-P_j)\, r_{ij}\cdot\nabla_i W_{ij}}{r_{ij}^2+\eta^2} \f$
///   (the Cummins & Rudman 1999 form with volumes, symmetric in i and j);
/// - viscosity between particles of different phases: the harmonic mean
///   \f$ 2\mu_i\mu_j/(\mu_i+\mu_j) \f$ (Cleary 1998, Appl. Math. Model. 22), which lets the less
///   viscous phase set the interface's shear stress (an arithmetic mean would drag water with the
///   sand's zero-shear viscosity, 1000 times water's for the paper's Cross law).
///
/// Sand density: the seed paper does not give it; shoal's sand scenes assume 2000 kg/m^3
/// (saturated sand: quartz 2650 kg/m^3 at a porosity of about 0.4), a parameter everywhere.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <tuple>
#include <utility>

#include "shoal/core/errors.hpp"
#include "shoal/core/stability.hpp"
#include "shoal/rheology/concepts.hpp"

namespace shoal {

/// \brief Saturated sand, kg/m^3: shoal's assumption where the seed paper is silent.
inline constexpr double default_sand_density = 2000.0;

/// \brief One material: its viscosity law and reference density.
template <Rheology Law>
struct Phase {
    Law law{};
    double rho0 = 1000.0;  ///< reference density, kg/m^3
};

/// \brief A compile-time list of phases; phase k of a particle is `field::phase == k`.
template <Rheology... Laws>
struct Phases {
    static_assert(sizeof...(Laws) >= 1 && sizeof...(Laws) <= 255, "shoal: Phases needs 1 to 255 laws");
    static constexpr std::size_t count = sizeof...(Laws);
    static constexpr bool is_newtonian = (Laws::is_newtonian && ...);

    std::tuple<Phase<Laws>...> phases{};

    constexpr Phases() = default;
    constexpr explicit(count == 1) Phases(Phase<Laws>... p) : phases(std::move(p)...) {}

    /// \brief Phase K (compile-time index), e.g. `get<1>().law.mu0`.
    template <std::size_t K>
    [[nodiscard]] constexpr auto& get() {
        return std::get<K>(phases);
    }
    template <std::size_t K>
    [[nodiscard]] constexpr const auto& get() const {
        return std::get<K>(phases);
    }

    /// \brief Reference density of phase k.
    [[nodiscard]] double rho0(std::size_t k) const {
        double out = 0;
        visit(k, [&](const auto& phase) { out = phase.rho0; });
        return out;
    }
    /// \brief Effective viscosity of phase k at shear rate gamma_dot.
    template <class S>
    [[nodiscard]] S viscosity(std::size_t k, S gamma_dot) const {
        S out = 0;
        visit(k, [&](const auto& phase) { out = phase.law.viscosity(gamma_dot); });
        return out;
    }
    /// \brief The same for a particle at total pressure p and height z (pressure-dependent laws use them).
    template <class S>
    [[nodiscard]] S viscosity(std::size_t k, S gamma_dot, S pressure, S height) const {
        S out = 0;
        visit(k, [&](const auto& phase) { out = law_viscosity(phase.law, gamma_dot, pressure, height); });
        return out;
    }
    /// \brief Whether any phase's law reads the pressure (law_reads_pressure).
    [[nodiscard]] bool reads_pressure() const {
        return std::apply([](const auto&... p) { return (law_reads_pressure(p.law) || ...); }, phases);
    }
    /// \brief The largest viscosity any phase can take.
    [[nodiscard]] double max_viscosity() const {
        return std::apply([](const auto&... p) { return std::max({p.law.max_viscosity()...}); }, phases);
    }
    /// \brief min over phases of 0.125 h^2 rho0_k / mu_max_k: the explicit viscous time-step limit.
    [[nodiscard]] double viscous_limit(double h) const {
        double out = std::numeric_limits<double>::infinity();
        std::apply([&](const auto&... p) { ((out = std::min(out, phase_viscous_limit(h, p))), ...); }, phases);
        return out;
    }
    void validate() const {
        std::size_t k = 0;
        std::apply([&](const auto&... p) { ((check_one(k++, p)), ...); }, phases);
    }

private:
    template <class F>
    void visit(std::size_t k, F&& f) const {
        visit_impl(k, f, std::index_sequence_for<Laws...>{});
    }
    template <class F, std::size_t... I>
    void visit_impl(std::size_t k, F& f, std::index_sequence<I...>) const {
        ((k == I ? f(std::get<I>(phases)) : void()), ...);
    }
    template <class P>
    static double phase_viscous_limit(double h, const P& p) {
        return shoal::viscous_limit(h, p.rho0, p.law.max_viscosity());
    }
    template <class P>
    static void check_one(std::size_t k, const P& p) {
        p.law.validate();
        require_positive("phase " + std::to_string(k) + " rho0", p.rho0);
    }
};

template <class R>
inline constexpr bool is_phases_v = false;
template <class... Laws>
inline constexpr bool is_phases_v<Phases<Laws...>> = true;

/// \brief What a solver takes as its rheology: one law (a `Rheology`) or a `Phases<...>` list.
template <class R>
concept SolverRheology = Rheology<R> || is_phases_v<R>;

/// \brief Whether a solver's `Rheology` parameter (one law or any law of a `Phases` list) depends
/// on the pressure: the solvers then pass each particle's pressure and height to it.
template <class R>
inline constexpr bool pressure_dependent_v = PressureDependentRheology<R>;
template <class... Laws>
inline constexpr bool pressure_dependent_v<Phases<Laws...>> = (PressureDependentRheology<Laws> || ...);

/// \brief How many phases a solver's `Rheology` parameter describes (1 for a single law).
template <class R>
inline constexpr std::size_t phase_count_v = [] {
    if constexpr (is_phases_v<R>)
        return R::count;
    else
        return std::size_t{1};
}();

/// \brief What a solver asks of its `Rheology` parameter, for one law or a `Phases` list alike.
/// `rho0_single` is `sph.rho0`: a one-law scene's density, and with `Phases` the density the
/// walls take (phase 0's, checked by `validate`).
template <class R>
struct PhaseTable {
    const R& rheology;
    double rho0_single;

    [[nodiscard]] double rho0(std::uint8_t k) const {
        if constexpr (is_phases_v<R>)
            return rheology.rho0(k);
        else
            return rho0_single;
    }
    template <class S>
    [[nodiscard]] S viscosity(std::uint8_t k, S gamma_dot) const {
        if constexpr (is_phases_v<R>)
            return rheology.viscosity(k, gamma_dot);
        else
            return rheology.viscosity(gamma_dot);
    }
    template <class S>
    [[nodiscard]] S viscosity(std::uint8_t k, S gamma_dot, S pressure, S height) const {
        if constexpr (is_phases_v<R>)
            return rheology.viscosity(k, gamma_dot, pressure, height);
        else
            return law_viscosity(rheology, gamma_dot, pressure, height);
    }
    /// \brief mu_eff of particle i (phase k) at position x: with its law pressure `pressure[i]`
    /// and its height (the last coordinate) where the rheology depends on the pressure, so that
    /// a rheology that does not compiles to the two-argument form (and `pressure` may be empty).
    template <class S, class Position>
    [[nodiscard]] S particle_viscosity(std::uint8_t k, S gamma_dot, std::span<const S> pressure, std::size_t i, const Position& x) const {
        if constexpr (pressure_dependent_v<R>)
            return viscosity(k, gamma_dot, pressure[i], static_cast<S>(x[x.size() - 1]));
        else
            return viscosity(k, gamma_dot);
    }
    /// \brief Whether the solver must pass pressures to the laws (any law reads them).
    [[nodiscard]] bool reads_pressure() const {
        if constexpr (is_phases_v<R>)
            return rheology.reads_pressure();
        else
            return law_reads_pressure(rheology);
    }
    /// \brief The explicit viscous limit over every phase.
    [[nodiscard]] double viscous_limit(double h) const {
        if constexpr (is_phases_v<R>)
            return rheology.viscous_limit(h);
        else
            return shoal::viscous_limit(h, rho0_single, rheology.max_viscosity());
    }
    /// \brief Checks the laws, and with `Phases` that phase 0's density is `sph.rho0`.
    void validate() const {
        rheology.validate();
        if constexpr (is_phases_v<R>) {
            if (rheology.rho0(0) != rho0_single)
                throw_invalid("sph.rho0", rho0_single,
                              "equal to phase 0's rho0 = " + detail::to_text(rheology.rho0(0)) +
                                  " (walls take phase 0's density)");
        }
    }
};

/// \brief Sum of the two viscosities entering a Morris pair term: \f$ \mu_i + \mu_j \f$ within a
/// phase, twice the harmonic mean \f$ 4\mu_i\mu_j/(\mu_i+\mu_j) \f$ across phases (0 if both are 0).
template <class S>
[[nodiscard]] inline S interphase_viscosity_sum(S mu_i, S mu_j, bool same_phase) {
    if (same_phase) return mu_i + mu_j;
    const S sum = mu_i + mu_j;
    return sum > S(0) ? S(4) * mu_i * mu_j / sum : S(0);
}

}  // namespace shoal
