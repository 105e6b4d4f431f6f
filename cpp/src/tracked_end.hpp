// SPDX-License-Identifier: MIT
#pragma once
/// \file tracked_end.hpp
/// The last located end of a branch with its first-order motion in load and speed (docs/model.md, "The end
/// tracked in load and speed"): a call clearly past it from a nearby load and speed is answered at once.

#include <Eigen/Dense>
#include <array>
#include <cmath>

#include "branch.hpp"
#include "end_conditions.hpp"
#include "linearisation.hpp"
#include "terrawheel/results.hpp"
#include "tuning.hpp"

namespace terrawheel {
namespace detail {

/// A located end: its slip and the outputs y = (theta_f, theta_r, Td, Qd, s) there, with their derivatives along
/// the curve of ends, d/d(load, speed).
struct TrackedEnd {
  bool valid = false;
  Status kind = Status::Converged;
  OperatingPoint at{NAN, NAN, NAN};  ///< the end: its signed slip, and the load and speed of its branch
  double dir = 1.0;                  ///< the half: +1 driving, -1 braking (past = beyond in dir)
  std::array<double, 2> dslip{};
  std::array<double, 5> y{};
  std::array<std::array<double, 2>, 5> dy{};
};

/// The end `kind` at signed slip `slip` and state x on the half `half`, from the linearisation `lin` there, with
/// its sensitivities from the end condition g(x, slip, p) = 0 on the branch F(x, slip, p) = 0: along the curve of
/// ends, d slip / dp = -(g_x dx/dp + g_p) / (g_x dx/dslip + g_slip); at a fold (det F_x = 0, left null vector
/// psi) psi^T (F_slip d slip + F_p dp) = 0, and dx the least-norm solution of F_x dx = -(F_slip d slip + F_p dp).
/// Not valid where a derivative is not finite.
inline TrackedEnd track_end(const Linearisation<6>& lin, Status kind, const Branch& half, double slip,
                            const Vec3& x) noexcept {
  using D = Dual<6>;
  TrackedEnd t;
  if (lin.forces.domain != Domain::Inside) return t;
  std::array<double, 2> ds{};
  std::array<Eigen::Vector3d, 2> dx;
  if (kind == Status::Fold) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(lin.fx, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d psi = svd.matrixU().col(2);
    const double den = psi.dot(lin.fp.col(0));
    for (int j = 0; j < 2; ++j) {
      ds[j] = -psi.dot(lin.fp.col(1 + j)) / den;
      const Eigen::Vector3d rhs = -(lin.fp.col(1 + j) + lin.fp.col(0) * ds[j]);
      dx[j].setZero();
      for (int k = 0; k < 2; ++k)
        dx[j] += svd.matrixV().col(k) * (svd.matrixU().col(k).dot(rhs) / svd.singularValues()[k]);
    }
  } else {
    const std::array<double, 6> g = end_row(condition_of(kind, x), lin);
    const Eigen::Vector3d gx(g[0], g[1], g[2]);
    const double den = gx.dot(lin.dxdp.col(0)) + g[3];
    for (int j = 0; j < 2; ++j) {
      ds[j] = -(gx.dot(lin.dxdp.col(1 + j)) + g[4 + j]) / den;
      dx[j] = lin.dxdp.col(0) * ds[j] + lin.dxdp.col(1 + j);
    }
  }
  const std::array<D, 5> ys{{D::variable(x[0], 0), D::variable(x[1], 1), lin.td, lin.forces.torque,
                             lin.forces.sinkage}};
  t.kind = kind, t.at = half.op, t.at.slip = slip, t.dslip = ds, t.dir = half.dir;
  bool finite = std::isfinite(ds[0]) && std::isfinite(ds[1]);
  for (int k = 0; k < 5; ++k) {
    t.y[k] = ys[k].v;
    for (int j = 0; j < 2; ++j) {
      double d = ys[k].g[3] * ds[j] + ys[k].g[4 + j];
      for (int c = 0; c < 3; ++c) d += ys[k].g[c] * dx[j][c];
      t.dy[k][j] = d;
      finite = finite && std::isfinite(d);
    }
  }
  t.valid = finite && std::isfinite(t.y[3]) && std::isfinite(t.y[4]);
  return t.valid ? t : TrackedEnd{};
}

/// A call at op clearly past the tracked end (tuning::track_reach, track_band) answered at once: the end's status,
/// and its slip and state to first order in the move of load and speed. False otherwise (the call is solved).
inline bool past_tracked_end(const TrackedEnd& t, const OperatingPoint& op, Result& out) noexcept {
  if (!t.valid) return false;
  const double dp[2] = {op.load - t.at.load, op.speed - t.at.speed};
  if (!(std::abs(dp[0]) <= tuning::track_reach * t.at.load && std::abs(dp[1]) <= tuning::track_reach * t.at.speed))
    return false;
  const double end = t.at.slip + t.dslip[0] * dp[0] + t.dslip[1] * dp[1];
  if (!(t.dir * (op.slip - end) > tuning::track_band + std::abs(end - t.at.slip))) return false;
  std::array<double, 5> y;
  for (int k = 0; k < 5; ++k) y[k] = t.y[k] + t.dy[k][0] * dp[0] + t.dy[k][1] * dp[1];
  out.status = t.kind;
  out.last_solved_slip = end;
  out.end_state = {y[0], y[1], y[2]};
  out.end_qd = y[3];
  out.end_s = y[4];
  return true;
}

}  // namespace detail
}  // namespace terrawheel
