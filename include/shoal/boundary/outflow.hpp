#pragma once
/// \file
/// \brief Outflow: fluid particles that leave the domain across an outflow axis's bounds are
/// removed from the simulation.
///
/// An open-topped tank loses the fluid a splash throws over its walls; a closed domain would stop
/// the run there (`out_of_domain`). With `Boundary::outflow` on an axis, the neighbour searches
/// accept positions beyond that axis's [lo, hi] (the step that carries a particle out finishes
/// normally), and after the step `shoal::run` calls `remove_outflow`: the fluid particles beyond
/// the bounds are dropped (the others keep their order), and the solver is given the old-to-new
/// index map (`particles_removed`) so that it renumbers what it keeps by index (moving
/// boundaries) and rebuilds its scratch. Wall particles are never removed. Mass leaves with
/// the particles; `RunSummary::removed` counts them.
///
/// The bounds are a choice of the scene: they should enclose the walls, so that only fluid that
/// has left over a wall's end (and would fall outside the tank) is removed.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "shoal/boundary/moving_boundary.hpp"
#include "shoal/core/domain.hpp"
#include "shoal/core/fields.hpp"
#include "shoal/core/particles.hpp"

namespace shoal {

/// \brief What `remove_outflow` removed.
template <int Dim, class Scalar>
struct OutflowRemoval {
    std::vector<std::size_t> removed;               ///< old indices of the removed particles, ascending
    std::vector<Vec<Scalar, Dim>> where;            ///< their positions when removed
    std::vector<std::ptrdiff_t> new_index;          ///< old index -> new index (-1: removed); empty when none was
    [[nodiscard]] bool empty() const { return removed.empty(); }
};

/// \brief Removes the fluid particles lying beyond `domain`'s outflow bounds
/// (`Domain::beyond_outflow`); the others keep their relative order.
template <class P, int Dim, class Scalar>
OutflowRemoval<Dim, Scalar> remove_outflow(P& particles, const Domain<Dim, Scalar>& domain) {
    OutflowRemoval<Dim, Scalar> out;
    if (!domain.any_outflow()) return out;
    const auto x = particles[field::position];
    const auto kind = particles[field::kind];
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (kind[i] == ParticleKind::fluid && domain.beyond_outflow(x[i])) {
            out.removed.push_back(i);
            out.where.push_back(x[i]);
        }
    if (out.removed.empty()) return out;
    out.new_index.assign(particles.size(), -1);
    std::vector<std::size_t> kept;
    kept.reserve(particles.size() - out.removed.size());
    std::size_t r = 0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (r < out.removed.size() && out.removed[r] == i) {
            ++r;
            continue;
        }
        out.new_index[i] = static_cast<std::ptrdiff_t>(kept.size());
        kept.push_back(i);
    }
    particles.keep(kept);
    return out;
}

/// \brief Renumbers the particles of each moving boundary after a removal (`new_index`: old ->
/// new, -1 removed). Moving boundaries consist of wall particles, which are never removed.
template <int Dim, class Scalar>
void renumber(std::vector<MovingBoundary<Dim, Scalar>>& moving, std::span<const std::ptrdiff_t> new_index) {
    for (auto& body : moving)
        for (auto& i : body.particles) {
            if (i >= new_index.size() || new_index[i] < 0)
                throw std::logic_error("shoal: particle " + std::to_string(i) + " of moving boundary '" + body.name +
                                       "' was removed; only fluid particles can leave through an outflow bound");
            i = static_cast<std::size_t>(new_index[i]);
        }
}

}  // namespace shoal
