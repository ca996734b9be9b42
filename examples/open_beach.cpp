// open_beach: the seed paper's open sandy beach (its section 5.1, Figs. 1-3). An 18 m flume,
// 0.6 m still water, a piston wave-maker at x = 0 moving with u(t) = sin(2 pi t) m/s, a 6 %
// beach of Cross-fluid sand (tau_B = 250 Pa rippled, 750 Pa smooth). Writes OUT/gauges.csv
// (t,x,eta), profile.csv (t,x,y), metrics.csv, particles_*.vtu + particles.pvd, snapshot_*.png
// and the summary line. Exit codes: 2 bad input, 3 numerical failure.
#include "beach_driver.hpp"

int main(int argc, char** argv) {
    return beach::main(argc, argv, "open_beach", "The paper's open sandy beach under piston waves (2D, water over Cross-fluid sand).",
                       beach::open_beach_defaults());
}
