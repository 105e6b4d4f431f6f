// SPDX-License-Identifier: MIT
#pragma once
/// \file kinematics.hpp
/// Rim kinematics of a driven wheel: amount of slip (eq. 4), rolling locus along the resultant force (eq. 15)
/// and loading speed (eq. 16), in closed form. T is double, or a dual number for the Jacobian; P, the type of the
/// operating point (slip, peripheral speed), is double, or T itself when derivatives with respect to it are wanted.

#include <cmath>

#include "terrawheel/detail/inline.hpp"

namespace terrawheel {

/// Kinematic state of the rim point at one angle.
template <class T>
struct BasicRimPoint {
  T sin_t, cos_t;  ///< sin and cos of theta
  T d;             ///< rolling locus along the resultant force (eq. 15) [m]
  T vp;            ///< loading speed (eq. 16) [m/s]
  T jd;            ///< amount of slip (eq. 4) [m]
};
using RimPoint = BasicRimPoint<double>;

/// Kinematics of one contact: wheel radius R, peripheral speed R*omega, slip i_d, entry angle theta_f and
/// direction alpha of the resultant force.
template <class T, class P = double>
class BasicKinematics {
 public:
  BasicKinematics(double radius, const P& peripheral_speed, const P& slip, const T& theta_f, const T& alpha) noexcept
      : r_(radius), r_omega_(peripheral_speed), slip_(slip), theta_f_(theta_f), alpha_(alpha) {
    using std::cos;
    using std::sin;
    sin_f_ = sin(theta_f);
    cos_f_ = cos(theta_f);
    cos_a_ = cos(alpha);
    sin_a_ = sin(alpha);
  }

  /// Everything at theta from one sine and cosine:
  /// j_d = R[(tf - t) - (1 - i)(sin tf - sin t)] (eq. 4);
  /// d = R[cos a (cos t - cos tf) + sin a ((sin tf - sin t) - (1 - i)(tf - t))], the closed form of eq. 15;
  /// Vp = R omega [sin(t + a) - (1 - i) sin a] = -omega dd/dtheta (eq. 16).
  TERRAWHEEL_HOT BasicRimPoint<T> point(const T& theta) const noexcept {
    using std::cos;
    using std::sin;
    BasicRimPoint<T> p;
    p.sin_t = sin(theta);
    p.cos_t = cos(theta);
    const T ds = sin_f_ - p.sin_t, dt = theta_f_ - theta;
    const P keep = 1.0 - slip_;
    p.jd = r_ * (dt - keep * ds);
    p.d = r_ * (cos_a_ * (p.cos_t - cos_f_) + sin_a_ * (ds - keep * dt));
    p.vp = r_omega_ * (p.sin_t * cos_a_ + p.cos_t * sin_a_ - keep * sin_a_);
    return p;
  }

  /// Amount of slip j_d(theta) (eq. 4) [m].
  T slip_amount(const T& theta) const noexcept { return point(theta).jd; }
  /// Rolling locus d(theta) along the resultant force (eq. 15) [m].
  T locus(const T& theta) const noexcept { return point(theta).d; }
  /// Loading speed Vp(theta) (eq. 16) [m/s].
  T loading_speed(const T& theta) const noexcept { return point(theta).vp; }

  /// Angle where d is largest (Vp = 0): asin((1 - i) sin alpha) - alpha.
  T theta_dmax() const noexcept {
    using std::asin;
    return asin((1.0 - slip_) * sin_a_) - alpha_;
  }

  double radius() const noexcept { return r_; }
  const P& peripheral_speed() const noexcept { return r_omega_; }
  const P& slip() const noexcept { return slip_; }
  const T& theta_f() const noexcept { return theta_f_; }
  const T& alpha() const noexcept { return alpha_; }
  const T& cos_alpha() const noexcept { return cos_a_; }
  const T& sin_alpha() const noexcept { return sin_a_; }

 private:
  double r_;
  P r_omega_, slip_;
  T theta_f_, alpha_;
  T sin_f_, cos_f_, cos_a_, sin_a_;
};
using Kinematics = BasicKinematics<double>;

}  // namespace terrawheel
