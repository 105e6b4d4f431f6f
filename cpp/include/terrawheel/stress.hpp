// SPDX-License-Identifier: MIT
#pragma once
/// \file stress.hpp
/// Stress laws of one contact state (eqs. 17-20): the dynamic plate loading/unloading curve along the rolling
/// locus, the Janosi-Hanamoto shear law, and the normal stress that satisfies both.

#include <algorithm>
#include <cmath>

#include "terrawheel/kinematics.hpp"
#include "terrawheel/options.hpp"
#include "terrawheel/parameters.hpp"

namespace terrawheel {

/// Stresses on the rim at one angle. Stresses in Pa, lengths in m, speeds in m/s, angles in rad.
struct StressPoint {
  double theta;  ///< central angle
  double sin_t;  ///< sin(theta)
  double cos_t;  ///< cos(theta)
  double d;      ///< rolling locus along the resultant force (eq. 15)
  double vp;     ///< loading speed (eq. 16)
  double jd;     ///< amount of slip (eq. 4)
  double q;      ///< stress component along the resultant force (eq. 17)
  double sigma;  ///< normal stress (eq. 18)
  double tau;    ///< shear stress (eq. 19)
  double p;      ///< resultant of sigma and tau
  double delta;  ///< angle of p from the radius (eq. 20)
};

/// Where a trial state (theta_f, theta_r, Td) lies relative to the model's physical domain.
enum class Domain {
  Inside,
  SinksPastRadius,  ///< entry angle at or beyond pi/2, or sinkage reaching the axle
  Outside,          ///< any other impossible state (exit ahead of the switch, |Td| >= W, no stress state)
};

namespace detail {
/// Clamped power: round-off can make a base that is zero in exact arithmetic slightly negative.
inline double cpow(double x, double e) noexcept { return x > 0.0 ? std::pow(x, e) : 0.0; }

/// Maximum of a unimodal f on [lo, hi] by golden-section search; returns its abscissa.
template <class F>
double golden_max(F&& f, double lo, double hi, int iterations = 80) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < iterations && hi - lo > 1e-14 * (1.0 + std::abs(lo)); ++k) {
    if (f1 < f2) {
      lo = x1; x1 = x2; f1 = f2; x2 = lo + g * (hi - lo); f2 = f(x2);
    } else {
      hi = x2; x2 = x1; f2 = f1; x1 = hi - g * (hi - lo); f1 = f(x1);
    }
  }
  return f1 < f2 ? x2 : x1;
}
}  // namespace detail

/// The stress field of one trial state: slip i_d, entry angle theta_f, exit angle theta_r and effective driving
/// force Td (which sets alpha = atan(Td/W)).
class ContactStress {
 public:
  ContactStress(const Wheel& wheel, const Terrain& terrain, const ModelOptions& options, double slip, double theta_f,
                double theta_r, double td) noexcept
      : w_(wheel), t_(terrain), o_(options), theta_f_(theta_f), theta_r_(theta_r),
        kin_(wheel.radius, wheel.peripheral_speed, slip, theta_f, std::atan(td / wheel.load)),
        inv_static_(1.0 / (1.0 + terrain.lam * std::pow(terrain.v0, terrain.kappa))) {
    const double half_pi = 0.5 * M_PI;
    if (theta_f >= half_pi) {
      domain_ = Domain::SinksPastRadius;
      return;
    }
    if (!(theta_f > 0.0) || !(std::abs(td) < wheel.load) || !(theta_r < half_pi) || !(theta_r > -theta_f)) {
      domain_ = Domain::Outside;
      return;
    }
    b_ = wheel.radius * (std::sin(theta_f) + std::sin(theta_r));  // size effect: contact length
    k1_ = terrain.kc1 / b_ + terrain.kphi1;                          // eq. 17
    k2_ = terrain.kc2 / b_ + terrain.kphi2;
    theta_dmax_ = kin_.theta_dmax();
    switch (options.switch_point) {  // A1
      case SwitchPoint::MaxDeformation: theta_s_ = theta_dmax_; break;
      case SwitchPoint::BottomDeadCentre: theta_s_ = 0.0; break;
      case SwitchPoint::MaxStress:
        theta_s_ = theta_dmax_ < theta_f
                       ? detail::golden_max([this](double th) { return loading_stress(th); }, theta_dmax_, theta_f)
                       : theta_dmax_;
        break;
    }
    if (!(theta_s_ < theta_f) || !(-theta_r < theta_s_)) {  // the exit must lie behind the switch
      domain_ = Domain::Outside;
      return;
    }
    d_s_ = std::max(kin_.locus(theta_s_), 0.0);
    q_s_ = loading_stress(theta_s_);
    theta_back_ = theta_s_;
    if (theta_s_ > theta_dmax_) {  // MaxStress: d >= d_s until the angle behind theta_dmax where d returns to d_s
      double lo = -theta_r, hi = theta_dmax_;
      if (kin_.locus(lo) >= d_s_) {
        theta_back_ = lo;
      } else {
        for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
          const double mid = 0.5 * (lo + hi);
          (kin_.locus(mid) < d_s_ ? lo : hi) = mid;
        }
        theta_back_ = 0.5 * (lo + hi);
      }
    }
  }

  Domain domain() const noexcept { return domain_; }
  const Kinematics& kinematics() const noexcept { return kin_; }
  double theta_f() const noexcept { return theta_f_; }
  double theta_r() const noexcept { return theta_r_; }
  double alpha() const noexcept { return kin_.alpha(); }
  double contact_length() const noexcept { return b_; }
  double k1() const noexcept { return k1_; }
  double theta_switch() const noexcept { return theta_s_; }
  double theta_dmax() const noexcept { return theta_dmax_; }
  /// Angle where d has fallen back to d_s behind theta_dmax (MaxStress only; else theta_switch).
  double theta_back() const noexcept { return theta_back_; }

  /// Velocity factor (1 + lambda V^kappa) / (1 + lambda V0^kappa) (eq. 17).
  double velocity_factor(double speed) const noexcept {
    return (1.0 + t_.lam * detail::cpow(speed, t_.kappa)) * inv_static_;
  }

  /// Loading branch of eq. 17: F(Vp) k1 d^n1.
  double loading_stress(double theta) const noexcept {
    return velocity_factor(kin_.loading_speed(theta)) * k1_ * detail::cpow(kin_.locus(theta), t_.n1);
  }

  /// Residual of the exit condition q(-theta_r) = 0, written in d and divided by R (smooth in theta_r).
  double exit_residual() const noexcept {
    const double exit = -theta_r_;
    const double unload = unloading_factor(exit) * k2_;
    return (kin_.locus(exit) - (d_s_ - std::pow(q_s_ / unload, 1.0 / t_.n2))) / w_.radius;
  }

  /// Stresses at theta (eqs. 4, 15-20).
  StressPoint at(double theta) const noexcept {
    StressPoint s = stresses(theta);
    s.p = std::hypot(s.sigma, s.tau);
    s.delta = std::atan2(s.tau, s.sigma);  // eq. 20
    return s;
  }

  /// As at(), without p and delta (which the integrals do not need).
  StressPoint stresses(double theta) const noexcept {
    StressPoint s;
    const RimPoint k = kin_.point(theta);
    s.theta = theta;
    s.sin_t = k.sin_t;
    s.cos_t = k.cos_t;
    s.d = k.d;
    s.vp = k.vp;
    s.jd = std::max(k.jd, 0.0);
    if (theta >= theta_s_)
      s.q = velocity_factor(s.vp) * k1_ * detail::cpow(s.d, t_.n1);
    else
      s.q = std::max(q_s_ - unloading_factor(theta) * k2_ * detail::cpow(d_s_ - s.d, t_.n2), 0.0);
    const double g = 1.0 - std::exp(-t_.a * s.jd);  // eq. 19
    const double ca = kin_.cos_alpha(), sa = kin_.sin_alpha();
    const double c = s.cos_t * ca - s.sin_t * sa, sn = s.sin_t * ca + s.cos_t * sa;  // of alpha + theta
    // q = sigma cos(alpha + theta) + tau sin(alpha + theta) with tau = (ca + sigma tan phi) g (eqs. 17-19)
    const double den = c + g * t_.tan_phi * sn;
    s.sigma = den > 0.0 ? std::max((s.q - t_.ca * g * sn) / den, 0.0) : NAN;
    s.tau = (t_.ca + s.sigma * t_.tan_phi) * g;
    s.p = NAN;
    s.delta = NAN;
    return s;
  }

 private:
  /// A2: velocity factor of the unloading branch, at the unloading speed |Vp|.
  double unloading_factor(double theta) const noexcept {
    return o_.velocity_effect == VelocityEffect::LoadingAndUnloading
               ? velocity_factor(std::abs(kin_.loading_speed(theta)))
               : 1.0;
  }

  const Wheel& w_;
  const Terrain& t_;
  const ModelOptions& o_;
  double theta_f_, theta_r_;
  Kinematics kin_;
  double inv_static_;  ///< 1 / (1 + lambda V0^kappa)
  Domain domain_ = Domain::Inside;
  double b_ = NAN, k1_ = NAN, k2_ = NAN;
  double theta_dmax_ = NAN, theta_s_ = NAN, theta_back_ = NAN, d_s_ = NAN, q_s_ = NAN;
};

}  // namespace terrawheel
