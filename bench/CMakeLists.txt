find_package(benchmark REQUIRED)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp)

add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE shoal::shoal shoal_warnings benchmark::benchmark_main)

add_executable(bench_neighbours bench_neighbours.cpp)
target_link_libraries(bench_neighbours PRIVATE shoal::shoal shoal_warnings benchmark::benchmark)
if(NANOFLANN_INCLUDE_DIR)
  target_include_directories(bench_neighbours SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})
  target_compile_definitions(bench_neighbours PRIVATE SHOAL_BENCH_WITH_NANOFLANN=1)
else()
  message(WARNING "nanoflann.hpp not found (Debian package libnanoflann-dev): the peer benchmark is left out")
endif()

add_executable(viscous_step_trade viscous_step_trade.cpp)
target_link_libraries(viscous_step_trade PRIVATE shoal::shoal shoal_warnings)

# Benchmarks are built with the tests but never run as timed tests; run them by hand:
#   build/bench/bench_kernels   build/bench/bench_neighbours   build/bench/viscous_step_trade
add_custom_target(bench DEPENDS bench_kernels bench_neighbours viscous_step_trade)
