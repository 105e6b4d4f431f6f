// SPDX-License-Identifier: MIT
#pragma once
/// \file kinematics.hpp
/// Rim kinematics of a driven wheel: amount of slip (eq. 4), rolling locus along the resultant force (eq. 15)
/// and loading speed (eq. 16), in closed form.

#include <cmath>

namespace terrawheel {

/// Kinematics of one contact: wheel radius R, peripheral speed R*omega, slip i_d, entry angle theta_f and
/// direction alpha of the resultant force.
class Kinematics {
 public:
  Kinematics(double radius, double peripheral_speed, double slip, double theta_f, double alpha) noexcept
      : r_(radius), r_omega_(peripheral_speed), slip_(slip), theta_f_(theta_f), alpha_(alpha),
        sin_f_(std::sin(theta_f)), cos_a_(std::cos(alpha)), sin_a_(std::sin(alpha)) {}

  /// Amount of slip j_d(theta) (eq. 4) [m].
  double slip_amount(double theta) const noexcept {
    return r_ * ((theta_f_ - theta) - (1.0 - slip_) * (sin_f_ - std::sin(theta)));
  }

  /// Rolling locus d(theta) along the resultant force, the closed form of eq. 15 [m]:
  /// R[cos a (cos t - cos tf) + sin a ((sin tf - sin t) - (1 - i)(tf - t))].
  double locus(double theta) const noexcept {
    return r_ * (cos_a_ * (std::cos(theta) - std::cos(theta_f_)) +
                 sin_a_ * ((sin_f_ - std::sin(theta)) - (1.0 - slip_) * (theta_f_ - theta)));
  }

  /// Loading speed Vp(theta) = R omega [sin(theta + alpha) - (1 - i) sin alpha] = -omega dd/dtheta (eq. 16) [m/s].
  double loading_speed(double theta) const noexcept {
    return r_omega_ * (std::sin(theta + alpha_) - (1.0 - slip_) * sin_a_);
  }

  /// Angle where d is largest (Vp = 0): asin((1 - i) sin alpha) - alpha.
  double theta_dmax() const noexcept { return std::asin((1.0 - slip_) * sin_a_) - alpha_; }

  double radius() const noexcept { return r_; }
  double slip() const noexcept { return slip_; }
  double theta_f() const noexcept { return theta_f_; }
  double alpha() const noexcept { return alpha_; }

 private:
  double r_, r_omega_, slip_, theta_f_, alpha_;
  double sin_f_, cos_a_, sin_a_;
};

}  // namespace terrawheel
