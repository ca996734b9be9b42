#include <catch2/catch.hpp>

#include "shoal/core/domain.hpp"

TEST_CASE("periodic displacement is the minimum image and wrap maps into lo <= x < hi", "[core]") {
    using V = shoal::Vec<double, 2>;
    shoal::Domain<2> d{V(0, -1), V(2, 1), {shoal::Boundary::periodic, shoal::Boundary::closed}};
    REQUIRE_NOTHROW(d.validate());
    CHECK(d.displacement(V(0.1, 0), V(1.9, 0)).isApprox(V(0.2, 0)));
    CHECK(d.displacement(V(1.9, 0.5), V(0.1, -0.5)).isApprox(V(-0.2, 1.0)));
    const V w = d.wrap(V(-0.5, 3.0));
    CHECK(w[0] == Approx(1.5));
    CHECK(w[1] == 3.0);  // closed axes are not wrapped
    CHECK(d.wrap(V(2.0, 0))[0] == 0.0);
    CHECK(d.wrap(V(-1e-18, 0))[0] < 2.0);
}
