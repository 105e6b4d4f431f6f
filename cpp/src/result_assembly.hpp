// SPDX-License-Identifier: MIT
#pragma once
/// \file result_assembly.hpp
/// A Result from a converged state of the branch and its linearisation: the outputs of eqs. 12-43, the warnings,
/// the largest normal stress and the sensitivities by the implicit function theorem.

#include <algorithm>
#include <array>
#include <cmath>

#include "branch.hpp"
#include "linearisation.hpp"
#include "terrawheel/detail/dual.hpp"
#include "terrawheel/detail/search.hpp"
#include "terrawheel/forces.hpp"
#include "terrawheel/results.hpp"
#include "terrawheel/stress.hpp"

namespace terrawheel {
namespace detail {

/// Where the power of a state comes from: the axle (Qd > 0, eq. 43), the vehicle (braking, Qd <= 0 and Td < 0,
/// with BrakingEfficiency::AxleOverDrawbar), or nowhere (Warning::NoInputPower).
enum class Input { Axle, Vehicle, None };
inline Input input_of(const ModelOptions& options, double qd, double td) noexcept {
  if (qd > 0.0) return Input::Axle;
  const bool vehicle = td < 0.0 && options.braking_efficiency == BrakingEfficiency::AxleOverDrawbar;
  return vehicle ? Input::Vehicle : Input::None;
}

/// Every output of `out` at the converged state x at op from its linearisation there, with the sensitivities
/// d/d(slip, load, speed[, terrain constants]) if asked. False where an output is not finite.
template <int N>
bool assemble_result(Result& out, const Problem& pb, const OperatingPoint& op, const Vec3& x,
                     const Linearisation<N>& lin, bool sensitivities) noexcept {
  using D = Dual<N>;
  const double R = pb.wheel.radius;
  const BasicContactForces<D>& f = lin.forces;
  const double td = x[2] * op.load;
  const ContactStress c(pb.wheel, op, pb.terrain, pb.options, x[0], x[1], td);
  out.theta_f = x[0];
  out.theta_r = x[1];
  out.theta_switch = c.theta_switch();
  out.td = td;
  out.alpha = c.alpha();
  out.qd = f.torque.v;
  out.driving_force = f.torque.v / R;
  out.lcd = f.compaction.v;
  out.s0 = f.s0.v;
  out.u0 = f.u0.v;
  out.ss = f.slip_sinkage.v;
  out.s = f.sinkage.v;
  out.wheel_sinkage = f.s0.v + f.slip_sinkage.v;
  out.ed0 = f.ed0.v;
  out.ed = f.ed.v;
  out.ld = f.ld.v;
  out.theta_ed = f.theta_ed.v;
  out.contact_length = c.contact_length();
  for (int i = 0; i < 3; ++i) out.residual[i] = f.residual[i].v;
  const SpeedRatios<double> ratio = speed_ratios(op.slip);
  const double omega = op.speed * ratio.rim / R;
  out.speed = op.speed * ratio.travel;              // eq. 2 (braking: V = u)
  out.e1 = out.qd * omega;                          // eq. 39
  out.e2 = out.lcd * out.speed;                     // eq. 40
  out.e3 = out.qd * (op.speed / R) * op.slip;       // eq. 41: (Qd/R)(R omega - V), R omega - V = u i
  out.e4 = td * out.speed;                          // eq. 42
  out.energy_residual = out.e1 - out.e2 - out.e3 - out.e4;
  const Input input = input_of(pb.options, out.qd, td);
  out.efficiency = input == Input::Axle      ? td * R * ratio.travel / (ratio.rim * out.qd)  // eq. 43: E4/E1
                   : input == Input::Vehicle ? out.qd * ratio.rim / (td * R * ratio.travel)  // A10: E1/E4
                                             : 0.0;
  out.max_loading_speed = c.kinematics().loading_speed(x[0]);
  out.warnings = 0;
  if (input == Input::None) out.warnings |= Warning::NoInputPower;
  if (!(out.lcd > 0.0)) out.warnings |= Warning::NoCompaction;
  if (out.max_loading_speed > pb.terrain.rate_speed_max) out.warnings |= Warning::RateLawExtrapolated;
  if (out.u0 > out.s0) out.warnings |= Warning::ReboundExceedsSinkage;
  // ds/d|i| along the branch (total: the state moves with the slip); at slip 0 the slope of eq. 29 is singular
  double ds = f.sinkage.g[3];
  for (int k = 0; k < 3; ++k) ds += f.sinkage.g[k] * lin.dxdp(k, 0);
  if (op.slip != 0.0 && (op.slip > 0.0 ? ds : -ds) < 0.0) out.warnings |= Warning::SinkageFallsWithSlip;
  // largest normal stress: the best of a uniform scan, refined by Brent's method between its neighbours
  constexpr int scan = 32;
  const double lo = -x[1], h = (x[0] + x[1]) / scan;
  std::array<double, scan + 1> angles;
  for (int k = 0; k <= scan; ++k) angles[k] = lo + h * k;
  int best = 0;
  double best_sigma = -1.0;
  c.stresses_batch(angles.data(), scan + 1, [&](int k, const StressPoint& s) {
    if (s.sigma > best_sigma) best_sigma = s.sigma, best = k;
  });
  const double a = lo + h * std::max(best - 1, 0), b = lo + h * std::min(best + 1, scan);
  out.theta_n = brent_max([&](double th) { return c.stresses(th).sigma; }, a, b, 1e-9);
  out.sigma_max = c.stresses(out.theta_n).sigma;

  bool finite = true;
  for (const ResultField& field : result_fields) finite = finite && std::isfinite(out.*field.member);
  if (!finite) return false;
  if (!sensitivities) return true;
  if constexpr (N < 6) {
    return false;  // the operating point's sensitivities need its three columns (Linearisation<6> or <21>)
  } else {
    // outputs as duals of (x, p); total derivatives d y / d p = dy/dp + dy/dx dx/dp
    const D slip_d = D::variable(op.slip, 3), speed_d = D::variable(op.speed, 5);
    const D theta_f = D::variable(x[0], 0), theta_r = D::variable(x[1], 1);
    const SpeedRatios<D> ratio_d = speed_ratios(slip_d);
    const D e4 = lin.td * speed_d * ratio_d.travel;
    const D eff = input == Input::Axle      ? lin.td * R * ratio_d.travel / (ratio_d.rim * f.torque)
                  : input == Input::Vehicle ? f.torque * ratio_d.rim / (lin.td * R * ratio_d.travel)
                                            : D(0.0);
    const std::array<const D*, output_count> ys{{&lin.td, &f.torque, nullptr, &f.compaction, &theta_f, &theta_r,
                                                 &f.sinkage, &f.slip_sinkage, &e4, &eff}};
    for (int i = 0; i < output_count; ++i) {
      const D y = ys[i] ? *ys[i] : f.torque / R;
      for (int j = 0; j < N - 3; ++j) {
        double d = y.g[3 + j];
        for (int k = 0; k < 3; ++k) d += y.g[k] * lin.dxdp(k, j);
        out.sensitivity[i][j] = d;
      }
    }
    return true;
  }
}

}  // namespace detail
}  // namespace terrawheel
