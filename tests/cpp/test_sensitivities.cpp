// SPDX-License-Identifier: MIT
// Exact sensitivities (implicit function theorem on the dual-number Jacobian) against finite differences of solves
// at tolerance 1e-14 with Richardson extrapolation, for the operating point and every terrain constant.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "census.hpp"

using namespace terrawheel;

namespace {

double output_of(const Result& r, int i) {
  switch (static_cast<Output>(i)) {
    case Output::Td: return r.td;
    case Output::Qd: return r.qd;
    case Output::DrivingForce: return r.driving_force;
    case Output::Lcd: return r.lcd;
    case Output::ThetaF: return r.theta_f;
    case Output::ThetaR: return r.theta_r;
    case Output::S: return r.s;
    case Output::Ss: return r.ss;
    case Output::E4: return r.e4;
    case Output::Efficiency: return r.efficiency;
  }
  return NAN;
}

/// The scale of each output: W for forces, W R for the torque, 1 rad, R for sinkages, W R omega for E4, 1.
double output_scale(const Problem& p, int i) {
  const double W = p.wheel.load, R = p.wheel.radius;
  switch (static_cast<Output>(i)) {
    case Output::Qd: return W * R;
    case Output::ThetaF: case Output::ThetaR: case Output::Efficiency: return 1.0;
    case Output::S: case Output::Ss: return R;
    case Output::E4: return W * p.wheel.peripheral_speed;
    default: return W;
  }
}

struct Check {
  int compared = 0, failed = 0;
  double worst = 0.0;  // largest |exact - FD| / (|FD| + scale)
};

/// Compares every output's derivative with respect to parameter j with Richardson-extrapolated differences of
/// solves of `solve_at(value)` around `value` (one-sided where value - 2h < lower: below the valid range, or across
/// slip 0 where the slip derivatives step).
void compare(const Problem& p, const Result& r, int j, double value, double scale,
             const std::function<Result(double)>& solve_at, Check& check, const char* what, double lower = 0.0) {
  const double h = 1e-3 * (value != 0.0 ? std::abs(value) : scale);
  const bool central = value - 2 * h >= lower && !(value > 0.0 && value - 2 * h < 0.0);
  Result rp[2], rm[2];
  for (int k = 0; k < 2; ++k) {
    const double hk = h / (1 << k);
    rp[k] = solve_at(value + hk);
    rm[k] = central ? solve_at(value - hk) : r;
    if (!rp[k].converged() || !rm[k].converged()) return;  // too near an end for differences
  }
  for (int i = 0; i < output_count; ++i) {
    double d[2];
    for (int k = 0; k < 2; ++k) {
      const double hk = h / (1 << k);
      d[k] = (output_of(rp[k], i) - output_of(rm[k], i)) / (central ? 2 * hk : hk);
    }
    const double fd = central ? (4 * d[1] - d[0]) / 3 : 2 * d[1] - d[0];
    const double exact = r.sensitivity[i][j];
    const double s = output_scale(p, i) / scale;
    const double err = std::abs(exact - fd) / (std::abs(fd) + s);
    ++check.compared;
    check.worst = std::max(check.worst, err);
    if (!(err <= 1e-6)) {
      ++check.failed;
      MESSAGE(what << ": d " << output_name(static_cast<Output>(i)) << " / d parameter " << j << " exact " << exact << " FD " << fd);
    }
  }
}

/// False if the solve at tolerance 1e-14 does not converge (round-off can keep the residuals above it).
bool check_case(const Problem& base, double slip, Check& check, const char* what) {
  Problem p = base;
  p.numerics.tolerance = 1e-14;
  Solver solver(p);
  const Result r = solver.try_solve(slip, Sensitivities::All);
  if (!r.converged()) return false;
  const double W = p.wheel.load, V = p.wheel.peripheral_speed;
  compare(p, r, 0, slip, 1.0, [&](double s) { return Solver(p).try_solve(s, W, V); }, check, what,
          slip < 0.0 ? -1.0 : 0.0);
  compare(p, r, 1, W, W, [&](double w) { return Solver(p).try_solve(slip, w, V); }, check, what);
  compare(p, r, 2, V, V, [&](double v) { return Solver(p).try_solve(slip, W, v); }, check, what);
  for (int k = 0; k < terrain_constant_count; ++k) {
    const double value = p.terrain.*terrain_constants<double>[k];
    const double scale = value != 0.0 ? std::abs(value) : 1000.0;  // ca = 0: per kPa
    compare(p, r, operating_parameter_count + k, value, scale,
            [&](double c) {
              Problem q = p;
              q.terrain.*terrain_constants<double>[k] = c;
              return Solver(q).try_solve(slip);
            },
            check, what);
  }
  return true;
}

}  // namespace

TEST_CASE("sensitivities equal Richardson-extrapolated finite differences of solves (paper case)") {
  const Problem paper{presets::muro1993_wheel(), presets::muro1993_terrain(), {}, {}};
  Check check;
  for (double slip : {0.02, 0.1, 0.25}) REQUIRE(check_case(paper, slip, check, "paper"));
  std::printf("paper case: %d derivatives compared, worst |exact - FD| / (|FD| + scale) = %.2g\n", check.compared,
              check.worst);
  CHECK(check.failed == 0);
  CHECK(check.compared >= 3 * 18 * output_count * 9 / 10);
}

TEST_CASE("sensitivities on random plausible cases, at slips inside their branch") {
  Check check;
  int cases = 0;
  for (int c = 0; c < 40 && cases < 6; ++c) {
    const Problem p = census::make_case(2024, c);
    Solver s(p);
    const Result end = s.try_solve(0.6);
    const double top = end.converged() ? 0.6 : end.last_solved_slip;
    if (!(top > 0.05)) continue;
    cases += check_case(p, 0.5 * top, check, ("case " + std::to_string(c)).c_str());
  }
  std::printf("random cases: %d, %d derivatives compared, worst %.2g\n", cases, check.compared, check.worst);
  CHECK(cases == 6);
  CHECK(check.failed == 0);
}

TEST_CASE("sensitivities: only on request, and operating-point ones cost no extra evaluation") {
  const Problem paper{presets::muro1993_wheel(), presets::muro1993_terrain(), {}, {}};
  Solver a(paper), b(paper), c(paper);
  a.try_solve(0.1);
  b.try_solve(0.1);
  const Result plain = a.try_solve(0.11), op = b.try_solve(0.11, Sensitivities::OperatingParameters);
  CHECK(std::isnan(plain.sensitivity[0][0]));
  CHECK(std::isfinite(op.sensitivity[0][0]));
  CHECK(std::isnan(op.sensitivity[0][operating_parameter_count]));
  CHECK(op.evaluations == plain.evaluations);
  CHECK(op.td == plain.td);
  const Result all = c.try_solve(0.11, Sensitivities::All);
  for (const auto& row : all.sensitivity)
    for (double d : row) CHECK(std::isfinite(d));
  // dTd/dW at fixed slip and speed agrees between the two requests
  CHECK(all.derivative(Output::Td, 1) == doctest::Approx(op.derivative(Output::Td, 1)).epsilon(1e-9));
}

TEST_CASE("sensitivities on braked states (paper case): skid, strong skid and the locked wheel") {
  const Problem paper{presets::muro1993_wheel(), presets::muro1993_terrain(), {}, {}};
  Check check;
  // differences in slip are one-sided (forward) below 0; at -1 only forward differences stay in [-1, 1)
  for (double slip : {-0.05, -0.3, -1.0})
    REQUIRE(check_case(paper, slip, check, ("braked, slip " + std::to_string(slip)).c_str()));
  std::printf("braked states: %d derivatives compared, worst |exact - FD| / (|FD| + scale) = %.2g\n", check.compared,
              check.worst);
  CHECK(check.failed == 0);
  CHECK(check.compared >= 3 * 18 * output_count * 9 / 10);
}
