// SPDX-License-Identifier: MIT
// The equilibrium branch on a census of random plausible wheels and soils: every way of asking (cold solves, warm
// solves up, down and in random order, sweeps on one and two threads) returns the state that a plain fixed-step
// Newton continuation from rest, written here, reaches; every reported end meets its defining condition. Both
// halves: driving (slips 0 to 0.6) and braking (slips 0 to -1, the locked wheel).
// TERRAWHEEL_CENSUS_CASES sets the number of cases (default 1000; the sanitizer build runs fewer);
// TERRAWHEEL_CENSUS_ONLY="67,74" runs just those cases (to study one).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/sweep.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numeric>
#include <random>
#include <vector>
#include <iomanip>
#include <iostream>

#include "census.hpp"

using namespace terrawheel;

namespace {

using D = detail::Dual<3>;
using Vec3 = std::array<double, 3>;

struct RefState {
  double slip;  // |slip| on the half
  Vec3 x;       // theta_f, theta_r, Td/W
};

/// Newton on the three residuals with the dual-number Jacobian; a step that leaves the domain is halved (no line
/// search on the residual, no step bound).
bool newton(const Problem& p, const QuadratureRule& rule, double slip, Vec3& x) {
  const OperatingPoint op{slip, p.wheel.load, p.wheel.peripheral_speed};
  Vec3 from = x;
  Eigen::Vector3d dx = Eigen::Vector3d::Zero();
  for (int it = 0, halvings = 0; it < 60; ++it) {
    const auto f = detail::evaluate_forces<D, double>(p.wheel, op, p.terrain, p.options, rule, D::variable(x[0], 0),
                                                      D::variable(x[1], 1), D::variable(x[2], 2) * op.load);
    if (f.domain != Domain::Inside) {
      if (it == 0 || ++halvings > 30) return false;
      dx *= 0.5;
      for (int a = 0; a < 3; ++a) x[a] = from[a] - dx[a];
      continue;
    }
    halvings = 0;
    Eigen::Matrix3d j;
    Eigen::Vector3d r;
    for (int a = 0; a < 3; ++a) {
      r[a] = f.residual[a].v;
      for (int b = 0; b < 3; ++b) j(a, b) = f.residual[a].g[b];
    }
    if (r.cwiseAbs().maxCoeff() <= 1e-11) return x[0] >= min_entry_angle && std::abs(f.ed.v) < p.wheel.radius;
    dx = j.partialPivLu().solve(r);
    if (!dx.allFinite()) return false;
    from = x;
    for (int a = 0; a < 3; ++a) x[a] -= dx[a];
  }
  return false;
}

/// One step of the reference from |slip| s0 (state a, slope v) to s1 on the half dir (slip = dir |slip|): Newton from the linear prediction (from a if
/// that fails: the prediction may overshoot a bound). No convergence, or a change much larger than the slope
/// predicts (|dx| > 10 h + 4 max(|v|, v_min) h: Newton left the branch), splits the step in ten, down to steps of
/// 1e-6 in slip (a steep but continuous stretch); beyond that the branch is taken to end.
bool advance(const Problem& p, const QuadratureRule& rule, double dir, double s0, const Vec3& a, const Vec3& v,
             double v_min, double s1, Vec3& x) {
  const double h = s1 - s0;
  for (int i = 0; i < 3; ++i) x[i] = a[i] + v[i] * h;
  if (newton(p, rule, dir * s1, x) || newton(p, rule, dir * s1, x = a)) {
    bool jump = false;
    for (int i = 0; i < 3; ++i) jump = jump || std::abs(x[i] - a[i]) > (10.0 + 4.0 * std::max(std::abs(v[i]), v_min)) * h;
    if (!jump) return true;
  }
  if (h <= 1.5e-6) return false;
  Vec3 y = a, w = v;
  double s = s0;
  for (int k = 1; k <= 10; ++k) {
    const double sk = s0 + h * k / 10;
    Vec3 z;
    if (!advance(p, rule, dir, s, y, w, k == 1 ? v_min : 0.0, sk, z)) return false;
    for (int i = 0; i < 3; ++i) w[i] = (z[i] - y[i]) / (sk - s);
    y = z, s = sk;
  }
  x = y;
  return true;
}

/// The half dir of the branch at slips 0, dir 1e-3, dir 2e-3, ... from the slip-0 state, by fixed steps with a
/// secant predictor (the first step from the slip-0 state itself, allowed a slope of 10: with c2 < 1 the branch
/// leaves slip 0 vertically); it stops where a step fails.
std::vector<RefState> reference(const Problem& p, double dir, const Vec3& start, double top) {
  const QuadratureRule& rule = smoothed_gauss_legendre(p.numerics.quadrature_nodes);
  std::vector<RefState> out{{0.0, start}};
  Vec3 v{0.0, 0.0, 0.0};
  for (int k = 1; k * 1e-3 <= top + 1e-12; ++k) {
    const double slip = k * 1e-3;
    Vec3 x;
    if (!advance(p, rule, dir, out.back().slip, out.back().x, v, k == 1 ? 10.0 : 0.0, slip, x)) break;
    for (int i = 0; i < 3; ++i) v[i] = (x[i] - out.back().x[i]) / (slip - out.back().slip);
    out.push_back({slip, x});
  }
  return out;
}

/// The case indices to run.
std::vector<int> census_cases() {
  std::vector<int> out;
  if (const char* only = std::getenv("TERRAWHEEL_CENSUS_ONLY")) {
    for (char* end = nullptr;; only = end) {
      const long c = std::strtol(only, &end, 10);
      if (end == only) break;
      out.push_back(static_cast<int>(c));
      if (*end == ',') ++end;
    }
    return out;
  }
  const char* env = std::getenv("TERRAWHEEL_CENSUS_CASES");
  out.resize(env ? std::max(1, std::atoi(env)) : 1000);
  std::iota(out.begin(), out.end(), 0);
  // and by default cases of larger censuses that once failed: a cubic predictor near a fold let a corrector meet a
  // root of another branch past it (cold solves and warm sweeps ended by TractionLimit beyond the Fold)
  if (!env) out.insert(out.end(), {1053, 1642, 2153});
  return out;
}

/// The census of the default run (no TERRAWHEEL_CENSUS_* variable set).
bool default_census() {
  return !std::getenv("TERRAWHEEL_CENSUS_ONLY") && !std::getenv("TERRAWHEEL_CENSUS_CASES");
}

/// Relative singularity of dF/dx at a state: smallest over largest singular value.
double singularity(const Problem& p, double slip, const Vec3& x) {
  const QuadratureRule& rule = smoothed_gauss_legendre(p.numerics.quadrature_nodes);
  const OperatingPoint op{slip, p.wheel.load, p.wheel.peripheral_speed};
  const auto f = detail::evaluate_forces<D, double>(p.wheel, op, p.terrain, p.options, rule, D::variable(x[0], 0),
                                                    D::variable(x[1], 1), D::variable(x[2], 2) * op.load);
  if (f.domain != Domain::Inside) return NAN;
  Eigen::Matrix3d j;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) j(a, b) = f.residual[a].g[b];
  const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3d>(j).singularValues();
  return s[2] / s[0];
}

/// The census of one half of the branch: dir = 1 driving, slips 0 to 0.6 by 0.01; dir = -1 braking, slips 0 to -1
/// by 0.02. The cases with a solver failure must be exactly `open` (known, documented in docs/robustness.md).
/// Returns the converged share in per cent.
double census_of(double dir, const std::vector<int>& open = {}) {
  const std::vector<int> indices = census_cases();
  const int cases = static_cast<int>(indices.size());
  const double top = dir > 0.0 ? 0.6 : 1.0;
  const int n = dir > 0.0 ? 60 : 50;
  std::vector<double> slips;
  for (int k = 0; k <= n; ++k) slips.push_back(dir * top * k / n);
  std::map<Status, int> ends, starts;
  int points = 0, disagreements = 0, failures = 0, converged = 0, bad_ends = 0;
  std::vector<int> open_cases;    // cases with a disagreement or an end that fails its condition
  std::vector<int> failed_cases;  // cases with a SolverFailure or WorkLimit anywhere
  double slowest = 0.0;
  std::mt19937 shuffle_rng(7);
  for (int c : indices) {
    const int before = disagreements + bad_ends, failures_before = failures;
    const Problem p = census::make_case(1993, c);
    const double W = p.wheel.load;
    Solver first(p);
    const Result r0 = first.try_solve(0.0);
    if (!r0.converged()) {
      ++starts[r0.status];
      failures += r0.status == Status::SolverFailure;
      if (r0.status == Status::SolverFailure) {
        failed_cases.push_back(c);
        MESSAGE("case " << c << ": " << std::string(r0.reason));
      }
      continue;
    }
    const std::vector<RefState> ref = reference(p, dir, {r0.theta_f, r0.theta_r, r0.td / W}, top);
    const double ref_last = ref.back().slip;
    const bool ref_complete = ref_last >= top - 1e-12;

    // the ways of asking
    std::vector<std::vector<Result>> ways;
    ways.push_back(solve_points(p, slips, 1));
    ways.push_back(solve_points(p, slips, 2));
    {
      Solver s(p);
      std::vector<Result> up, down(slips.size()), shuffled(slips.size());
      for (double i : slips) up.push_back(s.try_solve(i));
      ways.push_back(up);
      Solver t(p);
      for (std::size_t k = slips.size(); k-- > 0;) down[k] = t.try_solve(slips[k]);
      ways.push_back(down);
      std::vector<std::size_t> order(slips.size());
      std::iota(order.begin(), order.end(), 0);
      std::shuffle(order.begin(), order.end(), shuffle_rng);
      Solver u(p);
      for (std::size_t k : order) shuffled[k] = u.try_solve(slips[k]);
      ways.push_back(shuffled);
      std::vector<Result> cold;  // a new Solver for each of 6 slips drawn at random (every slip: too slow)
      for (int k = 0; k < 6; ++k) {
        const std::size_t at = shuffle_rng() % slips.size();
        const auto t0 = std::chrono::steady_clock::now();
        Solver fresh(p);
        Result r = fresh.try_solve(slips[at]);
        slowest = std::max(slowest, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        cold.push_back(r);
      }
      ways.push_back(cold);
    }
    double end_slip = NAN;
    for (std::size_t w = 0; w < ways.size(); ++w)
      for (const Result& r : ways[w]) {
        ++points;
        converged += r.converged();
        if (r.status == Status::SolverFailure || r.status == Status::WorkLimit) {
          ++failures;
          if (failures == failures_before + 1)
            MESSAGE("case " << c << " slip " << r.slip << ": " << std::string(to_string(r.status)) << ": "
                            << std::string(r.reason));
          continue;
        }
        const double sigma = dir * r.slip, end_sigma = dir * r.last_solved_slip;  // |slip| on the half
        const int k = static_cast<int>(std::lround(sigma * 1000));
        if (r.converged()) {
          const bool in_ref = k < static_cast<int>(ref.size());
          if (!in_ref) {  // only within the reference's last step of a located end
            if (!(sigma <= ref_last + 1e-3 + 1e-9)) {
              ++disagreements;
              if (disagreements + bad_ends == before + 1) MESSAGE("case " << c << " slip " << r.slip << " converged past the reference's end "
                                           << ref_last);
            }
            continue;
          }
          const Vec3& x = ref[k].x;
          const bool same = std::abs(r.td / W - x[2]) <= 1e-9 && std::abs(r.theta_f - x[0]) <= 1e-9 &&
                            std::abs(r.theta_r - x[1]) <= 1e-9;
          if (!same) {
            ++disagreements;
            if (disagreements + bad_ends == before + 1) MESSAGE("case " << c << " slip " << r.slip << ": Td/W " << r.td / W << " vs " << x[2]
                                         << ", theta_f " << r.theta_f << " vs " << x[0]);
          }
          continue;
        }
        // an end: where the reference stops, within its step
        if (std::isnan(end_slip)) end_slip = r.last_solved_slip;
        const bool consistent = std::abs(r.last_solved_slip - end_slip) <= 1e-8;
        const bool where = !ref_complete && end_sigma >= ref_last - 1e-6 && end_sigma <= ref_last + 1e-3 + 1e-6 &&
                           sigma > end_sigma;
        if (!consistent || !where) {
          ++disagreements;
          if (disagreements + bad_ends == before + 1) MESSAGE("case " << c << " way " << w << " slip " << r.slip << ": "
                                       << std::string(to_string(r.status)) << " at " << r.last_solved_slip
                                       << ", reference ends at " << ref_last << ", first end " << end_slip);
        }
      }
    // the end, checked once by its defining condition at its state
    for (const auto& way : ways) {
      auto it = std::find_if(way.begin(), way.end(), [](const Result& r) { return no_equilibrium(r.status); });
      if (it == way.end()) continue;
      const Result& r = *it;
      ++ends[r.status];
      const Vec3 x{r.end_state[0], r.end_state[1], r.end_state[2] / W};
      const ContactForces f = Solver(p).evaluate(r.last_solved_slip, x[0], x[1], r.end_state[2]);
      double residual = 0.0;
      for (double v : f.residual) residual = std::max(residual, std::abs(v));
      bool ok = f.domain == Domain::Inside && residual <= 1e-8;
      switch (r.status) {
        case Status::Fold: ok = ok && singularity(p, r.last_solved_slip, x) <= 1e-4; break;
        case Status::TractionLimit: ok = ok && std::abs(std::abs(x[2]) - 1.0) <= 1e-9; break;
        case Status::ContactVanishes: ok = ok && std::abs(x[0] - min_entry_angle) <= 1e-9; break;
        case Status::SinksPastRadius: ok = ok && std::abs(f.s0 + f.slip_sinkage - p.wheel.radius) <= 1e-9 * p.wheel.radius; break;
        default: ok = false;
      }
      if (!ok) {
        ++bad_ends;
        if (disagreements + bad_ends == before + 1) MESSAGE("case " << c << ": end " << std::string(to_string(r.status)) << " at " << r.last_solved_slip
                                     << " fails its condition (residual " << residual << ", state " << x[0] << " "
                                     << x[1] << " " << x[2] << ")");
      }
      break;
    }
    if (disagreements + bad_ends > before) open_cases.push_back(c);
    if (failures > failures_before) failed_cases.push_back(c);
  }
  std::printf("census, %s half: %d cases, %d points, %d converged (%.1f %%), %d disagreements, %d failures, %d bad ends; "
              "slowest cold solve %.1f ms\n  no branch:", dir > 0.0 ? "driving" : "braking", cases, points, converged, 100.0 * converged / points,
              disagreements, failures, bad_ends, 1e3 * slowest);
  for (const auto& [s, n] : starts) std::printf(" %s %d", to_string(s), n);
  std::printf("\n  ends:");
  for (const auto& [s, n] : ends) std::printf(" %s %d", to_string(s), n);
  std::printf("\n  cases with a disagreement or a bad end:");
  for (int c : open_cases) std::printf(" %d", c);
  std::printf("\n  cases with a solver failure:");
  for (int c : failed_cases) std::printf(" %d", c);
  std::printf("\n");
  CHECK(open_cases.empty());
  std::vector<int> expected;  // the known open cases among those run
  for (int c : open)
    if (std::find(indices.begin(), indices.end(), c) != indices.end()) expected.push_back(c);
  CHECK(failed_cases == expected);
  return 100.0 * converged / points;
}

}  // namespace

TEST_CASE("census, driving half: every way of asking returns the branch of a fixed-step continuation, or its end") {
  const double share = census_of(1.0);
  // the converged share of the census before every end was named and located (docs/robustness.md), on the same cases
  if (default_census()) CHECK(share >= 69.2);
}

TEST_CASE("census, braking half: the same to the locked wheel") {
  // case 972 (docs/robustness.md) once stalled: the arclength continuation, past the steep part, could not step
  // beyond the locked wheel (slip -1) to reach it
  census_of(-1.0);
}
