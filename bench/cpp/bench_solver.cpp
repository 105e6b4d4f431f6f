// SPDX-License-Identifier: MIT
// Google Benchmark suite of the terrawheel engine on the paper's case (Muro 1993, Table 1).
//
//   BM_ColdSolve            reset() then try_solve(0.1): the cold path from the rest state, no construction
//   BM_ColdSolve_Braked     as above at skids 30 % and 100 % (slip -0.3, the locked wheel -1)
//   BM_ColdSolve_NewLoad    as above with a new load each time (the load-change path)
//   BM_ColdSolve_Construct  a new Solver each time (KINSOL memory, rest state, solve)
//   BM_WarmSolve/step       slip alternating between 0.10 and 0.10 + step: each solve starts from the previous
//   BM_WarmSolve_Braked     as BM_WarmSolve between -0.30 and -0.30 - step
//   BM_WarmSolve_Load       slip and load both moving, warm-started
//   BM_RepeatedCall         try_solve at the previous call's operating point: its Result again, no solve
//   BM_Sweep_0_60           one Solver, 1 % steps, each point from the previous (the branch ends between 0.30
//                           and 0.60, where the equilibrium ceases to exist: the counter `converged` says where)
//   BM_SweepAPI_0_60        terrawheel::sweep of the CLI's default slips (the branch followed once, every point
//                           from it, then the refinement of the optimum and of Td_max), 1 and 2 threads
//   BM_PastBranchEnd        try_solve at a slip past the located end of the branch
//   BM_PastEndMovingLoad    try_solve_motion past the located end while the load moves by up to 2 % (tracked)
//   BM_InvalidInput         try_solve at an invalid slip: the input check and the Result
//   BM_Batch10k/threads     terrawheel::solve_batch on 10,000 random (slip, load) pairs, 1 and 2 threads (and the
//                           CPU time of all threads per point: equal for 1 and 2 threads = no parallel overhead)
//   BM_Residual             one evaluate_forces at a converged state: the cost floor of any solve
//
// Counters: evals = residual evaluations per solve (Result::evaluations), iters = Newton iterations per solve,
// points = points per call, converged = converged points per call, s_per_point = time per point (CPU time, or
// wall time for the real_time benchmarks; bench/run.py also divides the wall time by `points`).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <ctime>
#include <random>
#include <vector>

#include <terrawheel/terrawheel.hpp>

namespace tw = terrawheel;

namespace {

const tw::Wheel& paper_wheel() {
  static const tw::Wheel w = tw::presets::muro1993_wheel();
  return w;
}
const tw::Terrain& paper_terrain() {
  static const tw::Terrain t = tw::presets::muro1993_terrain();
  return t;
}
tw::Problem paper_problem() { return {paper_wheel(), paper_terrain()}; }

std::vector<double> slip_grid(int first_percent, int last_percent) {
  std::vector<double> s;
  for (int k = first_percent; k <= last_percent; ++k) s.push_back(k / 100.0);
  return s;
}

void set_per_solve_counters(benchmark::State& st, long evals, long iters, long failures) {
  st.counters["evals"] = benchmark::Counter(static_cast<double>(evals), benchmark::Counter::kAvgIterations);
  st.counters["iters"] = benchmark::Counter(static_cast<double>(iters), benchmark::Counter::kAvgIterations);
  if (failures) st.SkipWithError("a solve that should converge did not");
}

// ---- cold -------------------------------------------------------------------------------------------------

void cold_solve(benchmark::State& st, double slip) {
  tw::Solver solver(paper_wheel(), paper_terrain());
  solver.try_solve(slip);
  long evals = 0, iters = 0, failures = 0;
  for (auto _ : st) {
    solver.reset();
    const tw::Result r = solver.try_solve(slip);
    benchmark::DoNotOptimize(r);
    evals += r.evaluations;
    iters += r.iterations;
    failures += !r.converged();
  }
  set_per_solve_counters(st, evals, iters, failures);
}
void BM_ColdSolve(benchmark::State& st) { cold_solve(st, 0.1); }
BENCHMARK(BM_ColdSolve);
// the braked half: skid 30 % and the locked wheel (arg = -100 slip)
void BM_ColdSolve_Braked(benchmark::State& st) { cold_solve(st, -0.01 * static_cast<double>(st.range(0))); }
BENCHMARK(BM_ColdSolve_Braked)->ArgName("skid_pct")->Arg(30)->Arg(100);

void BM_ColdSolve_NewLoad(benchmark::State& st) {
  tw::Solver solver(paper_wheel(), paper_terrain());
  long evals = 0, iters = 0, failures = 0, k = 0;
  for (auto _ : st) {
    solver.reset();
    const tw::Result r = solver.try_solve(0.1, (k++ & 1) ? 1520.0 : 1521.0);  // a new load every call
    benchmark::DoNotOptimize(r);
    evals += r.evaluations;
    iters += r.iterations;
    failures += !r.converged();
  }
  set_per_solve_counters(st, evals, iters, failures);
}
BENCHMARK(BM_ColdSolve_NewLoad);

void BM_ColdSolve_Construct(benchmark::State& st) {
  long evals = 0, iters = 0, failures = 0;
  for (auto _ : st) {
    tw::Solver solver(paper_wheel(), paper_terrain());
    const tw::Result r = solver.try_solve(0.1);
    benchmark::DoNotOptimize(r);
    evals += r.evaluations;
    iters += r.iterations;
    failures += !r.converged();
  }
  set_per_solve_counters(st, evals, iters, failures);
}
BENCHMARK(BM_ColdSolve_Construct);

// ---- warm -------------------------------------------------------------------------------------------------

// Slip alternates between base and base + step: every solve starts from the previous one.
void warm_solve(benchmark::State& st, double base, double step) {
  tw::Solver solver(paper_wheel(), paper_terrain());
  for (double s : {base, base + step, base}) solver.try_solve(s);
  long evals = 0, iters = 0, failures = 0, k = 0;
  for (auto _ : st) {
    const tw::Result r = solver.try_solve(base + ((++k & 1) ? step : 0.0));
    benchmark::DoNotOptimize(r);
    evals += r.evaluations;
    iters += r.iterations;
    failures += !r.converged();
  }
  set_per_solve_counters(st, evals, iters, failures);
}
// from 0.10 by step = arg * 1e-4
void BM_WarmSolve(benchmark::State& st) { warm_solve(st, 0.1, static_cast<double>(st.range(0)) * 1e-4); }
BENCHMARK(BM_WarmSolve)->ArgName("step_1e-4")->Arg(10)->Arg(100);
// braked: from -0.30 by -step
void BM_WarmSolve_Braked(benchmark::State& st) { warm_solve(st, -0.3, -static_cast<double>(st.range(0)) * 1e-4); }
BENCHMARK(BM_WarmSolve_Braked)->ArgName("step_1e-4")->Arg(10)->Arg(100);

// Slip and load both move each call (a vehicle model's inner loop): 0.10..0.12 and 1500..1540 N.
void BM_WarmSolve_Load(benchmark::State& st) {
  tw::Solver solver(paper_wheel(), paper_terrain());
  solver.try_solve(0.1);
  long evals = 0, iters = 0, failures = 0, k = 0;
  for (auto _ : st) {
    const int phase = static_cast<int>(k++ % 20);
    const int tri = phase < 10 ? phase : 20 - phase;  // 0..10..0
    const tw::Result r = solver.try_solve(0.10 + 0.002 * tri, 1500.0 + 4.0 * tri);
    benchmark::DoNotOptimize(r);
    evals += r.evaluations;
    iters += r.iterations;
    failures += !r.converged();
  }
  set_per_solve_counters(st, evals, iters, failures);
}
BENCHMARK(BM_WarmSolve_Load);

// The same call again (a simulator stepping with an unchanged wheel state): the kept Result, no evaluation.
void BM_RepeatedCall(benchmark::State& st) {
  tw::Solver solver(paper_wheel(), paper_terrain());
  solver.try_solve(0.1);
  long evals = 0, failures = 0;
  for (auto _ : st) {
    const tw::Result r = solver.try_solve(0.1);
    benchmark::DoNotOptimize(r);
    evals += r.evaluations;
    failures += !r.converged();
  }
  set_per_solve_counters(st, evals, 0, failures);
}
BENCHMARK(BM_RepeatedCall);

// ---- sweeps -----------------------------------------------------------------------------------------------

// One Solver, reset at the start, each point from the previous: the warm sweep a caller writes by hand.
void sweep_by_hand(benchmark::State& st, int last_percent) {
  const std::vector<double> slips = slip_grid(0, last_percent);
  tw::Solver solver(paper_wheel(), paper_terrain());
  solver.try_solve(0.0);
  long evals = 0, converged = 0;
  for (auto _ : st) {
    solver.reset();
    for (double s : slips) {
      const tw::Result r = solver.try_solve(s);
      benchmark::DoNotOptimize(r);
      evals += r.evaluations;
      converged += r.converged();
    }
  }
  const double n = static_cast<double>(slips.size());
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations() * slips.size()));
  st.counters["points"] = n;
  st.counters["converged"] = benchmark::Counter(static_cast<double>(converged), benchmark::Counter::kAvgIterations);
  st.counters["evals_per_point"] =
      benchmark::Counter(static_cast<double>(evals) / n, benchmark::Counter::kAvgIterations);
  st.counters["s_per_point"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_Sweep_0_60(benchmark::State& st) { sweep_by_hand(st, 60); }
BENCHMARK(BM_Sweep_0_60)->Unit(benchmark::kMicrosecond);

// The library's sweep: the branch followed once to the largest slip, every point solved from it, then Brent's
// refinement of argmax E4 and argmax Td (extra solves, included: they are part of what sweep() returns).
void sweep_api(benchmark::State& st, int last_percent) {
  const std::vector<double> slips = slip_grid(0, last_percent);
  const tw::Problem pb = paper_problem();
  const int threads = static_cast<int>(st.range(0));
  long converged = 0;
  for (auto _ : st) {
    const tw::SweepResult r = tw::sweep(pb, slips, threads);
    benchmark::DoNotOptimize(r.optimum);
    for (const auto& p : r.points) converged += p.converged();
  }
  const double n = static_cast<double>(slips.size());
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations() * slips.size()));
  st.counters["points"] = n;
  st.counters["converged"] = benchmark::Counter(static_cast<double>(converged), benchmark::Counter::kAvgIterations);
  st.counters["s_per_point"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_SweepAPI_0_60(benchmark::State& st) { sweep_api(st, 60); }
BENCHMARK(BM_SweepAPI_0_60)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

// ---- answers without a solve ------------------------------------------------------------------------------

// A slip past the located end of the branch: answered from the branch, no residual evaluation.
void BM_PastBranchEnd(benchmark::State& st) {
  tw::Solver solver(paper_wheel(), paper_terrain());
  solver.try_solve(0.6);  // follows the branch to its end
  long evals = 0, converged = 0;
  for (auto _ : st) {
    const tw::Result r = solver.try_solve(0.6);
    benchmark::DoNotOptimize(r);
    evals += r.evaluations;
    converged += r.converged();
  }
  set_per_solve_counters(st, evals, 0, 0);
  if (converged) st.SkipWithError("slip 0.6 is expected past the end of the paper's branch");
}
BENCHMARK(BM_PastBranchEnd);

// Past the end while the load moves (a simulator's wheel spinning past its end): try_solve_motion tracks the end in
// load and speed, so a call clearly past it is answered without following the branch at the new load.
void BM_PastEndMovingLoad(benchmark::State& st) {
  tw::Solver solver(paper_wheel(), paper_terrain());
  const double W = paper_wheel().load;
  const double u = paper_wheel().peripheral_speed, V = 0.1 * u, omega = u / paper_wheel().radius;  // slip 0.9
  solver.try_solve_motion(V, omega, W);  // locates the end at the wheel's load
  long evals = 0, converged = 0, k = 0;
  for (auto _ : st) {
    const double load = W * (1.0 + 0.02 * std::sin(0.1 * static_cast<double>(++k)));
    const tw::Result r = solver.try_solve_motion(V, omega, load);
    benchmark::DoNotOptimize(r);
    evals += r.evaluations;
    converged += r.converged();
  }
  set_per_solve_counters(st, evals, 0, 0);
  if (converged) st.SkipWithError("slip 0.9 is expected past the end of the paper's branch");
}
BENCHMARK(BM_PastEndMovingLoad);

// An invalid slip: the input check and the Result, the floor of any call (the C++ side of the Python overhead).
void BM_InvalidInput(benchmark::State& st) {
  tw::Solver solver(paper_wheel(), paper_terrain());
  const double slip = 1.5;  // outside the slip range [-1, 1] (-1, the locked wheel, is a solve)
  if (solver.try_solve(slip).status != tw::Status::InvalidInput) st.SkipWithError("slip 1.5 is not refused");
  for (auto _ : st) {
    const tw::Result r = solver.try_solve(slip);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_InvalidInput);

// ---- batch ------------------------------------------------------------------------------------------------

struct Batch {
  std::vector<double> slips, loads;
};

const Batch& batch10k() {
  static const Batch b = [] {
    Batch out;
    std::mt19937_64 rng(20240611);
    std::uniform_real_distribution<double> slip(0.02, 0.28), load(1200.0, 1800.0);
    for (int k = 0; k < 10000; ++k) {
      out.slips.push_back(slip(rng));
      out.loads.push_back(load(rng));
    }
    return out;
  }();
  return b;
}

bool same_bits(const tw::Result& a, const tw::Result& b) {
  if (a.status != b.status || a.iterations != b.iterations || a.evaluations != b.evaluations) return false;
  for (const auto& f : tw::result_fields)
    if (std::memcmp(&(a.*f.member), &(b.*f.member), sizeof(double)) != 0) return false;
  return std::memcmp(a.residual.data(), b.residual.data(), sizeof a.residual) == 0;
}

// 1 if solve_batch gives bit-identical results on 1 and 2 threads (checked once, outside the timing).
bool batch_identical() {
  static const bool same = [] {
    const Batch& b = batch10k();
    const auto one = tw::solve_batch(paper_problem(), b.slips, b.loads, 1);
    const auto two = tw::solve_batch(paper_problem(), b.slips, b.loads, 2);
    for (std::size_t k = 0; k < one.size(); ++k)
      if (!same_bits(one[k], two[k])) return false;
    return true;
  }();
  return same;
}

void BM_Batch10k(benchmark::State& st) {
  const Batch& b = batch10k();
  const tw::Problem pb = paper_problem();
  const int threads = static_cast<int>(st.range(0));
  const bool identical = batch_identical();
  long converged = 0, evals = 0;
  double process_cpu = 0.0;  // CPU time of all threads (std::clock), to tell work efficiency from available cores
  for (auto _ : st) {
    const std::clock_t c0 = std::clock();
    const std::vector<tw::Result> r = tw::solve_batch(pb, b.slips, b.loads, threads);
    process_cpu += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    benchmark::DoNotOptimize(r.data());
    for (const auto& p : r) converged += p.converged(), evals += p.evaluations;
  }
  const double n = static_cast<double>(b.slips.size());
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations() * b.slips.size()));
  st.counters["points"] = n;
  st.counters["process_cpu_s_per_point"] = benchmark::Counter(process_cpu / n, benchmark::Counter::kAvgIterations);
  st.counters["identical_1_vs_2_threads"] = identical ? 1.0 : 0.0;
  st.counters["evals_per_point"] =
      benchmark::Counter(static_cast<double>(evals) / n, benchmark::Counter::kAvgIterations);
  st.counters["converged"] = benchmark::Counter(static_cast<double>(converged), benchmark::Counter::kAvgIterations);
  st.counters["s_per_point"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  if (!identical) st.SkipWithError("solve_batch results differ between 1 and 2 threads");
}
BENCHMARK(BM_Batch10k)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// ---- cost floor -------------------------------------------------------------------------------------------

void BM_Residual(benchmark::State& st) {
  tw::Solver solver(paper_wheel(), paper_terrain());
  const tw::Result r = solver.try_solve(0.1);
  if (!r.converged()) {
    st.SkipWithError("no converged state");
    return;
  }
  // Opaque inputs, so that nothing is hoisted out of the loop: volatile reads. (Not DoNotOptimize on the doubles:
  // its "+m,r" in/out constraint is miscompiled by GCC 12 here, handing evaluate() another variable's value.)
  const volatile double in[4] = {r.slip, r.theta_f, r.theta_r, r.td};
  long outside = 0;
  for (auto _ : st) {
    const double slip = in[0], tf = in[1], tr = in[2], td = in[3];
    const tw::ContactForces f = solver.evaluate(slip, tf, tr, td);
    outside += f.domain != tw::Domain::Inside;
    benchmark::DoNotOptimize(f);
  }
  if (outside) st.SkipWithError("the converged state evaluated outside the domain");
}
BENCHMARK(BM_Residual);

}  // namespace

BENCHMARK_MAIN();
