// The wall-contact policy (boundary/wall_contact.hpp): a fluid particle closer than the clearance
// to a wall particle loses its approach velocity along the smooth wall normal, keeps its
// tangential velocity, and a still tank never triggers it; likewise a close fluid pair with
// pair collisions on, momentum conserved.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <span>
#include <utility>
#include <vector>

#include "shoal/boundary/wall_contact.hpp"
#include "shoal/integrators/three_step_isph.hpp"
#include "shoal/scenes/lattice.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_wall_contact {

using V = shoal::Vec<double, 2>;
using Hood = shoal::Neighbourhood<2, double, shoal::QuinticSpline<2, double>, shoal::CellList<2, double>>;

namespace {

constexpr double dx = 0.02;

// A flat floor: three rows of wall particles at y = -dx/2, -3dx/2, -5dx/2 (the face at y = 0),
// x = -12 dx .. 12 dx, moving with `wall_velocity`, and one fluid particle at (x, y) moving with v.
struct Floor {
    std::vector<V> x, v;
    std::vector<unsigned char> fluid;
    Floor(double px, double py, V pv, V wall_velocity = V::Zero()) {
        for (int row = 0; row < 3; ++row)
            for (int k = -12; k <= 12; ++k) {
                x.emplace_back(k * dx, -(row + 0.5) * dx);
                v.push_back(wall_velocity);
                fluid.push_back(0);
            }
        x.emplace_back(px, py);
        v.push_back(pv);
        fluid.push_back(1);
    }
    // The fluid particle's velocity after the constraint, and whether it was touched.
    std::pair<V, bool> apply(const shoal::WallCollision& policy) {
        Hood hood(1.3 * dx, {});
        hood.update(x);
        std::vector<unsigned char> contact;
        policy.apply(hood, std::span<const unsigned char>(fluid), std::span<V>(v), dx, contact);
        return {v.back(), contact.back() != 0};
    }
};

}  // namespace

TEST_CASE("WallCollision removes the approach velocity along the wall normal and keeps the tangential one", "[isph][walls]") {
    const shoal::WallCollision policy{};  // clearance 0.5 dx, restitution 0
    SECTION("above a wall particle: exactly normal") {
        Floor floor(0.0, -0.5 * dx + 0.3 * dx, V(2.0, -5.0));
        const auto [v, touched] = floor.apply(policy);
        std::printf("wall contact above a wall particle: v = (%.15g, %.3g) from (2, -5)\n", v[0], v[1]);
        CHECK(touched);
        CHECK(std::abs(v[1]) < 1e-12);
        CHECK(std::abs(v[0] - 2.0) < 1e-12);
    }
    SECTION("off the wall lattice's symmetry lines: the normal tilts by less than 0.1 degree") {
        Floor floor(0.3 * dx, -0.5 * dx + 0.35 * dx, V(2.0, -5.0));
        const auto [v, touched] = floor.apply(policy);
        const double tilt_deg = std::atan2(std::abs(v[0] - 2.0), 5.0) * 180.0 / 3.141592653589793;
        std::printf("wall contact off the lattice's symmetry: v = (%.6g, %.3g), tangential change %.3g m/s (normal tilt %.3g deg)\n",
                    v[0], v[1], v[0] - 2.0, tilt_deg);
        CHECK(touched);
        CHECK(std::abs(v[1]) < 0.02 * 5.0);
        CHECK(tilt_deg < 0.1);
    }
    SECTION("moving away from the wall: untouched") {
        Floor floor(0.0, -0.5 * dx + 0.3 * dx, V(2.0, 1.0));
        const auto [v, touched] = floor.apply(policy);
        CHECK_FALSE(touched);
        CHECK(v == V(2.0, 1.0));
    }
    SECTION("at the resting distance (dx from the first wall row): untouched however fast it approaches") {
        Floor floor(0.0, 0.5 * dx, V(0.0, -50.0));
        const auto [v, touched] = floor.apply(policy);
        CHECK_FALSE(touched);
        CHECK(v == V(0.0, -50.0));
    }
    SECTION("restitution 1 reflects the approach") {
        shoal::WallCollision elastic;
        elastic.restitution = 1.0;
        Floor floor(0.0, -0.5 * dx + 0.3 * dx, V(1.0, -5.0));
        const auto [v, touched] = floor.apply(elastic);
        CHECK(touched);
        CHECK(std::abs(v[1] - 5.0) < 1e-12);
        CHECK(std::abs(v[0] - 1.0) < 1e-12);
    }
    SECTION("a moving wall: the approach is relative to the wall's velocity") {
        Floor slower(0.0, -0.5 * dx + 0.3 * dx, V(0.0, -0.5), V(0.0, -1.0));  // the wall retreats faster
        const auto [v_slow, touched_slow] = slower.apply(policy);
        CHECK_FALSE(touched_slow);
        CHECK(v_slow == V(0.0, -0.5));
        Floor faster(0.0, -0.5 * dx + 0.3 * dx, V(0.0, -3.0), V(0.0, -1.0));
        const auto [v_fast, touched_fast] = faster.apply(policy);
        CHECK(touched_fast);
        CHECK(std::abs(v_fast[1] + 1.0) < 1e-12);  // takes the wall's normal velocity
    }
}

// Two fluid particles, far from any wall, closer than the pair clearance.
TEST_CASE("WallCollision with pair_clearance: a close fluid pair loses its approach velocity, momentum conserved", "[isph][walls]") {
    auto collide = [](double separation, V v_a, V v_b, double m_a, double m_b, double pair_clearance) {
        std::vector<V> x{V(0.0, 0.0), V(separation * dx * 0.6, separation * dx * 0.8)};  // along n = (0.6, 0.8)
        std::vector<V> v{v_a, v_b};
        std::vector<double> m{m_a, m_b};
        std::vector<unsigned char> fluid{1, 1}, contact;
        Hood hood(1.3 * dx, {});
        hood.update(x);
        shoal::WallCollision policy;
        policy.pair_clearance = pair_clearance;
        const std::size_t touched = policy.apply(hood, std::span<const unsigned char>(fluid), std::span<V>(v), dx, contact,
                                                 std::span<const double>(m));
        return std::pair{v, touched};
    };
    const V n(0.6, 0.8);
    SECTION("equal masses, approaching: both leave with the mean normal velocity, the tangential kept") {
        const auto [v, touched] = collide(0.3, V(1.0, 2.0), V(-1.0, -1.0), 1.0, 1.0, 0.5);
        const V t(-0.8, 0.6);
        std::printf("pair collision: v_a = (%.6g, %.6g), v_b = (%.6g, %.6g)\n", v[0][0], v[0][1], v[1][0], v[1][1]);
        CHECK(touched == 2);
        CHECK(std::abs((v[0] - v[1]).dot(n)) < 1e-12);
        CHECK(std::abs(v[0].dot(t) - V(1.0, 2.0).dot(t)) < 1e-12);
        CHECK(std::abs(v[1].dot(t) - V(-1.0, -1.0).dot(t)) < 1e-12);
        CHECK((v[0] + v[1] - V(0.0, 1.0)).norm() < 1e-12);
    }
    SECTION("unequal masses: momentum conserved, approach removed") {
        const V a(0.5, 3.0), b(0.0, -2.0);
        const auto [v, touched] = collide(0.2, a, b, 1.0, 3.0, 0.5);
        CHECK(touched == 2);
        CHECK(std::abs((v[0] - v[1]).dot(n)) < 1e-12);
        CHECK((1.0 * v[0] + 3.0 * v[1] - (1.0 * a + 3.0 * b)).norm() < 1e-12);
    }
    SECTION("receding, beyond the clearance, or with pair collisions off: untouched") {
        CHECK(collide(0.3, V(-1.0, -1.0), V(1.0, 2.0), 1.0, 1.0, 0.5).second == 0);
        CHECK(collide(0.6, V(1.0, 2.0), V(-1.0, -1.0), 1.0, 1.0, 0.5).second == 0);
        CHECK(collide(0.3, V(1.0, 2.0), V(-1.0, -1.0), 1.0, 1.0, 0.0).second == 0);
    }
}

TEST_CASE("WallCollision: bad parameters are refused with their names", "[isph][walls][errors]") {
    shoal::WallCollision policy;
    policy.clearance = 0;
    CHECK_THROWS_WITH(policy.validate(), Catch::Matchers::Contains("wall_contact clearance"));
    policy = {};
    policy.restitution = 1.5;
    CHECK_THROWS_WITH(policy.validate(), Catch::Matchers::Contains("wall_contact restitution"));
    policy = {};
    policy.pair_clearance = -0.1;
    CHECK_THROWS_WITH(policy.validate(), Catch::Matchers::Contains("wall_contact pair_clearance"));
}

TEST_CASE("ConsistentISPH: a still tank never triggers the wall contact", "[isph][walls]") {
    using Solver = shoal::ConsistentISPH<2>;
    typename Solver::Options o;
    o.sph.dx = dx;
    o.wall_contact.pair_clearance = 0.5;  // and no fluid pair comes that close
    typename Solver::state_type state;
    const double mass = shoal::lattice_mass<shoal::QuinticSpline<2>>(dx, o.sph.h(), o.sph.rho0);
    shoal::add_fluid_block(state.particles, V(0, 0), V(0.4, 0.4), dx, o.sph.rho0, 0, mass);
    shoal::add_wall_box(state.particles, V(0, 0), V(0.4, 0.4), dx, 3, o.sph.rho0, true, mass);
    Solver solver(o);
    std::size_t contacts = 0;
    for (int s = 0; s < 50; ++s) {
        solver.step(state, 1e-3);
        contacts += solver.last_wall_contacts();
    }
    std::printf("still tank, 50 steps of 1 ms: %zu wall and pair contacts\n", contacts);
    CHECK(contacts == 0);
}

}  // namespace test_wall_contact
