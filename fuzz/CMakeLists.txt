# SPDX-License-Identifier: MIT
# Fuzz targets (TERRAWHEEL_BUILD_FUZZERS=ON). fuzz/run.sh configures, builds and runs them.
#   fuzz_solve         libFuzzer + AddressSanitizer + UndefinedBehaviorSanitizer (needs clang)
#   fuzz_solve_replay  the same target with a plain main that replays files (any compiler, no instrumentation)

add_executable(fuzz_solve_replay fuzz_solve.cpp replay_main.cpp)
target_link_libraries(fuzz_solve_replay PRIVATE terrawheel::terrawheel)
target_compile_features(fuzz_solve_replay PRIVATE cxx_std_17)

if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(TERRAWHEEL_FUZZ_SANITIZERS "-fsanitize=fuzzer,address,undefined" CACHE STRING
      "Sanitizer flags of the libFuzzer targets")
  # the library's sources compiled into the target, so that they are instrumented too
  add_executable(fuzz_solve fuzz_solve.cpp ${TERRAWHEEL_LIBRARY_SOURCES})
  target_include_directories(fuzz_solve PRIVATE $<TARGET_PROPERTY:terrawheel,INTERFACE_INCLUDE_DIRECTORIES>
                             ${TERRAWHEEL_SOURCE_DIR})
  target_link_libraries(fuzz_solve PRIVATE Eigen3::Eigen SUNDIALS::kinsol SUNDIALS::nvecserial
                        SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense Threads::Threads)
  target_compile_features(fuzz_solve PRIVATE cxx_std_17)
  target_compile_options(fuzz_solve PRIVATE ${TERRAWHEEL_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer -g)
  target_link_options(fuzz_solve PRIVATE ${TERRAWHEEL_FUZZ_SANITIZERS})
else()
  message(STATUS "terrawheel: fuzz_solve needs clang (libFuzzer); building fuzz_solve_replay only")
endif()
