# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.18)
# one version source: pyproject.toml (scikit-build-core passes it as SKBUILD_PROJECT_VERSION)
if(DEFINED SKBUILD_PROJECT_VERSION)
  set(terrawheel_version ${SKBUILD_PROJECT_VERSION})
else()
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml version_line REGEX "^version = ")
  string(REGEX REPLACE "^version = \"([^\"]+)\".*" "\\1" terrawheel_version "${version_line}")
endif()
project(terrawheel VERSION ${terrawheel_version} LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" TERRAWHEEL_TOP_LEVEL)
option(TERRAWHEEL_BUILD_TESTS "Build the C++ tests" ${TERRAWHEEL_TOP_LEVEL})
option(TERRAWHEEL_BUILD_PYTHON "Build the Python module" OFF)
option(TERRAWHEEL_BUILD_BENCHMARKS "Build the Google Benchmark targets" OFF)
option(TERRAWHEEL_BUILD_EXAMPLES "Build the C++ examples" OFF)
option(TERRAWHEEL_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
option(TERRAWHEEL_BUILD_FMU "Build the FMI 2.0 co-simulation FMU of one wheel (fmu/)" OFF)

find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(SUNDIALS CONFIG REQUIRED COMPONENTS kinsol nvecserial sunmatrixdense sunlinsoldense)
# the SUNDIALS majors cpp/src/kinsol.hpp is written for, checked here and by the installed package config
set(TERRAWHEEL_SUNDIALS_MIN 6)
set(TERRAWHEEL_SUNDIALS_BELOW 8)
if(SUNDIALS_VERSION VERSION_LESS TERRAWHEEL_SUNDIALS_MIN OR NOT SUNDIALS_VERSION VERSION_LESS TERRAWHEEL_SUNDIALS_BELOW)
  message(FATAL_ERROR "terrawheel needs SUNDIALS >= ${TERRAWHEEL_SUNDIALS_MIN} and < ${TERRAWHEEL_SUNDIALS_BELOW}, "
                      "found ${SUNDIALS_VERSION} in ${SUNDIALS_DIR}")
endif()
message(STATUS "terrawheel: SUNDIALS ${SUNDIALS_VERSION} (${SUNDIALS_DIR})")
find_package(Threads REQUIRED)

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/terrawheel/version.hpp @ONLY)

# The library: the formulas (kinematics, laws, stress, forces) are header-only templates; the solver, the sweeps and
# their dual-number instantiations are compiled here, so SUNDIALS stays out of the public headers. The FMU and the
# fuzz targets compile the same sources into themselves (TERRAWHEEL_LIBRARY_SOURCES) with their own flags.
set(TERRAWHEEL_LIBRARY_SOURCES ${PROJECT_SOURCE_DIR}/cpp/src/solver.cpp ${PROJECT_SOURCE_DIR}/cpp/src/sweep.cpp
  ${PROJECT_SOURCE_DIR}/cpp/src/tabulated_build.cpp ${PROJECT_SOURCE_DIR}/cpp/src/tabulated_format.cpp
  ${PROJECT_SOURCE_DIR}/cpp/src/tabulated_evaluate.cpp ${PROJECT_SOURCE_DIR}/cpp/src/node_math.cpp
  ${PROJECT_SOURCE_DIR}/cpp/src/quadrature.cpp)
set(TERRAWHEEL_SOURCE_DIR ${PROJECT_SOURCE_DIR}/cpp/src)
add_library(terrawheel ${TERRAWHEEL_LIBRARY_SOURCES})
add_library(terrawheel::terrawheel ALIAS terrawheel)
set_target_properties(terrawheel PROPERTIES POSITION_INDEPENDENT_CODE ON)  # the Python module and the FMU link it
target_compile_features(terrawheel PUBLIC cxx_std_17)
target_include_directories(terrawheel PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cpp/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(terrawheel PRIVATE ${TERRAWHEEL_SOURCE_DIR})
target_link_libraries(terrawheel PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE SUNDIALS::kinsol SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)

# C++ package: headers and an exported config (not part of the Python wheel)
install(TARGETS terrawheel EXPORT terrawheelTargets COMPONENT cpp)
install(DIRECTORY cpp/include/terrawheel DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT cpp)
install(FILES ${PROJECT_BINARY_DIR}/include/terrawheel/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/terrawheel COMPONENT cpp)
set(TERRAWHEEL_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/terrawheel)
install(EXPORT terrawheelTargets NAMESPACE terrawheel:: DESTINATION ${TERRAWHEEL_CMAKE_DIR} COMPONENT cpp)
configure_package_config_file(cmake/terrawheelConfig.cmake.in
  ${PROJECT_BINARY_DIR}/terrawheelConfig.cmake INSTALL_DESTINATION ${TERRAWHEEL_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/terrawheelConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/terrawheelConfig.cmake ${PROJECT_BINARY_DIR}/terrawheelConfigVersion.cmake
  DESTINATION ${TERRAWHEEL_CMAKE_DIR} COMPONENT cpp)

if(TERRAWHEEL_BUILD_TESTS)
  find_package(doctest QUIET)
  if(doctest_FOUND)
    enable_testing()
    add_subdirectory(tests/cpp)
  else()
    message(STATUS "terrawheel: doctest not found, the C++ tests are not built (Debian: apt install doctest-dev)")
  endif()
endif()
if(TERRAWHEEL_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(TERRAWHEEL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(TERRAWHEEL_BUILD_EXAMPLES)
  add_subdirectory(examples/cpp)
endif()
if(TERRAWHEEL_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(TERRAWHEEL_BUILD_FMU)
  add_subdirectory(fmu)
endif()
