// SPDX-License-Identifier: MIT
#pragma once
/// \file kinematics.hpp
/// Rim kinematics over the signed slip range: amount of slip (eq. 4), rolling locus along the resultant force
/// (eq. 15) and loading speed (eq. 16), in closed form. T is double, or a dual number for the Jacobian; P, the type
/// of the operating point (slip, reference speed), is double, or T itself when derivatives with respect to it are
/// wanted.
///
/// The signed slip is i = (R omega - V) / u with the reference speed u = max(V, R omega) (docs/model.md, "Braking"):
/// driving (i >= 0) R omega = u, V = u (1 - i) (eq. 2); braking (i < 0) V = u, R omega = u (1 + i); i = -1 is the
/// locked wheel. The slip displacement j and the horizontal part of the locus d accumulate the rim's velocity
/// (eqs. 1, 14) over the time R dtheta / u per angle: dtheta / omega, the paper's, when driving; the time the wheel
/// takes to travel the arc R dtheta when braking, finite for the locked wheel. The vertical part of d is the
/// rim's depth R (cos theta - cos theta_f) under either reading (eq. 11).

#include <cmath>

#include "terrawheel/detail/dual.hpp"
#include "terrawheel/detail/inline.hpp"

namespace terrawheel {

/// Speeds over the reference speed u = max(V, R omega) at signed slip i: rim = R omega / u = min(1, 1 + i),
/// travel = V / u = min(1, 1 - i); rim - travel = i on both sides. Their slopes in i step at i = 0 (the
/// convention's, not the soil's: the reference speed switches from R omega to V there).
template <class P>
struct SpeedRatios {
  P rim, travel;
};
/// True on the braked side, slip <= -0.0 (the sign bit: slip -0.0 is the braked side's limit at 0, with its
/// one-sided derivatives; +0.0 the driving side's).
template <class P>
bool braking(const P& slip) noexcept {
  return std::signbit(detail::value(slip));
}
template <class P>
SpeedRatios<P> speed_ratios(const P& slip) noexcept {
  if (!braking(slip)) return {P(1.0), 1.0 - slip};  // driving: eq. 2
  return {1.0 + slip, P(1.0)};                                   // braking: the skid R omega / V - 1
}

/// Kinematic state of the rim point at one angle.
template <class T>
struct BasicRimPoint {
  T sin_t, cos_t;  ///< sin and cos of theta
  T d;             ///< rolling locus along the resultant force (eq. 15) [m]
  T vp;            ///< loading speed (eq. 16) [m/s]
  T jd;            ///< amount of slip (eq. 4) [m]
};
using RimPoint = BasicRimPoint<double>;

/// Kinematics of one contact: wheel radius R, reference speed u (R omega when driving, V when braking), signed
/// slip i, entry angle theta_f and direction alpha of the resultant force.
template <class T, class P = double>
class BasicKinematics {
 public:
  BasicKinematics(double radius, const P& peripheral_speed, const P& slip, const T& theta_f, const T& alpha) noexcept
      : r_(radius), u_(peripheral_speed), slip_(slip), ratio_(speed_ratios(slip)), theta_f_(theta_f), alpha_(alpha) {
    using std::cos;
    using std::sin;
    sin_f_ = sin(theta_f);
    cos_f_ = cos(theta_f);
    cos_a_ = cos(alpha);
    sin_a_ = sin(alpha);
  }

  /// Everything at theta from one sine and cosine, with w = R omega / u and v = V / u (speed_ratios):
  /// j = R[w (tf - t) - v (sin tf - sin t)], eq. 1 (V_s = R omega - V cos t) integrated over R dtheta / u (eq. 4);
  /// d = R[cos a (cos t - cos tf) + sin a (w (sin tf - sin t) - v (tf - t))], the closed form of eq. 15;
  /// Vp = u [cos a sin t + sin a (w cos t - v)] = -(u / R) dd/dtheta, the loading speed (eq. 16).
  /// Driving (w = 1, v = 1 - i) these are the paper's.
  TERRAWHEEL_HOT BasicRimPoint<T> point(const T& theta) const noexcept {
    const double t = detail::value(theta);
    return point(theta, std::sin(t), std::cos(t));
  }
  /// The same from sin and cos of theta's value, computed by the caller (for a batch of nodes at once).
  TERRAWHEEL_HOT BasicRimPoint<T> point(const T& theta, double sin_value, double cos_value) const noexcept {
    BasicRimPoint<T> p;
    p.sin_t = detail::chain(theta, sin_value, cos_value);
    p.cos_t = detail::chain(theta, cos_value, -sin_value);
    const T ds = sin_f_ - p.sin_t, dt = theta_f_ - theta;
    const P& w = ratio_.rim;
    const P& keep = ratio_.travel;
    p.jd = r_ * (w * dt - keep * ds);
    p.d = r_ * (cos_a_ * (p.cos_t - cos_f_) + sin_a_ * (w * ds - keep * dt));
    p.vp = u_ * (p.sin_t * cos_a_ + w * p.cos_t * sin_a_ - keep * sin_a_);
    return p;
  }

  /// Amount of slip j_d(theta) (eq. 4) [m].
  T slip_amount(const T& theta) const noexcept { return point(theta).jd; }
  /// Rolling locus d(theta) along the resultant force (eq. 15) [m].
  T locus(const T& theta) const noexcept { return point(theta).d; }
  /// Loading speed Vp(theta) (eq. 16) [m/s].
  T loading_speed(const T& theta) const noexcept { return point(theta).vp; }

  /// Angle where d is largest (Vp = 0): cos a sin t + w sin a cos t = v sin a, so
  /// asin(v sin a / h) - atan2(w sin a, cos a) with h = hypot(cos a, w sin a); driving (w = 1) asin((1 - i) sin a) - a.
  /// It exists wherever |Td| < W: braking (v = 1) needs (1 - w^2) tan^2 a <= 1.
  T theta_dmax() const noexcept {
    using std::asin;
    using std::atan2;
    using std::sqrt;
    if (!braking(slip_)) return asin(ratio_.travel * sin_a_) - alpha_;  // the same angle, as printed
    const T ws = ratio_.rim * sin_a_;
    return asin(sin_a_ / sqrt(cos_a_ * cos_a_ + ws * ws)) - atan2(ws, cos_a_);
  }

  /// dVp/dtheta = u [cos a cos t - w sin a sin t].
  T loading_speed_slope(const BasicRimPoint<T>& p) const noexcept {
    return u_ * (p.cos_t * cos_a_ - ratio_.rim * p.sin_t * sin_a_);
  }

  double radius() const noexcept { return r_; }
  /// The reference speed u = max(V, R omega).
  const P& peripheral_speed() const noexcept { return u_; }
  const P& slip() const noexcept { return slip_; }
  /// R omega / u and V / u.
  const SpeedRatios<P>& ratios() const noexcept { return ratio_; }
  const T& theta_f() const noexcept { return theta_f_; }
  const T& alpha() const noexcept { return alpha_; }
  const T& cos_alpha() const noexcept { return cos_a_; }
  const T& sin_alpha() const noexcept { return sin_a_; }

 private:
  double r_;
  P u_, slip_;
  SpeedRatios<P> ratio_;
  T theta_f_, alpha_;
  T sin_f_, cos_f_, cos_a_, sin_a_;
};
using Kinematics = BasicKinematics<double>;

}  // namespace terrawheel
