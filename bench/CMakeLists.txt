# SPDX-License-Identifier: MIT
# Benchmarks (TERRAWHEEL_BUILD_BENCHMARKS=ON). `python bench/run.py` configures, builds and runs all of them and
# checks them against bench/targets.toml.
find_package(benchmark REQUIRED)

# Google Benchmark suite: cold, warm, sweeps, batches, one residual evaluation.
add_executable(bench_solver cpp/bench_solver.cpp)
target_link_libraries(bench_solver PRIVATE terrawheel::terrawheel benchmark::benchmark)

# Google Benchmark cases of TabulatedWheel: evaluation, and the build of the paper's table.
add_executable(bench_tabulated cpp/bench_tabulated.cpp)
target_link_libraries(bench_tabulated PRIVATE terrawheel::terrawheel benchmark::benchmark)

# Zero allocations per steady-state solve (a plain executable; exit status 0 = pass).
add_executable(alloc_check cpp/alloc_check.cpp)
target_link_libraries(alloc_check PRIVATE terrawheel::terrawheel)

# Accuracy against a converged reference vs the cost of a warm solve along the sweep to the branch end, per
# (quadrature_nodes, tolerance); the default row is the warm-sweep target.
add_executable(accuracy cpp/accuracy.cpp)
target_link_libraries(accuracy PRIVATE terrawheel::terrawheel)

# Cold solves over the census of random plausible cases (the generator of tests/cpp/census.hpp).
add_executable(census_cold cpp/census_cold.cpp)
target_include_directories(census_cold PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp)
target_link_libraries(census_cold PRIVATE terrawheel::terrawheel)

# JSON results of the baseline's cases, for the cross-check with the SciPy implementation.
add_executable(cases cpp/cases.cpp)
target_link_libraries(cases PRIVATE terrawheel::terrawheel)

# Fixed work for callgrind (`python bench/run.py --profile`, bench/profile.py).
add_executable(profile_driver cpp/profile_driver.cpp)
target_link_libraries(profile_driver PRIVATE terrawheel::terrawheel)

# The drive-cycle rover of examples/cpp (4 wheels solved per step): its step times (bench/run.py, rover_p99).
add_executable(rover_cycle ${PROJECT_SOURCE_DIR}/examples/cpp/rover_drive_cycle.cpp)
target_link_libraries(rover_cycle PRIVATE terrawheel::terrawheel)

foreach(target bench_solver bench_tabulated alloc_check accuracy census_cold cases profile_driver rover_cycle)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endforeach()

# Registered under ctest when the tests are enabled (the top level calls enable_testing() before this file).
add_test(NAME bench_allocation COMMAND alloc_check)
