// A downstream code: Shepard sum on a small lattice with the paper's cubic-spline kernel.
#include <cmath>
#include <cstdio>
#include <vector>

#include <shoal/shoal.hpp>

int main() {
    constexpr double dx = 0.1, h = 1.3 * dx;
    std::vector<shoal::Vec<double, 2>> x;
    for (int i = 0; i < 20; ++i)
        for (int j = 0; j < 20; ++j) x.emplace_back(i * dx, j * dx);
    shoal::CellList<2> cells;
    cells.build(x, shoal::support_radius<shoal::CubicSpline<2>>(h));
    const std::vector<double> volume(x.size(), dx * dx);
    const double sum = shoal::shepard_sum(shoal::CubicSpline<2>{}, cells, std::span<const double>(volume), h, 210);
    std::printf("shoal %s consumer: Shepard sum at an interior particle = %.6f\n", shoal::version_string, sum);
    return std::abs(sum - 1.0) < 0.01 ? 0 : 1;
}
