#pragma once
/// \file
/// \brief Ready compositions of `ThreeStepISPH`: the paper's and the validated one.
///
/// A composition names every policy of the step (integrators/composition.hpp):
/// | member            | family (concept)                              | choices |
/// |-------------------|-----------------------------------------------|---------|
/// | `kernel<D, S>`    | Kernel (kernels/concepts.hpp)                 | CubicSpline, QuinticSpline, WendlandC2, WendlandC4 |
/// | `search<D, S>`    | NeighbourSearch (neighbours/concepts.hpp)     | CellList, AllPairs |
/// | `rheology`        | Rheology (rheology/concepts.hpp), or Phases<> | Newtonian, Bingham, Cross, ..., Phases<Newtonian, Cross> |
/// | `pressure_solver` | PressureSolver (pressure/concepts.hpp)        | EigenBiCGSTAB<P>, RestartedGMRES<P>, JacobiRelaxation |
/// | `viscous`         | ViscousOperator (operators/concepts.hpp)      | MorrisViscosity, StressDivergence, ImplicitMorrisViscosity |
/// | `source`          | PressureSource                                | DensityInvariantSource, DivergenceFreeSource, StabilisedSource, StartingDensitySource |
/// | `free_surface`    | FreeSurfaceDetection (boundary/concepts.hpp)  | DensityRatioSurface, PositionDivergenceSurface, NoFreeSurface |
/// | `shifting`        | ParticleShifting (integrators/concepts.hpp)   | NoShifting, FickianShifting |
/// | `laplacian`       | PpeLaplacian                                  | MorrisLaplacian, ConsistentLaplacian |
/// | `wall_contact`    | WallContactPolicy                             | NoWallContact, WallCollision |
/// | `damping`         | VelocityDamping (boundary/concepts.hpp)       | NoDamping, DampingZone |
///
/// A composition may also name the default of `Options::predictor_fraction` (beta in
/// r* = r + beta dt V**) as `static constexpr double predictor_fraction`; 1 (the paper's) otherwise.

#include <Eigen/SparseCore>
#include <type_traits>

#include "shoal/boundary/damping_zone.hpp"
#include "shoal/boundary/free_surface.hpp"
#include "shoal/boundary/wall_contact.hpp"
#include "shoal/integrators/shifting.hpp"
#include "shoal/kernels/cubic_spline.hpp"
#include "shoal/kernels/quintic_spline.hpp"
#include "shoal/neighbours/cell_list.hpp"
#include "shoal/operators/implicit_viscosity.hpp"
#include "shoal/operators/viscosity.hpp"
#include "shoal/pressure/eigen_solver.hpp"
#include "shoal/pressure/laplacian.hpp"
#include "shoal/pressure/multigrid.hpp"
#include "shoal/pressure/source.hpp"
#include "shoal/rheology/newtonian.hpp"
#include "shoal/rheology/phases.hpp"

namespace shoal::isph {

/// \brief Selector: the density ratio (the paper's rho*/rho0 < 0.98) with one phase, the position
/// divergence with several. Next to a sand-water interface the number density dips to 0.98, and
/// density-ratio flags there switched on consistent rows inside the fluid, which seeded pressure
/// noise; with one phase the density ratio settles a still tank and a Bingham column better.
struct PhaseAwareSurface {
    template <class Context>
    using select = std::conditional_t<(phase_count_v<typename Context::rheology> > 1), PositionDivergenceSurface, DensityRatioSurface>;
};

/// \brief Selector: GMRES preconditioned by the multigrid built for consistent rows,
/// `SurfaceBlockAMG` in 2D and `SurfaceRowsAMG` in 3D (whose exact block leaves the rows'
/// neighbours out, so that it stays small in 3D's larger supports); pressure/multigrid.hpp.
struct SurfaceMultigrid {
    template <class Context>
    using select = std::conditional_t<Context::dim == 3, RestartedGMRES<SurfaceRowsAMG>, RestartedGMRES<SurfaceBlockAMG>>;
};

/// \brief The paper's composition (Shao & Lo 2003 as the seed paper uses it): cubic spline,
/// Morris Laplacian with P = 0 on particles flagged by rho*/rho0 < 0.98, the density-invariant
/// source, the stress-divergence viscous term, no shifting. It does not settle a still tank
/// (docs/validation.md); kept to reproduce the paper's method.
struct Paper {
    template <int Dim, class Scalar>
    using kernel = CubicSpline<Dim, Scalar>;
    template <int Dim, class Scalar>
    using search = CellList<Dim, Scalar>;
    using rheology = Newtonian;
    using pressure_solver = EigenBiCGSTAB<Eigen::IncompleteLUT>;
    using viscous = StressDivergence;
    using source = DensityInvariantSource;
    using free_surface = DensityRatioSurface;
    using shifting = NoShifting;
    using laplacian = MorrisLaplacian;
    using wall_contact = NoWallContact;
    using damping = NoDamping;
};

/// \brief The validated composition, the library's default (docs/validation.md): the consistent
/// operator near the free surface with Morris's elsewhere, the stabilised source, the quintic
/// spline (with the cubic spline a square starting lattice collapses under load), Morris's
/// viscous form (the stress divergence leaves odd-even velocity modes undamped), GMRES with the
/// surface multigrid, and `WallCollision`, which keeps fast fluid out of the wall particles (a
/// run-up that ends inside a wall's first layer costs the pressure rows there their consistency).
struct Consistent {
    template <int Dim, class Scalar>
    using kernel = QuinticSpline<Dim, Scalar>;
    template <int Dim, class Scalar>
    using search = CellList<Dim, Scalar>;
    using rheology = Newtonian;
    using pressure_solver = SurfaceMultigrid;
    using viscous = MorrisViscosity;
    using source = StabilisedSource;
    using free_surface = PhaseAwareSurface;
    using shifting = NoShifting;
    using laplacian = ConsistentLaplacian;
    using wall_contact = WallCollision;
    using damping = NoDamping;
};

/// \brief The validated composition for water waves (docs/wave_flume.md): `Consistent` with
/// beta = 1/2, whose step is neutral for an oscillation (the amplification factor
/// sqrt(1 - (beta - 1/2)(omega dt)^2) is 1; the paper's beta = 1 takes exp(-pi omega dt / 2) of a
/// wave's amplitude per period), and the source whose density term undoes expansion against each
/// particle's starting density (`StartingDensitySource`: compression-only, a wave's fluid expands
/// and the free-surface flags spread down). No shifting: Fickian shifting (Lind et al. 2012)
/// halves the loss of a steep wave (H/L 0.057) at 15 particles per depth but damps a gentle one.
struct Waves : Consistent {
    using source = StartingDensitySource;
    static constexpr double predictor_fraction = 0.5;
};

}  // namespace shoal::isph
