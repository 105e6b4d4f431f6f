// SPDX-License-Identifier: MIT
// The warm start of a Solver: a sweep in slip at fixed load and speed, linearised in the slip alone, follows the
// same path as with the full linearisation (the same iterates, evaluations and answers, bit for bit); a call that
// moves the load or the speed after it completes the tangent; and a call at the previous call's operating point
// returns its Result again without a solve, with no work reported.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/solver.hpp>

#include <cstring>
#include <vector>

#include "census.hpp"

using namespace terrawheel;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Every output, the residuals, the status, the warnings, and the work reported.
void require_identical(const Result& a, const Result& b) {
  REQUIRE(a.status == b.status);
  CHECK(a.warnings == b.warnings);
  CHECK(a.iterations == b.iterations);
  CHECK(a.evaluations == b.evaluations);
  for (const ResultField& f : result_fields) CHECK_MESSAGE(same_bits(a.*f.member, b.*f.member), f.name);
  for (int i = 0; i < 3; ++i) CHECK(same_bits(a.residual[i], b.residual[i]));
}

/// The slips of a sweep by hand on the driving half, or the braking half (dir -1).
std::vector<double> sweep_slips(double dir) {
  std::vector<double> s;
  for (int k = 0; k <= 40; ++k) s.push_back(dir * 0.01 * k);
  return s;
}

std::vector<Problem> cases() {
  std::vector<Problem> out{{presets::muro1993_wheel(), presets::muro1993_terrain(), {}, {}}};
  for (int c = 0; c < 12; ++c) out.push_back(census::make_case(7, c));
  return out;
}

}  // namespace

TEST_CASE("a sweep in slip linearised in the slip alone follows the full linearisation's path, bit for bit") {
  // with sensitivities the solutions are linearised in the whole operating point (Dual<6>), without them in the
  // slip alone (Dual<4>): the gradient lanes are independent, so dF/dx, the tangent and every iterate agree
  int compared = 0;
  for (const Problem& p : cases()) {
    for (double dir : {1.0, -1.0}) {
      Solver slip_only(p), full(p);
      for (double s : sweep_slips(dir)) {
        const Result a = slip_only.try_solve(s);
        const Result b = full.try_solve(s, Sensitivities::OperatingParameters);
        require_identical(a, b);
        compared += a.converged();
      }
    }
  }
  CHECK(compared > 500);
}

TEST_CASE("a call that moves the load after a sweep in slip completes the tangent: the full path's answers") {
  const Problem p{presets::muro1993_wheel(), presets::muro1993_terrain(), {}, {}};
  const double W = p.wheel.load, u = p.wheel.peripheral_speed;
  Solver slip_only(p), full(p);
  const OperatingPoint ops[] = {{0.10, W, u}, {0.11, W, u}, {0.12, W, u}, {0.125, 1.01 * W, u},
                                {0.13, 1.01 * W, 1.02 * u}, {0.14, 1.01 * W, 1.02 * u}, {0.13, W, u}};
  for (const OperatingPoint& op : ops) {
    const Result a = slip_only.try_solve(op);
    const Result b = full.try_solve(op, Sensitivities::OperatingParameters);
    REQUIRE(a.converged());
    REQUIRE(b.converged());
    // the same state; the slip-only solver spends one linearisation more where the load or speed moves first
    CHECK(same_bits(a.theta_f, b.theta_f));
    CHECK(same_bits(a.theta_r, b.theta_r));
    CHECK(same_bits(a.td, b.td));
    CHECK(a.iterations == b.iterations);
    CHECK(a.evaluations - b.evaluations == (&op == &ops[3] || &op == &ops[6] ? 1 : 0));
  }
}

TEST_CASE("a call at the previous call's operating point returns its Result again, with no work reported") {
  for (const Problem& p : cases()) {
    Solver solver(p);
    for (double s : {0.05, -0.2}) {
      const Result first = solver.try_solve(s);
      if (!first.converged()) continue;
      REQUIRE(first.evaluations > 0);
      const Result again = solver.try_solve(s);
      REQUIRE(again.converged());
      CHECK(again.evaluations == 0);
      CHECK(again.iterations == 0);
      CHECK(again.warnings == first.warnings);
      for (const ResultField& f : result_fields) CHECK(same_bits(again.*f.member, first.*f.member));
      // another sensitivity request, load or the other side of slip 0 is solved afresh
      CHECK(solver.try_solve(s, Sensitivities::OperatingParameters).evaluations > 0);
      const Result with = solver.try_solve(s, Sensitivities::OperatingParameters);
      CHECK(with.evaluations == 0);
      CHECK(std::isfinite(with.derivative(Output::Td, 0)));
      CHECK(solver.try_solve(s, p.wheel.load * 1.001).evaluations > 0);
      // the same answer as a new Solver's
      Solver fresh(p);
      const Result cold = fresh.try_solve(s);
      CHECK(std::abs(cold.td - again.td) <= 1e-8 * p.wheel.load);
    }
    // slip +0.0 and -0.0 are the two halves' limits (their one-sided derivatives): not the same point
    const Result plus = solver.try_solve(0.0);
    if (plus.converged()) CHECK(solver.try_solve(-0.0).evaluations > 0);
    // a failed call is not kept: past the end it is answered by the branch, not by a kept Result
    solver.reset();
    const Result past = solver.try_solve(0.99);
    CHECK(solver.try_solve(0.99).status == past.status);
  }
}

TEST_CASE("small steps met at their prediction: one evaluation a call, the dual-number pass, the same answers") {
  const Problem p{presets::muro1993_wheel(), presets::muro1993_terrain(), {}, {}};
  Solver solver(p);
  for (int k = 0; k < 6; ++k) solver.try_solve(k % 2 ? 0.100 : 0.101);  // until the prediction meets the tolerance
  for (int k = 0; k < 20; ++k) {
    const double s = k % 2 ? 0.100 : 0.101;
    const Result r = solver.try_solve(s);
    REQUIRE(r.converged());
    CHECK(r.iterations == 0);
    CHECK(r.evaluations == 1);  // its residuals from the linearisation the Result is made from
    Solver fresh(p);
    CHECK(std::abs(fresh.try_solve(s).td - r.td) <= 1e-8 * p.wheel.load);
  }
}

TEST_CASE("the repeated call after reset() solves again") {
  Solver solver(presets::muro1993_wheel(), presets::muro1993_terrain());
  const Result a = solver.try_solve(0.1);
  solver.reset();
  const Result b = solver.try_solve(0.1);
  CHECK(b.evaluations == a.evaluations);
  CHECK(b.evaluations > 0);
  CHECK(same_bits(a.td, b.td));
}
