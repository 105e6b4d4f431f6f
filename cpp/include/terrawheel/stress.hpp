// SPDX-License-Identifier: MIT
#pragma once
/// \file stress.hpp
/// Stress laws of one contact state (eqs. 17-20): the dynamic plate loading/unloading curve along the rolling
/// locus, the Janosi-Hanamoto shear law, and the normal stress that satisfies both.

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "terrawheel/detail/dual.hpp"
#include "terrawheel/detail/inline.hpp"
#include "terrawheel/detail/node_math.hpp"
#include "terrawheel/detail/search.hpp"
#include "terrawheel/kinematics.hpp"
#include "terrawheel/laws.hpp"
#include "terrawheel/options.hpp"
#include "terrawheel/parameters.hpp"

namespace terrawheel {

/// Stresses on the rim at one angle. Stresses in Pa, lengths in m, speeds in m/s, angles in rad.
template <class T>
struct BasicStressPoint {
  T theta;  ///< central angle
  T sin_t;  ///< sin(theta)
  T cos_t;  ///< cos(theta)
  T d;      ///< rolling locus along the resultant force (eq. 15)
  T vp;     ///< loading speed (eq. 16)
  T jd;     ///< amount of slip (eq. 4)
  T q;      ///< stress component along the resultant force (eq. 17)
  T sigma;  ///< normal stress (eq. 18)
  T tau;    ///< shear stress (eq. 19)
  T p;      ///< resultant of sigma and tau
  T delta;  ///< angle of p from the radius (eq. 20)
};
using StressPoint = BasicStressPoint<double>;

/// Where a trial state (theta_f, theta_r, Td) lies relative to the model's physical domain.
enum class Domain {
  Inside,
  SinksPastRadius,  ///< entry angle at or beyond pi/2, or sinkage reaching the axle
  Outside,          ///< any other impossible state (exit ahead of the switch, |Td| >= W, no stress state)
};

template <>
struct EnumTable<Domain> {
  static constexpr const char* name = "Domain";
  static constexpr const char* doc = "Where a trial state lies relative to the physical domain.";
  static constexpr std::array<EnumValue<Domain>, 3> values{{
      {Domain::Inside, "INSIDE", "a physical state"},
      {Domain::SinksPastRadius, "SINKS_PAST_RADIUS", "entry angle at or beyond pi/2, or sinkage to the axle"},
      {Domain::Outside, "OUTSIDE", "any other impossible state"},
  }};
};

/// The stress field of one trial state: entry angle theta_f, exit angle theta_r and effective driving force Td
/// (which sets alpha = atan(Td/W)) at an operating point (slip i_d, load W, peripheral speed R omega) of a wheel of
/// radius R and width B. T is double, or a dual number for the Jacobian; P, the type of the operating point, and C,
/// that of the terrain constants, are double, or T itself for derivatives with respect to them (a constant without
/// gradient is cheaper as a double: a product with it costs N multiplications, not 2N).
template <class T, class P = double, class C = P>
class BasicContactStress {
 public:
  BasicContactStress(const Wheel& geometry, const BasicOperatingPoint<P>& op, const BasicTerrain<C>& terrain,
                     const ModelOptions& options, const T& theta_f, const T& theta_r, const T& td) noexcept
      : w_(geometry), op_(op), t_(terrain), o_(options), theta_f_(theta_f), theta_r_(theta_r),
        kin_(geometry.radius, op.speed, op.slip, theta_f, atan_(td / op.load)),
        inv_static_(1.0 / (1.0 + terrain.lam * pow_(terrain.v0, terrain.kappa))) {
    using std::sin;
    const double half_pi = 0.5 * M_PI;
    if (theta_f >= half_pi) {
      domain_ = Domain::SinksPastRadius;
      return;
    }
    const double tf = detail::value(theta_f), tr = detail::value(theta_r);
    if (!(tf > 0.0) || !(std::abs(detail::value(td)) < detail::value(op.load)) || !(tr < half_pi) || !(tr > -tf)) {
      domain_ = Domain::Outside;
      return;
    }
    b_ = geometry.radius * (sin(theta_f) + sin(theta_r));  // size effect: contact length
    k1_ = terrain.kc1 / b_ + terrain.kphi1;               // eq. 17
    k2_ = terrain.kc2 / b_ + terrain.kphi2;
    theta_dmax_ = kin_.theta_dmax();
    switch (options.switch_point) {  // A1
      case SwitchPoint::MaxDeformation: theta_s_ = theta_dmax_; break;
      case SwitchPoint::BottomDeadCentre: theta_s_ = T(0.0); break;
      case SwitchPoint::MaxStress: theta_s_ = max_stress_angle(); break;
    }
    if (!(theta_s_ < theta_f) || !(-theta_r < theta_s_)) {  // the exit must lie behind the switch
      domain_ = Domain::Outside;
      return;
    }
    // sigma's denominator (see stresses()) must be positive at both ends, or the stress state does not exist on a
    // band beside that end (at the entry g = 0: theta_f + alpha < pi/2) that a quadrature rule may or may not sample
    if (!(stress_denominator(kin_.point(theta_f)) > 0.0) || !(stress_denominator(kin_.point(-theta_r)) > 0.0)) {
      domain_ = Domain::Outside;
      return;
    }
    d_s_ = std::max(kin_.locus(theta_s_), T(0.0));
    // at theta_dmax Vp = 0 by definition (eq. 16): its rounding residue (~1e-17 R omega) must not enter F(Vp), whose
    // Vp^kappa has an infinite slope at 0 (with kappa = 0.1 a residue of 1e-17 gives 0.02, of -1e-17 gives 0)
    q_s_ = detail::value(theta_s_) == detail::value(theta_dmax_)
               ? velocity_factor(T(0.0)) * k1_ * detail::cpow(d_s_, t_.n1)
               : loading_stress(theta_s_);
    theta_back_ = theta_s_;
    if (theta_s_ > theta_dmax_) {  // MaxStress: d >= d_s until the angle behind theta_dmax where d returns to d_s
      double lo = -tr, hi = detail::value(theta_dmax_);
      const double ds = detail::value(d_s_);
      auto locus = [&](double th) { return detail::value(kin_.locus(T(th))); };
      if (locus(lo) >= ds) {
        theta_back_ = T(lo);
      } else {
        for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
          const double mid = 0.5 * (lo + hi);
          (locus(mid) < ds ? lo : hi) = mid;
        }
        theta_back_ = T(0.5 * (lo + hi));  // q is continuous here: the integrals need no gradient of this point
      }
    }
  }

  /// The state at the wheel's own load and peripheral speed (for P = double).
  BasicContactStress(const Wheel& wheel, const Terrain& terrain, const ModelOptions& options, double slip,
                     const T& theta_f, const T& theta_r, const T& td) noexcept
      : BasicContactStress(wheel, OperatingPoint{slip, wheel.load, wheel.peripheral_speed}, terrain, options, theta_f,
                           theta_r, td) {}

  Domain domain() const noexcept { return domain_; }
  const BasicKinematics<T, P>& kinematics() const noexcept { return kin_; }
  const BasicOperatingPoint<P>& operating_point() const noexcept { return op_; }
  const BasicTerrain<C>& terrain() const noexcept { return t_; }
  const T& theta_f() const noexcept { return theta_f_; }
  const T& theta_r() const noexcept { return theta_r_; }
  const T& alpha() const noexcept { return kin_.alpha(); }
  const T& contact_length() const noexcept { return b_; }
  const T& k1() const noexcept { return k1_; }
  const T& theta_switch() const noexcept { return theta_s_; }
  const T& theta_dmax() const noexcept { return theta_dmax_; }
  /// Angle where d has fallen back to d_s behind theta_dmax (MaxStress only; else theta_switch).
  const T& theta_back() const noexcept { return theta_back_; }
  /// Adhesion ca of the terrain: with ca > 0, sigma can be clamped at 0 (see sigma_numerator).
  double adhesion() const noexcept { return detail::value(t_.ca); }

  /// Numerator of sigma, q - ca g sin(alpha + theta), on values: sigma is clamped at 0 where it is negative, so
  /// its sign changes are kinks of every integrand (breakpoints of the quadrature).
  double sigma_numerator(double theta) const noexcept {
    const BasicStressPoint<T> s = stresses(T(theta));
    const double g = laws::shear_fraction(detail::value(s.jd), detail::value(t_.a));
    return detail::value(s.q) - detail::value(t_.ca) * g * std::sin(theta + detail::value(kin_.alpha()));
  }

  /// Velocity factor (1 + lambda V^kappa) / (1 + lambda V0^kappa) (eq. 17).
  T velocity_factor(const T& speed) const noexcept { return velocity_factor_of(detail::cpow(speed, t_.kappa)); }

  /// Loading branch of eq. 17: F(Vp) k1 d^n1.
  T loading_stress(const T& theta) const noexcept {
    const BasicRimPoint<T> k = kin_.point(theta);
    return velocity_factor(k.vp) * k1_ * detail::cpow(k.d, t_.n1);
  }

  /// d/dtheta of the loading stress over k1: F'(Vp) Vp' d^n1 + F n1 d^(n1 - 1) d', with d' = -Vp R / u (eq. 16)
  /// and Vp' from the kinematics (driving: R omega cos(theta + alpha)).
  T loading_slope(const T& theta) const noexcept {
    const BasicRimPoint<T> k = kin_.point(theta);
    const T dd = -k.vp * (kin_.radius() / op_.speed);
    const T dvp = kin_.loading_speed_slope(k);
    const T df = k.vp > 0.0 ? t_.lam * t_.kappa * detail::cpow(k.vp, t_.kappa - 1.0) * inv_static_ * dvp : T(0.0);
    return df * detail::cpow(k.d, t_.n1) + velocity_factor(k.vp) * t_.n1 * detail::cpow(k.d, t_.n1 - 1.0) * dd;
  }

  /// Residual of the exit condition q(-theta_r) = 0, written in d and divided by R (smooth in theta_r).
  T exit_residual() const noexcept {
    using std::pow;
    const T exit = -theta_r_;
    const T unload = unloading_factor(exit) * k2_;
    return (kin_.locus(exit) - (d_s_ - pow(q_s_ / unload, 1.0 / t_.n2))) / w_.radius;
  }

  /// Stresses at theta (eqs. 4, 15-20).
  BasicStressPoint<T> at(const T& theta) const noexcept {
    using std::atan2;
    using std::hypot;
    BasicStressPoint<T> s = stresses(theta);
    s.p = hypot(s.sigma, s.tau);
    s.delta = atan2(s.tau, s.sigma);  // eq. 20
    return s;
  }

  /// As at(), without p and delta (which the integrals do not need).
  TERRAWHEEL_HOT BasicStressPoint<T> stresses(const T& theta) const noexcept {
    using std::abs;
    using std::exp;
    const BasicRimPoint<T> k = kin_.point(theta);
    const bool loading = theta >= theta_s_;
    const T speed = speed_power_needed(loading) ? detail::cpow(loading ? k.vp : abs(k.vp), t_.kappa) : T(0.0);
    return stresses_from(theta, k, loading, detail::cpow(depth_base(k, loading), depth_exponent(loading)), speed,
                         exp(shear_exponent(k)));
  }

  /// stresses() at the angles theta[0..n), passed to f(i, stresses): the sines, powers and exponentials of each
  /// detail::node_batch of them from one batch call each (node_math.hpp), the rest as in stresses(). The values
  /// are those of every scalar type T, P and C alike (a Result does not depend on the sensitivities asked for).
  template <class F>
  TERRAWHEEL_HOT void stresses_batch(const T* theta, int n, F&& f) const noexcept {
    for (int first = 0; first < n; first += detail::node_batch)
      stresses_chunk(theta + first, std::min(detail::node_batch, n - first),
                     [&](int i, const BasicStressPoint<T>& s) { f(first + i, s); });
  }

 private:
  /// stresses_batch() for n <= detail::node_batch angles.
  template <class F>
  TERRAWHEEL_HOT void stresses_chunk(const T* theta, int n, F&& f) const noexcept {
    using detail::value;
    using std::abs;
    constexpr int m = detail::node_batch;
    double x[m], sn[m], cs[m], depth[m], speed[m], shear[m];
    BasicRimPoint<T> k[m];
    bool loading[m];
    int loaded = 0;
    for (int i = 0; i < n; ++i) x[i] = value(theta[i]);
    detail::node_sincos(x, sn, cs, n);
    for (int i = 0; i < n; ++i) {
      k[i] = kin_.point(theta[i], sn[i], cs[i]);
      loading[i] = theta[i] >= theta_s_;
      loaded += loading[i];
      depth[i] = value(depth_base(k[i], loading[i]));
      speed[i] = loading[i] ? value(k[i].vp) : std::abs(value(k[i].vp));  // A2: the unloading speed is |Vp|
      shear[i] = value(shear_exponent(k[i]));
    }
    if (loaded == 0 || loaded == n) {
      detail::node_cpow(depth, value(depth_exponent(loaded > 0)), depth, n);
    } else {  // a piece across the switch (not made by breakpoints(), but allowed)
      for (int i = 0; i < n; ++i) detail::node_cpow(depth + i, value(depth_exponent(loading[i])), depth + i, 1);
    }
    // without a rate effect (lambda = 0 in doubles) the velocity factor is 1 / (1 + 0) whatever V^kappa
    const bool rate = !std::is_same<C, double>::value || value(t_.lam) != 0.0;
    if (rate) detail::node_cpow(speed, value(t_.kappa), speed, n);
    detail::node_exp(shear, shear, n);
    for (int i = 0; i < n; ++i) {
      const bool l = loading[i];
      const T speed_power =
          rate && speed_power_needed(l) ? detail::cpow_given(l ? k[i].vp : abs(k[i].vp), t_.kappa, speed[i]) : T(0.0);
      const T depth_power = detail::cpow_given(depth_base(k[i], l), depth_exponent(l), depth[i]);
      const T e = shear_exponent(k[i]);
      f(i, stresses_from(theta[i], k[i], l, depth_power, speed_power, detail::chain(e, shear[i], shear[i])));
    }
  }

  /// A1 MaxStress: the angle of the largest loading stress in (theta_dmax, theta_f), a root of loading_slope
  /// (theta_dmax itself when q falls from there on). Located on values, then given its gradient by one Newton
  /// step in T (implicit function theorem).
  T max_stress_angle() const noexcept {
    auto slope = [this](double th) { return detail::value(loading_slope(T(th))); };
    const double lo = detail::value(theta_dmax_), hi = detail::value(theta_f_);
    const double eps = 1e-9 * (hi - lo);
    const double a = lo + eps, b = hi - eps, fa = slope(a), fb = slope(b);
    if (!(hi > lo) || !(fa > 0.0) || !(fb < 0.0)) return theta_dmax_;
    const double root = detail::illinois(slope, a, b, fa, fb, 1e-15);
    const double h = 1e-7 * (hi - lo), curvature = (slope(root + h) - slope(root - h)) / (2.0 * h);
    return root - (loading_slope(T(root)) - slope(root)) / curvature;
  }

  /// q = sigma cos(alpha + theta) + tau sin(alpha + theta) with tau = (ca + sigma tan phi) g (eqs. 17-19) gives
  /// sigma = (q - ca g sin(alpha + theta)) / (cos(alpha + theta) + g tan phi sin(alpha + theta)): that denominator.
  T stress_denominator(const BasicRimPoint<T>& k, const T& g) const noexcept {
    const T& ca = kin_.cos_alpha();
    const T& sa = kin_.sin_alpha();
    return (k.cos_t * ca - k.sin_t * sa) + g * t_.tan_phi * (k.sin_t * ca + k.cos_t * sa);
  }
  T stress_denominator(const BasicRimPoint<T>& k) const noexcept {
    return stress_denominator(k, laws::shear_fraction(slip_amount(k), t_.a));
  }
  /// j (eq. 4): >= 0 when driving (the clamp takes the rounding residue near the entry); signed when braking.
  T slip_amount(const BasicRimPoint<T>& k) const noexcept {
    return braking(op_.slip) ? k.jd : std::max(k.jd, T(0.0));
  }

  static T atan_(const T& x) {
    using std::atan;
    return atan(x);
  }
  static C pow_(const C& x, const C& e) {
    using std::pow;
    return pow(x, e);
  }

  /// Eqs. 17-19 at theta from its rim point and the powers the laws take there: `depth` = d^n1 (loading) or
  /// (d_s - d)^n2 (unloading), `speed` = Vp^kappa (loading) or |Vp|^kappa (unloading, where A2 applies the velocity
  /// factor), `shear` = exp(-a |j|).
  TERRAWHEEL_HOT BasicStressPoint<T> stresses_from(const T& theta, const BasicRimPoint<T>& k, bool loading,
                                                   const T& depth, const T& speed, const T& shear) const noexcept {
    BasicStressPoint<T> s;
    s.theta = theta;
    s.sin_t = k.sin_t;
    s.cos_t = k.cos_t;
    s.d = k.d;
    s.vp = k.vp;
    s.jd = slip_amount(k);
    if (loading)
      s.q = velocity_factor_of(speed) * k1_ * depth;
    else
      s.q = std::max(q_s_ - (speed_power_needed(false) ? velocity_factor_of(speed) : T(1.0)) * k2_ * depth, T(0.0));
    const T g = laws::shear_fraction_of(s.jd, shear);  // eq. 19, the sign of j
    const T sn = s.sin_t * kin_.cos_alpha() + s.cos_t * kin_.sin_alpha();  // sin(alpha + theta)
    const T den = stress_denominator(k, g);
    s.sigma = den > 0.0 ? std::max((s.q - t_.ca * g * sn) / den, T(0.0)) : T(NAN);
    s.tau = (t_.ca + s.sigma * t_.tan_phi) * g;
    s.p = T(NAN);
    s.delta = T(NAN);
    return s;
  }
  /// The base and the exponent of the depth power of eq. 17: d^n1 loading, (d_s - d)^n2 unloading.
  T depth_base(const BasicRimPoint<T>& k, bool loading) const noexcept { return loading ? k.d : d_s_ - k.d; }
  const C& depth_exponent(bool loading) const noexcept { return loading ? t_.n1 : t_.n2; }
  /// Whether the velocity factor applies: always loading, unloading under A2's LoadingAndUnloading.
  bool speed_power_needed(bool loading) const noexcept {
    return loading || o_.velocity_effect == VelocityEffect::LoadingAndUnloading;
  }
  /// -a |j|: eq. 19's exponent.
  T shear_exponent(const BasicRimPoint<T>& k) const noexcept {
    using std::abs;
    return -t_.a * abs(slip_amount(k));
  }
  /// The velocity factor of eq. 17 from the power V^kappa.
  T velocity_factor_of(const T& power) const noexcept { return (1.0 + t_.lam * power) * inv_static_; }

  /// A2: velocity factor of the unloading branch, at the unloading speed |Vp|.
  T unloading_factor(const T& theta) const noexcept {
    using std::abs;
    return speed_power_needed(false) ? velocity_factor(abs(kin_.loading_speed(theta))) : T(1.0);
  }

  Wheel w_;  // copies: a trial state may outlive the arguments it was built from
  BasicOperatingPoint<P> op_;
  BasicTerrain<C> t_;
  ModelOptions o_;
  T theta_f_, theta_r_;
  BasicKinematics<T, P> kin_;
  C inv_static_;  ///< 1 / (1 + lambda V0^kappa)
  Domain domain_ = Domain::Inside;
  T b_ = T(NAN), k1_ = T(NAN), k2_ = T(NAN);
  T theta_dmax_ = T(NAN), theta_s_ = T(NAN), theta_back_ = T(NAN), d_s_ = T(NAN), q_s_ = T(NAN);
};
using ContactStress = BasicContactStress<double>;

}  // namespace terrawheel
