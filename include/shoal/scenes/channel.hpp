#pragma once
/// \file
/// \brief Plane channel flow between two plates, periodic along x (Poiseuille, power-law and
/// Bingham channel flows), and the velocity profile across it.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstddef>
#include <vector>

#include "shoal/core/domain.hpp"
#include "shoal/core/errors.hpp"
#include "shoal/core/fields.hpp"
#include "shoal/scenes/lattice.hpp"

namespace shoal {

/// \brief Plates at y = 0 and y = width; the strip [0, length) repeats along x.
struct ChannelGeometry {
    double width = 1e-3;  ///< m
    double length = 0;    ///< m; 0: 12 dx (the flow is uniform along x)

    void validate(double dx) const {
        require_positive("width", width);
        require_non_negative("length", length);
        if (width < 4 * dx) throw_invalid("dx", dx, "at most width / 4 = " + detail::to_text(width / 4));
        if (length != 0 && length < 4 * dx) throw_invalid("length", length, ">= 4 dx = " + detail::to_text(4 * dx) + " (or 0)");
    }
    [[nodiscard]] double strip_length(double dx) const { return length > 0 ? length : 12 * dx; }
};

/// \brief Fills `particles` with fluid between the plates and `layers` layers of wall
/// particles on each; returns the domain (periodic in x, open in y) the solver needs.
template <class P>
Domain<2, typename P::scalar_type> build_channel(P& particles, const ChannelGeometry& g, double dx, double rho0, int layers,
                                                 double mass = 0) {
    static_assert(P::dim == 2, "shoal: the channel scene is 2D");
    require_positive("dx", dx);
    g.validate(dx);
    if (layers < 1) throw_invalid("wall layers", layers, "integer >= 1");
    using S = typename P::scalar_type;
    using V = Vec<S, 2>;
    const S length = static_cast<S>(std::round(g.strip_length(dx) / dx) * dx), w = static_cast<S>(g.width);
    const S d = static_cast<S>(dx), t = static_cast<S>(layers * dx);
    add_fluid_block(particles, V(0, 0), V(length, w), d, S(rho0), 0, S(mass));
    add_block(particles, V(0, -t), V(length, 0), d, S(rho0), ParticleKind::wall, 0, S(mass));
    add_block(particles, V(0, w), V(length, w + t), d, S(rho0), ParticleKind::wall, 0, S(mass));
    return Domain<2, S>{V(0, -t), V(length, w + t), {Boundary::periodic, Boundary::open}};
}

/// \brief Sets the solver options every channel flow needs: spacing, density and the driving
/// body force along x; for a weakly compressible solver also the expected maximum speed (which
/// sets c0) and no artificial viscosity or density diffusion, which would add their own
/// dissipation to the profile.
template <class Options>
void configure_channel(Options& o, double dx, double rho0, double body_force, double max_velocity) {
    using S = decltype(o.sph.dx);
    o.sph.dx = static_cast<S>(dx);
    o.sph.rho0 = static_cast<S>(rho0);
    o.sph.gravity = decltype(o.sph.gravity)::Zero();
    o.sph.gravity[0] = static_cast<S>(body_force);
    if constexpr (requires { o.alpha; }) {
        o.max_velocity = max_velocity;
        o.alpha = 0;
        o.delta = 0;
    }
}

/// \brief Start-up Poiseuille flow between plates y = 0 and y = L, from rest, driven by the body
/// force F (m/s^2), kinematic viscosity nu (Morris, Fox & Zhu 1997, J. Comput. Phys. 136, eq. 21):
/// u(y, t) = F y (L - y) / (2 nu) - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi y / L) exp(-(2n+1)^2 pi^2 nu t / L^2).
inline double poiseuille_velocity(double y, double t, double L, double F, double nu, int terms = 200) {
    double u = F * y * (L - y) / (2 * nu);
    const double pi = std::numbers::pi;
    for (int n = 0; n < terms; ++n) {
        const double k = 2 * n + 1;
        u -= 4 * F * L * L / (nu * pi * pi * pi * k * k * k) * std::sin(k * pi * y / L) * std::exp(-k * k * pi * pi * nu * t / (L * L));
    }
    return u;
}

/// \brief One point of the profile: mean x-velocity of the fluid particles in a band of
/// height dx centred at y.
struct ProfilePoint {
    double y = 0, u = 0;
};

/// \brief The velocity profile across the channel: bands of height dx from y = 0 to width.
template <class P>
std::vector<ProfilePoint> channel_profile(const P& particles, const ChannelGeometry& g, double dx) {
    const auto bands = static_cast<std::size_t>(std::lround(g.width / dx));
    std::vector<double> sum(bands, 0.0);
    std::vector<std::size_t> count(bands, 0);
    const auto x = particles[field::position];
    const auto v = particles[field::velocity];
    const auto kind = particles[field::kind];
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (kind[i] != ParticleKind::fluid) continue;
        const auto band = static_cast<long>(std::floor(static_cast<double>(x[i][1]) / dx));
        if (band < 0 || band >= static_cast<long>(bands)) continue;
        sum[static_cast<std::size_t>(band)] += static_cast<double>(v[i][0]);
        ++count[static_cast<std::size_t>(band)];
    }
    std::vector<ProfilePoint> profile;
    for (std::size_t b = 0; b < bands; ++b)
        if (count[b] > 0) profile.push_back({(static_cast<double>(b) + 0.5) * dx, sum[b] / static_cast<double>(count[b])});
    return profile;
}

/// \brief A plug flow's measured plug: its speed (the largest band speed) and its width, the
/// distance between the two points where the profile crosses `fraction` of that speed, found by
/// linear interpolation between bands on the lower side (the profile is taken as symmetric about
/// the centre line `width / 2`).
struct Plug {
    double speed = 0, width = 0;
};
inline Plug measure_plug(const std::vector<ProfilePoint>& profile, double width, double fraction = 0.99) {
    Plug plug;
    for (const auto& pt : profile) plug.speed = std::max(plug.speed, pt.u);
    const double level = fraction * plug.speed;
    for (std::size_t k = 1; k < profile.size(); ++k) {
        const auto &a = profile[k - 1], &b = profile[k];
        if (a.u < level && b.u >= level) {
            plug.width = width - 2 * (a.y + (level - a.u) / (b.u - a.u) * (b.y - a.y));
            break;
        }
    }
    return plug;
}

}  // namespace shoal
