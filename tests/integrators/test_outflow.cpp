// Outflow bounds (boundary/outflow.hpp): fluid carried beyond a Boundary::outflow axis's bounds
// is removed after the step and counted, the survivors keep their order, moving boundaries are
// renumbered, and a run continues where a closed domain would stop with a diagnosed failure. A
// restart from a checkpoint written after a removal continues bit-identically.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "shoal/boundary/outflow.hpp"
#include "shoal/integrators/three_step_isph.hpp"
#include "shoal/integrators/wcsph.hpp"
#include "shoal/io/checkpoint.hpp"
#include "shoal/run.hpp"
#include "shoal/scenes/dam_break.hpp"

#include "../support/identical_states.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_outflow {

using Catch::Matchers::Contains;
using V = shoal::Vec<double, 2>;
namespace fs = std::filesystem;

namespace {

// A 0.5 m x 1 m column in an open 2 m x 1 m tank at dx = 0.05 m (200 fluid particles); the
// domain's closed top is at 2 m.
const shoal::DamBreakGeometry small_tank{.column_width = 0.5, .column_height = 1.0, .tank_length = 2.0, .tank_height = 1.0};
constexpr double dx = 0.05;

shoal::RunOptions quiet(double t_end) {
    shoal::RunOptions r;
    r.t_end = t_end;
    r.output_every = 0.05;  // restarts at multiples of it take the same steps
    r.progress_every_s = 0;
    return r;
}

// One more fluid particle, a drop at (0.1, 1.3) m above the column (0.3 m clear of it, beyond
// the kernels' reach), thrown at (-1.5, 2) m/s: it flies over the upstream wall's top end
// (y = 1 m) 0.35-0.5 m above it, and crosses the outflow bound at the walls' outer face
// (x = -0.15 or -0.2 m) at about t = 0.2 s and y = 1.5 m; it would rise no higher than 1.5 m
// (the domain's closed top is at 2 m).
template <class P>
void throw_drop_over_the_upstream_wall(P& particles, double rho0) {
    const std::size_t drop = particles.size();
    shoal::add_fluid_block(particles, V(0.1 - dx / 2, 1.3 - dx / 2), V(0.1 + dx / 2, 1.3 + dx / 2), dx, rho0);
    REQUIRE(particles.size() == drop + 1);
    particles[shoal::field::velocity][drop] = V(-1.5, 2.0);
}

template <class P>
std::size_t fluid_count(const P& particles) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < particles.size(); ++i) n += particles[shoal::field::kind][i] == shoal::ParticleKind::fluid;
    return n;
}

template <class Solver>
typename Solver::Options small_tank_options() {
    typename Solver::Options o;
    shoal::configure_dam_break(o, dx, small_tank);
    return o;
}

template <class Solver>
void check_outflow_run(const char* label) {
    const auto o = small_tank_options<Solver>();
    const double t_end = 0.4;

    // Open tank: the domain is an outflow bound along x (scenes/dam_break.hpp).
    typename Solver::state_type state;
    auto solver = shoal::make_dam_break<Solver>(state, o, small_tank);
    REQUIRE(solver.domain().any_outflow());
    throw_drop_over_the_upstream_wall(state.particles, o.sph.rho0);
    const std::size_t walls = state.particles.size() - fluid_count(state.particles);
    const std::size_t fluid = fluid_count(state.particles);
    const auto summary = shoal::run(solver, state, quiet(t_end), [](const auto&) {});
    std::printf("%s, drop thrown over the upstream wall: %s\n", label, summary.line().c_str());
    CHECK(summary.removed == 1);
    CHECK_THAT(summary.line(), Contains(" removed=1"));
    CHECK(state.time == Approx(t_end));
    CHECK(fluid_count(state.particles) == fluid - 1);
    CHECK(state.particles.size() - fluid_count(state.particles) == walls);
    for (std::size_t i = 0; i < state.particles.size(); ++i)
        if (state.particles[shoal::field::kind][i] == shoal::ParticleKind::fluid)
            CHECK_FALSE(solver.domain().beyond_outflow(state.particles[shoal::field::position][i]));

    // The same drop in the domain closed along x: the particle leaving stops the run.
    typename Solver::state_type closed_state;
    auto domain = shoal::build_dam_break(closed_state.particles, small_tank, dx, static_cast<double>(o.sph.rho0),
                                         shoal::wall_layers_for<typename Solver::kernel_type>(static_cast<double>(o.sph.h_over_dx)));
    domain.boundary[0] = shoal::Boundary::closed;
    Solver closed(o, domain);
    if constexpr (requires { closed.set_hydrostatic(closed_state, 1.0); }) closed.set_hydrostatic(closed_state, small_tank.column_height);
    throw_drop_over_the_upstream_wall(closed_state.particles, o.sph.rho0);
    CHECK_THROWS_WITH(shoal::run(closed, closed_state, quiet(t_end), [](const auto&) {}),
                      Contains("left the domain") && Contains("outside the domain along axis 0"));

    // Restarted from a checkpoint written after the removal, the run ends bit-identical to the
    // uninterrupted one.
    const fs::path file = fs::temp_directory_path() / "shoal_test_outflow" / (std::string(label) + ".ckp");
    fs::create_directories(file.parent_path());
    typename Solver::state_type first;
    auto solver_first = shoal::make_dam_break<Solver>(first, o, small_tank);
    throw_drop_over_the_upstream_wall(first.particles, o.sph.rho0);
    auto to_checkpoint = quiet(0.25);
    to_checkpoint.checkpoint_every = 0.25;
    to_checkpoint.checkpoint_file = file;
    REQUIRE(shoal::run(solver_first, first, to_checkpoint, [](const auto&) {}).removed == 1);
    typename Solver::state_type resumed;
    auto solver_resumed = shoal::make_dam_break<Solver>(resumed, o, small_tank);
    shoal::read_checkpoint(file, resumed, shoal::checkpoint_signature<Solver>());
    REQUIRE(fluid_count(resumed.particles) == fluid - 1);
    shoal::run(solver_resumed, resumed, quiet(t_end), [](const auto&) {});
    CHECK(shoal_test::identical_states(resumed, state, file.parent_path(), "outflow_restart"));
}

// A solver that has a domain but cannot be told of removals (no particles_removed).
struct SolverWithoutRemovalHook {
    using state_type = shoal::State<shoal::ParticlesFor<2, double, shoal::FieldList<shoal::field::PositionOld>>>;  // run's checks read it
    static constexpr const char* name = "no-removal-hook";
    shoal::Domain<2> bounds{V(0, 0), V(1, 1), {shoal::Boundary::outflow, shoal::Boundary::closed}};
    [[nodiscard]] const shoal::Domain<2>& domain() const { return bounds; }
    [[nodiscard]] shoal::TimeStepLimits limits(const state_type&) const { return {.cfl = 0.1}; }
    void step(state_type& state, double dt) {
        state.time += dt;
        ++state.step;
    }
};

}  // namespace

TEST_CASE("a solver that cannot be told of removals is refused an outflow domain", "[integrators][outflow][errors]") {
    SolverWithoutRemovalHook solver;
    SolverWithoutRemovalHook::state_type state;
    state.particles.resize(1);
    CHECK_THROWS_WITH(shoal::run(solver, state, quiet(1.0), [](const auto&) {}),
                      Contains("outflow axes") && Contains("particles_removed"));
    CHECK(state.step == 0);
    solver.bounds.boundary[0] = shoal::Boundary::closed;
    CHECK(shoal::run(solver, state, quiet(1.0), [](const auto&) {}).steps == 20);  // dt 0.1 s, cut to land on the outputs every 0.05 s
}

TEST_CASE("remove_outflow drops the fluid beyond outflow bounds and maps the survivors' indices", "[integrators][outflow]") {
    using P = shoal::ParticlesFor<2, double>;
    const shoal::Domain<2> domain{V(0, 0), V(1, 1), {shoal::Boundary::outflow, shoal::Boundary::closed}};
    P p(6);
    const std::vector<V> x = {V(0.5, 0.5), V(1.1, 0.5), V(0.2, 0.2), V(1.2, 0.9), V(-0.3, 0.5), V(0.9, 0.1)};
    for (std::size_t i = 0; i < x.size(); ++i) {
        p[shoal::field::position][i] = x[i];
        p[shoal::field::mass][i] = static_cast<double>(i + 1);
    }
    p[shoal::field::kind][3] = shoal::ParticleKind::wall;  // beyond the bound, but a wall: stays
    const auto removal = shoal::remove_outflow(p, domain);
    CHECK(removal.removed == std::vector<std::size_t>{1, 4});
    REQUIRE(removal.where.size() == 2);
    CHECK(removal.where[1] == V(-0.3, 0.5));
    CHECK(removal.new_index == std::vector<std::ptrdiff_t>{0, -1, 1, 2, -1, 3});
    REQUIRE(p.size() == 4);
    const std::vector<double> masses = {1, 3, 4, 6};
    for (std::size_t k = 0; k < p.size(); ++k) CHECK(p[shoal::field::mass][k] == masses[k]);

    // A moving boundary's wall particles are renumbered; one that was removed is a logic error.
    std::vector<shoal::MovingBoundary<2, double>> moving(1);
    moving[0].name = "piston";
    moving[0].particles = {3, 5};
    shoal::renumber(moving, removal.new_index);
    CHECK(moving[0].particles == std::vector<std::size_t>{2, 3});
    moving[0].particles = {1};
    CHECK_THROWS_WITH(shoal::renumber(moving, removal.new_index), Contains("piston") && Contains("particle 1"));

    // Nothing beyond the bounds, or no outflow axis: nothing removed, no map.
    CHECK(shoal::remove_outflow(p, domain).empty());
    P q(1);
    q[shoal::field::position][0] = V(5, 5);
    CHECK(shoal::remove_outflow(q, shoal::Domain<2>{}).empty());
    CHECK(q.size() == 1);
}

TEST_CASE("WCSPH: fluid thrown over an open tank's wall is removed and the run goes on", "[integrators][outflow]") {
    check_outflow_run<shoal::WCSPH<2, double>>("WCSPH");
}

TEST_CASE("ISPH: fluid thrown over an open tank's wall is removed and the run goes on", "[integrators][outflow]") {
    check_outflow_run<shoal::ConsistentISPH<2, double>>("ConsistentISPH");
}

}  // namespace test_outflow
