// Writes the seed corpus of fuzz_checkpoint: valid checkpoints of fuzz::Solver (no particles,
// three particles, a small dam break with its walls) into the folder given as argument.
#include <cstdio>
#include <filesystem>

#include <shoal/io/checkpoint.hpp>
#include <shoal/scenes/dam_break.hpp>

#include "fuzz_solver.hpp"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_checkpoint_seeds DIR\n");
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    const auto signature = shoal::checkpoint_signature<fuzz::Solver>();
    using State = typename fuzz::Solver::state_type;

    State empty;
    shoal::write_checkpoint(dir / "empty.ckp", empty, signature);

    State three;
    three.particles.resize(3);
    for (std::size_t i = 0; i < 3; ++i) {
        three.particles[shoal::field::position][i] = {0.1 * static_cast<double>(i), 0.2};
        three.particles[shoal::field::density][i] = 1000;
    }
    three.time = 0.5;
    three.step = 7;
    shoal::write_checkpoint(dir / "three.ckp", three, signature);

    State tank;
    shoal::DamBreakGeometry g{.column_width = 0.1, .column_height = 0.2, .tank_length = 0.4, .tank_height = 0.3};
    (void)shoal::build_dam_break(tank.particles, g, 0.05, 1000.0, 2);
    shoal::write_checkpoint(dir / "dam_break.ckp", tank, signature);
    std::printf("make_checkpoint_seeds: 3 checkpoints in %s\n", dir.string().c_str());
    return 0;
}
