// SPDX-License-Identifier: MIT
// Solver lifecycle: many Solvers created, used (with failing solves and thrown errors) and destroyed, alone, side
// by side and in sweeps. Under tools/run_sanitizers.sh, LeakSanitizer reports any KINSOL object or buffer a
// Solver fails to release; everywhere, the results must be identical (bit for bit) in every cycle.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include <terrawheel/terrawheel.hpp>

using namespace terrawheel;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Every output, status and counter of two results equal, bit for bit (NaN equals NaN).
bool identical(const Result& a, const Result& b) {
  for (const ResultField& f : result_fields)
    if (!same_bits(a.*f.member, b.*f.member)) return false;
  for (int k = 0; k < 3; ++k)
    if (!same_bits(a.residual[k], b.residual[k])) return false;
  return a.status == b.status && a.iterations == b.iterations && a.evaluations == b.evaluations &&
         a.kinsol_flag == b.kinsol_flag && same_bits(a.last_solved_slip, b.last_solved_slip);
}

/// Constructs (and destroys) a Solver: throws what the constructor throws.
void construct(const Wheel& w, const Terrain& t, const ModelOptions& o, const NumericalOptions& n) {
  const Solver solver(w, t, o, n);
}

/// What one cycle records.
struct Cycle {
  std::vector<Result> results;
  int invalid_arguments = 0;  // solve() with a bad slip or load
  int no_equilibrium = 0;     // solve() past the end of the branch or under an absurd load
};

/// One life of a Solver: solves on the branch, a warm start, failures reported by status and by exceptions.
/// `deep`: also a fold (a continuation from the rest state) and the stress distribution.
Cycle cycle(bool deep) {
  Cycle c;
  Solver solver(presets::muro1993_wheel(), presets::muro1993_terrain());
  c.results.push_back(solver.try_solve(0.1));       // from the rest state
  c.results.push_back(solver.try_solve(0.2));       // warm start
  c.results.push_back(solver.try_solve(0.1, 1e7));  // sinks past its radius
  try {
    solver.solve(0.1, 1e7);
  } catch (const NoEquilibriumError&) {
    ++c.no_equilibrium;
  }
  c.results.push_back(solver.try_solve(NAN));  // invalid input
  try {
    solver.solve(1.0);
  } catch (const std::invalid_argument&) {
    ++c.invalid_arguments;
  }
  try {
    solver.solve(0.1, -1.0);
  } catch (const std::invalid_argument&) {
    ++c.invalid_arguments;
  }
  c.results.push_back(solver.try_solve(0.15, 1200.0));  // another load
  if (deep) {
    solver.reset();
    c.results.push_back(solver.try_solve(0.7, 1520.0));  // past the fold
    try {
      solver.solve(0.6);
    } catch (const NoEquilibriumError&) {
      ++c.no_equilibrium;
    }
    const Result r = solver.try_solve(0.05);
    c.results.push_back(r);
    const Distribution d = solver.distribution(r, 33);
    Result summary;  // the distribution's extremes, carried in a Result so that identical() compares them
    summary.theta_f = d.theta.back();
    summary.theta_r = -d.theta.front();
    summary.sigma_max = *std::max_element(d.sigma.begin(), d.sigma.end());
    summary.qd = d.tau[16];
    c.results.push_back(summary);
  }
  return c;
}

void check_same(const Cycle& a, const Cycle& b) {
  REQUIRE(a.results.size() == b.results.size());
  for (std::size_t k = 0; k < a.results.size(); ++k) {
    INFO("result " << k << ": " << std::string(to_string(a.results[k].status)) << " vs " << std::string(to_string(b.results[k].status)));
    CHECK(identical(a.results[k], b.results[k]));
  }
  CHECK(a.invalid_arguments == b.invalid_arguments);
  CHECK(a.no_equilibrium == b.no_equilibrium);
}

}  // namespace

TEST_CASE("the reference cycle gives the expected statuses") {
  const Cycle c = cycle(true);
  REQUIRE(c.results.size() == 8);
  CHECK(c.results[0].status == Status::Converged);
  CHECK(c.results[1].status == Status::Converged);
  CHECK(c.results[2].status == Status::SinksPastRadius);
  CHECK(c.results[3].status == Status::InvalidInput);
  CHECK(c.results[4].status == Status::Converged);
  CHECK(c.results[5].status == Status::TractionLimit);
  CHECK(c.results[6].status == Status::Converged);
  CHECK(c.invalid_arguments == 2);
  CHECK(c.no_equilibrium == 2);
}

TEST_CASE("2000 create-solve-destroy cycles give identical results") {
  const Cycle light = cycle(false), deep = cycle(true);
  int mismatches = 0;
  for (int k = 0; k < 2000; ++k) {
    const bool is_deep = k % 200 == 0;
    const Cycle c = cycle(is_deep);
    const Cycle& ref = is_deep ? deep : light;
    bool same = c.results.size() == ref.results.size() && c.invalid_arguments == ref.invalid_arguments &&
                c.no_equilibrium == ref.no_equilibrium;
    for (std::size_t i = 0; same && i < c.results.size(); ++i) same = identical(c.results[i], ref.results[i]);
    if (!same) {
      ++mismatches;
      INFO("cycle " << k);
      check_same(c, ref);
    }
  }
  CHECK(mismatches == 0);
}

TEST_CASE("failed constructions release everything") {
  // validation throws before and after members are built: neither may leak
  for (int k = 0; k < 500; ++k) {
    Wheel w = presets::muro1993_wheel();
    Terrain t = presets::muro1993_terrain();
    ModelOptions o;
    NumericalOptions n;
    switch (k % 4) {
      case 0: w.load = NAN; break;
      case 1: t.c2 = 0.0; break;
      case 2: o.slip_sinkage_steps = 0; break;
      case 3: n.quadrature_nodes = 1; break;
    }
    CHECK_THROWS_AS(construct(w, t, o, n), std::invalid_argument);
  }
}

TEST_CASE("many Solvers alive at once are independent of each other and of their order of destruction") {
  const Cycle ref = cycle(false);
  std::vector<std::unique_ptr<Solver>> solvers;
  for (int k = 0; k < 64; ++k) {
    solvers.push_back(std::make_unique<Solver>(presets::muro1993_wheel(), presets::muro1993_terrain()));
    solvers.back()->try_solve(0.05 + 0.005 * (k % 7));  // each with a different history
  }
  for (int round = 0; round < 3; ++round) {
    for (std::size_t k = 0; k < solvers.size(); ++k) {
      Solver& s = *solvers[k];
      s.reset();
      const Result r = s.try_solve(0.1);
      CHECK(identical(r, ref.results[0]));
    }
    // destroy every other Solver (from the back), then refill
    for (std::size_t k = solvers.size(); k-- > 0;)
      if (k % 2 == 1) solvers.erase(solvers.begin() + static_cast<std::ptrdiff_t>(k));
    while (solvers.size() < 64)
      solvers.push_back(std::make_unique<Solver>(presets::muro1993_wheel(), presets::muro1993_terrain()));
  }
  solvers.clear();
  const Cycle after = cycle(false);
  check_same(after, ref);
}

TEST_CASE("a Solver moves with its branch and its previous solution: a vector of Solvers, one per wheel") {
  static_assert(std::is_nothrow_move_constructible_v<Solver> && std::is_nothrow_move_assignable_v<Solver>);
  static_assert(!std::is_copy_constructible_v<Solver> && !std::is_copy_assignable_v<Solver>);
  const Cycle ref = cycle(false);
  Solver a(presets::muro1993_wheel(), presets::muro1993_terrain());
  const Result before = a.try_solve(0.3);
  Solver b(std::move(a));  // the branch followed to 0.3 moves along: the next call is warm
  const Result warm = b.try_solve(0.3);
  CHECK(warm.status == before.status);
  CHECK(warm.td == doctest::Approx(before.td).epsilon(1e-12));
  CHECK(warm.evaluations < before.evaluations);
  b.reset();
  CHECK(identical(b.try_solve(0.1), ref.results[0]));  // reset: as a new Solver
  Solver c(presets::muro1993_wheel(), presets::muro1993_terrain(), ModelOptions{}, NumericalOptions{});
  c = std::move(b);
  c.reset();
  CHECK(identical(c.try_solve(0.1), ref.results[0]));
  a = std::move(c);  // a moved-from Solver may be assigned to
  a.reset();
  CHECK(identical(a.try_solve(0.1), ref.results[0]));
  std::vector<Solver> wheels;
  for (int k = 0; k < 8; ++k) {
    wheels.emplace_back(presets::muro1993_wheel(), presets::muro1993_terrain());  // reallocations move them
    wheels.back().try_solve(0.05 + 0.01 * k);
  }
  for (Solver& s : wheels) {
    s.reset();
    CHECK(identical(s.try_solve(0.1), ref.results[0]));
  }
}

TEST_CASE("repeated sweeps on worker threads give identical results") {
  Problem pb{presets::muro1993_wheel(), presets::muro1993_terrain()};
  std::vector<double> slips;
  for (int k = 0; k < 40; ++k) slips.push_back(0.015 * k);  // up to 0.585: past the fold, so some points fail
  const SweepResult ref = sweep(pb, slips, 1);
  std::size_t failed = 0;
  for (const Result& r : ref.points) failed += !r.converged();
  CHECK(failed > 0);
  CHECK(failed < ref.points.size());
  for (int k = 0; k < 20; ++k) {
    const SweepResult s = sweep(pb, slips, 2);
    REQUIRE(s.points.size() == ref.points.size());
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      INFO("sweep " << k << " point " << i);
      CHECK(identical(s.points[i], ref.points[i]));
    }
    CHECK(same_bits(s.optimum.slip, ref.optimum.slip));
    CHECK(same_bits(s.td_max.td, ref.td_max.td));
  }
}
