// SPDX-License-Identifier: MIT
#pragma once
/// \file linearisation.hpp
/// The linear model of the equilibrium at a state: the forces in dual numbers, dF/dx, dF/dp and dx/dp by the
/// implicit function theorem; and the branch point it makes.

#include <Eigen/Dense>

#include "branch.hpp"
#include "terrawheel/detail/dual.hpp"
#include "terrawheel/forces.hpp"
#include "terrawheel/solver.hpp"

namespace terrawheel {
namespace detail {

/// The linear model of the equilibrium at a state: residuals F, dF/dx, dF/dp, and the forces in dual numbers with
/// gradient components (x, p): N = 4 for the slip alone (a sweep in slip at fixed load and speed), 6 for the
/// operating point, 21 with the terrain constants.
template <int N>
struct Linearisation {
  static constexpr int parameters = N - 3;
  Eigen::Matrix3d fx;
  Eigen::Matrix<double, 3, parameters> fp;
  Eigen::Matrix<double, 3, parameters> dxdp;  ///< -fx^-1 fp
  BasicContactForces<Dual<N>> forces;
  Dual<N> td;
  bool ok = false;
};

/// The forces in Dual<N> at x and the operating point, gradients with respect to (x, slip[, load, speed[, the 15
/// terrain constants]]), and dx/dp by the implicit function theorem. The gradient lanes are independent: the first
/// N components of Dual<M> (M > N) are those of Dual<N>, bit for bit.
template <int N>
Linearisation<N> linearise(const Problem& pb, const QuadratureRule& rule, const OperatingPoint& op,
                           const Vec3& x) noexcept {
  using D = Dual<N>;
  Linearisation<N> lin;
  auto variable = [](double v, int i) { return i < N ? D::variable(v, i) : D(v); };  // a constant past N
  const BasicOperatingPoint<D> dop{variable(op.slip, 3), variable(op.load, 4), variable(op.speed, 5)};
  lin.td = D::variable(x[2], 2) * dop.load;
  const D theta_f = D::variable(x[0], 0), theta_r = D::variable(x[1], 1);
  if constexpr (N <= 6) {  // the terrain constants carry no gradient: doubles (the same lanes, bit for bit)
    lin.forces = evaluate_forces<D, D>(pb.wheel, dop, pb.terrain, pb.options, rule, theta_f, theta_r, lin.td);
  } else {
    BasicTerrain<D> t;
    for (int k = 0; k < terrain_constant_count; ++k)
      t.*terrain_constants<D>[k] = variable(pb.terrain.*terrain_constants<double>[k], 6 + k);
    t.rate_speed_min = pb.terrain.rate_speed_min;
    t.rate_speed_max = pb.terrain.rate_speed_max;
    lin.forces = evaluate_forces<D, D>(pb.wheel, dop, t, pb.options, rule, theta_f, theta_r, lin.td);
  }
  if (lin.forces.domain != Domain::Inside) return lin;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) lin.fx(i, j) = lin.forces.residual[i].g[j];
    for (int j = 0; j < N - 3; ++j) lin.fp(i, j) = lin.forces.residual[i].g[3 + j];
  }
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(lin.fx);
  if constexpr (N == 4) {  // the slip's column as the first of three: Linearisation<6>'s operations, bit for bit
    Eigen::Matrix3d fp = Eigen::Matrix3d::Zero();
    fp.col(0) = lin.fp.col(0);
    lin.dxdp = -lu.solve(fp).col(0);
  } else {
    lin.dxdp = -lu.solve(lin.fp);
  }
  lin.ok = lin.dxdp.allFinite();
  return lin;
}

/// The depth s0 + s_s of the rim's lowest point in dual numbers (the end where the wheel sinks to its axle).
template <int N>
Dual<N> depth_of(const Linearisation<N>& lin) noexcept {
  return lin.forces.s0 + lin.forces.slip_sinkage;
}

/// The branch point at (|slip| = sigma, x) of the half of direction `dir` from the linearisation there: its tangent
/// in |slip|, dF/dx, and the depth with its total derivative along the branch.
template <int N>
BranchPoint point_from(const Linearisation<N>& lin, double dir, double sigma, const Vec3& x) noexcept {
  BranchPoint p;
  p.slip = sigma;
  p.x = x;
  p.fx = lin.fx;
  for (int k = 0; k < 3; ++k) p.dx[k] = lin.dxdp(k, 0) * dir;
  const Dual<N> depth = depth_of(lin);
  p.depth = depth.v;
  p.ddepth = depth.g[3] * dir;
  for (int k = 0; k < 3; ++k) p.ddepth += depth.g[k] * lin.dxdp(k, 0) * dir;
  return p;
}

}  // namespace detail
}  // namespace terrawheel
