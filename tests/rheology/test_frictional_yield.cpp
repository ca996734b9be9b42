// The pressure-dependent yield law (rheology/frictional_yield.hpp): the Mohr–Coulomb yield
// stress against the pore pressure, the regularised viscosity below and above yield, the
// paper's Cross form as a regularisation, the dispatch through Phases, finiteness over the
// parameter extremes, and validation. Tolerances are round-off level (relative 1e-12).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "shoal/rheology/bingham.hpp"
#include "shoal/rheology/cross.hpp"
#include "shoal/rheology/frictional_yield.hpp"
#include "shoal/rheology/phases.hpp"

// One namespace per test file: the test executable is a unity build (tests/CMakeLists.txt).
namespace test_frictional_yield {

using Catch::Matchers::Contains;
using Sand = shoal::FrictionalYield<>;

static_assert(shoal::Rheology<Sand>);
static_assert(shoal::PressureDependentRheology<Sand>);
static_assert(!shoal::PressureDependentRheology<shoal::Cross>);
static_assert(shoal::pressure_dependent_v<shoal::Phases<shoal::Newtonian, Sand>>);
static_assert(!shoal::pressure_dependent_v<shoal::Phases<shoal::Newtonian, shoal::Cross>>);
static_assert(!shoal::pressure_dependent_v<shoal::Newtonian>);

namespace {
double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }
constexpr double tol = 1e-12;
}  // namespace

TEST_CASE("frictional yield: tau_y = c + max(p - p_w, 0) tan(phi) against the still water's pore pressure", "[rheology][yield]") {
    Sand sand;
    sand.friction_angle = 32;
    sand.cohesion = 50;
    sand.pore = {.level = 0.6, .water_density = 1000, .gravity = 9.81};
    const double tan_phi = std::tan(32 * std::numbers::pi / 180);
    // 0.2 m below the still-water level: p_w = 1962 Pa; a total pressure of 4000 Pa leaves 2038 Pa.
    CHECK(rel(sand.yield_stress(4000.0, 0.4), 50 + (4000 - 1000 * 9.81 * 0.2) * tan_phi) < tol);
    // Above the water: dry sand, p' = p.
    CHECK(rel(sand.yield_stress(3000.0, 0.7), 50 + 3000 * tan_phi) < tol);
    // A pressure below the pore pressure (suction, or an ISPH free surface): no friction, cohesion only.
    CHECK(sand.yield_stress(100.0, 0.0) == 50.0);
    // Dry sand by default.
    CHECK(rel(Sand{}.yield_stress(1000.0, -5.0), 1000 * tan_phi) < tol);
}

TEST_CASE("frictional yield: the default is the paper's Cross form in tau_y, 1e6 mu_B at rest, and with phi = 0, c = tau_B the paper's law",
          "[rheology][yield]") {
    Sand sand;  // Newtonian mu_B = 0.1 Pa s, phi 32, c 0, Cross form with F = 1e6
    REQUIRE(sand.max_viscosity() == 1e5);
    const double p = 2000, z = 0, tau_y = sand.yield_stress(p, z);
    CHECK(sand.viscosity(0.0, p, z) == 1e5);  // at rest: F mu_B
    // mu_B + (F mu_B - mu_B) / (1 + F mu_B gamma_dot / tau_y)
    for (double rate : {1e-6, 1e-3, 0.1, 1.0, 10.0, 1e4})
        CHECK(rel(sand.viscosity(rate, p, z), 0.1 + (1e5 - 0.1) / (1 + 1e5 * rate / tau_y)) < tol);
    // Far above yield the shear stress tends to tau_y + mu_B gamma_dot.
    CHECK(rel(sand.viscosity(1e4, p, z) * 1e4, tau_y + 0.1 * 1e4) < 1e-4);
    // The one-argument form has no confining pressure: tau_y = c = 0, the yielded law alone.
    CHECK(sand.viscosity(1.0) == 0.1);
    // Deeper sand (more pressure) is stronger at the same shear rate.
    CHECK(sand.viscosity(1.0, 4000.0, z) > sand.viscosity(1.0, 2000.0, z));

    // phi = 0, c = tau_B, F = 1000: the paper's eq. 12 (Cross::paper), bit for bit, at any pressure.
    Sand paper_mode;
    paper_mode.friction_angle = 0;
    paper_mode.cohesion = 250;
    paper_mode.regularisation.factor = 1000;
    const auto paper = shoal::Cross::paper(0.1, 250, 1000);
    for (double rate : {0.0, 1e-3, 0.5, 3.0, 1e3})
        for (double pressure : {-100.0, 0.0, 5000.0}) CHECK(paper_mode.viscosity(rate, pressure, 0.0) == paper.viscosity(rate));
    CHECK(paper_mode.max_viscosity() == paper.max_viscosity());
    // Bingham<CrossForm> is the same law.
    const shoal::Bingham<shoal::CrossForm> bingham{.mu_b = 0.1, .tau_b = 250, .regularisation = {.factor = 1000}};
    for (double rate : {0.0, 0.5, 3.0}) CHECK(bingham.viscosity(rate) == paper.viscosity(rate));
}

TEST_CASE("frictional yield: the bi-viscous and Papanastasiou regularisations", "[rheology][yield]") {
    shoal::FrictionalYield<shoal::Newtonian, shoal::BiViscous> bi;  // cap 1e5 Pa s by default
    REQUIRE(bi.max_viscosity() == 1e5);
    const double tau_y = bi.yield_stress(2000.0, 0.0);
    CHECK(bi.viscosity(0.0, 2000.0, 0.0) == 1e5);   // below yield: the cap, at rest too
    CHECK(bi.viscosity(1e-3, 2000.0, 0.0) == 1e5);
    for (double rate : {0.1, 1.0, 10.0, 1e4}) CHECK(rel(bi.viscosity(rate, 2000.0, 0.0) * rate, tau_y + 0.1 * rate) < tol);

    shoal::FrictionalYield<shoal::Newtonian, shoal::Papanastasiou> pap;
    CHECK_THROWS_WITH(pap.validate(), Contains("viscosity cap"));  // m tau_y grows without bound with p'
    pap.viscosity_cap = 1e4;
    REQUIRE_NOTHROW(pap.validate());
    CHECK(pap.max_viscosity() == 1e4);
    const double tau_p = pap.yield_stress(1000.0, 0.0);
    const double m = pap.regularisation.m;
    CHECK(rel(pap.viscosity(2.0, 1000.0, 0.0), 0.1 + tau_p * (1 - std::exp(-m * 2.0)) / 2.0) < tol);
    CHECK(pap.viscosity(0.0, 1e6, 0.0) == 1e4);  // the cap holds where m tau_y would exceed it
}

TEST_CASE("frictional yield: Phases passes pressure and height to the pressure-dependent phase only", "[rheology][yield][phases]") {
    Sand sand;
    sand.pore.level = 1.0;
    const shoal::Phases<shoal::Newtonian, Sand> phases{{shoal::Newtonian{1e-3}, 1000.0}, {sand, 2000.0}};
    CHECK(phases.viscosity(0, 2.0, 1e4, 0.0) == 1e-3);
    CHECK(phases.viscosity(1, 2.0, 1e4, 0.0) == sand.viscosity(2.0, 1e4, 0.0));
    CHECK(phases.viscosity(1, 2.0, 1e4, 0.0) > phases.viscosity(1, 2.0));
    const shoal::PhaseTable<Sand> single{sand, 2000.0};
    CHECK(single.viscosity(0, 2.0, 1e4, 0.5) == sand.viscosity(2.0, 1e4, 0.5));
}

TEST_CASE("frictional yield: finite and within its cap over the parameter extremes", "[rheology][yield][extremes]") {
    const double inf = std::numeric_limits<double>::infinity();
    for (double phi : {0.0, 20.0, 32.0, 45.0})
        for (double c : {0.0, 1.0, 1e4})
            for (double factor : {1e3, 1e6}) {  // regularisation up to 1e6 mu_B
                const double cap = factor * 0.1;
                Sand sand;
                sand.friction_angle = phi;
                sand.cohesion = c;
                sand.regularisation.factor = factor;
                sand.pore.level = 0.5;
                REQUIRE_NOTHROW(sand.validate());
                for (double rate : {0.0, 1e-300, 1e-9, 1.0, 1e9, inf})
                    for (double p : {-1e5, 0.0, 1e3, 1e8})
                        for (double z : {-1.0, 0.5, 2.0}) {
                            const double mu = sand.viscosity(rate, p, z);
                            INFO("phi " << phi << " c " << c << " F " << factor << " rate " << rate << " p " << p << " z " << z);
                            CHECK(std::isfinite(mu));
                            CHECK(mu >= 0.1);
                            CHECK(mu <= cap);
                        }
            }
}

TEST_CASE("frictional yield: bad parameters are refused by name", "[rheology][yield][errors]") {
    Sand sand;
    sand.friction_angle = 85;
    CHECK_THROWS_WITH(sand.validate(), Contains("friction angle") && Contains("85"));
    sand = Sand{};
    sand.cohesion = -1;
    CHECK_THROWS_WITH(sand.validate(), Contains("cohesion"));
    sand = Sand{};
    sand.regularisation.factor = 0.5;  // at rest below mu_B
    CHECK_THROWS_WITH(sand.validate(), Contains("cross factor"));
    sand = Sand{};
    sand.pore.level = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(sand.validate(), Contains("pore water level"));
    sand = Sand{};
    sand.yielded.mu = -1;
    CHECK_THROWS_WITH(sand.validate(), Contains("mu"));
}

}  // namespace test_frictional_yield
