// SPDX-License-Identifier: MIT
// Accuracy vs cost of the engine on the paper's case, along the warm sweep of the benchmark targets: slips 0, 0.01,
// ... up to the end of the branch (located by a default Solver), one Solver, each point from the previous.
//
// For each quadrature_nodes in {8, 12, 16, 20, 24, 32, 48} and tolerance in {1e-6, 1e-8, 1e-10, 1e-11, 1e-12}:
// the largest error of Td (relative, and |dTd|/W, which Td's zero crossing near slip 0.21 does not amplify),
// theta_f, theta_r and s against a converged reference (quadrature_nodes = 128, tolerance = 1e-14), and the time
// per warm solve (the points after the first) over repeated sweeps, wall clock and thread CPU time. The settings
// are timed in interleaved rounds so that a noisy machine spreads its noise over all of them. The row of the
// default NumericalOptions is the warm-sweep target's measurement. Prints a table; writes JSON with --json.
//
//   accuracy [--json out.json] [--rounds 15]

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>

namespace tw = terrawheel;

namespace {

struct Errors {
  double td = 0, theta_f = 0, theta_r = 0, s = 0;
  double td_over_load = 0;  // |Td - Td_ref| / W: not amplified where Td crosses zero (near slip 0.21)
  bool all_converged = true;
};

Errors compare(const std::vector<tw::Result>& got, const std::vector<tw::Result>& ref) {
  Errors e;
  auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
  for (std::size_t k = 0; k < ref.size(); ++k) {
    if (!got[k].converged()) {
      e.all_converged = false;
      continue;
    }
    e.td = std::max(e.td, rel(got[k].td, ref[k].td));
    e.td_over_load = std::max(e.td_over_load, std::abs(got[k].td - ref[k].td) / ref[k].load);
    e.theta_f = std::max(e.theta_f, rel(got[k].theta_f, ref[k].theta_f));
    e.theta_r = std::max(e.theta_r, rel(got[k].theta_r, ref[k].theta_r));
    e.s = std::max(e.s, rel(got[k].s, ref[k].s));
  }
  return e;
}

std::vector<tw::Result> run_sweep(tw::Solver& solver, const std::vector<double>& slips) {
  solver.reset();
  std::vector<tw::Result> out;
  out.reserve(slips.size());
  for (double s : slips) out.push_back(solver.try_solve(s));
  return out;
}

struct Setting {
  int nodes;
  double tol;
  std::unique_ptr<tw::Solver> solver;
  Errors err;
  double evals_per_warm_solve = 0;
  std::vector<double> per_solve_s;  // one entry per round: mean wall time of the warm solves of that round
  std::vector<double> per_solve_cpu_s;
};

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void json_number(std::FILE* f, double v) {
  if (std::isfinite(v))
    std::fprintf(f, "%.6g", v);
  else
    std::fprintf(f, "null");
}

}  // namespace

int main(int argc, char** argv) {
  const char* json_path = nullptr;
  int rounds = 15;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--json")) {
      json_path = argv[i + 1];
    } else if (!std::strcmp(argv[i], "--rounds")) {
      rounds = std::max(1, std::atoi(argv[i + 1]));
    } else {
      std::fprintf(stderr, "usage: accuracy [--json out.json] [--rounds N]\n");
      return 2;
    }
  }
  const tw::Wheel wheel = tw::presets::muro1993_wheel();
  const tw::Terrain terrain = tw::presets::muro1993_terrain();
  // the branch end of the paper's case, as a default Solver locates it
  const tw::Result end = tw::Solver(wheel, terrain).try_solve(0.99);
  const double end_slip = end.converged() ? 0.99 : end.last_solved_slip;
  if (!(end_slip > 0.0)) {
    std::fprintf(stderr, "no branch end found (%s)\n", tw::to_string(end.status));
    return 1;
  }
  std::vector<double> slips;
  for (int k = 0; k / 100.0 <= end_slip; ++k) slips.push_back(k / 100.0);

  tw::NumericalOptions ref_numerics;
  ref_numerics.quadrature_nodes = 128;
  ref_numerics.tolerance = 1e-14;
  tw::Solver reference(wheel, terrain, {}, ref_numerics);
  const std::vector<tw::Result> ref = run_sweep(reference, slips);
  for (const auto& r : ref)
    if (!r.converged()) {
      std::fprintf(stderr, "reference did not converge at slip %g (%s)\n", r.slip, tw::to_string(r.status));
      return 1;
    }
  // How good the reference is: the next lower order at the same tolerance.
  tw::NumericalOptions check_numerics = ref_numerics;
  check_numerics.quadrature_nodes = 96;
  tw::Solver check(wheel, terrain, {}, check_numerics);
  const Errors ref_err = compare(run_sweep(check, slips), ref);

  std::vector<std::pair<int, double>> grid;
  for (int nodes : {8, 12, 16, 20, 24, 32, 48})
    for (double tol : {1e-6, 1e-8, 1e-10, 1e-11, 1e-12}) grid.emplace_back(nodes, tol);
  std::vector<Setting> settings;
  for (const auto& [nodes, tol] : grid) {
    tw::NumericalOptions numerics;
    numerics.quadrature_nodes = nodes;
    numerics.tolerance = tol;
    Setting s{nodes, tol, std::make_unique<tw::Solver>(wheel, terrain, tw::ModelOptions{}, numerics),
              {}, 0, {}, {}};
    const std::vector<tw::Result> got = run_sweep(*s.solver, slips);
    s.err = compare(got, ref);
    long evals = 0;
    for (std::size_t k = 1; k < got.size(); ++k) evals += got[k].evaluations;
    s.evals_per_warm_solve = static_cast<double>(evals) / static_cast<double>(got.size() - 1);
    settings.push_back(std::move(s));
  }

  using clock = std::chrono::steady_clock;
  double sink = 0;
  for (int round = 0; round < rounds; ++round)
    for (Setting& s : settings) {
      s.solver->reset();
      sink += s.solver->try_solve(slips[0]).td;  // the cold first point is not timed
      const double c0 = thread_cpu_seconds();
      const auto t0 = clock::now();
      for (std::size_t k = 1; k < slips.size(); ++k) sink += s.solver->try_solve(slips[k]).td;
      const auto t1 = clock::now();
      const double c1 = thread_cpu_seconds();
      const double n = static_cast<double>(slips.size() - 1);
      s.per_solve_s.push_back(std::chrono::duration<double>(t1 - t0).count() / n);
      s.per_solve_cpu_s.push_back((c1 - c0) / n);
    }

  const tw::NumericalOptions defaults;
  std::printf("accuracy vs cost, paper case, warm sweep 0..%.2f (1 %% steps; the branch ends at %.6f: %s), %d rounds\n",
              slips.back(), end_slip, tw::to_string(end.status), rounds);
  std::printf("reference: 128 nodes, tol 1e-14 (96 nodes differ by Td %.1e, theta_f %.1e)\n", ref_err.td,
              ref_err.theta_f);
  std::printf("%5s %7s %10s %10s %10s %10s %7s %9s %9s %9s %9s\n", "nodes", "tol", "|dTd|/W", "thf err", "thr err",
              "s err", "evals", "med [us]", "min [us]", "max [us]", "cpu [us]");
  for (const Setting& s : settings) {
    const bool is_default = s.nodes == defaults.quadrature_nodes && s.tol == defaults.tolerance;
    std::printf("%5d %7.0e %10.2e %10.2e %10.2e %10.2e %7.2f %9.2f %9.2f %9.2f %9.2f%s%s\n", s.nodes, s.tol,
                s.err.td_over_load, s.err.theta_f, s.err.theta_r, s.err.s, s.evals_per_warm_solve,
                1e6 * quantile(s.per_solve_s, 0.5), 1e6 * quantile(s.per_solve_s, 0.0),
                1e6 * quantile(s.per_solve_s, 1.0), 1e6 * quantile(s.per_solve_cpu_s, 0.5),
                s.err.all_converged ? "" : "  (not all converged)", is_default ? "  (default)" : "");
  }

  if (json_path) {
    std::FILE* f = std::fopen(json_path, "w");
    if (!f) {
      std::fprintf(stderr, "cannot write %s\n", json_path);
      return 1;
    }
    std::fprintf(f, "{\"SPDX-License-Identifier\": \"MIT\",\n");  // JSON has no comments: the licence is a key
    std::fprintf(f, " \"case\": \"paper case, warm sweep of slips 0, 0.01, ... to the branch end\",\n");
    std::fprintf(f, " \"branch_end\": {\"slip\": %.17g, \"status\": \"%s\"},\n", end_slip, tw::to_string(end.status));
    std::fprintf(f, " \"defaults\": {\"quadrature_nodes\": %d, \"tolerance\": %g},\n", defaults.quadrature_nodes,
                 defaults.tolerance);
    std::fprintf(f, " \"slips\": [");
    for (std::size_t k = 0; k < slips.size(); ++k) std::fprintf(f, "%s%.2f", k ? ", " : "", slips[k]);
    std::fprintf(f, "],\n \"reference\": {\"quadrature_nodes\": 128, \"tolerance\": 1e-14, "
                    "\"check_96_nodes\": {\"td\": ");
    json_number(f, ref_err.td);
    std::fprintf(f, ", \"theta_f\": ");
    json_number(f, ref_err.theta_f);
    std::fprintf(f, "}},\n \"rounds\": %d,\n \"settings\": [", rounds);
    for (std::size_t i = 0; i < settings.size(); ++i) {
      const Setting& s = settings[i];
      std::fprintf(f, "%s\n  {\"quadrature_nodes\": %d, \"tolerance\": %.0e, \"all_converged\": %s", i ? "," : "",
                   s.nodes, s.tol, s.err.all_converged ? "true" : "false");
      const std::pair<const char*, double> fields[] = {
          {"td_rel_err", s.err.td},
          {"td_err_over_load", s.err.td_over_load},
          {"theta_f_rel_err", s.err.theta_f},
          {"theta_r_rel_err", s.err.theta_r},
          {"s_rel_err", s.err.s},
          {"evals_per_warm_solve", s.evals_per_warm_solve},
          {"warm_solve_s_median", quantile(s.per_solve_s, 0.5)},
          {"warm_solve_s_min", quantile(s.per_solve_s, 0.0)},
          {"warm_solve_s_max", quantile(s.per_solve_s, 1.0)},
          {"warm_solve_s_q1", quantile(s.per_solve_s, 0.25)},
          {"warm_solve_s_q3", quantile(s.per_solve_s, 0.75)},
          {"warm_solve_cpu_s_median", quantile(s.per_solve_cpu_s, 0.5)},
      };
      for (const auto& [name, value] : fields) {
        std::fprintf(f, ", \"%s\": ", name);
        json_number(f, value);
      }
      std::fprintf(f, "}");
    }
    std::fprintf(f, "]}\n");
    std::fclose(f);
  }
  return sink == 12345.678 ? 3 : 0;  // keeps the timed work observable
}
