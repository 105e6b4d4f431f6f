// SPDX-License-Identifier: MIT
// Google Benchmark cases of TabulatedWheel on the paper's wheel over the box its defaults are made for
// (0.9-1.1 W, 7.07 cm/s / sqrt 2 to x sqrt 2, slip from the locked wheel up to the end of the branch).
//
//   BM_TableEvaluate          one evaluate() at a random (slip, load, speed) of the box's driving half: Td, Qd, s,
//                             s0 + s_s and their 12 derivatives (1024 points cycled, so the table is cache-warm as
//                             in a simulator)
//   BM_TableEvaluate_Braked   the same on the braked half
//   BM_TableTowed             towed() at a random (travel speed, load): the free-rolling state located on the table
//   BM_TableEvaluateBatch     the batch evaluate() of 100,000 random points of the driving half into columns, on 1
//                             and 2 threads (per_point_s: the wall time per point; cpu_time: of all threads)
//   BM_TableEvaluate_Coherent the four wheels of a vehicle step: small moves of slip, load and speed per call
//   BM_WarmSolve_Reference    the solver's warm-started try_solve with Sensitivities::OperatingParameters along the path
//                             of one wheel of the coherent case, for comparison
//   BM_TableBuild             TabulatedWheel::build with the default resolution, one thread
//
// Counters: per_wheel_s = time per wheel evaluation (coherent case); points = distinct (load, speed) points x slip
// nodes of the table (BM_TableBuild); max_error_over_scale = the table's largest error against the solver.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <terrawheel/terrawheel.hpp>

#include "../../tests/cpp/census.hpp"

namespace tw = terrawheel;

namespace {

tw::Problem paper_problem() { return {tw::presets::muro1993_wheel(), tw::presets::muro1993_terrain(), {}, {}}; }

tw::TableBox paper_box() {
  const tw::Wheel w = tw::presets::muro1993_wheel();
  return {0.6, 0.9 * w.load, 1.1 * w.load, w.peripheral_speed / std::sqrt(2.0), w.peripheral_speed * std::sqrt(2.0)};
}

const tw::TabulatedWheel& paper_table() {
  static const tw::TabulatedWheel t = tw::TabulatedWheel::build(paper_problem(), paper_box());
  return t;
}

struct Points {
  std::vector<double> slip, load, speed;
};

/// n random operating points of the box, within the branch on the driving half (or the braked half).
Points random_points(const tw::TabulatedWheel& t, int n, bool braked = false) {
  census::Random rng(42);
  Points p;
  const tw::TableBox& b = t.box();
  for (int k = 0; k < n; ++k) {
    const double W = rng.log_uniform(b.load_min, b.load_max), V = rng.log_uniform(b.speed_min, b.speed_max);
    const double end = braked ? t.bottom_slip(W, V) : t.top_slip(W, V);
    p.load.push_back(W), p.speed.push_back(V), p.slip.push_back(end * rng.uniform(0.0, 1.0));
  }
  return p;
}

void evaluate_at_random_points(benchmark::State& st, bool braked) {
  const tw::TabulatedWheel& t = paper_table();
  const Points p = random_points(t, 1024, braked);
  std::size_t k = 0;
  for (auto _ : st) {
    const tw::TabulatedResult r = t.evaluate(p.slip[k], p.load[k], p.speed[k]);
    benchmark::DoNotOptimize(r);
    k = (k + 1) & 1023;
  }
}
void BM_TableEvaluate(benchmark::State& st) { evaluate_at_random_points(st, false); }
BENCHMARK(BM_TableEvaluate);
void BM_TableEvaluate_Braked(benchmark::State& st) { evaluate_at_random_points(st, true); }
BENCHMARK(BM_TableEvaluate_Braked);

void BM_TableTowed(benchmark::State& st) {
  const tw::TabulatedWheel& t = paper_table();
  const Points p = random_points(t, 1024);
  std::size_t k = 0;
  for (auto _ : st) {
    const tw::TabulatedResult r = t.towed(p.speed[k], p.load[k]);
    benchmark::DoNotOptimize(r);
    k = (k + 1) & 1023;
  }
}
BENCHMARK(BM_TableTowed);

void BM_TableEvaluateBatch(benchmark::State& st) {
  const tw::TabulatedWheel& t = paper_table();
  const std::size_t n = 100000;
  const Points p = random_points(t, static_cast<int>(n));
  std::vector<tw::Status> status(n);
  std::vector<double> v[7], d[4];
  for (auto& c : v) c.resize(n);
  for (auto& c : d) c.resize(3 * n);
  const tw::TabulatedColumns out{status.data(), v[0].data(), v[1].data(), v[2].data(), v[3].data(), v[4].data(),
                                 d[0].data(),    d[1].data(), d[2].data(), d[3].data(), v[5].data()};
  for (auto _ : st) {
    t.evaluate(n, p.slip.data(), p.load.data(), p.speed.data(), out, static_cast<int>(st.range(0)));
    benchmark::DoNotOptimize(status.data());
    benchmark::ClobberMemory();
  }
  st.counters["per_point_s"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TableEvaluateBatch)->Arg(1)->Arg(2)->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_TableEvaluate_Coherent(benchmark::State& st) {
  const tw::TabulatedWheel& t = paper_table();
  const double W = tw::presets::muro1993_wheel().load, V = tw::presets::muro1993_wheel().peripheral_speed;
  long step = 0;
  for (auto _ : st) {
    const double phase = 1e-3 * static_cast<double>(step++ % 1000);
    for (int wheel = 0; wheel < 4; ++wheel) {
      const tw::TabulatedResult r =
          t.evaluate(0.1 + 0.2 * phase, W * (0.95 + 0.02 * wheel + 0.01 * phase), V * (1.0 + 0.1 * phase));
      benchmark::DoNotOptimize(r);
    }
  }
  st.counters["per_wheel_s"] = benchmark::Counter(4.0, benchmark::Counter::kIsIterationInvariantRate |
                                                           benchmark::Counter::kInvert);
}
BENCHMARK(BM_TableEvaluate_Coherent);

void BM_WarmSolve_Reference(benchmark::State& st) {
  const tw::Wheel w = tw::presets::muro1993_wheel();
  tw::Solver solver(paper_problem());
  long step = 0;
  for (auto _ : st) {  // the path of one wheel of BM_TableEvaluate_Coherent: each call near the previous
    const double phase = 1e-3 * static_cast<double>(step++ % 1000);
    const tw::Result r = solver.try_solve(0.1 + 0.2 * phase, w.load * (0.95 + 0.01 * phase),
                                          w.peripheral_speed * (1.0 + 0.1 * phase), tw::Sensitivities::OperatingParameters);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_WarmSolve_Reference);

void BM_TableBuild(benchmark::State& st) {
  int points = 0;
  for (auto _ : st) {
    const tw::TabulatedWheel t = tw::TabulatedWheel::build(paper_problem(), paper_box());
    points = t.load_points() * t.speed_points() * t.slip_nodes();
    benchmark::DoNotOptimize(t);
  }
  st.counters["points"] = points;
  // the accuracy of what was built: the largest error of Td/W, Qd/(W R) and s/R against the solver at 300 random
  // points of the box (off the build grid)
  const tw::TabulatedWheel& t = paper_table();
  const Points p = random_points(t, 300);
  tw::Solver solver(paper_problem());
  const double R = paper_problem().wheel.radius;
  double worst = 0.0;
  for (std::size_t k = 0; k < p.slip.size(); ++k) {
    const tw::TabulatedResult e = t.evaluate(p.slip[k], p.load[k], p.speed[k]);
    const tw::Result r = solver.try_solve(p.slip[k], p.load[k], p.speed[k]);
    if (!e.ok() || !r.converged()) continue;
    const double W = p.load[k];
    worst = std::max({worst, std::abs(e.td - r.td) / W, std::abs(e.qd - r.qd) / (W * R), std::abs(e.s - r.s) / R});
  }
  st.counters["max_error_over_scale"] = worst;
}
BENCHMARK(BM_TableBuild)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
