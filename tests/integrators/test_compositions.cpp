// Solvers composed by name (integrators/composition.hpp, isph_compositions.hpp): a derived
// composition changes the policy it restates and nothing else; selectors follow the derived
// composition's choices; every shipped policy satisfies its family's concept and a policy of
// the wrong family does not (the static_assert where a solver is composed then names it).
#include <catch2/catch.hpp>

#include <array>
#include <type_traits>

#include "shoal/boundary/concepts.hpp"
#include "shoal/integrators/concepts.hpp"
#include "shoal/integrators/three_step_isph.hpp"
#include "shoal/integrators/wcsph.hpp"
#include "shoal/kernels/wendland.hpp"
#include "shoal/operators/concepts.hpp"
#include "shoal/pressure/concepts.hpp"
#include "shoal/pressure/jacobi_relaxation.hpp"
#include "shoal/rheology/cross.hpp"
#include "shoal/rheology/frictional_yield.hpp"
#include "shoal/scenes/lattice.hpp"
#include "shoal/scenes/beach_flume.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_compositions {

using shoal::ThreeStepISPH;

struct Shifted : shoal::isph::Consistent {
    using shifting = shoal::FickianShifting;
};
struct Beach : shoal::isph::Consistent {
    using rheology = shoal::WaterSand;
};
struct CubicBeach : Beach {
    template <int D, class S>
    using kernel = shoal::CubicSpline<D, S>;
};

// The library's default is the validated composition.
static_assert(std::is_same_v<ThreeStepISPH<2>, shoal::ConsistentISPH<2>>);
static_assert(std::is_same_v<ThreeStepISPH<2>::laplacian_type, shoal::ConsistentLaplacian>);
static_assert(std::is_same_v<shoal::PaperISPH<2>::laplacian_type, shoal::MorrisLaplacian>);
static_assert(std::is_same_v<shoal::PaperISPH<2>::kernel_type, shoal::CubicSpline<2, double>>);

// One policy restated, the others kept.
using S = ThreeStepISPH<2, double, Shifted>;
static_assert(std::is_same_v<S::shifting_type, shoal::FickianShifting>);
static_assert(std::is_same_v<S::kernel_type, ThreeStepISPH<2>::kernel_type>);
static_assert(std::is_same_v<S::laplacian_type, ThreeStepISPH<2>::laplacian_type>);
static_assert(std::is_same_v<S::pressure_solver_type, ThreeStepISPH<2>::pressure_solver_type>);
static_assert(std::is_same_v<S::wall_contact_type, shoal::WallCollision>);
static_assert(std::is_same_v<ThreeStepISPH<2, double, CubicBeach>::kernel_type, shoal::CubicSpline<2, double>>);
static_assert(std::is_same_v<ThreeStepISPH<2, double, CubicBeach>::rheology_type, shoal::WaterSand>);

// Selectors follow the derived composition: the surface test by the number of phases, the
// pressure solver by the dimension.
static_assert(std::is_same_v<ThreeStepISPH<2>::free_surface_type, shoal::DensityRatioSurface>);
static_assert(std::is_same_v<ThreeStepISPH<2, double, Beach>::free_surface_type, shoal::PositionDivergenceSurface>);
static_assert(std::is_same_v<ThreeStepISPH<2>::pressure_solver_type, shoal::RestartedGMRES<shoal::SurfaceBlockAMG>>);
static_assert(std::is_same_v<ThreeStepISPH<3>::pressure_solver_type, shoal::RestartedGMRES<shoal::SurfaceRowsAMG>>);
static_assert(std::is_same_v<shoal::WCSPH<2, double, shoal::WithKernel<shoal::wcsph::Standard, shoal::WendlandC2>>::kernel_type,
                             shoal::WendlandC2<2, double>>);

// Every shipped policy satisfies its concept...
static_assert(shoal::PressureSolver<shoal::EigenBiCGSTAB<>> && shoal::PressureSolver<shoal::EigenBiCGSTAB<Eigen::IncompleteLUT>> &&
              shoal::PressureSolver<shoal::RestartedGMRES<shoal::SurfaceBlockAMG>> && shoal::PressureSolver<shoal::JacobiRelaxation>);
static_assert(shoal::PressureSource<shoal::DensityInvariantSource> && shoal::PressureSource<shoal::DivergenceFreeSource> &&
              shoal::PressureSource<shoal::StabilisedSource> && shoal::PressureSource<shoal::StartingDensitySource>);
// isph::Waves measures the density against each particle's starting density, which it carries.
static_assert(std::is_same_v<ThreeStepISPH<2, double, shoal::isph::Waves>::source_type, shoal::StartingDensitySource>);
static_assert(ThreeStepISPH<2, double, shoal::isph::Waves>::particles_type::template has<shoal::field::StartingDensity>() &&
              !ThreeStepISPH<2>::particles_type::template has<shoal::field::StartingDensity>());
static_assert(shoal::PpeLaplacian<shoal::MorrisLaplacian> && shoal::PpeLaplacian<shoal::ConsistentLaplacian>);
static_assert(shoal::FreeSurfaceDetection<shoal::DensityRatioSurface> && shoal::FreeSurfaceDetection<shoal::PositionDivergenceSurface> &&
              shoal::FreeSurfaceDetection<shoal::NoFreeSurface>);
static_assert(shoal::WallContactPolicy<shoal::NoWallContact> && shoal::WallContactPolicy<shoal::WallCollision>);
static_assert(shoal::ViscousOperator<shoal::MorrisViscosity> && shoal::ViscousOperator<shoal::StressDivergence> &&
              shoal::ViscousOperator<shoal::ImplicitMorrisViscosity>);
static_assert(shoal::ParticleShifting<shoal::NoShifting> && shoal::ParticleShifting<shoal::FickianShifting>);
static_assert(shoal::SolverRheology<shoal::Newtonian> && shoal::SolverRheology<shoal::WaterSand> && shoal::SolverRheology<shoal::Cross>);
static_assert(shoal::Integrator<ThreeStepISPH<2>> && shoal::Integrator<ThreeStepISPH<3>> && shoal::Integrator<shoal::PaperISPH<2, float>> &&
              shoal::Integrator<shoal::WCSPH<2>> && shoal::Integrator<shoal::WCSPH<3, float>>);

// ...and a policy of another family does not.
static_assert(!shoal::PressureSolver<shoal::MorrisLaplacian> && !shoal::PressureSolver<shoal::Newtonian>);
static_assert(!shoal::PressureSource<shoal::DensityRatioSurface>);
static_assert(!shoal::PpeLaplacian<shoal::StabilisedSource>);
static_assert(!shoal::FreeSurfaceDetection<shoal::ConsistentLaplacian>);
static_assert(!shoal::ViscousOperator<shoal::Newtonian>);
static_assert(!shoal::ParticleShifting<shoal::MorrisViscosity>);
static_assert(!shoal::SolverRheology<shoal::MorrisViscosity>);
static_assert(!shoal::Integrator<shoal::Newtonian> && !shoal::Integrator<shoal::CubicSpline<2, double>>);

TEST_CASE("The stabilised sources act against compression by rho0 and against expansion only by the starting density", "[composition]") {
    // s = div/dt + gamma e / (rho0 dt^2); rho0 = 1000, dt = 0.01, gamma = 0.01, div = 0.5 (div/dt = 50).
    const shoal::StabilisedSource compression_only;
    const shoal::StartingDensitySource starting;
    constexpr double rho0 = 1000, dt = 0.01, div = 0.5, scale = 0.01 / (rho0 * dt * dt);
    // compressed: both act against rho0
    CHECK(compression_only(1002.0, rho0, 990.0, div, dt) == Approx(50 - 2 * scale));
    CHECK(starting(1002.0, rho0, 990.0, div, dt) == Approx(50 - 2 * scale));
    // between the starting density (a particle under the surface, 990) and rho0: neither acts
    CHECK(compression_only(995.0, rho0, 990.0, div, dt) == Approx(50));
    CHECK(starting(995.0, rho0, 990.0, div, dt) == Approx(50));
    // expanded below its starting density: only the starting-density source pulls it back
    CHECK(compression_only(985.0, rho0, 990.0, div, dt) == Approx(50));
    CHECK(starting(985.0, rho0, 990.0, div, dt) == Approx(50 + 5 * scale));
    // an interior particle (rho_start = rho0) is held both ways
    CHECK(starting(997.0, rho0, rho0, div, dt) == Approx(50 + 3 * scale));
}

TEST_CASE("A composition that restates one policy builds a solver that runs with it", "[composition]") {
    // The derived composition's shifting is active from its options; everything else is the validated solver's.
    using Solver = ThreeStepISPH<2, double, Shifted>;
    Solver::Options o;
    o.shifting.coefficient = 0.5;
    CHECK(o.shifting.active());
    CHECK_NOTHROW(o.validate());
    CHECK(std::string(Solver::name) == "isph");
    CHECK(Solver::Options{}.laplacian.only_near_surface == ThreeStepISPH<2>::Options{}.laplacian.only_near_surface);
}

namespace {
// A still dry sand block (frictional yield law) in a box: 20 steps of either solver.
template <class Solver>
void still_sand_block() {
    using V = shoal::Vec<double, 2>;
    constexpr double dx = 0.02, rho = 1600;
    typename Solver::Options o;
    o.sph.dx = dx;
    o.sph.rho0 = rho;
    if constexpr (requires { o.max_velocity; }) {
        o.max_velocity = 2.0;
        if constexpr (!decltype(o.viscous)::implicit)
            o.rheology.regularisation.factor = 1e3;  // WCSPH's explicit viscous step: a cap of 1e3 mu_B keeps dt affordable
    }
    typename Solver::state_type state;
    auto& p = state.particles;
    const double mass = shoal::lattice_mass<typename Solver::kernel_type>(dx, o.sph.h(), rho);
    const std::size_t fluid = shoal::add_fluid_block(p, V(0, 0), V(0.2, 0.1), dx, rho, 0, mass);
    for (std::size_t i = 0; i < fluid; ++i) p[shoal::field::pressure][i] = rho * 9.81 * (0.1 - p[shoal::field::position][i][1]);
    shoal::add_wall_box(p, V(0, 0), V(0.2, 0.15), dx, shoal::wall_layers_for<typename Solver::kernel_type>(o.sph.h_over_dx), rho, true, mass);
    Solver solver(o);
    for (int k = 0; k < 20; ++k) solver.step(state, std::min(solver.limits(state).smallest(), 1e-3));
    double fastest = 0;
    for (std::size_t i = 0; i < fluid; ++i) {
        REQUIRE(p[shoal::field::position][i].allFinite());
        fastest = std::max(fastest, static_cast<double>(p[shoal::field::velocity][i].norm()));
    }
    CHECK(fastest < 0.05);  // a still block stays still (g dt over the 20 steps is 0.2 m/s)
}
}  // namespace

struct IsphSand : shoal::isph::Consistent {
    using rheology = shoal::FrictionalYield<>;
    using viscous = shoal::ImplicitMorrisViscosity;
};
struct WcsphSand : shoal::wcsph::Standard {
    using rheology = shoal::FrictionalYield<>;
};

TEST_CASE("a pressure-dependent law (frictional yield) composes with both solvers and a still block stays still", "[composition][yield]") {
    static_assert(shoal::pressure_dependent_v<ThreeStepISPH<2, double, IsphSand>::rheology_type>);
    still_sand_block<ThreeStepISPH<2, double, IsphSand>>();
    using Wcsph = shoal::WCSPH<2, double, WcsphSand>;
    static_assert(shoal::pressure_dependent_v<WcsphSand::rheology>);
    still_sand_block<Wcsph>();
}

struct WcsphImplicitSand : WcsphSand {
    using viscous = shoal::ImplicitMorrisViscosity;
};

TEST_CASE("WCSPH with the implicit viscous step: no viscous dt limit, a still block of 1e5 Pa s sand stays still, Verlet and the lagged pressure refused",
          "[composition][yield][implicit]") {
    using Solver = shoal::WCSPH<2, double, WcsphImplicitSand>;
    still_sand_block<Solver>();
    Solver::Options o;
    o.max_velocity = 1.0;
    Solver::state_type state;
    CHECK(Solver(o).limits(state).viscous == shoal::TimeStepLimits{}.viscous);  // no bound from the 1e5 Pa s at rest
    o.scheme = Solver::Scheme::verlet;
    try {
        o.validate();
        FAIL("Verlet with the implicit viscous step was accepted");
    } catch (const shoal::invalid_argument& e) {
        CHECK(std::string(e.what()).find("'scheme'") != std::string::npos);
    }
    o.scheme = Solver::Scheme::symplectic;
    o.viscous.lagged_pressure = true;  // ThreeStepISPH's incremental form; WCSPH has no projection
    try {
        o.validate();
        FAIL("the lagged pressure was accepted by WCSPH");
    } catch (const shoal::invalid_argument& e) {
        CHECK(std::string(e.what()).find("'lagged_pressure'") != std::string::npos);
    }
}

TEST_CASE("the Shepard-mean pressure a pressure-dependent law reads: a linear field is kept inside, a surface particle gets its layer's",
          "[composition][yield]") {
    using V = shoal::Vec<double, 2>;
    using Solver = ThreeStepISPH<2, double, IsphSand>;
    constexpr double dx = 0.02;
    Solver::Options o;
    o.sph.dx = dx;
    Solver::state_type state;
    auto& p = state.particles;
    shoal::add_fluid_block(p, V(0, 0), V(0.4, 0.2), dx, 1000.0);
    shoal::Neighbourhood<2, double, Solver::kernel_type, Solver::search_type> hood(o.sph.h(), {});
    hood.update(p[shoal::field::position]);
    std::vector<double> rho(p.size(), 1000.0), mean(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) p[shoal::field::pressure][i] = 1000 * 9.81 * (0.2 - p[shoal::field::position][i][1]);
    const auto top = p.size() - 1;  // the last lattice point: the top row
    p[shoal::field::pressure][top] = 0;  // an ISPH free-surface particle
    shoal::mean_fluid_pressure(hood, p, std::span<const double>(rho), std::span<double>(mean));
    // At the block's centre, far from every edge, the mean of a linear field is the field.
    std::size_t centre = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        if ((p[shoal::field::position][i] - V(0.21, 0.11)).norm() < 1e-9) centre = i;
    CHECK(std::abs(mean[centre] - p[shoal::field::pressure][centre]) < 1e-6 * p[shoal::field::pressure][centre]);
    CHECK(mean[top] > 0);  // the surface particle's P = 0 is lifted to its layer's pressure
}

TEST_CASE("the law pressure's own-phase mean: a thin sand bed under water reads the sand's effective pressure, not the water's",
          "[composition][yield]") {
    using V = shoal::Vec<double, 2>;
    using Solver = ThreeStepISPH<2, double, IsphSand>;
    constexpr double dx = 0.02, g = 9.81, rho_w = 1000, rho_s = 2000, water_top = 0.3;
    CHECK(Solver::Options{}.law_pressure_mean == shoal::LawPressureMean::own_phase);  // ISPH's default
    Solver::Options o;
    o.sph.dx = dx;
    // A bed of `rows` sand rows under water, at the layered hydrostatic pressure; returns p' at
    // the sand's top row, mid-tank: exact, from the own-phase mean and from the all-fluid mean.
    auto effective_pressures = [&](int rows) {
        const double sand_top = rows * dx;
        Solver::state_type state;
        auto& p = state.particles;
        shoal::add_fluid_block(p, V(0, 0), V(0.4, sand_top), dx, rho_s, std::uint8_t{1});
        shoal::add_fluid_block(p, V(0, sand_top), V(0.4, water_top), dx, rho_w, std::uint8_t{0});
        shoal::Neighbourhood<2, double, Solver::kernel_type, Solver::search_type> hood(o.sph.h(), {});
        hood.update(p[shoal::field::position]);
        const auto x = p[shoal::field::position];
        const auto phase = p[shoal::field::phase];
        std::vector<double> rho(p.size()), all(p.size()), own(p.size());
        std::size_t top = p.size();
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double z = x[i][1];
            rho[i] = phase[i] == 1 ? rho_s : rho_w;
            p[shoal::field::pressure][i] = z >= sand_top ? rho_w * g * (water_top - z)
                                                         : rho_w * g * (water_top - sand_top) + rho_s * g * (sand_top - z);
            if (phase[i] == 1 && std::abs(x[i][0] - 0.21) < 1e-9 && std::abs(z - (sand_top - dx / 2)) < 1e-9) top = i;
        }
        REQUIRE(top < p.size());
        shoal::mean_fluid_pressure(hood, p, std::span<const double>(rho), std::span<double>(all));
        shoal::mean_fluid_pressure(hood, p, std::span<const double>(rho), std::span<double>(own), shoal::LawPressureMean::own_phase);
        const double pore = rho_w * g * (water_top - x[top][1]);
        return std::array<double, 3>{p[shoal::field::pressure][top] - pore, own[top] - pore, all[top] - pore};
    };
    // One row (the tip of a bed thinning to nothing): the own phase lies at the particle's height,
    // so its mean is the exact p' = (rho_s - rho_w) g dx/2; the water above pulls the all-fluid
    // mean below zero, a sand without strength.
    const auto [exact1, own1, all1] = effective_pressures(1);
    INFO("one row: p' exact " << exact1 << " Pa, own-phase mean " << own1 << " Pa, all-fluid mean " << all1 << " Pa");
    CHECK(own1 == Approx(exact1).epsilon(1e-9));
    CHECK(all1 < 0.5 * exact1);
    // Five rows: the top row's own-phase mean leans on the rows below it and reads more than the
    // exact p' (a stronger top row); both means are positive.
    const auto [exact5, own5, all5] = effective_pressures(5);
    INFO("five rows: p' exact " << exact5 << " Pa, own-phase mean " << own5 << " Pa, all-fluid mean " << all5 << " Pa");
    CHECK(own5 >= exact5);
    CHECK(all5 > 0);
}

}  // namespace test_compositions
