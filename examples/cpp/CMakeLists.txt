# SPDX-License-Identifier: MIT
# C++ examples. Built with the project (-DTERRAWHEEL_BUILD_EXAMPLES=ON), or on their own against an installed
# terrawheel: cmake -S examples/cpp -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.18)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  project(terrawheel_examples LANGUAGES CXX)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_package(terrawheel CONFIG REQUIRED)
endif()

# A four-wheel rover climbing a slope of the paper's sand, one Solver per wheel, 1 kHz for 10 s.
add_executable(rover_on_sand rover_on_sand.cpp)
target_link_libraries(rover_on_sand PRIVATE terrawheel::terrawheel)
target_compile_options(rover_on_sand PRIVATE -Wall -Wextra -Wpedantic)

# The same rover through a drive cycle from what a simulator has (travel speed, angular velocity, load): drives off,
# climbs, coasts, brakes to a stop and stands still, with its energy ledger and the time per step.
add_executable(rover_drive_cycle rover_drive_cycle.cpp)
target_link_libraries(rover_drive_cycle PRIVATE terrawheel::terrawheel)
target_compile_options(rover_drive_cycle PRIVATE -Wall -Wextra -Wpedantic)

# Smoke tests under ctest when the project's tests are enabled: a short climb, and a slope too steep for the wheels,
# which dig to the end of their equilibrium branch (the example exits non-zero if its state becomes non-finite or a
# wheel cannot be solved at rest).
if(TERRAWHEEL_BUILD_TESTS)
  add_test(NAME example_rover_on_sand_climb
    COMMAND rover_on_sand --duration 3 ${CMAKE_CURRENT_BINARY_DIR}/rover_on_sand_climb.csv)
  add_test(NAME example_rover_on_sand_tabulated
    COMMAND rover_on_sand --tabulated --duration 3 ${CMAKE_CURRENT_BINARY_DIR}/rover_on_sand_tabulated.csv)
  add_test(NAME example_rover_on_sand_too_steep
    COMMAND rover_on_sand --slope 25 --ramp 1 --duration 3 ${CMAKE_CURRENT_BINARY_DIR}/rover_on_sand_too_steep.csv)
  # the whole cycle (drive off, climb, coast, brake to a stop, stand), and braking on the hill at 200 Hz: the rover
  # rolls back, is braked on locked wheels skidding past the end of their braked branch, and stops on level ground;
  # the Python twin's test (tests/python/test_examples_motion.py) checks the stop and the ledger
  add_test(NAME example_rover_drive_cycle
    COMMAND rover_drive_cycle --duration 6 ${CMAKE_CURRENT_BINARY_DIR}/rover_drive_cycle.csv)
  add_test(NAME example_rover_drive_cycle_steep_brake
    COMMAND rover_drive_cycle --slope 20 --rate 200 --duration 6
    ${CMAKE_CURRENT_BINARY_DIR}/rover_drive_cycle_steep.csv)
endif()
