#pragma once
/// \file
/// \brief Particle-shifting policies (applied after the position update).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include "shoal/core/errors.hpp"
#include "shoal/core/vec.hpp"

namespace shoal {

/// \brief No shifting (the paper's scheme).
struct NoShifting {
    static constexpr bool enabled = false;
    void validate() const {}
};

/// \brief Fickian shifting (Lind et al. 2012, J. Comput. Phys. 231; Skillen et al. 2013):
/// \f$ \delta r_i = -A\,h\,|v_i|\,\Delta t\,\nabla C_i \f$ with
/// \f$ \nabla C_i = \sum_j (m_j/\rho_j)(1 + R (W_{ij}/W(\Delta x))^4)\nabla_i W_{ij} \f$;
/// on free-surface particles only the tangential part is kept (normal n = -grad C / |grad C|),
/// and |delta r| is capped at `max_fraction` dx. Shifting keeps particles from clumping where
/// the pressure goes negative (a thinning jet, a splash), but with ConsistentISPH's
/// compression-only source the dam break's fluid expands under it (A = 2: 62 % of the particles
/// below 0.95 rho0 by t = 0.65 s); docs/isph_status.md, session 18.
struct FickianShifting {
    static constexpr bool enabled = true;
    double coefficient = 2.0;    ///< A (0: no shifting, decided at run time)
    double tensile = 0.2;        ///< R
    double max_fraction = 0.2;   ///< cap on |delta r| / dx
    void validate() const {
        require_non_negative("shifting coefficient", coefficient);
        require_non_negative("shifting tensile", tensile);
        require_positive("shifting max_fraction", max_fraction);
    }

    [[nodiscard]] bool active() const { return coefficient > 0; }
    /// \brief The shift of one particle, given its concentration gradient.
    template <class S, int Dim>
    [[nodiscard]] Vec<S, Dim> shift(const Vec<S, Dim>& grad_c, S h, S speed, S dt, S dx, bool at_surface) const {
        Vec<S, Dim> d = -static_cast<S>(coefficient) * h * speed * dt * grad_c;
        if (at_surface) {
            const S norm = grad_c.norm();
            if (norm > S(0)) {
                const Vec<S, Dim> n = -grad_c / norm;
                d -= n.dot(d) * n;
            }
        }
        const S cap = static_cast<S>(max_fraction) * dx, len = d.norm();
        if (len > cap) d *= cap / len;
        return d;
    }
};

}  // namespace shoal
