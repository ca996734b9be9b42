#pragma once
/// \file
/// \brief The paper's three-step incompressible SPH (eqs. 4-9), composed from policies.
///
/// Status (v0.1): the `ConsistentISPH` composition (end of this file) holds a 40-deep still
/// tank at hydrostatic pressure (tests/validation/test_hydrostatic.cpp); the paper's own
/// composition (Morris Laplacian, density-invariant source, P = 0 on flagged particles) does
/// not settle, and neither does any composition with the cubic spline on a square starting
/// lattice. See docs/isph_status.md for the measurements.
///
/// Per step of size dt (Shao & Lo 2003, Adv. Water Resour. 26; the seed paper's eqs. 4-9):
/// 1. \f$ V^* = V + g\,\Delta t \f$;
/// 2. \f$ V^{**} = V^* + \Delta t\,(1/\rho)\nabla\cdot\tau \f$ (viscous policy; explicit: tau from
///    V(t), so the step's g dt does not shear against the walls; implicit: backward Euler);
/// 3. move with V** (\f$ r^* = r + \Delta t V^{**} \f$), summation density rho*, flag the free
///    surface (P = 0 there), solve \f$ \nabla\cdot(\nabla P/\rho^*) = s_i \f$ (source policy) with the
///    Laplacian \f$ \sum_j \frac{8 m_j}{(\rho_i+\rho_j)^2}\frac{(P_i - P_j)\, r_{ij}\cdot\nabla_i W_{ij}}{r_{ij}^2+\eta^2} \f$,
///    then \f$ V = V^{**} - \Delta t \sum_j m_j (P_i/\rho_i^{*2} + P_j/\rho_j^2)\nabla_i W_{ij} \f$;
/// 4. \f$ r(t+\Delta t) = r(t) + \tfrac{\Delta t}{2}(V(t+\Delta t) + V(t)) \f$.
///
/// Walls are particles in enough layers to fill the kernel support; they enter every sum like
/// fluid, with reference density rho0, and their pressure is an unknown of the same linear
/// system, tied to the fluid by the pressure condition of Adami et al. (2012) (see WallState).

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "shoal/boundary/free_surface.hpp"
#include "shoal/boundary/moving_boundary.hpp"
#include "shoal/boundary/outflow.hpp"
#include "shoal/boundary/wall_contact.hpp"
#include "shoal/core/domain.hpp"
#include "shoal/core/errors.hpp"
#include "shoal/core/fields.hpp"
#include "shoal/core/particles.hpp"
#include "shoal/integrators/shifting.hpp"
#include "shoal/integrators/sph_common.hpp"
#include "shoal/integrators/time_step.hpp"
#include "shoal/kernels/cubic_spline.hpp"
#include "shoal/kernels/quintic_spline.hpp"
#include "shoal/neighbours/cell_list.hpp"
#include "shoal/operators/implicit_viscosity.hpp"
#include "shoal/operators/viscosity.hpp"
#include "shoal/pressure/concepts.hpp"
#include "shoal/pressure/eigen_solver.hpp"
#include "shoal/pressure/laplacian.hpp"
#include "shoal/pressure/multigrid.hpp"
#include "shoal/pressure/source.hpp"
#include "shoal/rheology/newtonian.hpp"
#include "shoal/rheology/phases.hpp"

namespace shoal {

/// \brief Three-step ISPH solver.
/// \tparam Dim, Scalar     dimension and floating-point type
/// \tparam KernelT         kernel template (CubicSpline: the paper's)
/// \tparam SearchT         neighbour-search template (CellList)
/// \tparam Rheology        viscosity law (Newtonian), or `Phases<Laws...>` for several materials
///                         (rheology/phases.hpp: two-phase sums only when there are two phases)
/// \tparam PressureSolver  EigenBiCGSTAB<Eigen::IncompleteLUT> (assembled; see eigen_solver.hpp for why ILUT),
///                         RestartedGMRES<SurfaceBlockAMG> (multigrid; ConsistentISPH's), EigenBiCGSTAB<> (Jacobi)
///                         or JacobiRelaxation (explicit)
/// \tparam Viscous         StressDivergence (the paper's eq. 5), MorrisViscosity, or ImplicitMorrisViscosity
///                         (backward Euler: no viscous time-step limit)
/// \tparam Source          DensityInvariantSource (the paper's) or DivergenceFreeSource
/// \tparam FreeSurface     DensityRatioSurface, PositionDivergenceSurface or NoFreeSurface
/// \tparam Shifting        NoShifting (the paper's) or FickianShifting
/// \tparam Laplacian       MorrisLaplacian (the paper's) or ConsistentLaplacian
/// \tparam WallContact     NoWallContact (the paper's) or WallCollision (boundary/wall_contact.hpp)
template <int Dim, class Scalar = double, template <int, class> class KernelT = CubicSpline,
          template <int, class> class SearchT = CellList, class Rheology = Newtonian,
          class PressureSolver = EigenBiCGSTAB<Eigen::IncompleteLUT>, class Viscous = StressDivergence,
          class Source = DensityInvariantSource, class FreeSurface = DensityRatioSurface,
          class Shifting = NoShifting, class Laplacian = MorrisLaplacian, class WallContact = NoWallContact>
class ThreeStepISPH {
    // Measured on the dam break (dx = 0.05 m): Jacobi sweeps on the consistent operator's rows,
    // which are not diagonally dominant, diverge in the first step (dt collapses to 1e-7 s and
    // below); with the Morris Laplacian the same sweeps run the dam break through.
    static_assert(PressureSolver::is_iterative_krylov || !Laplacian::consistent,
                  "shoal: an explicit (relaxation) pressure solver needs MorrisLaplacian: it diverges on ConsistentLaplacian's rows");

public:
    using kernel_type = KernelT<Dim, Scalar>;
    using search_type = SearchT<Dim, Scalar>;
    using vec_type = Vec<Scalar, Dim>;
    using fields = FieldList<field::PositionOld, field::VelocityOld, field::FreeSurface>;
    using particles_type = ParticlesFor<Dim, Scalar, fields>;
    using state_type = State<particles_type>;
    /// The pressure system is assembled and solved in double whatever Scalar is: in float,
    /// BiCGSTAB stalls at a relative residual of 1e-5 to 1e-4 and the PPE fails on the dam break;
    /// float particle data still halves the memory the particle loops stream.
    using ppe_scalar = double;
    using vector_x = Eigen::Matrix<ppe_scalar, Eigen::Dynamic, 1>;
    using Neighbourhood_t = Neighbourhood<Dim, Scalar, kernel_type, search_type>;
    static constexpr int dim = Dim;
    static constexpr const char* name = "isph";
    static constexpr bool multiphase = phase_count_v<Rheology> > 1;

    struct Options {
        SphParameters<Dim, Scalar> sph{};
        Rheology rheology{};
        PressureSolver pressure{};
        Viscous viscous{};
        Source source{};
        FreeSurface free_surface{};
        Shifting shifting{};
        Laplacian laplacian{};
        WallContact wall_contact{};
        /// C in dt <= C h / |V|max. On the dam break (docs/benchmarks.md, session 19) 0.4 gives the
        /// same front in 0.62-0.66 of the wall time (the dam_break driver's ISPH default), while at
        /// 0.1 the time step of ConsistentISPH (quintic, a/dx = 20) collapses before T = 3.
        double cfl = 0.2;
        /// C_p in dt <= C_p h / sqrt(P_max / rho): the wall coupling makes a still tank unstable
        /// above dt = (0.69-0.76) h / sqrt(g H) (measured, ConsistentISPH, cubic spline, depth H =
        /// 0.4-1.6 m, dx = 0.005-0.02 m), a limit that the body-force one (0.25 sqrt(h/g)) misses
        /// at fine dx; 0.4 keeps a margin.
        double pressure_cfl = 0.4;
        /// Keep the neighbour pairs at r* (`Neighbourhood::update(x, true)`), which the dozen
        /// sweeps of the step's second half then read instead of searching again (bit-identical).
        /// They cost a 32-bit index and one scalar per pair. Measured (docs/benchmarks.md,
        /// sessions 24 and 25): the 2D dam break is 1.3x faster; a 3D column (quintic, 48,896
        /// particles, 2 threads) takes 1.64 s per step and 0.71 GB (session 24's store, with r_ij,
        /// r_ij^2 and grad W per pair: 1.86 s, 1.15 GB). Off: each sweep searches and evaluates the
        /// kernel gradient again, the consistent rows' two-ring sums included (that 3D column:
        /// 2.64 s per step, 0.65 GB).
        bool keep_neighbour_pairs = true;
        void validate() const {
            sph.validate();
            PhaseTable<Rheology>{rheology, sph.rho0}.validate();
            if constexpr (requires { viscous.validate(); }) viscous.validate();
            pressure.validate();
            source.validate();
            free_surface.validate();
            shifting.validate();
            laplacian.validate();
            wall_contact.validate();
            require_in_range("cfl", cfl, 1e-6, 1.0);
            require_in_range("pressure_cfl", pressure_cfl, 1e-6, 1.0);
        }
    };

    explicit ThreeStepISPH(Options options, Domain<Dim, Scalar> domain = {},
                           std::vector<MovingBoundary<Dim, Scalar>> moving = {})
        : options_((options.validate(), options)), hood_(options_.sph.h(), domain), moving_(std::move(moving)) {}

    [[nodiscard]] const Options& options() const { return options_; }
    [[nodiscard]] const SolveReport& last_solve() const { return last_solve_; }
    /// \brief The implicit viscous step's last solve (ImplicitMorrisViscosity only; empty otherwise).
    [[nodiscard]] const SolveReport& last_viscous_solve() const { return last_viscous_solve_; }
    [[nodiscard]] const Domain<Dim, Scalar>& domain() const { return hood_.domain(); }
    /// \brief Per particle, whether its pressure row in the last step was a consistent (two-ring)
    /// row (ConsistentLaplacian; all 0 with MorrisLaplacian).
    [[nodiscard]] std::span<const unsigned char> consistent_rows() const { return consistent_rows_; }
    /// \brief Fluid particles whose velocity the wall-contact policy changed in the last step.
    [[nodiscard]] std::size_t last_wall_contacts() const { return last_wall_contacts_; }
    /// \brief Told that particles were removed (an outflow bound, boundary/outflow.hpp; `new_index`
    /// maps old to new indices, -1 removed): renumbers the moving boundaries, and the next step
    /// initialises again (scratch sizes, neighbour grid; the density carried is kept).
    void particles_removed(std::span<const std::ptrdiff_t> new_index) {
        renumber(moving_, new_index);
        initialised_ = false;
        if (previous_unknown_of_.size() == new_index.size()) {  // the last solve's unknowns, renumbered with their particles
            std::vector<std::ptrdiff_t> kept;
            for (std::size_t i = 0; i < new_index.size(); ++i)
                if (new_index[i] >= 0) kept.push_back(previous_unknown_of_[i]);
            previous_unknown_of_.swap(kept);
        }
    }

    /// \brief Steps between the pressure preconditioner's fresh set-ups: a multigrid hierarchy
    /// kept through the particles (`KrylovSolver::hierarchy_reuse`) is built anew in every step
    /// that starts at a multiple of this step count. A checkpoint taken at such a step count
    /// (`shoal::run` defers its checkpoints to one) restarts bit-identically, because the
    /// restarted solver, which has no hierarchy yet, builds the same one. 1 without a kept hierarchy.
    [[nodiscard]] std::size_t restart_alignment() const {
        if constexpr (requires { PressureSolver::keeps_hierarchy; options_.pressure.hierarchy_reuse; }) {
            if constexpr (PressureSolver::keeps_hierarchy) return static_cast<std::size_t>(std::max(1, options_.pressure.hierarchy_reuse));
        }
        return 1;
    }

    /// \brief Stability limits: CFL (C h/|V|max), viscous (0.125 h^2 rho0/mu_max), body force (0.25 sqrt(h/|g|)).
    [[nodiscard]] TimeStepLimits limits(const state_type& state) const {
        const auto& p = state.particles;
        const Scalar h = options_.sph.h();
        const vec_type g = options_.sph.gravity;
        const double g_norm = g.norm();
        double vmax = 0, p_over_rho = 0, lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (!detail::is_fluid(p, i)) continue;
            vmax = std::max(vmax, static_cast<double>(p[field::velocity][i].norm()));
            if (p[field::density][i] > 0) p_over_rho = std::max(p_over_rho, static_cast<double>(p[field::pressure][i] / p[field::density][i]));
            const double height = g_norm > 0 ? -static_cast<double>(p[field::position][i].dot(g)) / g_norm : 0.0;
            lowest = std::min(lowest, height);
            highest = std::max(highest, height);
        }
        for (const auto& body : moving_) vmax = std::max(vmax, static_cast<double>(body.velocity(state.time).norm()));
        TimeStepLimits l;
        if (vmax > 0) l.cfl = options_.cfl * h / vmax;
        // The pressure field's speed sqrt(P/rho): the largest fluid P/rho, or before the first
        // solve (no pressure yet) |g| times the fluid's height along g.
        if (p_over_rho <= 0 && highest > lowest) p_over_rho = g_norm * (highest - lowest);
        if (p_over_rho > 0) l.cfl = std::min(l.cfl, options_.pressure_cfl * h / std::sqrt(p_over_rho));
        // The laws' bounds over all shear rates (the paper's Cross law: 1000 mu_B).
        if constexpr (!Viscous::implicit) l.viscous = phases().viscous_limit(h);
        l.body_force = body_force_limit(h, options_.sph.gravity.norm());
        return l;
    }

    /// \brief Advances `state` by dt (one three-step ISPH step).
    void step(state_type& state, double dt_in) {
        auto& p = state.particles;
        if (!initialised_) initialise(state);
        const auto S_dt = static_cast<Scalar>(dt_in);
        const std::size_t n = p.size();
        auto x = p[field::position];
        auto v = p[field::velocity];
        auto rho = p[field::density];
        auto P = p[field::pressure];
        const auto m = p[field::mass];
        auto x_old = p[field::position_old];
        auto v_old = p[field::velocity_old];
        resize_scratch(n);
        classify(p);
        // The per-particle updates of the step go on all threads too, so that each particle's
        // data stay with the thread that sweeps them in the pair loops (serial, these loops took
        // 1.5 % of the main thread's time on 2 threads, and 60 % more time than on one thread;
        // docs/benchmarks.md, session 31).
        Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
            x_old[i] = x[i];
            v_old[i] = v[i];
        });

        // Steps 1 and 2: V* = V + g dt, V** = V* + dt (1/rho) div tau. The stress is taken from
        // V(t), fluid and wall ghost velocities (no-slip) alike, not from V*: the step's g dt is
        // uniform in the fluid, but against the walls' ghost velocities it is a shear of 2 g dt
        // across the wall, and a viscous phase would hold itself up by it instead of by pressure
        // (with the sand's 100 Pa s at its viscous dt limit, about 0.2 g on the rows next to the
        // floor, whatever the resolution). The explicit step adds dt (g + (1/rho) div tau(V(t))).
        // The implicit one solves (I - dt L) V** = V* with the same wall velocities, so it still
        // diffuses the step's g dt against the walls (a lagged pressure gradient in its right-hand
        // side was tried and not kept: docs/two_phase.md).
        hood_.update(x);
        set_moving_boundary_kinematics(state.time, dt_in, v, /*stage=*/0);
        set_force_density(rho);
        update_wall_state(hood_, p, options_.sph, std::span<const Scalar>(rho_force_), walls_);
        if constexpr (!Laplacian::consistent) wall_density_part(p, wall_part_);
        if constexpr (!Viscous::implicit) viscous_step(p, S_dt);
        Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
            if (is_fluid_[i]) v[i] += S_dt * options_.sph.gravity;
        });
        if constexpr (Viscous::implicit) viscous_step(p, S_dt);

        // Step 3: move with V**, rho* by summation, free surface, PPE, pressure correction.
        set_moving_boundary_kinematics(state.time, dt_in, v, /*stage=*/1);
        Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
            if (is_fluid_[i]) x[i] = hood_.domain().wrap(vec_type(x_old[i] + S_dt * v[i]));
        });
        move_boundaries(x, x_old, state.time, dt_in);
        // The rest of the step sweeps r* a dozen times: the pairs are kept, and the density summed
        // in the sweep that keeps them.
        if (options_.keep_neighbour_pairs) {
            hood_.update_with_density(x, m, rho, density_form);
        } else {
            hood_.update(x);
            density(m, rho);
        }
        // MorrisLaplacian: the walls' share of rho* is taken at r(t): the wall rows of the
        // pressure system already carry the wall-normal motion (Neumann data), so the source
        // must not count it again. (ConsistentLaplacian differentiates the correction itself.)
        if constexpr (!Laplacian::consistent) {
            wall_density_part(p, wall_part_now_);
            for (std::size_t i = 0; i < n; ++i)
                if (is_fluid_[i]) rho[i] += wall_part_[i] - wall_part_now_[i];
        }
        set_force_density(rho);
        flag_free_surface(p);
        update_wall_state(hood_, p, options_.sph, std::span<const Scalar>(rho_force_), walls_);
        const auto pressure_start = std::chrono::steady_clock::now();
        solve_pressure(p, S_dt, state.step + 1, state.time);
        last_solve_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - pressure_start).count();
        pressure_gradient(m, P, accel_);
        Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
            if (is_fluid_[i]) v[i] -= S_dt * accel_[i];
        });
        // A fluid particle that has come too close to a wall particle (at r*), or with pair
        // collisions to another fluid particle, loses its approach velocity before the position
        // update (WallContact policy).
        if constexpr (WallContact::enabled)
            last_wall_contacts_ = options_.wall_contact.apply(hood_, std::span<const unsigned char>(is_fluid_), v, options_.sph.dx, wall_contact_,
                                                              std::span<const Scalar>(p[field::mass]));

        // Step 4: r(t+dt) = r(t) + dt/2 (V(t+dt) + V(t)).
        Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
            if (is_fluid_[i]) x[i] = hood_.domain().wrap(vec_type(x_old[i] + Scalar(0.5) * S_dt * (v[i] + v_old[i])));
        });
        if constexpr (Shifting::enabled)
            if (options_.shifting.active()) shift_particles(p, S_dt);
        set_moving_boundary_kinematics(state.time, dt_in, v, /*stage=*/2);
        state.time += dt_in;
        ++state.step;
    }

    /// \brief Computes the summation density and classifies particles; called by the first step.
    /// A state that has already taken steps (one read from a checkpoint) keeps the density it
    /// carries, the rho* of its last step, so that a restarted run continues bit-identically.
    void initialise(state_type& state) {
        auto& p = state.particles;
        detail::check_scene(p, hood_.domain());
        detail::check_phases(p, phase_count_v<Rheology>);
        resize_scratch(p.size());
        hood_.update(p[field::position]);
        hood_.check_coincident(p.size(), static_cast<Scalar>(coincident_fraction * options_.sph.dx));
        if (state.step == 0) density(p[field::mass], p[field::density]);
        initialised_ = true;
    }

private:
    [[nodiscard]] PhaseTable<Rheology> phases() const { return {options_.rheology, options_.sph.rho0}; }

    // rho* by summation: sum_j m_j W_ij with one phase, m_i sum_j W_ij (number density) with several.
    static constexpr auto density_form = multiphase ? Neighbourhood_t::DensityForm::number : Neighbourhood_t::DensityForm::summation;
    void density(std::span<const Scalar> m, std::span<Scalar> rho) const {
        if constexpr (density_form == Neighbourhood_t::DensityForm::number)
            hood_.number_density(m, rho);
        else
            hood_.summation_density(m, rho);
    }

    // The pressure gradient G_i = sum_j (grad_self_weight P_i + grad_weight P_j) grad W_ij and the
    // velocity divergence sum_j div_weight (v_j - v_i).grad W_ij, densities rho_force_. One phase:
    // m_j (P_i/rho_i^2 + P_j/rho_j^2) and m_j/rho_i. Several phases: the same sums written with
    // the number density sigma = rho/rho0_i and the reference volume V0_j = m_j/rho0_j,
    // (V0_j/rho0_i)(P_i/sigma_i^2 + P_j/sigma_j^2) and V0_j/sigma_i (identical for one phase), so a
    // pressure continuous across an interface acts as grad P / rho0_i on either side (a mass-weighted
    // m_j/rho_j^2 would not; the volume forms m_j (P_i + P_j)/(rho_i rho_j), m_j/rho_j, which WCSPH
    // uses, let a still ISPH tank drift at 3e-2 sqrt(gH) even at one density).
    // Weight of P_of in pair (i, j): of = j for grad_weight, of = i for grad_self_weight.
    // (Both with the inverses that set_force_density keeps: a division per pair was the long pole
    // of these sweeps and of the consistent rows' two-ring sums.)
    [[nodiscard]] Scalar pressure_weight(std::span<const Scalar> m, std::size_t i, std::size_t j, std::size_t of) const {
        if constexpr (multiphase)
            return m[j] / (rho0_[j] * rho0_[i]) * inverse_density_squared_[of];
        else
            return m[j] * inverse_density_squared_[of];
    }
    // out_i = G_i P = sum_j (grad_self_weight P_i + grad_weight P_j) grad W_ij for fluid i (the paper's
    // eq. 7 without dt), densities rho_force_, at the neighbour lists' current positions.
    void pressure_gradient(std::span<const Scalar> m, std::span<const Scalar> P, std::vector<vec_type>& out) const {
        out.resize(P.size());
        Neighbourhood_t::parallel_for(P.size(), [&](std::size_t i) {
            vec_type grad = vec_type::Zero();
            if (is_fluid_[i])
                hood_.for_each_neighbour_gradient(i, [&](std::size_t j, const vec_type&, const vec_type& g) {
                    grad += (grad_self_weight(m, i, j) * P[i] + grad_weight(m, i, j) * P[j]) * g;
                });
            out[i] = grad;
        });
    }
    [[nodiscard]] Scalar grad_weight(std::span<const Scalar> m, std::size_t i, std::size_t j) const {
        return pressure_weight(m, i, j, j);
    }
    [[nodiscard]] Scalar grad_self_weight(std::span<const Scalar> m, std::size_t i, std::size_t j) const {
        return pressure_weight(m, i, j, i);
    }
    [[nodiscard]] Scalar div_weight(std::span<const Scalar> m, std::size_t i, std::size_t j) const {
        if constexpr (multiphase)
            return m[j] / rho0_[j] * inverse_density_[i];
        else
            return m[j] * inverse_density_[i];
    }
    // rho_force_: rho for fluid, rho0 for walls; and the inverse of the density measure of the
    // pair weights above and its square (one phase rho, several sigma = rho / rho0).
    void set_force_density(std::span<const Scalar> rho) {
        Neighbourhood_t::parallel_for(rho.size(), [&](std::size_t i) {
            rho_force_[i] = is_fluid_[i] ? rho[i] : rho0_[i];
            const Scalar inverse = multiphase ? rho0_[i] / rho_force_[i] : Scalar(1) / rho_force_[i];
            inverse_density_[i] = inverse;
            inverse_density_squared_[i] = inverse * inverse;
        });
    }

    void resize_scratch(std::size_t n) {
        if (is_fluid_.size() == n && rho_force_.size() == n) return;
        is_fluid_.assign(n, 0);
        rho_force_.assign(n, Scalar(0));
        inverse_density_.assign(n, Scalar(0));
        inverse_density_squared_.assign(n, Scalar(0));
        rho0_.assign(n, Scalar(0));
        accel_.assign(n, vec_type::Zero());
        viscous_velocity_.assign(n, vec_type::Zero());
        divergence_.assign(n, Scalar(0));
        wall_row_scale_.assign(n, Scalar(1));
        grad_self_.assign(n, vec_type::Zero());
        div_self_.assign(n, vec_type::Zero());
        unknown_of_.assign(n, -1);
        wall_released_.assign(n, 0);
        consistent_rows_.assign(n, 0);
        walls_.resize(n);
    }

    // Fluid flags and reference densities (walls: sph.rho0, phase 0's).
    void classify(const particles_type& p) {
        const auto kind = p[field::kind];
        const auto phase = p[field::phase];
        const auto table = phases();
        Neighbourhood_t::parallel_for(p.size(), [&](std::size_t i) {
            is_fluid_[i] = kind[i] == ParticleKind::fluid;
            rho0_[i] = static_cast<Scalar>(is_fluid_[i] ? table.rho0(phase[i]) : options_.sph.rho0);
        });
    }

    // Stage 0: walls at u(t) for the viscous step; 1: u(t + dt/2) while moving; 2: u(t + dt) at the end.
    void set_moving_boundary_kinematics(double t, double dt, std::span<vec_type> v, int stage) {
        for (const auto& body : moving_) {
            const double when = stage == 0 ? t : stage == 1 ? t + 0.5 * dt : t + dt;
            const vec_type u = body.velocity(when);
            const vec_type a = body.acceleration(when, dt);
            for (std::size_t i : body.particles) {
                v[i] = u;
                walls_.acceleration[i] = a;
            }
        }
    }

    void move_boundaries(std::span<vec_type> x, std::span<const vec_type> x_old, double t, double dt) {
        for (const auto& body : moving_) {
            const vec_type u = body.velocity(t + 0.5 * dt);
            for (std::size_t i : body.particles) x[i] = hood_.domain().wrap(vec_type(x_old[i] + static_cast<Scalar>(dt) * u));
        }
    }

    void wall_density_part(const particles_type& p, std::vector<Scalar>& out) const {
        const auto m = p[field::mass];
        out.assign(p.size(), Scalar(0));
        Neighbourhood_t::parallel_for(p.size(), [&](std::size_t i) {
            if (!is_fluid_[i]) return;
            Scalar sum = 0;
            hood_.for_each_neighbour_r2(i, [&](std::size_t j, const vec_type&, Scalar r2) {
                if (!is_fluid_[j]) sum += (multiphase ? m[i] : m[j]) * hood_.W(std::sqrt(r2));
            });
            out[i] = sum;
        });
    }

    void viscous_step(particles_type& p, Scalar dt) {
        const std::size_t n = p.size();
        auto v = p[field::velocity];
        const bool no_slip = options_.sph.wall_slip == WallSlip::no_slip;
        for (std::size_t i = 0; i < n; ++i) {
            viscous_velocity_[i] = is_fluid_[i] ? v[i] : walls_.ghost_velocity[i];
            accel_[i] = vec_type::Zero();
        }
        const auto table = phases();
        const auto phase = p[field::phase];
        auto mu_of = [&](std::size_t i, Scalar gamma_dot) { return table.viscosity(phase[i], gamma_dot); };
        auto pair_sum = [&](std::size_t i, std::size_t j, Scalar mu_i, Scalar mu_j) {
            return interphase_viscosity_sum(mu_i, mu_j, !multiphase || phase[i] == phase[j]);
        };
        auto takes_part = [&](std::size_t j) { return no_slip || is_fluid_[j] != 0; };
        const Scalar eta_sq = options_.sph.eta_sq_factor * options_.sph.h() * options_.sph.h();
        const auto mass = std::span<const Scalar>(p[field::mass]);
        const auto fluid = std::span<const unsigned char>(is_fluid_);
        if constexpr (Viscous::implicit) {
            last_viscous_solve_ = options_.viscous.template advance<Rheology::is_newtonian>(
                hood_, mass, std::span<vec_type>(viscous_velocity_), std::span<const Scalar>(rho_force_), fluid, mu_of, pair_sum,
                takes_part, eta_sq, dt, viscous_scratch_);
            for (std::size_t i = 0; i < n; ++i)
                if (is_fluid_[i]) v[i] = viscous_velocity_[i];
        } else {
            options_.viscous.template add<Rheology::is_newtonian>(hood_, mass, std::span<const vec_type>(viscous_velocity_),
                                                                  std::span<const Scalar>(rho_force_), fluid, mu_of, pair_sum,
                                                                  takes_part, eta_sq, std::span<vec_type>(accel_), viscous_scratch_);
            for (std::size_t i = 0; i < n; ++i)
                if (is_fluid_[i]) v[i] += dt * accel_[i];
        }
    }

    void flag_free_surface(particles_type& p) {
        auto surface = p[field::free_surface];
        const auto rho = p[field::density];
        if constexpr (FreeSurface::needs_position_divergence)
            hood_.position_divergence(p[field::mass], std::span<const Scalar>(rho_force_), std::span<Scalar>(divergence_));
        Neighbourhood_t::parallel_for(p.size(), [&](std::size_t i) {
            surface[i] = is_fluid_[i] && options_.free_surface.template is_surface<Dim>(rho[i] / rho0_[i], divergence_[i]);
        });
    }

    // `step` and `time` (the step's number and start) only name the failure in the message.
    void solve_pressure(particles_type& p, Scalar dt, std::size_t step, double time) {
        const std::size_t n = p.size();
        const auto m = p[field::mass];
        const auto v = p[field::velocity];
        const auto surface = p[field::free_surface];
        auto P = p[field::pressure];
        const Scalar eta_sq = options_.sph.eta_sq_factor * options_.sph.h() * options_.sph.h();

        // Which fluid rows use the consistent operator: all of them, or (only_near_surface) the
        // band seeds (flagged particles at or next to a truncated support, ConsistentLaplacian::
        // band_divergence) and those with a seed in reach; the rest use Morris's.
        for (std::size_t i = 0; i < n; ++i) consistent_rows_[i] = 0;
        if constexpr (Laplacian::consistent) {
            const bool band_only = options_.laplacian.only_near_surface;
            const auto band_limit = static_cast<Scalar>(options_.laplacian.band_divergence * Dim);
            // truncated_: flagged with a truncated support; band_seed_: flagged and truncated or next to a truncated one.
            truncated_.assign(n, 0);
            band_seed_.assign(n, 0);
            if (band_only) {
                const std::span<const Scalar> rho_star(rho_force_);
                Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
                    if (!is_fluid_[i] || !surface[i]) return;
                    truncated_[i] = band_limit <= Scalar(0) || hood_.position_divergence_at(m, rho_star, i) < band_limit;
                });
                Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
                    if (!is_fluid_[i] || !surface[i]) return;
                    bool seed = truncated_[i] != 0;
                    if (!seed)
                        hood_.for_each_neighbour_r2(i, [&](std::size_t j, const vec_type&, Scalar) {
                            if (truncated_[j]) seed = true;
                        });
                    band_seed_[i] = seed;
                });
            }
            Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
                if (!is_fluid_[i]) return;
                bool near = !band_only || band_seed_[i] != 0;
                if (!near)
                    hood_.for_each_neighbour_r2(i, [&](std::size_t j, const vec_type&, Scalar) {
                        if (band_seed_[j]) near = true;
                    });
                consistent_rows_[i] = near;
            });
            flag_droplets();
        }
        if constexpr (Source::needs_velocity_divergence) {
            // MorrisLaplacian: a wall enters div V** with u_w(t) + g dt, because the wall rows'
            // Neumann data rho (g - a_w).n already remove the normal velocity that the body force
            // gave the fluid in this step; the source must see only the fluid's motion relative to
            // the wall at time t. ConsistentLaplacian: the correction itself is differentiated, so
            // walls enter with their own velocity and the wall rows only extend the pressure.
            const auto v_then = p[field::velocity_old];
            const vec_type gravity_dt = dt * options_.sph.gravity;
            Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
                if (!is_fluid_[i]) return;
                Scalar div = 0;
                const bool consistent = consistent_rows_[i] != 0;
                hood_.for_each_neighbour_gradient(i, [&](std::size_t j, const vec_type&, const vec_type& g) {
                    const vec_type vj = is_fluid_[j] || consistent ? v[j] : vec_type(v_then[j] + gravity_dt);
                    div -= div_weight(m, i, j) * (v[i] - vj).dot(g);
                });
                divergence_[i] = div;
            });
        }
        // Unknowns: fluid off the free surface, and walls with fluid in reach. MorrisLaplacian: a
        // wall cannot pull on the fluid, so a wall whose pressure comes out negative (above the
        // free surface, where the extrapolation P_f - rho g dy goes below the ambient 0) is set
        // to P = 0 and the system solved again (an active set; two rounds suffice in practice).
        // ConsistentLaplacian: no release; the projection itself keeps fluid out of the walls,
        // and a released wall (mass without pressure) pushes corner particles off the side walls.
        for (std::size_t i = 0; i < n; ++i) wall_released_[i] = 0;
        if constexpr (Laplacian::consistent) {
            // G_i = P_i c_i + sum_k grad_weight(i,k) P_k grad W_ik with c_i = sum_k grad_self_weight(i,k) grad W_ik,
            // and div_i(u) = d_i . u_i - sum_j div_weight(i,j) grad W_ij . u_j with d_i = sum_j div_weight(i,j) grad W_ij.
            Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
                vec_type c = vec_type::Zero(), d = vec_type::Zero();
                if (is_fluid_[i])
                    hood_.for_each_neighbour_gradient(i, [&](std::size_t j, const vec_type&, const vec_type& g) {
                        c += grad_self_weight(m, i, j) * g;
                        d += div_weight(m, i, j) * g;
                    });
                grad_self_[i] = c;
                div_self_[i] = d;
            });
        }
        // A wall row, P_w - sum_f (W_wf / sum W) P_f = its hydrostatic term, is multiplied by the
        // diagonal that a Morris row would have at the wall particle (the same sum as the fluid
        // rows', over its neighbours): the solution is the same, but the wall rows then weigh as
        // much as the fluid rows in the relative residual and in the multigrid's coarse operators.
        // Unscaled (diagonal 1, against the fluid rows' mean 24 at dx = 0.01 m and 99 at 0.005 m,
        // cubic spline: it grows as 1/h^2), the Galerkin products all but ignored the wall rows:
        // on the cubic-spline dam break at a/dx = 200 (81,209 unknowns) SurfaceBlockAMG's V-cycle
        // multiplied the residual by 89 and GMRES did not converge in 2000 applications; scaled,
        // it took 7 (a/dx = 100: 6 against 8; docs/isph_status.md, session 26).
        Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
            if (is_fluid_[i] || !(walls_.weight_sum[i] > Scalar(0))) return;
            Scalar diag = 0;
            hood_.for_each_neighbour_gradient(i, [&](std::size_t j, const vec_type& rij, const vec_type& g) {
                diag += morris_weight(m, i, j, rij, g, eta_sq);
            });
            wall_row_scale_[i] = diag > Scalar(0) && std::isfinite(diag) ? diag : Scalar(1);
        });
        vector_x b, x;
        for (int round = 0;; ++round) {
            particle_of_.resize(n);
            std::size_t unknowns = 0;
            for (std::size_t i = 0; i < n; ++i) {
                // Morris: P = 0 (Dirichlet) on the flagged surface. Consistent: every fluid
                // particle but a splash droplet's is an unknown; the empty side of a truncated
                // support acts as P = 0 through the symmetric gradient, and the flags only steer
                // shifting and output.
                const bool dirichlet = Laplacian::consistent ? droplet_[i] != 0 : surface[i] != 0;
                const bool unknown = is_fluid_[i] ? !dirichlet : (walls_.weight_sum[i] > Scalar(0) && !wall_released_[i]);
                unknown_of_[i] = unknown ? static_cast<std::ptrdiff_t>(unknowns) : -1;
                particle_of_[unknowns] = i;  // (written always, kept where unknowns advances: no call per particle)
                unknowns += unknown;
            }
            particle_of_.resize(unknowns);
            const std::size_t nu = unknowns;
            // Without a free surface (a periodic channel, a full closed box) pressure is defined
            // up to a constant: the first fluid unknown is then pinned at P = 0.
            bool anchored = false;
            std::size_t pinned = nu;
            for (std::size_t k = 0; k < nu; ++k) {
                const std::size_t i = particle_of_[k];
                if (is_fluid_[i] && pinned == nu) pinned = k;
                if (consistent_rows_[i]) anchored = true;
            }
            for (std::size_t i = 0; i < n && !anchored; ++i) anchored = is_fluid_[i] && unknown_of_[i] < 0;
            if (anchored) pinned = nu;
            b.resize(static_cast<Eigen::Index>(nu));
            x.resize(static_cast<Eigen::Index>(nu));
            Neighbourhood_t::parallel_for(nu, [&](std::size_t k) {
                const std::size_t i = particle_of_[k];
                b[static_cast<Eigen::Index>(k)] = k == pinned ? Scalar(0)
                                                  : is_fluid_[i] ? -options_.source(rho_force_[i], rho0_[i], divergence_[i], dt)
                                                                 : wall_row_scale_[i] * walls_.hydrostatic[i];
                x[static_cast<Eigen::Index>(k)] = P[i];
            });
            // Pinned (closed) systems: the Neumann problem has a solution only if the fluid's
            // source integrates to zero; a uniform compression (masses that do not match the
            // kernel's lattice sum, e.g. Wendland C2 at h/dx = 1.3: rho* = 1.0105 rho0) cannot
            // be relieved in a closed box, and left in the source it drains into the pinned
            // particle (rho 1200 within 45 steps). Its volume-weighted mean is removed.
            if (pinned < nu) remove_mean_source(m, b, pinned);
            if constexpr (Laplacian::consistent) build_gradient_rows(m);
            // Row k: fluid -> -(PPE Laplacian); wall -> s_w (P_w - sum_f (W_wf / sum W) P_f), s_w its scale.
            auto row = [&](std::size_t k, auto&& emit) {
                const std::size_t i = particle_of_[k];
                if (k == pinned) {
                    emit(k, Scalar(1));
                    return;
                }
                if constexpr (Laplacian::consistent) {
                    if (consistent_rows_[i]) {
                        consistent_row(p, i, emit);
                        return;
                    }
                }
                if (is_fluid_[i]) {
                    Scalar diag = 0;
                    hood_.for_each_neighbour_gradient(i, [&](std::size_t j, const vec_type& rij, const vec_type& g) {
                        const Scalar a = morris_weight(m, i, j, rij, g, eta_sq);
                        diag += a;
                        if (unknown_of_[j] >= 0) emit(static_cast<std::size_t>(unknown_of_[j]), -a);
                    });
                    emit(k, diag);
                } else {
                    const Scalar scale = wall_row_scale_[i];
                    emit(k, scale);
                    const Scalar inv = scale / walls_.weight_sum[i];
                    hood_.for_each_neighbour_r2(i, [&](std::size_t f, const vec_type&, Scalar r2) {
                        if (is_fluid_[f] && unknown_of_[f] >= 0)
                            emit(static_cast<std::size_t>(unknown_of_[f]), -hood_.W(std::sqrt(r2)) * inv);
                    });
                }
            };
            const int previous_iterations = round == 0 ? 0 : last_solve_.iterations;
            // Unknown k's place in the last solve, through its particle, so that a multigrid
            // hierarchy can be kept (restart_alignment: none is kept into a step that starts at
            // a multiple of it; a later round of this step continues this step's first).
            continuity_.clear();
            if (previous_unknown_of_.size() == n && (round > 0 || (step - 1) % restart_alignment() != 0)) {
                continuity_.resize(nu);
                Neighbourhood_t::parallel_for(nu, [&](std::size_t k) { continuity_[k] = static_cast<int>(previous_unknown_of_[particle_of_[k]]); });
            }
            if constexpr (requires { options_.pressure.template solve<ppe_scalar>(nu, row, b, x, std::span<const int>(continuity_)); })
                last_solve_ = options_.pressure.template solve<ppe_scalar>(nu, row, b, x, std::span<const int>(continuity_));
            else
                last_solve_ = options_.pressure.template solve<ppe_scalar>(nu, row, b, x);
            previous_unknown_of_ = unknown_of_;
            last_solve_.iterations += previous_iterations;
            if (!last_solve_.converged) {
                std::string worst;
                if (last_solve_.worst_unknown >= 0) {
                    const std::size_t i = particle_of_[static_cast<std::size_t>(last_solve_.worst_unknown)];
                    worst = "; largest residual at particle " + std::to_string(i) + " (" + (is_fluid_[i] ? "fluid" : "wall") +
                            ") at " + Domain<Dim, Scalar>::format(p[field::position][i]);
                }
                throw numerical_failure("shoal: the pressure Poisson equation did not converge in step " + std::to_string(step) +
                                        " from t = " + detail::to_text(time) + " s: " + std::to_string(last_solve_.iterations) +
                                        " iterations, relative residual " + detail::to_text(last_solve_.residual) + " (" +
                                        std::to_string(nu) + " unknowns)" + worst);
            }
            bool released = false;
            for (std::size_t k = 0; k < nu; ++k) {
                const std::size_t i = particle_of_[k];
                if (!Laplacian::consistent && !is_fluid_[i] && x[static_cast<Eigen::Index>(k)] < Scalar(0)) {
                    wall_released_[i] = 1;
                    released = true;
                }
            }
            if (!released || round == 3) break;
            Neighbourhood_t::parallel_for(nu, [&](std::size_t k) { P[particle_of_[k]] = static_cast<Scalar>(x[static_cast<Eigen::Index>(k)]); });
        }
        Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
            P[i] = unknown_of_[i] >= 0 ? static_cast<Scalar>(x[static_cast<Eigen::Index>(unknown_of_[i])]) : Scalar(0);
        });
    }

    // ConsistentLaplacian::droplet_size: a cluster of fluid particles closed under the kernel
    // support (no other fluid and no wall in reach of any member) with fewer than droplet_size
    // members is a splash droplet: droplet_ = 1, P = 0. Its members have fewer than droplet_size - 1
    // neighbours each (`Neighbourhood::neighbour_count`, from the kept pairs), so only such
    // particles seed a search, and one with more ends it: the bulk costs nothing. A droplet need
    // not be flagged as free surface: a clump of four particles 0.3 dx apart in a splash (dam
    // break, dx = 0.02 m, t = 0.83 s) has more than the reference density, and its 4 x 4 block
    // was singular to round-off (the sparse LU's solutions reached 1e20). Serial, in particle
    // order: deterministic.
    void flag_droplets() {
        const std::size_t n = is_fluid_.size();
        droplet_.assign(n, 0);
        const auto limit = static_cast<std::size_t>(options_.laplacian.droplet_size);
        auto small = [&](std::size_t i) { return is_fluid_[i] && hood_.neighbour_count(i) + 1 < limit; };
        auto& cluster = droplet_cluster_;
        for (std::size_t seed = 0; seed < n; ++seed) {
            if (!small(seed) || droplet_[seed]) continue;
            cluster.assign(1, seed);
            bool closed = true;
            for (std::size_t k = 0; k < cluster.size() && closed; ++k)
                hood_.for_each_neighbour_r2(cluster[k], [&](std::size_t j, const vec_type&, Scalar) {
                    if (!closed || std::find(cluster.begin(), cluster.end(), j) != cluster.end()) return;
                    if (!small(j) || cluster.size() + 1 >= limit) {
                        closed = false;
                        return;
                    }
                    cluster.push_back(j);
                });
            if (closed && cluster.size() < limit)
                for (std::size_t i : cluster) droplet_[i] = 1;
        }
        const int sparse = options_.laplacian.splash_neighbours;
        for (std::size_t i = 0; i < n; ++i)
            if (is_fluid_[i] && static_cast<int>(hood_.neighbour_count(i)) <= sparse) droplet_[i] = 1;
    }

    // b_k -= sum_f V_f b_f / sum_f V_f over the fluid unknowns but the pinned one (V_f = m_f / rho*_f).
    void remove_mean_source(std::span<const Scalar> m, vector_x& b, std::size_t pinned) const {
        double volume = 0, integral = 0;
        for (std::size_t k = 0; k < particle_of_.size(); ++k) {
            const std::size_t i = particle_of_[k];
            if (k == pinned || !is_fluid_[i]) continue;
            const double V = static_cast<double>(m[i]) / static_cast<double>(rho_force_[i]);
            volume += V;
            integral += V * b[static_cast<Eigen::Index>(k)];
        }
        if (volume <= 0) return;
        const double mean = integral / volume;
        for (std::size_t k = 0; k < particle_of_.size(); ++k)
            if (k != pinned && is_fluid_[particle_of_[k]]) b[static_cast<Eigen::Index>(k)] -= mean;
    }

    // The Morris-Laplacian pair coefficient (times r_ij.grad W_ij < 0 it is positive): -8 m_j/(rho_i+rho_j)^2
    // with one phase; with several, in number densities (see grad_weight), -8 V0_j/(sigma_i+sigma_j)^2
    // times 2/(rho0_i + rho0_j), the inverse of the pair's mean reference density. A wall particle
    // extends the fluid it bounds, so in the pair mean it takes fluid i's rho0 (its own volume
    // V0_j stays): with the walls' phase-0 density, sand (2000) on a floor saw a pair density of
    // 1500 and its bottom rows came out up to 1.8 % of the bottom pressure too high.
    // As a numerator and a denominator, so that a pair weight takes one division.
    [[nodiscard]] std::pair<Scalar, Scalar> morris_fraction(std::span<const Scalar> m, std::size_t i, std::size_t j) const {
        if constexpr (multiphase) {
            const Scalar ss = rho_force_[i] / rho0_[i] + rho_force_[j] / rho0_[j];
            const Scalar rho0_pair = is_fluid_[j] ? rho0_[j] : rho0_[i];
            return {-Scalar(16) * m[j], rho0_[j] * ss * ss * (rho0_[i] + rho0_pair)};
        } else {
            const Scalar rs = rho_force_[i] + rho_force_[j];
            return {-Scalar(8) * m[j], rs * rs};
        }
    }

    // Pair (i, j)'s term of a Morris row, > 0: the diagonal's share, and minus the entry of column j.
    // One division and no square root (r_ij^2 from r_ij): they were the row loop's long pole.
    [[nodiscard]] Scalar morris_weight(std::span<const Scalar> m, std::size_t i, std::size_t j, const vec_type& rij, const vec_type& g,
                                       Scalar eta_sq) const {
        const auto [numerator, denominator] = morris_fraction(m, i, j);
        return numerator * rij.dot(g) / (denominator * (rij.squaredNorm() + eta_sq));
    }

    // The gradient rows that consistent rows read: for each fluid particle i with a consistent row
    // or in reach of one, the coefficients grad_weight(i, k) grad W_ik of G_i's unknowns P_k (k
    // != i; columns of known pressure left out), from the kept pairs. A two-ring row reads about
    // 20 of them, so each is built once here rather than once per row that reads it (dam break,
    // cubic spline, a/dx = 100, one thread: the consistent rows took 1.9 ms of a 38 ms step;
    // docs/benchmarks.md, session 30).
    void build_gradient_rows(std::span<const Scalar> m) {
        const std::size_t n = unknown_of_.size();
        auto& start = gradient_row_start_;  // row i's length in start[i + 1] first, then the row starts
        start.assign(n + 1, 0);
        Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
            if (!is_fluid_[i]) return;
            bool needed = consistent_rows_[i] != 0;
            if (!needed)
                hood_.for_each_neighbour_r2(i, [&](std::size_t j, const vec_type&, Scalar) { needed = needed || consistent_rows_[j] != 0; });
            if (!needed) return;
            hood_.for_each_neighbour_r2(i, [&](std::size_t k, const vec_type&, Scalar) { start[i + 1] += unknown_of_[k] >= 0; });
        });
        for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
        gradient_column_.resize(start[n]);
        gradient_coefficient_.resize(start[n]);
        Neighbourhood_t::parallel_for(n, [&](std::size_t i) {
            if (start[i] == start[i + 1]) return;
            std::size_t at = start[i];
            hood_.for_each_neighbour_gradient(i, [&](std::size_t k, const vec_type&, const vec_type& g) {
                if (unknown_of_[k] < 0) return;
                gradient_column_[at] = static_cast<std::uint32_t>(k);
                gradient_coefficient_[at] = grad_weight(m, i, k) * g;
                ++at;
            });
        });
    }
    // f(k, c) over the gradient row of particle i (built by build_gradient_rows).
    template <class F>
    void for_each_in_gradient_row(std::size_t i, F&& f) const {
        for (std::size_t at = gradient_row_start_[i], end = gradient_row_start_[i + 1]; at < end; ++at) f(gradient_column_[at], gradient_coefficient_[at]);
    }

    // Row of -div(G) at fluid particle i (ConsistentLaplacian), G_j = 0 on walls; entries on
    // the same column are merged before they are emitted (a per-thread dense accumulator).
    template <class Emit>
    void consistent_row(const particles_type& p, std::size_t i, Emit&& emit) const {
        thread_local std::vector<Scalar> acc;
        thread_local std::vector<std::size_t> touched;
        const std::size_t n = p.size();
        if (acc.size() < n) acc.assign(n, Scalar(0));
        touched.clear();
        const auto m = p[field::mass];
        auto add = [&](std::size_t col, Scalar value) {
            if (acc[col] == Scalar(0)) touched.push_back(col);
            acc[col] += value;
            if (acc[col] == Scalar(0)) acc[col] = std::numeric_limits<Scalar>::min();  // keep it listed
        };
        auto add_if_unknown = [&](std::size_t col, Scalar value) {
            if (unknown_of_[col] >= 0) add(col, value);  // known pressure (free surface, released wall): P = 0
        };
        const auto lambda = static_cast<Scalar>(options_.laplacian.morris_blend);
        if (lambda > Scalar(0)) {
            const Scalar eta_sq = options_.sph.eta_sq_factor * options_.sph.h() * options_.sph.h();
            hood_.for_each_neighbour_gradient(i, [&](std::size_t j, const vec_type& rij, const vec_type& g) {
                const Scalar a = lambda * morris_weight(m, i, j, rij, g, eta_sq);
                add_if_unknown(i, a);
                add_if_unknown(j, -a);
            });
        }
        const Scalar weight = Scalar(1) - lambda;
        const vec_type d_i = weight * div_self_[i];
        // d_i . G_i
        add_if_unknown(i, d_i.dot(grad_self_[i]));
        for_each_in_gradient_row(i, [&](std::size_t k, const vec_type& c) { add(k, d_i.dot(c)); });
        // -sum_j div_weight(i,j) grad W_ij . G_j over moving (fluid) neighbours j
        hood_.for_each_neighbour_gradient(i, [&](std::size_t j, const vec_type&, const vec_type& gij) {
            if (!is_fluid_[j]) return;
            const vec_type w = weight * div_weight(m, i, j) * gij;
            add_if_unknown(j, -w.dot(grad_self_[j]));
            for_each_in_gradient_row(j, [&](std::size_t k, const vec_type& c) { add(k, -w.dot(c)); });
        });
        std::sort(touched.begin(), touched.end());
        for (std::size_t col : touched) {
            emit(static_cast<std::size_t>(unknown_of_[col]), acc[col]);
            acc[col] = Scalar(0);
        }
    }

    void shift_particles(particles_type& p, Scalar dt) {
        auto x = p[field::position];
        const auto v = p[field::velocity_old];
        const auto m = p[field::mass];
        const auto surface = p[field::free_surface];
        const Scalar h = hood_.h(), dx = options_.sph.dx;
        const Scalar w_dx = hood_.kernel().W(dx, h);
        const auto R = static_cast<Scalar>(options_.shifting.tensile);
        Neighbourhood_t::parallel_for(p.size(), [&](std::size_t i) {
            if (!is_fluid_[i]) return;
            vec_type grad_c = vec_type::Zero();
            hood_.for_each_neighbour(i, [&](std::size_t j, const vec_type&, Scalar r, const vec_type& g) {
                const Scalar ratio = hood_.W(r) / w_dx;
                grad_c += m[j] / rho_force_[j] * (Scalar(1) + R * ratio * ratio * ratio * ratio) * g;
            });
            accel_[i] = options_.shifting.shift(grad_c, h, v[i].norm(), dt, dx, surface[i] != 0);
        });
        for (std::size_t i = 0; i < p.size(); ++i)
            if (is_fluid_[i]) x[i] = hood_.domain().wrap(vec_type(x[i] + accel_[i]));
    }

    Options options_;
    Neighbourhood_t hood_;
    std::vector<MovingBoundary<Dim, Scalar>> moving_;
    WallState<Dim, Scalar> walls_;
    SolveReport last_solve_, last_viscous_solve_;
    bool initialised_ = false;
    std::vector<unsigned char> is_fluid_;
    std::vector<Scalar> rho_force_, rho0_, divergence_, wall_part_, wall_part_now_, wall_row_scale_;
    std::vector<Scalar> inverse_density_, inverse_density_squared_;  // see set_force_density
    // The gradient rows of build_gradient_rows: particle i's are [start[i], start[i + 1]).
    std::vector<std::size_t> gradient_row_start_;
    std::vector<std::uint32_t> gradient_column_;
    std::vector<vec_type> gradient_coefficient_;
    std::vector<vec_type> accel_, viscous_velocity_, grad_self_, div_self_;
    ViscousScratch<Scalar, Dim> viscous_scratch_;
    std::vector<std::ptrdiff_t> unknown_of_;
    std::vector<std::ptrdiff_t> previous_unknown_of_;  // unknown_of_ of the last pressure solve (empty before the first)
    std::vector<int> continuity_;                      // per unknown, its index in the last solve (see solve_pressure)
    std::vector<unsigned char> wall_released_, consistent_rows_, truncated_, band_seed_, droplet_, wall_contact_;
    std::size_t last_wall_contacts_ = 0;
    std::vector<std::size_t> droplet_cluster_;
    std::vector<std::size_t> particle_of_;
};

/// \brief Free-surface flags of ConsistentISPH: the density ratio (the paper's rho*/rho0 < 0.98)
/// with one phase; the position divergence with several, because next to a sand-water interface
/// the number density dips to 0.98 and a density-ratio flag there switched on consistent PPE rows
/// in the interior, which seeded 4-5 % pressure noise (docs/two_phase.md). With one phase the
/// density ratio is the better of the two (hydrostatic tank: late speed 8.9e-4 against 1.1e-3
/// sqrt(gH); the standing Bingham column: the geometric flags let it slump by more than dx).
template <class Rheology>
using ConsistentSurface = std::conditional_t<(phase_count_v<Rheology> > 1), PositionDivergenceSurface, DensityRatioSurface>;

/// \brief The composition validated on the still tank (docs/isph_status.md): the consistent
/// operator near the free surface with Morris's elsewhere, the stabilised source, the surface
/// flags above, the quintic spline (with the cubic spline the square starting lattice
/// collapses under load within about 0.5 s; see the status page) and the Morris viscous form
/// (the paper's stress divergence leaves odd-even velocity modes undamped). The pressure system is
/// solved with `SurfaceBlockAMG` (pressure/multigrid.hpp), built for its two-ring rows,
/// by default (`PressureSolver`; in 3D `SurfaceRowsAMG`, whose exact block leaves the rows'
/// neighbours out), with GMRES, which needs fewer applications of it than BiCGSTAB
/// (pressure/eigen_solver.hpp). `WallCollision` (boundary/wall_contact.hpp) keeps fast fluid
/// out of the wall particles: without it, a dam break's run-up ends inside the far wall's first
/// particle layer and the pressure rows there lose their consistency (docs/isph_status.md).
/// `Shifting`: NoShifting by default (every validation figure); FickianShifting is experimental
/// (on the dam break it stops the splash clumping but lets the fluid expand; what the dam break
/// at dx = 0.01 m uses instead is `WallCollision::pair_clearance`; docs/isph_status.md, session 18).
template <int Dim, class Scalar = double, template <int, class> class KernelT = QuinticSpline, class Rheology = Newtonian,
          class Viscous = MorrisViscosity,
          class PressureSolver = std::conditional_t<Dim == 3, RestartedGMRES<SurfaceRowsAMG>, RestartedGMRES<SurfaceBlockAMG>>,
          class WallContact = WallCollision, class Shifting = NoShifting>
using ConsistentISPH = ThreeStepISPH<Dim, Scalar, KernelT, CellList, Rheology, PressureSolver, Viscous,
                                     StabilisedSource, ConsistentSurface<Rheology>, Shifting, ConsistentLaplacian, WallContact>;

}  // namespace shoal
