// SPDX-License-Identifier: MIT
// Cold solves over a census of random plausible cases (tests/cpp/census.hpp, the generator of the branch census):
// for each case, a new Solver plus try_solve at a slip drawn uniformly in [0, branch end], the end located first
// (untimed) by another Solver. A case without a branch (no rest state) is counted and skipped. Each case is timed
// `repeats` times and its median kept; prints the median over the cases and writes JSON with --json. --braking
// draws the slips of the braked half instead, in [branch end, 0] (the end -1, the locked wheel, where none comes
// before).
//
//   census_cold [--cases 200] [--repeats 5] [--seed 1993] [--braking 1] [--json out.json]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "census.hpp"  // tests/cpp: the generator of the branch census

namespace tw = terrawheel;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Case {
  int index;
  double end_slip, slip, seconds;
  bool converged;
};

}  // namespace

int main(int argc, char** argv) {
  int cases = 200, repeats = 5;
  unsigned long seed = 1993;
  const char* json_path = nullptr;
  bool braking = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--cases")) cases = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--repeats")) repeats = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoul(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--json")) json_path = argv[i + 1];
    else if (!std::strcmp(argv[i], "--braking")) braking = std::atoi(argv[i + 1]) != 0;
    else {
      std::fprintf(stderr,
                   "usage: census_cold [--cases N] [--repeats N] [--seed S] [--braking 0|1] [--json out.json]\n");
      return 2;
    }
  }
  // the largest |slip| asked for: a branch that reaches it ends there for the census
  const double top = braking ? -1.0 : 0.99;
  std::vector<Case> done;
  int no_branch = 0;
  double sink = 0.0;
  census::Random draw(seed + 1);  // the slips: independent of the generator of the cases
  for (int c = 0; c < cases; ++c) {
    const tw::Problem p = census::make_case(seed, c);
    const double u = draw.uniform(0.0, 1.0);
    tw::Solver probe(p);
    const tw::Result end = probe.try_solve(top);
    const double end_slip = end.converged() ? top : end.last_solved_slip;
    if (!(end_slip * top >= 0.0)) {
      ++no_branch;
      continue;
    }
    const double slip = u * end_slip;
    std::vector<double> t;
    bool converged = true;
    for (int k = 0; k < repeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      tw::Solver fresh(p);
      const tw::Result r = fresh.try_solve(slip);
      t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      converged = converged && r.converged();
      sink += r.td;
    }
    done.push_back({c, end_slip, slip, median(t), converged});
  }
  if (done.empty()) {
    std::fprintf(stderr, "no case has a branch\n");
    return 1;
  }
  std::vector<double> times;
  int failed = 0;
  for (const Case& c : done) times.push_back(c.seconds), failed += !c.converged;
  std::sort(times.begin(), times.end());
  auto q = [&](double f) { return times[static_cast<std::size_t>(std::lround(f * (times.size() - 1)))]; };
  std::printf("census cold solves: %zu cases (seed %lu; %d without a branch), %d repeats each: median %.1f us, "
              "q1 %.1f us, q3 %.1f us, max %.1f us; %d did not converge\n",
              done.size(), seed, no_branch, repeats, 1e6 * median(times), 1e6 * q(0.25), 1e6 * q(0.75),
              1e6 * times.back(), failed);
  if (json_path) {
    std::FILE* f = std::fopen(json_path, "w");
    if (!f) {
      std::fprintf(stderr, "cannot write %s\n", json_path);
      return 1;
    }
    std::fprintf(f, "{\"SPDX-License-Identifier\": \"MIT\",\n \"seed\": %lu, \"cases\": %d, \"repeats\": %d, "
                    "\"without_branch\": %d, \"not_converged\": %d,\n \"median_s\": %.6g, \"q1_s\": %.6g, "
                    "\"q3_s\": %.6g, \"min_s\": %.6g, \"max_s\": %.6g,\n \"per_case\": [",
                 seed, cases, repeats, no_branch, failed, median(times), q(0.25), q(0.75), times.front(),
                 times.back());
    for (std::size_t k = 0; k < done.size(); ++k)
      std::fprintf(f, "%s\n  {\"case\": %d, \"end_slip\": %.9g, \"slip\": %.9g, \"seconds\": %.6g, \"converged\": %s}",
                   k ? "," : "", done[k].index, done[k].end_slip, done[k].slip, done[k].seconds,
                   done[k].converged ? "true" : "false");
    std::fprintf(f, "]}\n");
    std::fclose(f);
  }
  return sink == 12345.678 ? 3 : 0;  // keeps the timed work observable
}
