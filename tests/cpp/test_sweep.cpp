// SPDX-License-Identifier: MIT
// Sweeps and batches: identical results for any thread count, the refined optima, failed points, loads, and
// concurrent Solvers.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/presets.hpp>
#include <terrawheel/sweep.hpp>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

using namespace terrawheel;

namespace {

const Problem paper{presets::muro1993_wheel(), presets::muro1993_terrain()};

std::vector<double> grid(double lo, double hi, int n) {
  std::vector<double> out;
  for (int k = 0; k <= n; ++k) out.push_back(lo + (hi - lo) * k / n);
  return out;
}

/// Bitwise equality of two doubles (so NaN equals the same NaN, and 0.0 differs from -0.0).
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Every field of two Results equal bit for bit; returns the name of the first that differs ("" if none).
std::string first_difference(const Result& a, const Result& b) {
  if (a.status != b.status) return "status";
  for (const ResultField& f : result_fields)
    if (!same_bits(a.*(f.member), b.*(f.member))) return f.name;
  for (int k = 0; k < 3; ++k)
    if (!same_bits(a.residual[k], b.residual[k])) return "residual";
  if (!same_bits(a.last_solved_slip, b.last_solved_slip)) return "last_solved_slip";
  if (a.iterations != b.iterations) return "iterations";
  if (a.evaluations != b.evaluations) return "evaluations";
  if (a.kinsol_flag != b.kinsol_flag) return "kinsol_flag";
  return "";
}

bool same_optimum(const Optimum& a, const Optimum& b) {
  return a.found == b.found && same_bits(a.slip, b.slip) && same_bits(a.td, b.td) && same_bits(a.e4, b.e4);
}

}  // namespace

TEST_CASE("result_fields lists every scalar of Result once") {
  // the bitwise comparisons below walk result_fields: it must not miss a field
  std::size_t doubles = 0;
  for (const ResultField& f : result_fields) {
    ++doubles;
    for (const ResultField& g : result_fields)
      if (&f != &g) CHECK(std::string(f.name) != g.name);
  }
  // Result = status + reason + warnings + the listed doubles + residual[3] + last_solved_slip + end_state[3] +
  // end_qd + end_s + the sensitivities (operating point and terrain, motion) + 3 ints, with at most two 4-byte
  // paddings: a double member missing from result_fields would make it larger
  const std::size_t payload =
      sizeof(Status) + sizeof(const char*) + sizeof(unsigned) + 3 * sizeof(int) +
      (doubles + 9 + output_count * (parameter_count + motion_parameter_count)) * sizeof(double);
  CHECK(sizeof(Result) >= payload);
  CHECK(sizeof(Result) <= payload + 3 * sizeof(int));
}

TEST_CASE("a reset Solver reproduces a fresh one bit for bit (what makes a sweep thread-count independent)") {
  // sweep() reuses one Solver per thread and reset()s it at each block: a block's results, diagnostics included,
  // must not depend on what that Solver solved before
  auto fresh = [](double slip) { return Solver(paper.wheel, paper.terrain).try_solve(slip); };
  {
    Solver s(paper.wheel, paper.terrain);
    s.try_solve(0.1);
    s.reset();
    CHECK(first_difference(s.try_solve(0.2), fresh(0.2)) == "");
  }
  {
    Solver s(paper.wheel, paper.terrain);  // after the end of the branch was found at another slip
    REQUIRE(s.try_solve(0.7).status == Status::TractionLimit);
    s.reset();
    CHECK(first_difference(s.try_solve(0.35), fresh(0.35)) == "");
    s.reset();
    CHECK(first_difference(s.try_solve(0.0), fresh(0.0)) == "");
  }
  {
    Solver s(paper.wheel, paper.terrain);  // after another load
    s.try_solve(0.1, 2500.0);
    s.reset();
    CHECK(first_difference(s.try_solve(0.15, paper.wheel.load), fresh(0.15)) == "");
  }
}

TEST_CASE("sweep: serial and 2 or 3 threads give bitwise identical results") {
  std::vector<double> slips = grid(0.0, 0.3, 96);  // 97 points: seven blocks
  slips[40] = 0.7;                                  // and a failure inside a block
  const SweepResult serial = sweep(paper, slips, 1);
  REQUIRE(serial.points.size() == slips.size());
  for (int threads : {2, 3, 2}) {
    const SweepResult threaded = sweep(paper, slips, threads);
    REQUIRE(threaded.points.size() == slips.size());
    for (std::size_t k = 0; k < slips.size(); ++k) {
      INFO(threads << " threads, slip " << slips[k]);
      CHECK(serial.points[k].converged() == (k != 40));
      CHECK(first_difference(serial.points[k], threaded.points[k]) == "");
    }
    CHECK(same_optimum(serial.optimum, threaded.optimum));
    CHECK(same_optimum(serial.td_max, threaded.td_max));
  }
}

TEST_CASE("sweep optimum: argmax of E4 refined between grid points; td_max likewise") {
  const std::vector<double> slips = grid(0.0, 0.3, 30);  // step 0.01
  const double step = slips[1] - slips[0];
  const SweepResult s = sweep(paper, slips, 2);
  REQUIRE(s.optimum.found);
  REQUIRE(s.td_max.found);
  std::size_t ke = 0, kt = 0;
  for (std::size_t k = 0; k < slips.size(); ++k) {
    REQUIRE(s.points[k].converged());
    CHECK(s.optimum.e4 >= s.points[k].e4);
    CHECK(s.td_max.td >= s.points[k].td);
    if (s.points[k].e4 > s.points[ke].e4) ke = k;
    if (s.points[k].td > s.points[kt].td) kt = k;
  }
  CHECK(std::abs(s.optimum.slip - slips[ke]) <= step);
  CHECK(std::abs(s.td_max.slip - slips[kt]) <= step);
  MESSAGE("optimum slip " << s.optimum.slip << " (E4 = " << s.optimum.e4 << " W, Td_opt = " << s.optimum.td
                          << " N); largest Td " << s.td_max.td << " N at slip " << s.td_max.slip);
  // the optimum is a stationary point of E4(slip): its neighbours are not better
  Solver solver(paper.wheel, paper.terrain);
  const Result at = solver.solve(s.optimum.slip);
  CHECK(at.e4 == doctest::Approx(s.optimum.e4).epsilon(1e-9));
  CHECK(at.td == doctest::Approx(s.optimum.td).epsilon(1e-9));
  for (double h : {1e-3, 1e-4}) {
    CHECK(solver.solve(s.optimum.slip + h).e4 <= s.optimum.e4 * (1 + 1e-10));
    CHECK(solver.solve(s.optimum.slip - h).e4 <= s.optimum.e4 * (1 + 1e-10));
    CHECK(solver.solve(s.td_max.slip + h).td <= s.td_max.td * (1 + 1e-10));
    CHECK(solver.solve(s.td_max.slip - h).td <= s.td_max.td * (1 + 1e-10));
  }
  // E4 = Td V with V = R omega (1 - i_d) falling with slip: where Td peaks (Td' = 0, Td > 0), E4 already falls
  CHECK(s.td_max.td > 0.0);
  CHECK(s.optimum.slip < s.td_max.slip);
}

TEST_CASE("sweep optimum does not depend on the order of the slips") {
  // a sweep from high slip down (or any order) has the same neighbours in slip around its best point
  std::vector<double> up = grid(0.0, 0.3, 30), down(up.rbegin(), up.rend()), shuffled;
  for (std::size_t k = 0; k < up.size(); ++k) shuffled.push_back(up[(7 * k) % up.size()]);
  const SweepResult a = sweep(paper, up), b = sweep(paper, down), c = sweep(paper, shuffled);
  REQUIRE(a.optimum.found);
  for (const SweepResult* s : {&b, &c}) {
    REQUIRE(s->optimum.found);
    CHECK(s->optimum.slip == doctest::Approx(a.optimum.slip).epsilon(1e-9));
    CHECK(s->optimum.e4 == doctest::Approx(a.optimum.e4).epsilon(1e-12));
    CHECK(s->td_max.slip == doctest::Approx(a.td_max.slip).epsilon(1e-9));
    CHECK(s->td_max.td == doctest::Approx(a.td_max.td).epsilon(1e-12));
  }
  // the refined optimum is off the grid: the refinement did something
  CHECK(std::abs(a.optimum.slip - 0.08) > 1e-4);
  CHECK(a.optimum.e4 > a.points[8].e4);
}

TEST_CASE("sweep: failed points are marked, the others converge") {
  const double nan = std::nan("");
  const std::vector<double> slips{0.0, 0.05, 0.6, 0.1, -1.5, 0.15, nan, 0.2, 0.25, 0.9, 0.3};
  const SweepResult s = sweep(paper, slips, 2);
  REQUIRE(s.points.size() == slips.size());
  Solver reference(paper.wheel, paper.terrain);
  for (std::size_t k = 0; k < slips.size(); ++k) {
    const Result& r = s.points[k];
    INFO("slip " << slips[k] << ": " << std::string(to_string(r.status)));
    if (std::isnan(slips[k]) || slips[k] < -1.0) {
      CHECK(r.status == Status::InvalidInput);
    } else if (slips[k] >= 0.6) {
      CHECK(r.status == Status::TractionLimit);
      CHECK(std::isfinite(r.last_solved_slip));
    } else {
      REQUIRE(r.converged());
      reference.reset();
      const Result alone = reference.solve(slips[k]);
      CHECK(r.td == doctest::Approx(alone.td).epsilon(1e-9).scale(paper.wheel.load));
      CHECK(r.theta_f == doctest::Approx(alone.theta_f).epsilon(1e-9).scale(1.0));
    }
    if (!r.converged()) {
      CHECK(std::isnan(r.td));
      CHECK(std::isnan(r.e4));
    }
  }
  // the failures do not hide the optimum among the converged points
  CHECK(s.optimum.found);
  CHECK(s.optimum.slip > 0.0);
  CHECK(s.optimum.slip < 0.2);
}

TEST_CASE("sweep of nothing, and of no converged point") {
  const SweepResult empty = sweep(paper, {}, 2);
  CHECK(empty.points.empty());
  CHECK(!empty.optimum.found);
  const SweepResult none = sweep(paper, {0.6, 0.7}, 2);
  CHECK(!none.optimum.found);
  CHECK(!none.td_max.found);
  CHECK(std::isnan(none.optimum.slip));
}

TEST_CASE("solve_batch with loads agrees with individual solves, for any thread count") {
  std::vector<double> slips, loads;
  for (int k = 0; k < 37; ++k) {
    slips.push_back(0.01 * (k % 25));
    loads.push_back(900.0 + 47.0 * k);
  }
  const std::vector<Result> one = solve_batch(paper, slips, loads, 1);
  const std::vector<Result> two = solve_batch(paper, slips, loads, 2);
  REQUIRE(one.size() == slips.size());
  for (std::size_t k = 0; k < slips.size(); ++k) {
    INFO("slip " << slips[k] << " load " << loads[k]);
    CHECK(first_difference(one[k], two[k]) == "");
    Wheel w = paper.wheel;
    w.load = loads[k];
    const Result alone = Solver(w, paper.terrain).try_solve(slips[k]);
    CHECK(one[k].status == alone.status);
    if (!alone.converged()) continue;
    CHECK(one[k].load == loads[k]);
    CHECK(one[k].theta_f == doctest::Approx(alone.theta_f).epsilon(1e-9).scale(1.0));
    CHECK(one[k].theta_r == doctest::Approx(alone.theta_r).epsilon(1e-9).scale(1.0));
    CHECK(one[k].td == doctest::Approx(alone.td).epsilon(1e-9).scale(loads[k]));
  }
  CHECK_THROWS_AS(solve_batch(paper, {0.1, 0.2}, {1000.0}), std::invalid_argument);
}

TEST_CASE("8 threads, each with its own Solver, 200 random solves: identical to serial") {
  constexpr int threads = 8, per_thread = 25;
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> slip(0.0, 0.3), load(800.0, 2500.0);
  std::vector<std::pair<double, double>> jobs(threads * per_thread);
  for (auto& j : jobs) j = {slip(rng), load(rng)};
  // an order no other test uses, so that the threads race to build its quadrature rule
  NumericalOptions numerics;
  numerics.quadrature_nodes = 41;
  const Problem pb{paper.wheel, paper.terrain, {}, numerics};

  auto run = [&](int t, std::vector<Result>& out) {
    Solver solver(pb.wheel, pb.terrain, pb.options, pb.numerics);
    for (int k = 0; k < per_thread; ++k) {
      const auto& [s, w] = jobs[t * per_thread + k];
      out[t * per_thread + k] = solver.try_solve(s, w);
    }
  };
  std::vector<Result> parallel(jobs.size());
  {
    std::atomic<int> ready{0};
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        ++ready;
        while (ready.load() < threads) std::this_thread::yield();
        run(t, parallel);
      });
    for (auto& th : pool) th.join();
  }
  std::vector<Result> serial(jobs.size());
  for (int t = 0; t < threads; ++t) run(t, serial);

  int converged = 0;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    INFO("job " << k << ": slip " << jobs[k].first << " load " << jobs[k].second);
    CHECK(first_difference(parallel[k], serial[k]) == "");
    converged += serial[k].converged();
  }
  MESSAGE(converged << " of " << jobs.size() << " random (slip, load) solves converged");
  CHECK(converged > static_cast<int>(jobs.size()) / 2);
}

namespace {

/// 40 problems (the paper's terrain with tan_phi and c0 varied, every fifth also a wider wheel) at 3 slips each,
/// consecutive cases of one problem, and one problem whose terrain is invalid.
std::pair<std::vector<Problem>, std::vector<Case>> ensemble() {
  std::vector<Problem> problems;
  std::vector<Case> cases;
  std::mt19937_64 random(7);
  std::normal_distribution<double> spread(0.0, 0.05);
  for (int p = 0; p < 40; ++p) {
    Problem pb = paper;
    pb.terrain.tan_phi *= 1.0 + spread(random);
    pb.terrain.c0 *= 1.0 + spread(random);
    if (p % 5 == 0) pb.wheel.width *= 1.2;
    if (p == 17) pb.terrain.n1 = 2.5;  // out of range: its cases are invalid input, the others are solved
    problems.push_back(pb);
    for (double slip : {0.05, 0.2, 0.35})
      cases.push_back({static_cast<std::size_t>(p), {slip, 1520.0 * (1.0 + 0.1 * (p % 3)), 0.0707}});
  }
  return {problems, cases};
}

}  // namespace

TEST_CASE("solve_cases: identical for any thread count and any split at whole blocks, invalid cases kept") {
  const auto [problems, cases] = ensemble();
  const std::vector<Result> serial = solve_cases(problems, cases, 1, Sensitivities::All);
  for (int threads : {2, 3, 8}) {
    const std::vector<Result> parallel = solve_cases(problems, cases, threads, Sensitivities::All);
    for (std::size_t k = 0; k < cases.size(); ++k) {
      CHECK_MESSAGE(first_difference(serial[k], parallel[k]) == "", "case ", k, " threads ", threads);
      for (int i = 0; i < output_count; ++i)
        for (int j = 0; j < parameter_count; ++j)
          CHECK(same_bits(serial[k].sensitivity[i][j], parallel[k].sensitivity[i][j]));
    }
  }
  const std::size_t cut = 3 * sweep_block;  // a split at a whole number of blocks
  const std::vector<Case> first(cases.begin(), cases.begin() + cut), second(cases.begin() + cut, cases.end());
  std::vector<Result> split = solve_cases(problems, first, 2);
  const std::vector<Result> rest = solve_cases(problems, second, 2);
  split.insert(split.end(), rest.begin(), rest.end());
  const std::vector<Result> whole = solve_cases(problems, cases, 2);
  for (std::size_t k = 0; k < cases.size(); ++k) CHECK_MESSAGE(first_difference(whole[k], split[k]) == "", "case ", k);

  int converged = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    if (c.problem == 17) {
      CHECK(serial[k].status == Status::InvalidInput);
      CHECK(std::string(serial[k].reason) == invalid_problem_reason);
      CHECK(serial[k].slip == c.point.slip);
      continue;
    }
    // each case is the branch of its own problem followed from rest: what a new Solver of that problem gives
    Solver fresh(problems[c.problem]);
    const Result r = fresh.try_solve(c.point);
    REQUIRE(r.status == serial[k].status);
    if (!r.converged()) continue;
    ++converged;
    CHECK(serial[k].td == doctest::Approx(r.td).epsilon(1e-7));
    CHECK(serial[k].s == doctest::Approx(r.s).epsilon(1e-7));
    CHECK(serial[k].theta_f == doctest::Approx(r.theta_f).epsilon(1e-7));
  }
  CHECK(converged >= 100);
}

TEST_CASE("solve_cases: a problem index past the list is an error") {
  const std::vector<Problem> problems{paper};
  CHECK_THROWS_AS(solve_cases(problems, {{1, {0.1, 1520.0, 0.0707}}}), std::out_of_range);
  CHECK(solve_cases(problems, {}).empty());
}

TEST_CASE("cases_from_columns: one problem per run of equal rows, the solves those of the problems listed") {
  const auto [problems, cases] = ensemble();
  std::vector<double> slip, load, speed, width, tan_phi, c0, n1;
  for (const Case& c : cases) {
    const Problem& pb = problems[c.problem];
    slip.push_back(c.point.slip);
    load.push_back(c.point.load);
    speed.push_back(c.point.speed);
    width.push_back(pb.wheel.width);
    tan_phi.push_back(pb.terrain.tan_phi);
    c0.push_back(pb.terrain.c0);
    n1.push_back(pb.terrain.n1);
  }
  const CaseBatch batch = cases_from_columns(
      paper, {{"tan_phi", tan_phi}, {"slip", slip}, {"load", load}, {"peripheral_speed", speed},
              {"width", width}, {"c0", c0}, {"n1", n1}});
  REQUIRE(batch.problems.size() == problems.size());  // the ensemble's problems differ one from the next
  REQUIRE(batch.cases.size() == cases.size());
  for (std::size_t p = 0; p < problems.size(); ++p) {
    CHECK(same_bits(batch.problems[p].wheel.width, problems[p].wheel.width));
    CHECK(same_bits(batch.problems[p].wheel.radius, paper.wheel.radius));  // not given: the base's
    for (int j = 0; j < terrain_constant_count; ++j)
      CHECK(same_bits(batch.problems[p].terrain.*terrain_constants<double>[j],
                      problems[p].terrain.*terrain_constants<double>[j]));
  }
  for (std::size_t k = 0; k < cases.size(); ++k) {
    CHECK(batch.cases[k].problem == cases[k].problem);
    CHECK(same_bits(batch.cases[k].point.load, cases[k].point.load));
  }
  const std::vector<Result> listed = solve_cases(problems, cases, 2), grouped = solve_cases(batch.problems,
                                                                                           batch.cases, 2);
  for (std::size_t k = 0; k < cases.size(); ++k)
    CHECK_MESSAGE(first_difference(listed[k], grouped[k]) == "", "case ", k);

  // a row equal to the one before shares its problem, one that differs (even by its last bit) starts a new one;
  // the operating point not given is the base wheel's
  const double nudged = std::nextafter(0.7, 1.0);
  const CaseBatch runs = cases_from_columns(paper, {{"slip", {0.1, 0.2, 0.3, 0.4}}, {"a", {0.7, 0.7, nudged, 0.7}}});
  REQUIRE(runs.problems.size() == 3);
  CHECK(runs.cases[1].problem == 0);
  CHECK(runs.cases[2].problem == 1);
  CHECK(runs.cases[3].problem == 2);
  CHECK(runs.problems[1].terrain.a == nudged);
  CHECK(runs.cases[3].point.load == paper.wheel.load);
  CHECK(runs.cases[3].point.speed == paper.wheel.peripheral_speed);
  CHECK(cases_from_columns(paper, {{"slip", {}}}).cases.empty());
}

TEST_CASE("cases_from_columns: unknown, repeated, missing and ragged columns are errors naming the column") {
  auto message = [](const std::vector<std::pair<std::string, std::vector<double>>>& columns) {
    try {
      cases_from_columns(paper, columns);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  CHECK(message({{"slip", {0.1}}, {"tanphi", {0.5}}}).find("unknown column 'tanphi'") != std::string::npos);
  CHECK(message({{"slip", {0.1}}, {"slip", {0.2}}}).find("'slip' is given twice") != std::string::npos);
  CHECK(message({{"tan_phi", {0.5}}}).find("'slip' is required") != std::string::npos);
  CHECK(message({{"slip", {0.1}}, {"c0", {1.0, 2.0}}}).find("column 'c0' has 2 rows") != std::string::npos);
  CHECK(case_column_names.size() == case_column_count);
  CHECK(std::string(case_column_names[3]) == "radius");
  CHECK(std::string(case_column_names[case_column_count - 1]) == "c2");
}
