#pragma once
// The dam_break driver's options: declared, parsed and checked here, so the driver
// (examples/dam_break.cpp) and the option fuzzer (tests/fuzz/fuzz_driver_options.cpp) share them.
#include <optional>
#include <string>
#include <vector>

#include <shoal/io/cli.hpp>
#include <shoal/pressure/laplacian.hpp>
#include <shoal/scenes/dam_break.hpp>

#include "run_control_options.hpp"

#ifndef SHOAL_VALIDATION_DATA_DIR
#define SHOAL_VALIDATION_DATA_DIR "../shared/data/validation"
#endif

namespace dam_break {

struct Options : examples::RunControl {
    std::string solver = "wcsph", kernel = "cubic", ppe_operator = "consistent", out = "dam_break_out", data_dir = SHOAL_VALIDATION_DATA_DIR;
    std::string wcsph_scheme = "symplectic";
    double dx = 0.02, t_end = 1.0, output_every = 0.01, vtu_every = 0.1;
    std::optional<double> dt;
    shoal::DamBreakGeometry geometry{};
    std::string probe_heights;  // comma-separated heights of pressure sensors on the downstream wall, m
    double alpha = 0.02;        // WCSPH artificial viscosity
    double wall_clearance = 0.5;  // ConsistentISPH's wall contact (boundary/wall_contact.hpp), in dx
    double shifting = 0.0;        // ConsistentISPH's Fickian shifting coefficient A (0: none)
    double pair_clearance = 0.5;  // ConsistentISPH's fluid-fluid collision distance, in dx (0: none)
    double band_divergence = shoal::ConsistentLaplacian{}.band_divergence;  // where the consistent rows' band starts
    std::optional<double> cfl;    // the Courant number; absent: cfl_for(solver)
    double pressure_cfl = 0.6;    // ISPH's pressure limit C_p, dt <= C_p h / sqrt(P_max / rho); see cfl_for
};

// The default Courant number. ISPH: 0.8, four times the library's 0.2, with the pressure limit
// at 0.6 (the library's 0.4; a still tank goes unstable above 0.69-0.76). Measured on this dam
// break (open tank, cubic, 1 s) against 0.4 and 0.4: the same front against Martin & Moyce to
// 0.7 % at dx = 0.05, 0.02 and 0.01 m, in 0.53-0.62 of the steps and 0.55-0.58 of the wall time
// (docs/benchmarks.md, session 24). WCSPH: the library's acoustic 0.2.
inline double cfl_for(const Options& opt) { return opt.cfl.value_or(opt.solver == "isph" ? 0.8 : 0.2); }

inline std::vector<double> parse_heights(const std::string& text, double tank_height) {
    return shoal::parse_number_list("probe-heights", text, 0.0, tank_height, false, "height (m)");
}

// Reads the command line into `opt`. Returns false when --help was asked; throws
// shoal::invalid_argument naming a bad option.
inline bool parse(int argc, const char* const* argv, Options& opt) {
    shoal::CommandLine cli("dam_break", "2D dam break (Martin & Moyce 1952 geometry by default: column a x 2a).");
    cli.choice("solver", opt.solver, "time integration scheme", {"isph", "wcsph"})
        .choice("ppe-operator", opt.ppe_operator,
                "ISPH pressure operator: consistent (div of the pressure gradient) or morris (the paper's, P = 0 on the flagged surface)",
                {"consistent", "morris"})
        .choice("kernel", opt.kernel, "smoothing kernel", {"cubic", "wendland-c2", "wendland-c4", "quintic"})
        .number("dx", opt.dx, "particle spacing, m", 1e-4, 1.0)
        .number("t-end", opt.t_end, "simulated time, s", 1e-6, 1e4)
        .optional_number("dt", opt.dt, "fixed time step, s (absent: adaptive)", 1e-9, 1.0)
        .optional_number("cfl", opt.cfl,
                         "adaptive dt: Courant number C, dt <= C h / |V|max (ISPH) or C h / (c0 + |V|max) (WCSPH) "
                         "(absent: 0.8 for isph, 0.2 for wcsph; docs/benchmarks.md, time to solution)",
                         1e-3, 1.0)
        .number("pressure-cfl", opt.pressure_cfl,
                "ISPH: adaptive dt also <= C_p h / sqrt(P_max / rho), the speed of the pressure field (a still tank is unstable above "
                "0.69-0.76; docs/benchmarks.md, time to solution)",
                1e-3, 1.0)
        .number("column-width", opt.geometry.column_width, "water column width a, m", 1e-3, 1e3)
        .number("column-height", opt.geometry.column_height, "water column height, m", 1e-3, 1e3)
        .number("tank-length", opt.geometry.tank_length, "tank length, m", 1e-3, 1e3)
        .number("tank-height", opt.geometry.tank_height, "tank height, m", 1e-3, 1e3)
        .flag("closed-top", opt.geometry.closed_top, "put a wall-particle lid on the tank (a jet up the far wall stays inside)")
        .number("output-every", opt.output_every, "seconds between front.csv rows", 1e-6, 1e4)
        .number("vtu-every", opt.vtu_every, "seconds between VTU snapshots", 1e-6, 1e4)
        .text("out", opt.out, "output folder")
        .text("validation-data", opt.data_dir, "folder with the Martin & Moyce table, for front.png")
        .text("probe-heights", opt.probe_heights, "heights (m, comma-separated) of pressure sensors on the downstream wall; writes wall_pressure.csv (t,y,p)")
        .number("wall-clearance", opt.wall_clearance,
                "ISPH (consistent operator): a fluid particle closer than this many dx to a wall particle loses its approach velocity",
                1e-3, 1.0)
        .number("pair-clearance", opt.pair_clearance,
                "ISPH (consistent operator): two fluid particles closer than this many dx lose their approach velocity "
                "(momentum-conserving collision; keeps the splash from clumping; 0: off)",
                0.0, 1.0)
        .number("band-divergence", opt.band_divergence,
                "ISPH (consistent operator): the two-ring PPE rows grow from flagged particles whose position divergence is below "
                "this x the dimension, and those in reach of one (0: from every flagged particle; docs/isph_status.md, session 21)",
                0.0, 1.0)
        .number("shifting", opt.shifting,
                "ISPH (consistent operator): Fickian shifting coefficient A (Lind et al. 2012; 0: none). Experimental: it keeps particles "
                "from clumping, but with A = 2 the fluid expands (docs/isph_status.md, session 18)",
                0.0, 100.0)
        .number("alpha", opt.alpha, "WCSPH artificial viscosity (Monaghan alpha)", 0.0, 2.0)
        .choice("wcsph-scheme", opt.wcsph_scheme, "WCSPH time integration: symplectic (two rate evaluations per step) or verlet (one)",
                {"symplectic", "verlet"});
    examples::declare_run_control(cli, opt, 1e4);
    return cli.parse(argc, argv);
}

// Every check that needs no particles, before anything is built or written.
inline void check_options(const Options& opt) {
    opt.geometry.validate();
    parse_heights(opt.probe_heights, opt.geometry.tank_height);
}

}  // namespace dam_break
