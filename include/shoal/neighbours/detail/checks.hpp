#pragma once
/// \file
/// \brief Input checks shared by the neighbour searches (internal).

#include <string>

#include "shoal/core/domain.hpp"
#include "shoal/core/errors.hpp"

namespace shoal::detail {

/// \brief The search radius must be finite, positive and, on periodic axes, at most half the
/// period (so the minimum image is the only image within reach).
template <int Dim, class Scalar>
void check_search_radius(const Domain<Dim, Scalar>& domain, Scalar radius) {
    require_positive("radius", radius);
    for (int k = 0; k < Dim; ++k)
        if (domain.is_periodic(k) && radius > Scalar(0.5) * domain.length(k))
            throw_invalid("radius", radius,
                          "(0, " + to_text(Scalar(0.5) * domain.length(k)) + "] (half the period along periodic axis " +
                              std::to_string(k) + ")");
}

}  // namespace shoal::detail
