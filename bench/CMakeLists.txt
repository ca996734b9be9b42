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

# The solver-step benchmarks are the slowest programs to compile (about 2 and 1 minutes) and are
# only ever run by hand: built by `cmake --build build --target bench`, not by default. CI checks
# that they compile (clang -fsyntax-only, .ci/run).
add_executable(bench_step EXCLUDE_FROM_ALL bench_step.cpp)
target_link_libraries(bench_step PRIVATE shoal::shoal shoal_warnings benchmark::benchmark)

# The speed-versus-accuracy study (docs/accuracy/accuracy_vs_cost.md); its reduced grid runs as a test.
add_executable(accuracy_vs_cost accuracy_vs_cost.cpp)
target_link_libraries(accuracy_vs_cost PRIVATE shoal::shoal shoal_warnings shoal_driver_cli)
if(NOT SHOAL_VALIDATION_DATA_DIR)
  set(SHOAL_VALIDATION_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/validation")
endif()
target_compile_definitions(accuracy_vs_cost PRIVATE
  SHOAL_VALIDATION_DATA_DIR="${SHOAL_VALIDATION_DATA_DIR}"
  SHOAL_PLOT_ACCURACY_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_accuracy_vs_cost.py")
# The study and the DualSPHysics peer benchmark compare the dam break with Martin & Moyce's
# table: their tests need the data.
if(SHOAL_BUILD_TESTS AND NOT EXISTS "${SHOAL_VALIDATION_DATA_DIR}/dambreak_martin_moyce_1952_front.csv")
  message(WARNING "validation data not found in ${SHOAL_VALIDATION_DATA_DIR}: the accuracy study's and the peer benchmark's tests are left out")
elseif(SHOAL_BUILD_TESTS)
  find_program(SHOAL_BENCH_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  add_test(NAME bench_accuracy_vs_cost_reduced
    COMMAND ${SHOAL_BENCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_accuracy_vs_cost.py
            $<TARGET_FILE:accuracy_vs_cost> ${CMAKE_CURRENT_BINARY_DIR}/accuracy_vs_cost_reduced)
  set(_bench_tests bench_accuracy_vs_cost_reduced)
  if(TARGET dam_break)  # the peer benchmark's own checks, against a stand-in for DualSPHysics
    add_test(NAME bench_peer_dualsphysics_checks
      COMMAND ${SHOAL_BENCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_peer_dualsphysics.py
              $<TARGET_FILE:dam_break> ${CMAKE_CURRENT_BINARY_DIR}/peer_dualsphysics_check)
    list(APPEND _bench_tests bench_peer_dualsphysics_checks)
  endif()
  set_tests_properties(${_bench_tests} PROPERTIES LABELS "bench" ENVIRONMENT "OMP_NUM_THREADS=1")
endif()

add_executable(viscous_step_trade EXCLUDE_FROM_ALL viscous_step_trade.cpp)
target_link_libraries(viscous_step_trade PRIVATE shoal::shoal shoal_warnings)

# Benchmarks are never run as timed tests; build them all with `cmake --build build --target bench`
# and run them by hand:
#   build/bench/bench_kernels   build/bench/bench_neighbours   build/bench/bench_step   build/bench/viscous_step_trade
#   build/bench/accuracy_vs_cost --out docs/accuracy   (about 45 minutes; docs/accuracy/accuracy_vs_cost.md)
add_custom_target(bench)
add_dependencies(bench bench_kernels bench_neighbours bench_step accuracy_vs_cost viscous_step_trade)
