#pragma once
/// \file
/// \brief The seed paper's wave flume ready to run: water over a sand beach, a piston
/// wave-maker as a moving boundary (any velocity law, or a target wave from wave-maker theory
/// with active absorption at its face), the still-water pressure, and the coastal measurements
/// (bed profile and its change, wave gauges) the beach drivers and tests share.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "shoal/boundary/moving_boundary.hpp"
#include "shoal/boundary/wave_maker.hpp"
#include "shoal/core/domain.hpp"
#include "shoal/core/errors.hpp"
#include "shoal/rheology/cross.hpp"
#include "shoal/rheology/frictional_yield.hpp"
#include "shoal/rheology/newtonian.hpp"
#include "shoal/rheology/phases.hpp"
#include "shoal/scenes/beach.hpp"
#include "shoal/scenes/beach_measures.hpp"
#include "shoal/scenes/lattice.hpp"
#include "shoal/scenes/sand_profile.hpp"
#include "shoal/scenes/wave_envelope.hpp"
#include "shoal/scenes/wave_gauge.hpp"

namespace shoal {

/// The beach's sand: the frictional yield law in the paper's Cross form (rheology/frictional_yield.hpp),
/// which with phi = 0 and c = tau_B is the paper's eq. 12 bit for bit.
using BeachSand = FrictionalYield<Newtonian, CrossForm>;
/// Water (phase 0, Newtonian) and sand (phase 1, BeachSand).
using WaterSand = Phases<Newtonian, BeachSand>;

/// \brief Which sand law a beach uses: the paper's Cross law (eq. 12), or the frictional yield law.
enum class SandLaw { paper, yield };

/// \brief The two materials of the flume (the paper's values; sand density our assumption).
struct BeachMaterials {
    double water_density = 1000;       ///< kg/m^3
    double water_viscosity = 1e-3;     ///< Pa s
    double sand_density = default_sand_density;  ///< kg/m^3 (saturated sand; the paper is silent)
    double mu_b = 0.1;                 ///< Cross/Bingham plastic viscosity mu_B, Pa s
    double tau_b = 250;                ///< the paper's law: yield stress tau_B, Pa (250: rippled beach, 750: smooth)
    double cross_factor = 1000;        ///< the paper's law: mu_0 = factor mu_B (the paper: 1000)
    SandLaw sand_law = SandLaw::paper;
    double friction_angle = 32;        ///< yield law: phi, degrees
    double cohesion = 0;               ///< yield law: c, Pa
    double yield_factor = 1e6;         ///< yield law: viscosity at rest = factor mu_B

    void validate() const {
        require_positive("water density", water_density);
        require_positive("water viscosity", water_viscosity);
        require_positive("sand density", sand_density);
        (void)Cross::paper(mu_b, tau_b, cross_factor);  // validates mu_B, tau_B, the factor
        sand(0.0, 9.81).validate();
    }
    /// \brief The sand's law; the yield law's pore water stands at `still_level` (m) under gravity g.
    [[nodiscard]] BeachSand sand(double still_level, double gravity) const {
        BeachSand law;
        law.yielded = Newtonian{mu_b};
        if (sand_law == SandLaw::paper) {  // Cross::paper(mu_b, tau_b, cross_factor)
            law.friction_angle = 0;
            law.cohesion = tau_b;
            law.regularisation.factor = cross_factor;
        } else {
            law.friction_angle = friction_angle;
            law.cohesion = cohesion;
            law.regularisation.factor = yield_factor;
            law.pore = {.level = still_level, .water_density = water_density, .gravity = gravity};
        }
        return law;
    }
    [[nodiscard]] WaterSand phases(double still_level, double gravity) const {
        validate();
        return WaterSand{{Newtonian{water_viscosity}, water_density}, {sand(still_level, gravity), sand_density}};
    }
};

/// \brief Still-flume pressure at (x, y): water hydrostatics above the bed, the sand's own
/// weight added below it, p = rho_w g (depth - max(y, bed))^+ + rho_s g (bed - y)^+ (no water
/// column over dry sand).
inline double beach_still_pressure(const BeachGeometry& g, const BeachMaterials& m, double gravity, double x, double y) {
    const double bed = g.bed(x);
    const double water = m.water_density * gravity * std::max(0.0, g.depth - std::max(y, bed));
    return water + m.sand_density * gravity * std::max(0.0, bed - y);
}

/// \brief The fixed bottom reaches `paddle_travel` behind the piston's rest face: throws where
/// the piston making `paddle`'s wave would move back beyond it (half its stroke, plus the
/// second-order term's amplitude).
inline void check_paddle_travel(const BeachGeometry& geometry, const waves::PistonWaveMaker& paddle) {
    const double back = 0.5 * paddle.stroke() + std::abs(paddle.second_order_amplitude());
    if (back > geometry.paddle_travel)
        throw_invalid("paddle_travel", geometry.paddle_travel,
                      ">= the piston's backward travel, " + detail::to_text(back) + " m for this wave (half its stroke)");
}

/// \brief A flume, its particles and a solver over them. `Solver` is any shoal solver whose
/// rheology is `WaterSand`; `options` carries the caller's numerical choices (dx, h/dx, solver
/// settings); the rheology and reference density are set here from `materials`.
template <class Solver>
class BeachFlume {
public:
    using state_type = typename Solver::state_type;
    using Options = typename Solver::Options;
    using vec_type = typename Solver::vec_type;

    BeachFlume(const BeachGeometry& geometry, const BeachMaterials& materials,
               std::function<vec_type(double)> piston_velocity, Options options)
        : geometry_((geometry.validate(), geometry)),
          materials_((materials.validate(), materials)),
          options_(configure(options, materials, geometry)),
          scene_(build_beach(state_.particles, geometry, static_cast<double>(options_.sph.dx), materials.water_density,
                             materials.sand_density,
                             wall_layers_for<typename Solver::kernel_type>(static_cast<double>(options_.sph.h_over_dx)))),
          solver_(options_, flume_domain(), {MovingBoundary<2, typename Solver::kernel_type::scalar_type>{
                                                "piston", scene_.piston, std::move(piston_velocity)}}),
          base_(profile_base()),
          initial_profile_(profile()) {
        const double g = static_cast<double>(options_.sph.gravity.norm());
        auto still = [&](const vec_type& x) {
            return beach_still_pressure(geometry_, materials_, g, static_cast<double>(x[0]), static_cast<double>(x[1]));
        };
        if constexpr (requires { solver_.set_pressure(state_, [](const vec_type&) { return 0.0; }); }) {
            solver_.set_pressure(state_, still);
        } else if (options_.rheology.reads_pressure()) {
            // ISPH solves its pressure in the first step; a yield law reads it before (in the
            // viscous sub-step), so the fluid starts with the still water's.
            using S = typename Solver::kernel_type::scalar_type;
            auto& particles = state_.particles;
            for (std::size_t i = 0; i < particles.size(); ++i)
                if (particles[field::kind][i] == ParticleKind::fluid)
                    particles[field::pressure][i] = static_cast<S>(still(particles[field::position][i]));
        }
        still_x_ = fluid_x_positions(state_.particles);
        for (std::size_t i = 0; i < state_.particles.size(); ++i)
            if (state_.particles[field::kind][i] == ParticleKind::fluid) still_area_.push_back(particle_area(i));
        paddle_rest_x_ = paddle_mean_x();
    }

    /// \brief A flume whose piston makes `paddle`'s wave. With `absorption` its velocity is
    /// waves::absorbing_velocity from the elevation measured 2 dx in front of its face (the
    /// gain tuned to the wave: waves::absorption_gain), with the drift correction of
    /// waves::absorbing_piston_velocity (as WaveFlume); without, it follows the target exactly.
    /// Not copyable: the law reads this flume.
    BeachFlume(const BeachGeometry& geometry, const BeachMaterials& materials, const waves::PistonWaveMaker& paddle, bool absorption,
               Options options)
        : BeachFlume(geometry, materials, [this](double t) { return vec_type(static_cast<scalar>(paddle_velocity(t)), scalar(0)); },
                     std::move(options)) {
        paddle.validate();
        check_paddle_travel(geometry, paddle);
        paddle_ = paddle;
        absorbing_ = absorption;
        absorption_gain_ = waves::absorption_gain(paddle.wave);
    }
    BeachFlume(const BeachFlume&) = delete;
    BeachFlume& operator=(const BeachFlume&) = delete;

    [[nodiscard]] state_type& state() { return state_; }
    [[nodiscard]] const state_type& state() const { return state_; }
    [[nodiscard]] Solver& solver() { return solver_; }
    [[nodiscard]] const BeachScene& scene() const { return scene_; }
    [[nodiscard]] const BeachGeometry& geometry() const { return geometry_; }
    [[nodiscard]] double dx() const { return static_cast<double>(options_.sph.dx); }

    /// \brief Bed profile from the wave-maker's rest face to the far wall, columns dx wide (on the
    /// lattice columns): the sand area of each column over the rigid base under it, so the
    /// starting profile is the geometric bed line at the column centres.
    [[nodiscard]] SandProfile profile() const {
        return sand_profile(state_.particles, 0.0, geometry_.length, dx(), dx() * dx(), [&](double x) {
            const auto k = static_cast<std::size_t>(std::max(0.0, std::floor(x / dx())));
            return base_[std::min(k, base_.size() - 1)];
        });
    }
    [[nodiscard]] const SandProfile& initial_profile() const { return initial_profile_; }
    /// \brief Profile change since the start.
    [[nodiscard]] ProfileChange profile_change() const { return compare_profiles(initial_profile_, profile()); }

    /// \brief Free-surface elevation above still water at x (m from the wave-maker's rest face):
    /// the fluid area (water and sand, each particle m / rho0 of its phase) in a 2 dx wide
    /// hat-weighted column less the same column's at rest, from the starting positions, so that
    /// every gauge reads 0 at rest.
    [[nodiscard]] double surface_elevation(double x) const {
        require_in_range("gauge x", x, 0.0, geometry_.length);
        return shoal::surface_elevation(state_.particles, x, 2 * dx(), area_of(), still_reading(x));
    }
    /// \brief The water as it stands against the specified still-water line at x: the water's area
    /// in a gauge's column less the still depth over the bed there, depth - bed(x) (m; at rest 0
    /// wherever that depth is linear across the gauge's 2 dx hat, i.e. off the toe and shoreline).
    [[nodiscard]] double water_level_error(double x) const {
        require_in_range("gauge x", x, 0.0, geometry_.length);
        const auto& p = state_.particles;
        return shoal::surface_elevation(
            p, x, 2 * dx(), [this, &p](std::size_t i) { return p[field::phase][i] == 0 ? particle_area(i) : 0.0; },
            std::max(0.0, geometry_.depth - geometry_.bed(x)));
    }
    /// \brief The elevation at every station of `row` (surface_elevation's gauge at each, in one
    /// pass over the particles). The row's rest readings are kept for the next call on it.
    [[nodiscard]] std::vector<double> surface_elevations(const StationRow& row) const {
        if (!rest_row_ || rest_row_->first != row.first || rest_row_->spacing != row.spacing || rest_row_->count != row.count) {
            rest_row_ = row;
            rest_readings_ = station_readings(row, 2 * dx(), [this](auto&& visit) {
                for (std::size_t k = 0; k < still_x_.size(); ++k) visit(still_x_[k], still_area_[k]);
            });
        }
        std::vector<double> eta = station_readings(state_.particles, row, 2 * dx(), area_of());
        for (std::size_t k = 0; k < eta.size(); ++k) eta[k] -= rest_readings_[k];
        return eta;
    }
    /// \brief The water's mean depth per profile column (its area per column width, on the bed
    /// profile's columns).
    [[nodiscard]] SandProfile water_columns() const {
        return sand_profile(state_.particles, 0.0, geometry_.length, dx(), area_of(), [](double) { return 0.0; }, 0);
    }
    /// \brief The seawall's landward face (the wall is `layers` particles thick); NaN without one.
    [[nodiscard]] double wall_landward_x() const {
        return geometry_.has_seawall() ? geometry_.seawall + wall_layers_for<typename Solver::kernel_type>(
                                                                 static_cast<double>(options_.sph.h_over_dx)) * dx()
                                       : NAN;
    }
    /// \brief The run-up now (beach_measures.hpp's run_up) on the bed `bed` (this flume's
    /// profile() now): walked from the toe through columns with at least dx/4 of water; with a
    /// seawall, the top of the water within dx of its face (the highest water particle's centre
    /// plus half its spacing) when the water reaches it.
    [[nodiscard]] RunUp run_up() const { return run_up(profile()); }
    [[nodiscard]] RunUp run_up(const SandProfile& bed) const {
        const auto& p = state_.particles;
        double wall_top = NAN;
        if (geometry_.has_seawall())
            for (std::size_t i = 0; i < p.size(); ++i) {
                const auto x = p[field::position][i];
                if (p[field::kind][i] != ParticleKind::fluid || p[field::phase][i] != 0) continue;
                if (static_cast<double>(x[0]) < geometry_.seawall - dx() || static_cast<double>(x[0]) > geometry_.seawall) continue;
                const double top = static_cast<double>(x[1]) + 0.5 * particle_area(i) / dx();
                wall_top = std::isnan(wall_top) ? top : std::max(wall_top, top);
            }
        return shoal::run_up(bed, water_columns(), geometry_.depth, geometry_.toe, 0.25 * dx(),
                             geometry_.has_seawall() ? geometry_.seawall : NAN, wall_top);
    }

    /// \brief A fluid particle's area, m / rho0 of its phase, m^2 (the water's vertical spacing
    /// varies by column).
    [[nodiscard]] double particle_area(std::size_t i) const {
        const auto& p = state_.particles;
        return static_cast<double>(p[field::mass][i]) / (p[field::phase][i] == 0 ? materials_.water_density : materials_.sand_density);
    }
    /// \brief The piston face's displacement from rest, m.
    [[nodiscard]] double paddle_displacement() const { return paddle_mean_x() - paddle_rest_x_; }
    /// \brief The elevation the absorption measures: a gauge 2 dx in front of the piston's face
    /// (as WaveFlume's), against the still depth.
    [[nodiscard]] double paddle_elevation() const {
        return shoal::surface_elevation(state_.particles, paddle_displacement() + 2 * dx(), 2 * dx(), area_of(), geometry_.depth);
    }
    /// \brief The piston's velocity at t under the target-wave constructor, m/s (0 without one).
    [[nodiscard]] double paddle_velocity(double t) const {
        if (!paddle_) return 0.0;
        if (!absorbing_) return paddle_->velocity(t);
        return waves::absorbing_piston_velocity(*paddle_, t, paddle_elevation(), paddle_displacement(), absorption_gain_);
    }
    static constexpr double absorption_drift_periods = waves::absorption_drift_periods;

    /// \brief Count and total mass of the fluid particles of one phase (0 water, 1 sand).
    struct PhaseTotals {
        std::size_t count = 0;
        double mass = 0;
    };
    [[nodiscard]] PhaseTotals phase_totals(int phase) const {
        const auto& p = state_.particles;
        PhaseTotals t;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (p[field::kind][i] == ParticleKind::fluid && p[field::phase][i] == phase) {
                ++t.count;
                t.mass += static_cast<double>(p[field::mass][i]);
            }
        return t;
    }

    /// \brief Water volume error as the mean density of the water particles over its reference,
    /// mean(rho) / rho_w - 1 (0 with no water).
    [[nodiscard]] double water_density_error() const {
        const auto& p = state_.particles;
        double sum = 0;
        std::size_t n = 0;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (p[field::kind][i] == ParticleKind::fluid && p[field::phase][i] == 0) {
                sum += static_cast<double>(p[field::density][i]);
                ++n;
            }
        return n ? sum / static_cast<double>(n) / materials_.water_density - 1 : 0.0;
    }

private:
    using scalar = typename Solver::kernel_type::scalar_type;
    [[nodiscard]] double paddle_mean_x() const { return mean_x(state_.particles, std::span<const std::size_t>(scene_.piston)); }
    // A gauge's fluid area at rest, from the starting positions.
    [[nodiscard]] double still_reading(double x) const { return rest_reading(still_x_, still_area_, x, 2 * dx()); }
    [[nodiscard]] auto area_of() const {
        return [this](std::size_t i) { return particle_area(i); };
    }
    // The rigid base under each column: the bed line at its centre less the sand area the
    // starting lattice put in it (the floor or rigid slope as the lattice resolved it).
    [[nodiscard]] std::vector<double> profile_base() const {
        const SandProfile sand = sand_profile(state_.particles, 0.0, geometry_.length, dx(), dx() * dx());
        std::vector<double> base(sand.size());
        for (std::size_t k = 0; k < sand.size(); ++k) base[k] = geometry_.bed(sand.x(k)) - sand.y[k];
        return base;
    }
    static Options configure(Options o, const BeachMaterials& m, const BeachGeometry& g) {
        o.rheology = m.phases(g.depth, static_cast<double>(o.sph.gravity.norm()));
        o.sph.rho0 = static_cast<decltype(o.sph.rho0)>(m.water_density);
        return o;
    }
    // Closed around the flume and the bottom behind the piston (a particle outside it is a
    // numerical failure), with room for splash above the walls.
    [[nodiscard]] Domain<2, typename Solver::kernel_type::scalar_type> flume_domain() const {
        using S = typename Solver::kernel_type::scalar_type;
        const double skin = (wall_layers_for<typename Solver::kernel_type>(static_cast<double>(options_.sph.h_over_dx)) + 1) * dx();
        const double top = geometry_.depth + geometry_.freeboard;
        return Domain<2, S>{.lo = {static_cast<S>(-skin - geometry_.paddle_travel - dx()), static_cast<S>(-skin)},
                            .hi = {static_cast<S>(geometry_.length + skin), static_cast<S>(3 * top)},
                            .boundary = {Boundary::closed, Boundary::closed}};
    }

    BeachGeometry geometry_;
    BeachMaterials materials_;
    Options options_;
    state_type state_;
    BeachScene scene_;
    Solver solver_;
    std::vector<double> base_;
    SandProfile initial_profile_;
    std::vector<double> still_x_;     ///< the fluid's starting x (the gauges' rest readings)
    std::vector<double> still_area_;  ///< and each one's area
    mutable std::optional<StationRow> rest_row_;  ///< the station row whose rest readings are kept
    mutable std::vector<double> rest_readings_;
    double paddle_rest_x_ = 0;
    std::optional<waves::PistonWaveMaker> paddle_;  ///< the target wave (the target-wave constructor)
    bool absorbing_ = false;
    double absorption_gain_ = 0;
};

}  // namespace shoal
