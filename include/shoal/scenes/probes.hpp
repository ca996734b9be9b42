#pragma once
/// \file
/// \brief Pressure probes: the fluid pressure at a point (e.g. a sensor on a wall) by a
/// Shepard-normalised kernel interpolation, \f$ p(x) = \sum_f p_f W(x - x_f) / \sum_f W(x - x_f) \f$
/// over fluid particles (the probe convention of DualSPHysics and PySPH).

#include <cmath>
#include <cstddef>

#include "shoal/core/fields.hpp"
#include "shoal/core/vec.hpp"
#include "shoal/kernels/concepts.hpp"

namespace shoal {

/// \brief Interpolated fluid pressure at `point`; 0 when no fluid is within the kernel support
/// (or its kernel weight is below `min_weight` of a full support, i.e. the probe is dry).
template <Kernel K, class P>
double probe_pressure(const K& kernel, const P& particles, double h, const Vec<typename P::scalar_type, P::dim>& point,
                      double min_weight = 0.1) {
    using S = typename P::scalar_type;
    const auto x = particles[field::position];
    const auto p = particles[field::pressure];
    const auto m = particles[field::mass];
    const auto rho = particles[field::density];
    const auto kind = particles[field::kind];
    const double reach = K::support * h;
    double wsum = 0, psum = 0, volume_weight = 0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (kind[i] != ParticleKind::fluid) continue;
        const S r = (x[i] - point).norm();
        if (r >= reach) continue;
        const double w = kernel.W(r, static_cast<S>(h));
        wsum += w;
        psum += w * p[i];
        volume_weight += w * m[i] / rho[i];
    }
    return volume_weight >= min_weight && wsum > 0 ? psum / wsum : 0.0;
}

}  // namespace shoal
