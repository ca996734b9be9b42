// The test executables' main: Catch2's runner, after the allocator setting that the drivers and
// benchmarks use (core/memory.hpp), so the tests time and exercise what the programs run.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "shoal/core/memory.hpp"

int main(int argc, char* argv[]) {
    shoal::retain_freed_memory();
    return Catch::Session().run(argc, argv);
}
