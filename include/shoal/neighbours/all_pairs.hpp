#pragma once
/// \file
/// \brief Brute-force O(N^2) neighbour search: the reference every other search is tested against.

#include <cstddef>
#include <span>
#include <vector>

#include "shoal/core/domain.hpp"
#include "shoal/core/errors.hpp"
#include "shoal/core/vec.hpp"
#include "shoal/neighbours/detail/checks.hpp"

namespace shoal {

/// \brief All-pairs neighbour search over a copy of the positions (for tests and tiny scenes).
template <int Dim, class Scalar = double>
class AllPairs {
public:
    static constexpr int dim = Dim;
    using scalar_type = Scalar;
    using vec_type = Vec<Scalar, Dim>;

    explicit AllPairs(Domain<Dim, Scalar> domain = {}) : domain_(domain) { domain_.validate(); }

    /// \brief Stores the positions and the search radius. Throws on a non-positive radius,
    /// non-finite positions, or particles outside closed/periodic bounds.
    void build(std::span<const vec_type> x, Scalar radius) {
        detail::check_search_radius(domain_, radius);
        radius_ = radius;
        update(x);
    }

    /// \brief Re-reads positions, keeping the radius.
    void update(std::span<const vec_type> x) {
        domain_.check_positions(x, OutflowPositions::accept);
        x_.assign(x.begin(), x.end());
    }

    [[nodiscard]] std::size_t size() const { return x_.size(); }
    [[nodiscard]] Scalar radius() const { return radius_; }
    [[nodiscard]] const Domain<Dim, Scalar>& domain() const { return domain_; }

    template <class F>
    void for_each_neighbour(std::size_t i, F&& f) const {
        const Scalar r2max = radius_ * radius_;
        for (std::size_t j = 0; j < x_.size(); ++j) {
            if (j == i) continue;
            const vec_type d = domain_.displacement(x_[i], x_[j]);
            const Scalar r2 = d.squaredNorm();
            if (r2 <= r2max) f(j, d, r2);
        }
    }

    template <class F>
    void for_each_pair(F&& f) const {
        const Scalar r2max = radius_ * radius_;
        for (std::size_t i = 0; i < x_.size(); ++i)
            for (std::size_t j = i + 1; j < x_.size(); ++j) {
                const vec_type d = domain_.displacement(x_[i], x_[j]);
                const Scalar r2 = d.squaredNorm();
                if (r2 <= r2max) f(i, j, d, r2);
            }
    }

private:
    Domain<Dim, Scalar> domain_;
    std::vector<vec_type> x_;
    Scalar radius_ = Scalar(0);
};

}  // namespace shoal
