// SPDX-License-Identifier: MIT
#pragma once
/// \file kinematics.hpp
/// Rim kinematics of a driven wheel: amount of slip (eq. 4), rolling locus along the resultant force (eq. 15)
/// and loading speed (eq. 16), in closed form.

#include <cmath>

namespace terrawheel {

/// Kinematic state of the rim point at one angle.
struct RimPoint {
  double sin_t, cos_t;  ///< sin and cos of theta
  double d;             ///< rolling locus along the resultant force (eq. 15) [m]
  double vp;            ///< loading speed (eq. 16) [m/s]
  double jd;            ///< amount of slip (eq. 4) [m]
};

/// Kinematics of one contact: wheel radius R, peripheral speed R*omega, slip i_d, entry angle theta_f and
/// direction alpha of the resultant force.
class Kinematics {
 public:
  Kinematics(double radius, double peripheral_speed, double slip, double theta_f, double alpha) noexcept
      : r_(radius), r_omega_(peripheral_speed), slip_(slip), theta_f_(theta_f), alpha_(alpha),
        sin_f_(std::sin(theta_f)), cos_f_(std::cos(theta_f)), cos_a_(std::cos(alpha)), sin_a_(std::sin(alpha)) {}

  /// Everything at theta from one sine and cosine:
  /// j_d = R[(tf - t) - (1 - i)(sin tf - sin t)] (eq. 4);
  /// d = R[cos a (cos t - cos tf) + sin a ((sin tf - sin t) - (1 - i)(tf - t))], the closed form of eq. 15;
  /// Vp = R omega [sin(t + a) - (1 - i) sin a] = -omega dd/dtheta (eq. 16).
  RimPoint point(double theta) const noexcept {
    RimPoint p;
    p.sin_t = std::sin(theta);
    p.cos_t = std::cos(theta);
    const double ds = sin_f_ - p.sin_t, dt = theta_f_ - theta, keep = 1.0 - slip_;
    p.jd = r_ * (dt - keep * ds);
    p.d = r_ * (cos_a_ * (p.cos_t - cos_f_) + sin_a_ * (ds - keep * dt));
    p.vp = r_omega_ * (p.sin_t * cos_a_ + p.cos_t * sin_a_ - keep * sin_a_);
    return p;
  }

  /// Amount of slip j_d(theta) (eq. 4) [m].
  double slip_amount(double theta) const noexcept { return point(theta).jd; }
  /// Rolling locus d(theta) along the resultant force (eq. 15) [m].
  double locus(double theta) const noexcept { return point(theta).d; }
  /// Loading speed Vp(theta) (eq. 16) [m/s].
  double loading_speed(double theta) const noexcept { return point(theta).vp; }
  double cos_alpha() const noexcept { return cos_a_; }
  double sin_alpha() const noexcept { return sin_a_; }

  /// Angle where d is largest (Vp = 0): asin((1 - i) sin alpha) - alpha.
  double theta_dmax() const noexcept { return std::asin((1.0 - slip_) * sin_a_) - alpha_; }

  double radius() const noexcept { return r_; }
  double slip() const noexcept { return slip_; }
  double theta_f() const noexcept { return theta_f_; }
  double alpha() const noexcept { return alpha_; }

 private:
  double r_, r_omega_, slip_, theta_f_, alpha_;
  double sin_f_, cos_f_, cos_a_, sin_a_;
};

}  // namespace terrawheel
