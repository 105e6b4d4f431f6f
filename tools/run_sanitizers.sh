#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the C++ tests with AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer, Debug, and runs
# them with ctest. Any sanitizer report fails the run (-fno-sanitize-recover=all, halt_on_error=1, leaks exit 23).
#
# Usage: tools/run_sanitizers.sh [build directory]     (default: build-asan at the top of the repository)
#   CXX   the compiler (default: the system c++; clang++ works too)
#   JOBS  parallel build and test jobs (default 2)
# SUNDIALS is a prebuilt, uninstrumented shared library: its memory is still tracked (malloc/free are
# intercepted, so leaks of KINSOL objects are reported), but accesses inside it are not checked.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-asan}
jobs=${JOBS:-2}
sanitize="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"

args=(-S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS=$sanitize"
      -DTERRAWHEEL_BUILD_TESTS=ON -DTERRAWHEEL_BUILD_PYTHON=OFF)
if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then
  args+=(-G Ninja)
fi
# SUNDIALS' CMake package looks for OpenMP; with clang and no libomp, point it at GCC's libgomp (not linked)
cxx=${CXX:-c++}
if "$cxx" --version 2>/dev/null | grep -qi clang && command -v g++ >/dev/null 2>&1; then
  gomp=$(g++ -print-file-name=libgomp.so)
  [ -f "$gomp" ] && args+=(-DOpenMP_CXX_FLAGS=-fopenmp=libgomp -DOpenMP_CXX_LIB_NAMES=gomp "-DOpenMP_gomp_LIBRARY=$gomp")
fi

cmake "${args[@]}"
cmake --build "$build" -j "$jobs"

export ASAN_OPTIONS="detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
log="$build/sanitizers.log"
set +e
TERRAWHEEL_CENSUS_CASES=${TERRAWHEEL_CENSUS_CASES:-25} ctest --test-dir "$build" --output-on-failure -j "$jobs" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e
# a report that did not stop a test (there should be none with the options above) still fails the run
if grep -Eq "ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:" "$log"; then
  echo "run_sanitizers.sh: sanitizer reports in $log" >&2
  exit 1
fi
if [ "$status" -ne 0 ]; then
  echo "run_sanitizers.sh: ctest failed (see $log)" >&2
  exit "$status"
fi
echo "run_sanitizers.sh: all tests passed under AddressSanitizer, LeakSanitizer and UndefinedBehaviorSanitizer"
