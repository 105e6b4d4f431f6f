#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds fuzz_solve (libFuzzer + AddressSanitizer + UndefinedBehaviorSanitizer) with clang and fuzzes the C++
# solve entry point for a bounded time. Exits non-zero on a crash, an invariant violation, a leak or a timeout;
# the input that triggered it is saved in the build directory (artifacts/), and can be replayed with
#   <build>/fuzz/fuzz_solve <artifact>              (sanitized), or
#   <build>/fuzz/fuzz_solve_replay <artifact>       (plain; TERRAWHEEL_FUZZ_VERBOSE=1 prints every solve)
#
# Usage: fuzz/run.sh [seconds]            (default 60)
#   CXX_FUZZ        clang++ to use (default: the newest clang++ on PATH)
#   FUZZ_BUILD      build directory (default: build-fuzz at the top of the repository)
#   FUZZ_TIMEOUT    seconds one input may take before it counts as a hang (default 30)
#   TERRAWHEEL_FUZZ_SLOW_SECONDS
#                   a solve slower than this (default 5 s in the sanitized build, which runs the solver 5-20x
#                   slower than a release build) is printed as "SLOW" and its input saved in <build>/slow/;
#                   at the end those inputs are timed again in the uninstrumented fuzz_solve_replay
#   FUZZ_ARGS       extra libFuzzer flags
# Needs clang with libFuzzer (Debian: apt-get install clang-14 libclang-rt-14-dev), CMake, Eigen, SUNDIALS.
set -euo pipefail

seconds=${1:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD:-$root/build-fuzz}
timeout=${FUZZ_TIMEOUT:-30}

cxx=${CXX_FUZZ:-}
if [ -z "$cxx" ]; then
  for c in clang++ clang++-19 clang++-18 clang++-17 clang++-16 clang++-15 clang++-14; do
    if command -v "$c" >/dev/null 2>&1; then cxx=$(command -v "$c"); break; fi
  done
fi
if [ -z "$cxx" ]; then
  echo "run.sh: clang++ not found (Debian: apt-get install clang-14 libclang-rt-14-dev)" >&2
  exit 2
fi

args=(-S "$root" -B "$build" "-DCMAKE_CXX_COMPILER=$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo
      -DTERRAWHEEL_BUILD_FUZZERS=ON -DTERRAWHEEL_BUILD_TESTS=OFF -DTERRAWHEEL_BUILD_PYTHON=OFF)
if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then
  args+=(-G Ninja)
fi
# SUNDIALS' CMake package looks for OpenMP; without clang's libomp, point it at GCC's libgomp (not linked)
if command -v g++ >/dev/null 2>&1; then
  gomp=$(g++ -print-file-name=libgomp.so)
  [ -f "$gomp" ] && args+=(-DOpenMP_CXX_FLAGS=-fopenmp=libgomp -DOpenMP_CXX_LIB_NAMES=gomp "-DOpenMP_gomp_LIBRARY=$gomp")
fi
cmake "${args[@]}" >/dev/null
cmake --build "$build" -j 2 --target fuzz_solve fuzz_solve_replay

# the committed seeds stay as they are; new inputs go to a corpus in the build directory
corpus="$build/corpus"
artifacts="$build/artifacts"
slow_dir="$build/slow"
mkdir -p "$corpus" "$artifacts" "$slow_dir"
log="$build/fuzz.log"
export TERRAWHEEL_FUZZ_SLOW_SECONDS=${TERRAWHEEL_FUZZ_SLOW_SECONDS:-5}
export TERRAWHEEL_FUZZ_SLOW_DIR="$slow_dir"

export ASAN_OPTIONS="detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
set +e
# shellcheck disable=SC2086
"$build/fuzz/fuzz_solve" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2048 -max_len=512 \
  -print_final_stats=1 -artifact_prefix="$artifacts/" ${FUZZ_ARGS:-} "$corpus" "$root/fuzz/corpus" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e

executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
slow=$(find "$slow_dir" -type f -name 'slow-*' | wc -l)
if [ "$slow" -gt 0 ]; then
  echo "inputs slower than ${TERRAWHEEL_FUZZ_SLOW_SECONDS} s under the sanitizers, timed without them:"
  TERRAWHEEL_FUZZ_SLOW_SECONDS=1e300 "$build/fuzz/fuzz_solve_replay" "$slow_dir" 2>&1 | sort -rn | head -20
fi
echo "fuzz_solve: ${executions:-?} executions in ${seconds} s, $(find "$corpus" -type f | wc -l) corpus inputs," \
     "${slow} slow inputs, exit status ${status}"
if [ "$status" -ne 0 ]; then
  echo "run.sh: the fuzzer found a problem; see $log and $artifacts/" >&2
fi
exit "$status"
