// seawall: the seed paper's beach with a seawall (its section 5.2, Fig. 4): the open-beach flume
// shortened to 16.5 m, with an impermeable vertical wall standing on the beach at x = 15.5 m,
// just seaward of the still-water shoreline (16 m), so the waves reflect from it and scour its
// toe. Same options and outputs as open_beach, plus --seawall-x.
#include "beach_driver.hpp"

int main(int argc, char** argv) {
    return beach::main(argc, argv, "seawall", "The paper's sandy beach with a vertical seawall under piston waves (2D).",
                       beach::seawall_defaults());
}
