// dam_break: the paper's validation problem. A water column (width a, height 2a by default
// 1 m x 2 m) collapses in a tank; writes OUT/front.csv (t,front_x,column_height), VTU snapshots
// with a ParaView series, and the summary line. Exit codes: 2 bad input, 3 numerical failure,
// 130/143 stopped by SIGINT/SIGTERM (after writing OUT/checkpoint.bin; --restart continues it).
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <vector>
#include <string>
#include <utility>

#include <shoal/integrators/three_step_isph.hpp>
#include <shoal/integrators/wcsph.hpp>
#include <shoal/io/cli.hpp>
#include <shoal/io/csv.hpp>
#include <shoal/io/vtu.hpp>
#include <shoal/kernels/quintic_spline.hpp>
#include <shoal/kernels/wendland.hpp>
#include <shoal/run.hpp>
#include <shoal/scenes/dam_break.hpp>
#include <shoal/scenes/probes.hpp>

namespace {

struct Options {
    std::string solver = "wcsph", kernel = "cubic", ppe_operator = "consistent", out = "dam_break_out", data_dir = SHOAL_VALIDATION_DATA_DIR;
    std::string restart;
    double dx = 0.02, t_end = 1.0, output_every = 0.01, vtu_every = 0.1, checkpoint_every = 0;
    std::optional<double> dt;
    shoal::DamBreakGeometry geometry{};
    int threads = 0;
    std::string probe_heights;  // comma-separated heights of pressure sensors on the downstream wall, m
    double alpha = 0.02;        // WCSPH artificial viscosity
};

std::vector<double> parse_heights(const std::string& text, double tank_height) {
    std::vector<double> heights;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        char* end = nullptr;
        const double y = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !(y >= 0 && y <= tank_height))
            throw shoal::invalid_argument("option --probe-heights: '" + item + "' is not a height in [0, " +
                                          shoal::detail::to_text(tank_height) + "] m");
        heights.push_back(y);
    }
    return heights;
}

// OUT/front.png: the front against Martin & Moyce, drawn by plot_dam_break.py (matplotlib).
// A missing plotter is a warning: the CSV is the result, the picture a convenience.
void plot_front(const Options& opt) {
    char label[64];
    std::snprintf(label, sizeof label, "%s, dx = %g m", opt.solver.c_str(), opt.dx);
    const std::string cmd = "/usr/bin/python3 \"" SHOAL_PLOT_SCRIPT "\" \"" + opt.out + "/front.png\" " +
                            std::to_string(opt.geometry.column_width) + " \"" + opt.data_dir + "\" \"" + opt.out + "=" +
                            label + "\" > /dev/null";
    if (std::system(cmd.c_str()) != 0)
        std::fprintf(stderr, "dam_break: warning: could not draw %s/front.png (needs python3-matplotlib)\n", opt.out.c_str());
}

template <class Solver>
void configure(typename Solver::Options& o, const Options& opt) {
    o.sph.dx = opt.dx;
    if constexpr (requires { o.max_velocity; }) {
        o.max_velocity = 2 * std::sqrt(9.81 * opt.geometry.column_height);  // shallow-water front speed
        o.alpha = opt.alpha;
    }
}

template <template <int, class> class Kernel, class Solver>
int simulate(const Options& opt) {
    typename Solver::Options so;
    configure<Solver>(so, opt);
    typename Solver::state_type state;
    const int layers = shoal::wall_layers_for<Kernel<2, double>>(so.sph.h_over_dx);
    const auto domain = shoal::build_dam_break(state.particles, opt.geometry, opt.dx, so.sph.rho0, layers);
    Solver solver(so, domain);  // closed: a particle thrown out of the tank stops the run with exit code 3
    if constexpr (requires { solver.set_hydrostatic(state, 1.0); }) solver.set_hydrostatic(state, opt.geometry.column_height);
    std::optional<double> t_restart;
    if (!opt.restart.empty()) {
        const std::size_t built = state.particles.size();
        t_restart = shoal::restart_from(opt.restart, state, shoal::checkpoint_signature<Solver>());
        if (state.particles.size() != built)
            shoal::throw_invalid("option --restart", static_cast<double>(state.particles.size()),
                                 "a checkpoint of this tank (" + std::to_string(built) + " particles): give the options of the run that wrote it");
        if (!(opt.t_end > *t_restart))
            shoal::throw_invalid("option --t-end", opt.t_end, "> the checkpoint's time " + shoal::detail::to_text(*t_restart) + " s");
    }

    shoal::RunOptions run;
    run.t_end = opt.t_end;
    run.output_every = opt.output_every;
    if (opt.dt) run.time_step = shoal::FixedTimeStep{.dt = *opt.dt};
    run.checkpoint_every = opt.checkpoint_every;
    run.checkpoint_file = std::filesystem::path(opt.out) / "checkpoint.bin";
    run.failure_file = std::filesystem::path(opt.out) / "last_good_state.bin";  // written only on a numerical failure
    run.validate();  // before anything is written

    const std::vector<double> probes = parse_heights(opt.probe_heights, opt.geometry.tank_height);
    std::filesystem::create_directories(opt.out);
    // A restart continues the files of the run it resumes (rows after the checkpoint dropped).
    auto front = shoal::CsvWriter::open(std::filesystem::path(opt.out) / "front.csv", "t,front_x,column_height", t_restart);
    std::optional<shoal::CsvWriter> wall_pressure;
    if (!probes.empty()) wall_pressure.emplace(shoal::CsvWriter::open(std::filesystem::path(opt.out) / "wall_pressure.csv", "t,y,p", t_restart));
    const Kernel<2, double> kernel{};
    auto series = shoal::PvdSeries::open(std::filesystem::path(opt.out) / "particles.pvd", t_restart);
    double next_vtu = t_restart ? shoal::detail::next_multiple(*t_restart, opt.vtu_every) : 0.0;
    bool skip_first = t_restart.has_value();     // the resumed state's rows are already in the files
    const shoal::StopOnSignals stop_on_signals;  // SIGINT/SIGTERM: final checkpoint, exit 130/143
    const auto summary = shoal::run(solver, state, run, [&](const auto& s) {
        if (std::exchange(skip_first, false)) return;
        const auto f = shoal::measure_dam_break(s.particles, opt.dx);
        front.row(s.time, f.front_x, f.column_height);
        for (double y : probes)
            wall_pressure->row(s.time, y,
                               shoal::probe_pressure(kernel, s.particles, so.sph.h(), shoal::Vec<double, 2>(opt.geometry.tank_length, y)));
        if (s.time >= next_vtu - 1e-9 || s.time >= opt.t_end - 1e-9) {
            const std::string name = "particles_" + std::to_string(series.size()) + ".vtu";
            shoal::write_vtu(std::filesystem::path(opt.out) / name, s.particles);
            series.add(s.time, name);
            next_vtu += opt.vtu_every;
        }
    });
    plot_front(opt);
    std::fprintf(stderr, "%s\n", summary.line().c_str());
    return 0;
}

template <template <int, class> class Kernel>
int with_kernel(const Options& opt) {
    if (opt.solver == "wcsph") return simulate<Kernel, shoal::WCSPH<2, double, Kernel>>(opt);
    std::fprintf(stderr, "dam_break: warning: the ISPH solver is experimental and not yet validated\n");
    if (opt.ppe_operator == "morris") return simulate<Kernel, shoal::ThreeStepISPH<2, double, Kernel>>(opt);
    // The consistent operator near the free surface (Morris elsewhere) with the stabilised source.
    return simulate<Kernel, shoal::ConsistentISPH<2, double, Kernel>>(opt);
}

}  // namespace

int main(int argc, char** argv) {
    Options opt;
    shoal::CommandLine cli("dam_break", "2D dam break (Martin & Moyce 1952 geometry by default: column a x 2a).");
    cli.choice("solver", opt.solver, "time integration scheme", {"isph", "wcsph"})
        .choice("ppe-operator", opt.ppe_operator,
                "ISPH pressure operator: consistent (div of the pressure gradient) or morris (the paper's, P = 0 on the flagged surface)",
                {"consistent", "morris"})
        .choice("kernel", opt.kernel, "smoothing kernel", {"cubic", "wendland-c2", "wendland-c4", "quintic"})
        .number("dx", opt.dx, "particle spacing, m", 1e-4, 1.0)
        .number("t-end", opt.t_end, "simulated time, s", 1e-6, 1e4)
        .optional_number("dt", opt.dt, "fixed time step, s (absent: adaptive)", 1e-9, 1.0)
        .number("column-width", opt.geometry.column_width, "water column width a, m", 1e-3, 1e3)
        .number("column-height", opt.geometry.column_height, "water column height, m", 1e-3, 1e3)
        .number("tank-length", opt.geometry.tank_length, "tank length, m", 1e-3, 1e3)
        .number("tank-height", opt.geometry.tank_height, "tank height, m", 1e-3, 1e3)
        .number("output-every", opt.output_every, "seconds between front.csv rows", 1e-6, 1e4)
        .number("vtu-every", opt.vtu_every, "seconds between VTU snapshots", 1e-6, 1e4)
        .text("out", opt.out, "output folder")
        .text("validation-data", opt.data_dir, "folder with the Martin & Moyce table, for front.png")
        .text("probe-heights", opt.probe_heights, "heights (m, comma-separated) of pressure sensors on the downstream wall; writes wall_pressure.csv (t,y,p)")
        .number("alpha", opt.alpha, "WCSPH artificial viscosity (Monaghan alpha)", 0.0, 2.0)
        .integer("threads", opt.threads, "OpenMP threads (0: all)", 0, 1024)
        .number("checkpoint-every", opt.checkpoint_every, "simulated s between checkpoints OUT/checkpoint.bin (0: only on SIGINT/SIGTERM)", 0.0, 1e4)
        .text("restart", opt.restart, "continue from this checkpoint (give the same options as the run that wrote it)");
    return shoal::driver_main("dam_break", [&] {
        if (!cli.parse(argc, argv)) return 0;
        opt.geometry.validate();
        if (opt.threads > 0) shoal::set_threads(opt.threads);
        if (opt.kernel == "cubic") return with_kernel<shoal::CubicSpline>(opt);
        if (opt.kernel == "wendland-c2") return with_kernel<shoal::WendlandC2>(opt);
        if (opt.kernel == "wendland-c4") return with_kernel<shoal::WendlandC4>(opt);
        return with_kernel<shoal::QuinticSpline>(opt);
    });
}
