// SPDX-License-Identifier: MIT
// Fixed amounts of work for a profiler (valgrind --tool=callgrind --instr-atstart=no): the set-up runs outside
// the instrumented region, so a profile shows the steady state only.
//
//   profile_driver warm|cold|sweep|construct|residual [count]
//
//   warm       count warm solves, slip alternating 0.10 / 0.11 (a 1 % sweep step)
//   cold       count reset() + try_solve(0.1)
//   sweep      count sweeps 0..0.30 in 1 % steps, one Solver, reset at the start of each
//   construct  count times: a new Solver and try_solve(0.1)
//   residual   count evaluate() calls at the converged state of slip 0.1

#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define TERRAWHEEL_HAVE_CALLGRIND 1
#endif
#endif
#ifndef TERRAWHEEL_HAVE_CALLGRIND
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif

#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>

namespace tw = terrawheel;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: profile_driver warm|cold|sweep|construct|residual [count]\n");
    return 2;
  }
  const char* what = argv[1];
  const long count = argc > 2 ? std::atol(argv[2]) : 100;
  const tw::Wheel wheel = tw::presets::muro1993_wheel();
  const tw::Terrain terrain = tw::presets::muro1993_terrain();
  tw::Solver solver(wheel, terrain);
  const tw::Result at = solver.try_solve(0.1);
  solver.try_solve(0.11);
  solver.try_solve(0.1);
  double sink = 0.0;
  long failures = 0;

  CALLGRIND_START_INSTRUMENTATION;
  if (!std::strcmp(what, "warm")) {
    for (long k = 0; k < count; ++k) {
      const tw::Result r = solver.try_solve((k & 1) ? 0.10 : 0.11);
      sink += r.td;
      failures += !r.converged();
    }
  } else if (!std::strcmp(what, "cold")) {
    for (long k = 0; k < count; ++k) {
      solver.reset();
      const tw::Result r = solver.try_solve(0.1);
      sink += r.td;
      failures += !r.converged();
    }
  } else if (!std::strcmp(what, "sweep")) {
    for (long k = 0; k < count; ++k) {
      solver.reset();
      for (int p = 0; p <= 30; ++p) {
        const tw::Result r = solver.try_solve(p / 100.0);
        sink += r.td;
        failures += !r.converged();
      }
    }
  } else if (!std::strcmp(what, "construct")) {
    for (long k = 0; k < count; ++k) {
      tw::Solver fresh(wheel, terrain);
      const tw::Result r = fresh.try_solve(0.1);
      sink += r.td;
      failures += !r.converged();
    }
  } else if (!std::strcmp(what, "residual")) {
    for (long k = 0; k < count; ++k)
      sink += solver.evaluate(0.1, at.theta_f, at.theta_r, at.td * (1.0 + 1e-12 * static_cast<double>(k))).ed;
  } else {
    std::fprintf(stderr, "unknown case %s\n", what);
    return 2;
  }
  CALLGRIND_STOP_INSTRUMENTATION;

  std::printf("%s x %ld: checksum %.6g, failures %ld\n", what, count, sink, failures);
  return failures ? 1 : 0;
}
