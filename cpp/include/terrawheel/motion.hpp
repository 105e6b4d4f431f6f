// SPDX-License-Identifier: MIT
#pragma once
/// \file motion.hpp
/// The wheel as a simulator sees it: travel speed V and angular velocity omega in place of slip and reference speed.
/// The static state (V = omega = 0), the low-speed treatment below v_eps, reversing by the mirror symmetry, and the
/// chain rule from (slip, u) to (V, omega) (docs/model.md, "The wheel in motion"). Solver::try_solve_motion uses it.

#include <algorithm>
#include <cmath>

#include "terrawheel/detail/dual.hpp"
#include "terrawheel/detail/search.hpp"
#include "terrawheel/laws.hpp"
#include "terrawheel/parameters.hpp"
#include "terrawheel/quadrature.hpp"
#include "terrawheel/results.hpp"
#include "terrawheel/wheel_slip.hpp"

namespace terrawheel {

/// Default v_eps [m/s] of the low-speed treatment: below a reference speed max(|V|, |R omega|) of v_eps the state
/// is blended from the static state (at 0) to the rolling state at v_eps. 1 mm/s: a fiftieth of the paper's 5 cm/s.
inline constexpr double default_low_speed = 1e-3;

namespace detail {

/// The vertical force the static wheel carries at entry angle theta0 (docs/model.md, "The static state"): the
/// quasi-static loading curve of eq. 17 on the sinkage z = R (cos theta - cos theta0) of eq. 11 over the whole
/// contact -theta0..theta0 (nothing unloads: nothing has moved), no shear (no slip displacement, eq. 4), so that
/// eq. 21 gives W = R B int q dtheta with q = F(0) k1 z^n1 and k1 = kc1/b + kphi1 at b = 2 R sin theta0.
template <class T>
T static_vertical_force(const Wheel& w, const Terrain& t, const QuadratureRule& rule, const T& theta0) {
  using std::cos;
  using std::sin;
  const double R = w.radius;
  const T b = 2.0 * R * sin(theta0);
  const T k1 = laws::size_effect(t.kc1, t.kphi1, b);                    // eq. 17
  const double f0 = laws::velocity_factor(0.0, t.lam, t.kappa, t.v0);  // eq. 17 at Vp = 0
  const T c0 = cos(theta0);
  const T half = integrate(rule, T(0.0), theta0, [&](const T& th) {  // eq. 11 under the loading curve
    return laws::loading_pressure(R * (cos(th) - c0), k1, t.n1, f0);
  });
  return 2.0 * R * w.width * half;  // eq. 21 with alpha = 0, tau = 0
}

/// The static state's entry angle theta0 (= its exit angle) at `load`, and d theta0 / d load; NaN where even
/// theta0 -> pi/2 does not carry the load (the wheel sinks to its axle).
inline double static_entry_angle(const Wheel& w, const Terrain& t, const QuadratureRule& rule, double load,
                                 double& dtheta_dload) {
  constexpr double lo = 1e-9, hi = 0.5 * M_PI - 1e-9;
  auto residual = [&](double th) { return static_vertical_force(w, t, rule, th) - load; };
  const double flo = residual(lo), fhi = residual(hi);
  dtheta_dload = NAN;
  if (!(flo < 0.0) || !(fhi > 0.0)) return NAN;
  const double theta0 = illinois(residual, lo, hi, flo, fhi, 1e-15, 200);
  const Dual<1> force = static_vertical_force(w, t, rule, Dual<1>::variable(theta0, 0));
  dtheta_dload = 1.0 / force.g[0];  // implicit function theorem on W(theta0) = load
  return theta0;
}

/// The static state (V = omega = 0) as a Result at `load`: theta_f = theta_r = theta0, no force along the
/// ground, no torque, the sinkage s0 = R (1 - cos theta0) and no rebound (the rim has not left the soil), so
/// s = s0; with its derivatives with respect to the load if `sensitivities`.
inline Result static_result(const Wheel& w, const Terrain& t, const QuadratureRule& rule, double load,
                            bool sensitivities) {
  Result r;
  r.slip = 0.0, r.load = load, r.peripheral_speed = 0.0, r.speed = 0.0;
  double dth = NAN;
  const double th = static_entry_angle(w, t, rule, load, dth);
  if (!std::isfinite(th)) {
    r.status = Status::SinksPastRadius;
    r.reason = "the wheel sinks to its axle at rest: the soil cannot carry the load";
    return r;
  }
  const double R = w.radius, s0 = R * (1.0 - std::cos(th));
  const Terrain& tt = t;
  const double b = 2.0 * R * std::sin(th);
  r.status = Status::Converged;
  r.theta_f = r.theta_r = th;
  r.theta_switch = -th;  // the whole contact is on the loading curve
  r.theta_n = 0.0;
  r.sigma_max = laws::loading_pressure(s0, laws::size_effect(tt.kc1, tt.kphi1, b), tt.n1,
                                       laws::velocity_factor(0.0, tt.lam, tt.kappa, tt.v0));
  r.td = r.alpha = r.qd = r.driving_force = r.lcd = 0.0;
  r.s0 = s0, r.u0 = 0.0, r.ss = 0.0, r.s = s0, r.wheel_sinkage = s0;  // no slip sinkage, no rebound
  r.ed0 = r.ed = r.ld = r.theta_ed = 0.0;
  r.e1 = r.e2 = r.e3 = r.e4 = r.energy_residual = r.efficiency = 0.0;
  r.contact_length = b;
  r.max_loading_speed = 0.0;
  r.residual = {{static_vertical_force(w, t, rule, th) / load - 1.0, 0.0, 0.0}};
  r.warnings = Warning::NoInputPower | Warning::NoCompaction | Warning::LowSpeed;
  if (sensitivities) {
    for (auto& row : r.sensitivity) row[1] = 0.0;  // d/d load; the other columns stay NaN (no slip, no speed)
    const double ds = R * std::sin(th) * dth;
    r.sensitivity[static_cast<int>(Output::ThetaF)][1] = dth;
    r.sensitivity[static_cast<int>(Output::ThetaR)][1] = dth;
    r.sensitivity[static_cast<int>(Output::S)][1] = ds;
  }
  return r;
}

/// A call (V, R omega) in the frame of the branch: mirrored when reversing, its reference speed u, the slip and
/// reference speed the rolling state is solved at (ue = max(u, v_eps)), the blend weight w = min(u / v_eps, 1), and
/// the partial derivatives of u with respect to V and R omega (in the mirrored frame).
struct MotionPoint {
  bool mirrored = false;
  double v = 0.0, r_omega = 0.0;  ///< in the branch's frame (mirrored if reversing)
  double u = 0.0, ue = 0.0, slip = 0.0, weight = 1.0;
  double du_dv = 0.0, du_dr = 0.0;
  const char* invalid = nullptr;  ///< why the call is outside the model, or null
};

inline MotionPoint motion_point(double V, double r_omega, double v_eps) noexcept {
  MotionPoint m;
  m.mirrored = V + r_omega < 0.0;  // reversing: the mirror symmetry x -> -x maps it onto forward travel
  m.v = m.mirrored ? -V : V;
  m.r_omega = m.mirrored ? -r_omega : r_omega;
  m.u = std::max(std::abs(m.v), std::abs(m.r_omega));
  m.ue = std::max(m.u, v_eps);
  m.weight = m.u < v_eps ? m.u / v_eps : 1.0;
  // at a kink of u (|V| = |R omega|: free rolling, and rest) the driving side's derivative
  if (std::abs(m.r_omega) >= std::abs(m.v)) m.du_dr = m.r_omega >= 0.0 ? 1.0 : -1.0;
  else m.du_dv = m.v >= 0.0 ? 1.0 : -1.0;
  m.slip = m.r_omega / m.ue - m.v / m.ue;  // slip_ratio (wheel_slip.hpp), regularised below v_eps
  if (m.slip >= 1.0 && m.v == 0.0)
    m.invalid = "travel_speed 0 with the wheel turning: a wheel spinning in place (slip 1) is a limit of the model "
                "(the rut plate 2 pi R (1 - i) of eq. 31 vanishes)";
  else if (m.slip >= 1.0 || m.slip < -1.0)
    m.invalid = "travel_speed and angular_velocity of opposite signs beyond the low-speed band: the wheel turns "
                "against its travel (|slip| > 1), outside the model";
  return m;
}

}  // namespace detail
}  // namespace terrawheel
