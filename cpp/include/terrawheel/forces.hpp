// SPDX-License-Identifier: MIT
#pragma once
/// \file forces.hpp
/// Forces, sinkage, eccentricity and the equilibrium residuals of one trial state (eqs. 21-35).

#include <algorithm>
#include <array>
#include <cmath>

#include "terrawheel/quadrature.hpp"
#include "terrawheel/stress.hpp"

namespace terrawheel {

/// Everything eqs. 21-35 give for one trial state, with the three equilibrium residuals.
template <class T>
struct BasicContactForces {
  Domain domain = Domain::Outside;
  T load = T(NAN);          ///< W from the stresses (eq. 21) [N]
  T torque = T(NAN);        ///< Qd (eq. 22) [N m]
  T ground_slip = T(NAN);   ///< j_s (eq. 28) [m]
  T slip_sinkage = T(NAN);  ///< s_s (eq. 29) [m]
  T s0 = T(NAN);            ///< static sinkage (eq. 12) [m]
  T u0 = T(NAN);            ///< rebound (eq. 13) [m]
  T sinkage = T(NAN);       ///< total sinkage s (eq. 30) [m]
  T compaction = T(NAN);    ///< Lcd (eq. 31) [N]
  T ed0 = T(NAN);           ///< eccentricity without slip sinkage (eq. 32) [m]
  T ed = T(NAN);            ///< eccentricity (eq. 33) [m]
  T ld = T(NAN);            ///< vertical distance of G below the axle, N ed / Lcd (eq. 37) [m]
  T theta_ed = T(NAN);      ///< angle of G (eq. 35) [rad]
  T td_model = T(NAN);      ///< (Qd/R) cos theta_ed - Lcd (eq. 35) [N]
  /// Vertical force W(eq. 21)/W - 1, exit condition (over R), (Td - td_model)/W.
  std::array<T, 3> residual{{T(NAN), T(NAN), T(NAN)}};
};
using ContactForces = BasicContactForces<double>;

namespace detail {

/// With adhesion the vertical traction p_v = sigma cos theta + tau sin theta turns negative near the exit, where
/// eq. 29 clamps p_v^c1 at 0: the angle behind the switch where p_v crosses 0 (-theta_r if it does not).
template <class T, class P, class C>
T vertical_traction_zero(const BasicContactStress<T, P, C>& c) {
  auto pv = [&](double th) {
    const BasicStressPoint<T> s = c.stresses(T(th));
    return value(s.sigma * s.cos_t + s.tau * s.sin_t);
  };
  double a = -value(c.theta_r()), b = std::min(value(c.theta_switch()), value(c.theta_dmax()));
  if (!(b > a) || !(pv(a) < 0.0) || !(pv(b) > 0.0)) return -c.theta_r();
  for (int k = 0; k < 60 && b - a > 1e-15; ++k) {
    const double m = 0.5 * (a + b);
    (pv(m) < 0.0 ? a : b) = m;
  }
  return T(0.5 * (a + b));  // the clamped integrand is continuous here: the point needs no gradient
}

/// Braking: the angles of (-theta_r, theta_f) where the slip displacement j (eq. 4) changes sign, where the shear of
/// eq. 19 has a kink (|j|). j(theta_f) = 0 and j' = R(v cos theta - w) vanishes at +-acos(w / v): j is monotone on
/// the pieces between those angles, so each holds at most one root (at most two in all). tau is continuous there:
/// the integrals need no gradient of these points. Returns the number written to out.
template <class T, class P, class C>
int slip_reversals(const BasicContactStress<T, P, C>& c, std::array<double, 2>& out) {
  const BasicKinematics<T, P>& k = c.kinematics();
  if (!braking(k.slip())) return 0;  // driving: j >= 0 (eq. 4)
  const double lo = -value(c.theta_r()), hi = value(c.theta_f());
  const double turn = std::acos(std::min(value(k.ratios().rim) / value(k.ratios().travel), 1.0));
  std::array<double, 4> ends{{lo, -turn, turn, hi}};
  auto j = [&](double th) { return value(k.slip_amount(T(th))); };
  int n = 0;
  double a = lo;
  for (int e = 1; e < 4; ++e) {
    const double b = std::min(std::max(ends[e], a), hi);
    if (b > a && b < hi) {  // the piece ending at theta_f has its root at theta_f itself
      const double fa = j(a), fb = j(b);
      if ((fa < 0.0) != (fb < 0.0) && fa != 0.0 && fb != 0.0)
        out[n++] = illinois(j, a, b, fa, fb, 1e-15 * (1.0 + b - a));
    }
    a = b;
  }
  return n;
}

/// Sorted breakpoints of [-theta_r, theta_f] where an integrand is not smooth: the switch, theta_dmax (a kink of
/// Vp's clamp), for MaxStress the end of the plateau, when braking the sign changes of j, and with adhesion the zero
/// of p_v and the angles where sigma is clamped at 0. Returns the number of points written (2 to 12).
template <class T, class P, class C>
int breakpoints(const BasicContactStress<T, P, C>& c, std::array<T, 12>& out) {
  const T lo = -c.theta_r(), hi = c.theta_f();
  std::array<T, 4> inner{{c.theta_back(), c.theta_switch(), c.theta_dmax(), vertical_traction_zero(c)}};
  std::sort(inner.begin(), inner.end());
  int n = 0;
  out[n++] = lo;
  for (const T& x : inner)
    if (x > out[n - 1] + 1e-13 && x < hi - 1e-13) out[n++] = x;
  out[n++] = hi;
  std::array<double, 2> reversals{};
  const int m = slip_reversals(c, reversals);
  for (int i = 0; i < m; ++i)
    if (reversals[i] > value(lo) + 1e-13 && reversals[i] < value(hi) - 1e-13) out[n++] = T(reversals[i]);
  if (m > 0) std::sort(out.begin(), out.begin() + n, [](const T& x, const T& y) { return value(x) < value(y); });
  if (!(c.adhesion() > 0.0)) return n;
  // sigma = max(q - ca g sin(alpha + theta), 0) / den: where the numerator changes sign sigma has a kink. Sample it on
  // each smooth piece (just inside its ends: at the entry and the exit the numerator is 0 or tends to it), refine
  // each sign change; sigma, tau and p_v are continuous there, so the integrals need no gradient of these points
  // (as for theta_back).
  constexpr int samples = 8;
  constexpr double inside = 1e-9;
  auto numerator = [&](double th) { return c.sigma_numerator(th); };
  std::array<double, 4> roots{};
  int found = 0;
  for (int k = 0; k + 1 < n && found < 4; ++k) {
    const double a = value(out[k]), b = value(out[k + 1]), h = (b - a) / samples;
    double x0 = a + inside * (b - a), f0 = numerator(x0);
    for (int i = 1; i <= samples && found < 4; ++i) {
      const double x1 = i == samples ? b - inside * (b - a) : a + h * i, f1 = numerator(x1);
      if (std::isfinite(f0) && std::isfinite(f1) && (f0 < 0.0) != (f1 < 0.0)) {
        const double r = illinois(numerator, x0, x1, f0, f1, 1e-15 * (1.0 + std::abs(x0)));
        if (r > a + 1e-13 && r < b - 1e-13) roots[found++] = r;
      }
      x0 = x1, f0 = f1;
    }
  }
  for (int i = 0; i < found; ++i) out[n++] = T(roots[i]);
  std::sort(out.begin(), out.begin() + n, [](const T& x, const T& y) { return value(x) < value(y); });
  return n;
}

/// Integral of f(StressPoint, weight) over the contact, piece by piece, the nodes of a piece in batches
/// (BasicContactStress::stresses_batch).
template <class T, class P, class C, class F>
void integrate_contact(const BasicContactStress<T, P, C>& c, const QuadratureRule& rule, F&& f) {
  std::array<T, 12> pts;
  const int n = breakpoints(c, pts);
  std::array<T, node_batch> theta;
  for (int k = 0; k + 1 < n; ++k) {
    const T a = pts[k], h = pts[k + 1] - pts[k];
    for (int first = 0; first < rule.size(); first += node_batch) {
      const int m = std::min(node_batch, rule.size() - first);
      for (int i = 0; i < m; ++i) theta[i] = a + h * rule.x(first + i);
      c.stresses_batch(theta.data(), m, [&](int i, const BasicStressPoint<T>& s) { f(s, h * rule.w(first + i)); });
    }
  }
}

/// Evaluates eqs. 21-35 at the trial state (theta_f, theta_r, Td) of a wheel of radius R and width B (`geometry`)
/// at the operating point `op`. P (operating point) and C (terrain) are double, or T for derivatives with respect
/// to them.
template <class T, class P, class C = P>
BasicContactForces<T> evaluate_forces(const Wheel& geometry, const BasicOperatingPoint<P>& op,
                                      const BasicTerrain<C>& t, const ModelOptions& o, const QuadratureRule& rule,
                                      const T& theta_f, const T& theta_r, const T& td) {
  using std::abs;
  using std::acos;
  using std::asin;
  using std::atan2;
  using std::cos;
  using std::pow;
  using std::sin;
  using std::sqrt;
  BasicContactForces<T> f;
  const BasicContactStress<T, P, C> c(geometry, op, t, o, theta_f, theta_r, td);
  f.domain = c.domain();
  if (f.domain != Domain::Inside) return f;

  const double R = geometry.radius, B = geometry.width;
  const P& slip = op.slip;
  const T span = theta_f + theta_r;
  const bool cos_moment = o.eccentricity_moment == EccentricityMoment::Literal;
  T vertical(0.0), shear(0.0), sink(0.0), moment(0.0);
  integrate_contact(c, rule, [&](const BasicStressPoint<T>& s, const T& wt) {
    const T pv = s.sigma * s.cos_t + s.tau * s.sin_t;  // p cos(theta - delta)
    vertical += wt * pv;                               // eq. 21
    shear += wt * s.tau;                               // eq. 22
    moment += wt * pv * s.sin_t * (cos_moment ? s.cos_t : T(1.0));  // eq. 32, A6
    if (o.slip_sinkage == SlipSinkage::Integral)  // eq. 29, A4: c0 p^c1 d(j^c2), j = j_s t
      sink += wt * cpow_product(pv, t.c1, (theta_f - s.theta) / span, t.c2 - 1.0);
  });
  f.load = B * R * vertical;
  f.torque = B * R * R * shear;

  const SpeedRatios<P>& ratio = c.kinematics().ratios();
  f.ground_slip = c.contact_length() * (slip / ratio.travel);  // eq. 28: b (R omega - V) / V, signed
  // A9: the slip sinkage of a skid, from the ground slip's magnitude, or none
  const T sliding = o.skid_sinkage == SkidSinkage::Magnitude ? abs(f.ground_slip) : std::max(f.ground_slip, T(0.0));
  if (o.slip_sinkage == SlipSinkage::Integral) {
    f.slip_sinkage = t.c0 * t.c2 * cpow(sliding, t.c2) / span * sink;
  } else {
    const int N = o.slip_sinkage_steps;
    T sum(0.0);
    for (int n = 1; n <= N; ++n) {
      const BasicStressPoint<T> s = c.stresses(theta_f - span * (double(n) / N));
      sum += cpow(s.sigma * s.cos_t + s.tau * s.sin_t, t.c1);
    }
    f.slip_sinkage = t.c0 * cpow(sliding / double(N), t.c2) * sum;
  }
  f.s0 = R * (1.0 - cos(theta_f));  // eq. 12
  f.u0 = R * (1.0 - cos(theta_r));  // eq. 13
  f.sinkage = f.s0 - f.u0 + f.slip_sinkage;  // eq. 30
  if (!(f.s0 + f.slip_sinkage < R)) {
    f.domain = Domain::SinksPastRadius;
    return f;
  }

  // eq. 31, A5: Lcd = B k1' int_0^s F(V_z) z^n1 dz; the wheel advances 2 pi R V / (R omega) per turn (infinite
  // for the locked wheel: k1' = kphi1)
  const T k1p = o.rut_plate == RutPlate::ContactLength
                    ? t.kc1 / c.contact_length() + t.kphi1
                    : T(t.kc1 * ratio.rim / (2.0 * M_PI * R * ratio.travel)) + t.kphi1;
  const T s = std::max(f.sinkage, T(0.0));
  if (o.compaction_speed == CompactionSpeed::None) {
    f.compaction = B * k1p * cpow(s, t.n1 + 1.0) / (t.n1 + 1.0);
  } else {
    const bool from_surface = o.compaction_speed == CompactionSpeed::DepthFromSurface;
    const bool inverted = o.compaction_factor == CompactionFactor::Inverted;
    const T bottom = f.s0 + f.slip_sinkage;  // depth of the rim's lowest point below the surface
    f.compaction = B * k1p * integrate(rule, T(0.0), s, [&](const T& z) {
      const T cz = 1.0 - (from_surface ? bottom - z : z) / R;  // cos of the rim angle at depth z
      const T factor = c.velocity_factor(op.speed * sqrt(std::max(1.0 - cz * cz, T(0.0))));
      return (inverted ? 1.0 / factor : factor) * cpow(z, t.n1);
    });
  }

  f.ed0 = B * R * R * moment / op.load;  // eq. 32
  const T depth = o.corrected_entry == CorrectedEntry::WheelDepth ? f.s0 + f.slip_sinkage : f.sinkage;  // A8
  const T theta_fc = acos(std::clamp(1.0 - depth / R, T(-1.0), T(1.0)));
  const T sin_r = sin(theta_r);
  f.ed = (sin(theta_fc) + sin_r) * (R * sin_r + f.ed0) / (sin(theta_f) + sin_r) - R * sin_r;  // eq. 33
  f.ld = f.compaction > 0.0 ? op.load * f.ed / f.compaction : T(0.0);  // eq. 37 with N = W (eq. 34); 0: undefined
  switch (o.resultant_angle) {           // A7
    case ResultantAngle::FromEccentricity:  // |ed| < R holds at an equilibrium; the clamp keeps trial states defined
      f.theta_ed = asin(std::clamp(f.ed / R, T(-1.0), T(1.0)));
      break;
    case ResultantAngle::MomentBalance: f.theta_ed = atan2(f.compaction, T(op.load)); break;  // atan(ed / ld)
    case ResultantAngle::Zero: f.theta_ed = T(0.0); break;
  }
  f.td_model = f.torque / R * cos(f.theta_ed) - f.compaction;  // eq. 35

  f.residual = {f.load / op.load - 1.0, c.exit_residual(), (td - f.td_model) / op.load};
  using std::isfinite;
  for (const T& r : f.residual)
    if (!isfinite(r)) f.domain = Domain::Outside;
  return f;
}

/// As above, at the wheel's own load and peripheral speed and slip i_d.
template <class T>
BasicContactForces<T> evaluate_forces(const Wheel& w, const Terrain& t, const ModelOptions& o,
                                      const QuadratureRule& rule, double slip, const T& theta_f, const T& theta_r,
                                      const T& td) {
  return evaluate_forces<T, double>(w, OperatingPoint{slip, w.load, w.peripheral_speed}, t, o, rule, theta_f,
                                    theta_r, td);
}

/// The values of a dual-number evaluation: the same numbers as the double evaluation at the same point.
template <class D>
ContactForces values_of(const BasicContactForces<D>& d) noexcept {
  ContactForces f;
  f.domain = d.domain;
  f.load = value(d.load), f.torque = value(d.torque), f.ground_slip = value(d.ground_slip);
  f.slip_sinkage = value(d.slip_sinkage), f.s0 = value(d.s0), f.u0 = value(d.u0), f.sinkage = value(d.sinkage);
  f.compaction = value(d.compaction), f.ed0 = value(d.ed0), f.ed = value(d.ed), f.ld = value(d.ld);
  f.theta_ed = value(d.theta_ed), f.td_model = value(d.td_model);
  for (int i = 0; i < 3; ++i) f.residual[i] = value(d.residual[i]);
  return f;
}

}  // namespace detail

/// Evaluates eqs. 21-35 at the trial state (theta_f, theta_r, Td) for slip i_d.
inline ContactForces evaluate_forces(const Wheel& w, const Terrain& t, const ModelOptions& o,
                                     const QuadratureRule& rule, double slip, double theta_f, double theta_r,
                                     double td) {
  return detail::evaluate_forces<double>(w, t, o, rule, slip, theta_f, theta_r, td);
}

}  // namespace terrawheel
