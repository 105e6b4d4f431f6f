// SPDX-License-Identifier: MIT
#pragma once
/// \file wheel_in_motion.hpp
/// The Result of the wheel in motion (docs/model.md, "The wheel in motion") from the branch's state at the
/// (regularised) slip and reference speed: blended with the static state in the low-speed band, the derivatives
/// d/dV and d/d omega by the chain rule, and mirrored when reversing.

#include "terrawheel/motion.hpp"
#include "terrawheel/results.hpp"

namespace terrawheel {
namespace detail {

/// The Result at the motion point m (load W, travel speed V, radius R) from `roll`, the branch's state at m's slip
/// and reference speed ue (solved only where needed: m.u > 0 or sensitivities `sens`), and the static state
/// rest_state() (called only in the low-speed band).
template <class RestState>
Result in_motion(const MotionPoint& m, const Result& roll, RestState&& rest_state, double R, double load, double V,
                 bool sens) noexcept {
  Result out;
  if (m.weight == 1.0) {
    out = roll;
  } else {
    const Result rest = rest_state();
    if (!rest.converged() || (m.weight == 0.0 && !roll.converged())) {
      out = rest;  // at rest the rolling state only gives the speed derivatives
    } else if (!roll.converged()) {
      out = roll;
    } else {
      out = roll;
      const double w = m.weight;
      for (const ResultField& f : result_fields) out.*f.member = w * (roll.*f.member) + (1.0 - w) * (rest.*f.member);
      const double omega_b = m.r_omega / R;  // in the branch's frame
      out.e1 = out.qd * omega_b;
      out.e2 = out.lcd * m.v;
      out.e3 = out.qd / R * (m.r_omega - m.v);  // eq. 41: (Qd/R)(R omega - V)
      out.e4 = out.td * m.v;
      out.energy_residual = out.e1 - out.e2 - out.e3 - out.e4;
      out.warnings = Warning::LowSpeed | (roll.warnings & Warning::RateLawExtrapolated) |
                     (out.qd > 0.0 ? 0u : unsigned{Warning::NoInputPower}) |
                     (out.lcd > 0.0 ? 0u : unsigned{Warning::NoCompaction}) |
                     (out.u0 > out.s0 ? unsigned{Warning::ReboundExceedsSinkage} : 0u);
      if (sens) {
        const double ve = m.ue;
        for (int i = 0; i < output_count; ++i) {
          const double Result::*y = output_members[i].member;
          const double fr = roll.*y, fs = rest.*y, fi = roll.sensitivity[i][0];
          out.motion_sensitivity[i][0] = m.du_dv / ve * (fr - fs) - w * fi / ve;       // d/dV
          out.motion_sensitivity[i][1] = R * (m.du_dr / ve * (fr - fs) + w * fi / ve);  // d/d omega
          out.sensitivity[i].fill(NAN);
          out.sensitivity[i][1] = w * roll.sensitivity[i][1] + (1.0 - w) * rest.sensitivity[i][1];
        }
        // E4 = Td V (recomputed, not blended)
        auto& e4 = out.motion_sensitivity[static_cast<int>(Output::E4)];
        const auto& td = out.motion_sensitivity[static_cast<int>(Output::Td)];
        e4 = {{td[0] * m.v + out.td, td[1] * m.v}};
        out.sensitivity[static_cast<int>(Output::E4)][1] = out.sensitivity[static_cast<int>(Output::Td)][1] * m.v;
      }
    }
  }
  if (m.weight == 1.0 && sens && out.converged()) {
    // the chain rule through i = (R omega - V)/u and u = max(|V|, |R omega|)
    const double di_dv = (-1.0 - m.slip * m.du_dv) / m.u, di_dr = (1.0 - m.slip * m.du_dr) / m.u;
    for (int i = 0; i < output_count; ++i) {
      const double fi = out.sensitivity[i][0], fu = out.sensitivity[i][2];
      out.motion_sensitivity[i][0] = fi * di_dv + fu * m.du_dv;
      out.motion_sensitivity[i][1] = R * (fi * di_dr + fu * m.du_dr);
    }
  }
  out.slip = m.slip;
  out.load = load;
  out.speed = V;
  out.peripheral_speed = m.u;
  if (m.mirrored) {  // x -> -x: the longitudinal force and torque change sign, and d/dV, d/d omega once more
    for (double Result::*f : {&Result::td, &Result::alpha, &Result::qd, &Result::driving_force}) out.*f = -(out.*f);
    out.end_state[2] = -out.end_state[2];
    out.end_qd = -out.end_qd;
    for (int i = 0; i < output_count; ++i) {
      const bool flips = i == static_cast<int>(Output::Td) || i == static_cast<int>(Output::Qd) ||
                         i == static_cast<int>(Output::DrivingForce);
      for (double& d : out.sensitivity[i]) d = flips ? -d : d;
      for (double& d : out.motion_sensitivity[i]) d = flips ? d : -d;
    }
  }
  return out;
}

}  // namespace detail
}  // namespace terrawheel
