// SPDX-License-Identifier: MIT
#pragma once
/// \file branch.hpp
/// The equilibrium branch as followed: its points with their tangents, both halves through slip 0, the predictor
/// between two points, and the previous solution of a call (the warm start of the next).

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

#include "terrawheel/results.hpp"
#include "terrawheel/solver.hpp"
#include "tuning.hpp"

namespace terrawheel {
namespace detail {

using Vec3 = std::array<double, 3>;

/// One state of the branch: slip, x = (theta_f, theta_r, Td/W), its tangent dx/d(slip), and the depth s0 + s_s of
/// the rim's lowest point with its derivative along the branch (for the end where the wheel sinks to its axle).
struct BranchPoint {
  double slip = NAN;
  Vec3 x{}, dx{};
  double depth = NAN, ddepth = NAN;
  Eigen::Matrix3d fx = Eigen::Matrix3d::Zero();  ///< dF/dx there: the first Jacobian of a corrector from it
};

/// One half of the equilibrium branch at one (load, reference speed), as far as it has been followed: fixed storage,
/// no allocation. Its parameter is |slip| (slip = dir |slip|): points are in increasing |slip| from the slip-0
/// state; the end, once located, answers every larger |slip| at once. Point slips and tangents are in |slip|.
struct Branch {
  static constexpr int capacity = 96;
  double dir = 1.0;  ///< +1: the driving half (slip >= 0); -1: the braking half (slip <= 0)
  OperatingPoint op{0.0, NAN, NAN};  ///< the load and speed of the branch (its slip unused)
  Status start = Status::SolverFailure;  ///< Converged when the branch exists (a state at slip 0 was found)
  const char* start_reason = "";
  double sign = 0.0;                     ///< sign of det(dF/dx) along the branch
  int count = 0;
  std::array<BranchPoint, capacity> points{};
  double step = tuning::first_step;      ///< the next continuation step in slip
  Status end = Status::Converged;        ///< how the branch ends; Converged while not located
  double end_slip = INFINITY;
  Vec3 end_state{{NAN, NAN, NAN}};
  /// The branch is the one of op's load and speed.
  bool at(const OperatingPoint& o) const noexcept { return op.load == o.load && op.speed == o.speed; }
  /// The operating point at |slip| = sigma (at sigma = 0 of the braking half, slip -0.0).
  OperatingPoint point(double sigma) const noexcept { return {dir * sigma, op.load, op.speed}; }
  /// The largest |slip|: below 1 when driving; the locked wheel, 1, when braking.
  double reach_max() const noexcept { return dir > 0.0 ? 1.0 - 1e-12 : 1.0; }
  /// |slip| = sigma is a valid slip of the half: below 1 driving, up to 1 braking.
  bool in_reach(double sigma) const noexcept { return dir > 0.0 ? sigma < 1.0 : sigma <= 1.0; }
  /// The located end's state (theta_f, theta_r, Td/W).
  Vec3 end_x() const noexcept { return {end_state[0], end_state[1], end_state[2] / op.load}; }
};

/// Both halves of the branch through slip 0 (their first points are the same state, with the one-sided
/// tangents).
struct Branches {
  std::array<Branch, 2> half{{Branch{}, braking_half()}};
  static Branch braking_half() noexcept {
    Branch b;
    b.dir = -1.0;
    return b;
  }
};

/// The predictor at `slip` from two states a, b of one (load, speed) with their tangents in slip, `from` being one
/// of them: the cubic through both (Hermite; its error falls as h^4 where the tangent's falls as h^2), with dF/dx
/// linear in slip between theirs, where the cubic stays within half the tangent's step of the tangent's prediction
/// xt from `from`; else xt itself with dF/dx at `from` (near a fold the cubic extrapolates the steepening too far).
inline void predict(const BranchPoint& a, const BranchPoint& b, const BranchPoint& from, double slip, Vec3& xp,
                    Vec3& xt, Eigen::Matrix3d& fx) noexcept {
  const double h = b.slip - a.slip, t = (slip - a.slip) / h, t2 = t * t, t3 = t2 * t;
  const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0, h10 = t3 - 2.0 * t2 + t, h01 = 3.0 * t2 - 2.0 * t3, h11 = t3 - t2;
  double step = 0.0, apart = 0.0;
  for (int k = 0; k < 3; ++k) {
    xt[k] = from.x[k] + from.dx[k] * (slip - from.slip);
    xp[k] = h00 * a.x[k] + h10 * h * a.dx[k] + h01 * b.x[k] + h11 * h * b.dx[k];
    step = std::max(step, std::abs(xt[k] - from.x[k]));
    apart = std::max(apart, std::abs(xp[k] - xt[k]));
  }
  if (apart <= 0.5 * step) {
    fx = a.fx + (b.fx - a.fx) * t;
  } else {
    xp = xt;
    fx = from.fx;
  }
}

/// The previous solution of a Solver with its tangent dx/dp, p = (slip, load, speed): the warm start of the next;
/// the solution before it where that had the same load and speed (the cubic predictor in slip); and the Result of
/// the previous call, which a call at the same operating point with the same sensitivities returns again.
struct WarmStart {
  bool valid = false;
  OperatingPoint op{};
  Vec3 x{};
  std::array<Vec3, 3> dxdp{};  ///< dxdp[j][k] = d x_k / d p_j
  bool full = false;           ///< dxdp has the load and speed columns (else only the slip's: Linearisation<4>)
  Eigen::Matrix3d fx = Eigen::Matrix3d::Zero();  ///< dF/dx at x
  double sign = 0.0;
  bool has_before = false;
  BranchPoint before;  ///< the solution before, at op.load and op.speed and another slip
  bool at_prediction = false;  ///< x was a warm start's prediction, within the tolerance (no Newton iteration)
  bool has_result = false;
  Sensitivities want = Sensitivities::None;
  Result result;  ///< the Result of the call that solved x, with the sensitivities `want`
  BranchPoint last() const noexcept { return {op.slip, x, dxdp[0], NAN, NAN, fx}; }
  /// Becomes the solution x at `at` with its linearisation `lin` (a detail::Linearisation), keeping the solution
  /// before where it had the same load and speed.
  template <class Lin>
  void update(const OperatingPoint& at, const Vec3& x_at, const Lin& lin) noexcept {
    has_before = valid && op.load == at.load && op.speed == at.speed && op.slip != at.slip;
    if (has_before) before = last();
    valid = true;
    has_result = false;
    at_prediction = false;
    op = at;
    x = x_at;
    complete(lin);
    fx = lin.fx;
    sign = lin.fx.determinant() > 0.0 ? 1.0 : -1.0;
  }
  /// The tangent's columns from `lin` at x (Linearisation<4>: the slip's; <6> or more: all three).
  template <class Lin>
  void complete(const Lin& lin) noexcept {
    full = Lin::parameters >= 3;
    for (int j = 0; j < std::min(Lin::parameters, 3); ++j)
      for (int k = 0; k < 3; ++k) dxdp[j][k] = lin.dxdp(k, j);
  }
  /// Keeps the Result of the call that solved x.
  void keep(const Result& r, Sensitivities w) noexcept {
    has_result = true;
    want = w;
    result = r;
  }
  /// The kept Result answers a call at `at` with sensitivities `w`: the same slip (its sign too: -0.0 is the braked
  /// side), load, speed and sensitivities.
  bool answers(const OperatingPoint& at, Sensitivities w) const noexcept {
    return valid && has_result && want == w && at.slip == op.slip && std::signbit(at.slip) == std::signbit(op.slip) &&
           at.load == op.load && at.speed == op.speed;
  }
};

}  // namespace detail
}  // namespace terrawheel
