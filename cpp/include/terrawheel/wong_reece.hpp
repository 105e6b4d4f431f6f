// SPDX-License-Identifier: MIT
#pragma once
/// \file wong_reece.hpp
/// The rigid wheel of J. Y. Wong and A. R. Reece (1967), J. Terramechanics 4(1) 81-98 and 4(2) 7-25, driven and
/// braked, on a Bekker-Wong soil (bekker.hpp): the normal stress from the pressure-sinkage law at the rim's depth in
/// front of the angle of the largest stress theta_m = (c1 + c2 i) theta_f, mirrored behind it, the Janosi-Hanamoto
/// shear along the rim, and the vertical balance for the entry angle. Equations: docs/wong_reece.md.

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <type_traits>
#include <vector>

#include "terrawheel/bekker.hpp"
#include "terrawheel/detail/dual.hpp"
#include "terrawheel/errors.hpp"
#include "terrawheel/options.hpp"
#include "terrawheel/parameters.hpp"
#include "terrawheel/quadrature.hpp"
#include "terrawheel/results.hpp"

namespace terrawheel {

/// Where the largest normal stress lies under skid (i < 0). Values and meanings: EnumTable<SkidTransition>.
enum class SkidTransition { SlipMagnitude, Constant };

template <>
struct EnumTable<SkidTransition> {
  static constexpr const char* name = "SkidTransition";
  static constexpr const char* doc =
      "Wong-Reece: the angle of the largest normal stress under skid (the driven rule theta_m = (c1 + c2 i) "
      "theta_f holds for i >= 0).";
  static constexpr std::array<EnumValue<SkidTransition>, 2> values{{
      {SkidTransition::SlipMagnitude, "SLIP_MAGNITUDE",
       "theta_m = (c1 + c2 |i|) theta_f: moves forward with the skid as with the slip"},
      {SkidTransition::Constant, "CONSTANT", "theta_m = c1 theta_f: the towed wheel's angle at every skid"},
  }};
};

/// The choices of the Wong-Reece model and its quadrature.
struct WongReeceOptions {
  double c1 = 0.43;               ///< theta_m = (c1 + c2 i) theta_f (Wong & Reece 1967, Part I: 0.43 and 0.32)
  double c2 = 0.32;               ///< slip coefficient of theta_m
  double rear_angle_ratio = 0.0;  ///< theta_r / theta_f: rebound behind the bottom-dead-centre (0: none)
  SkidTransition skid_transition = SkidTransition::SlipMagnitude;  ///< theta_m under skid
  int quadrature_nodes = 32;      ///< Gauss-Legendre nodes per smooth piece of every integral
};

template <>
struct FieldTable<WongReeceOptions> {
  using O = WongReeceOptions;
  static constexpr const char* name = "WongReeceOptions";
  static constexpr const char* prefix = "options";
  static constexpr const char* doc = "The choices of the Wong-Reece model (docs/wong_reece.md).";
  static constexpr bool required = false;
  static constexpr auto fields = std::make_tuple(
      Field<O, double>{"c1", &O::c1, "", "", {0.0, 1.0, false, true, "in [0, 1)"},
                       "theta_m = (c1 + c2 i) theta_f: the constant part (Wong & Reece: 0.43)"},
      Field<O, double>{"c2", &O::c2, "", "", non_negative, "the slip coefficient of theta_m (Wong & Reece: 0.32)"},
      Field<O, double>{"rear_angle_ratio", &O::rear_angle_ratio, "", "", closed(0.0, 1.0, "in [0, 1]"),
                       "theta_r / theta_f: the rear contact behind the bottom-dead-centre (0: none)"},
      Field<O, SkidTransition>{"skid_transition", &O::skid_transition, "", "", any_enum_value,
                               EnumTable<SkidTransition>::doc},
      Field<O, int>{"quadrature_nodes", &O::quadrature_nodes, "", "", closed(2, 256, "an integer in [2, 256]"),
                    "Gauss-Legendre nodes per smooth piece of every integral"});
};

inline void validate(const WongReeceOptions& o) {
  detail::validate_fields(o);
  detail::require(o.c1 + o.c2 < 1.0, "options.c2", o.c2,
                  ">= 0 with c1 + c2 < 1 (theta_m stays in front of the exit up to |i| = 1)");
}

/// Outputs of a Wong-Reece solve with sensitivities (rows of WongReeceResult::sensitivity); the columns are slip,
/// load, the 6 soil constants of the form (bekker_constant_names or reece_constant_names), c1 and c2.
enum class WongReeceOutput { Td, Qd, DrivingForce, Lcd, ThetaF, ThetaM, S, WheelSinkage, SigmaMax };
constexpr int wong_reece_output_count = 9;
inline constexpr const char* wong_reece_output_names[wong_reece_output_count] = {
    "td", "qd", "driving_force", "lcd", "theta_f", "theta_m", "s", "wheel_sinkage", "sigma_max"};
constexpr int wong_reece_parameter_count = 2 + soil_constant_count + 2;

/// The wheel at one slip and load. SI units; NaN where the solve failed.
struct WongReeceResult {
  Status status = Status::SolverFailure;  ///< Converged, SinksPastRadius, InvalidInput or SolverFailure
  const char* reason = "";                ///< why the solve did not converge ("" when it did); a static string
  double slip = NAN;            ///< signed slip i: (R omega - V) / max(|V|, |R omega|) [-]
  double load = NAN;            ///< W [N]
  double theta_f = NAN;         ///< entry angle theta_1 [rad]
  double theta_m = NAN;         ///< angle of the largest normal stress [rad]
  double theta_r = NAN;         ///< rear (exit) angle, behind the bottom-dead-centre [rad]
  double sigma_max = NAN;       ///< normal stress at theta_m [Pa]
  double td = NAN;              ///< drawbar pull DP [N] (negative: the wheel brakes or is towed)
  double qd = NAN;              ///< torque T on the wheel's axle [N m] (negative: braking torque)
  double driving_force = NAN;   ///< T / R [N]
  double lcd = NAN;             ///< compaction resistance b (kc/b + kphi) z0^(n+1) / (n+1) at this sinkage [N]
  double wheel_sinkage = NAN;   ///< z0 = R (1 - cos theta_f): the wheel's lowest point below the surface [m]
  double s = NAN;               ///< rut depth R (cos theta_r - cos theta_f) [m]
  int iterations = 0;           ///< evaluations of the vertical balance
  /// d(output)/d(parameter) (NaN unless requested): rows WongReeceOutput, columns slip, load, soil constants, c1, c2.
  std::array<std::array<double, wong_reece_parameter_count>, wong_reece_output_count> sensitivity;

  WongReeceResult() noexcept {
    for (auto& row : sensitivity) row.fill(NAN);
  }
  bool converged() const noexcept { return status == Status::Converged; }
};

/// One scalar output of WongReeceResult, for generic tables (bindings, sweeps): its name, member, SI unit and meaning.
struct WongReeceField {
  const char* name;
  double WongReeceResult::*member;
  const char* unit;
  const char* description;
};

/// Every scalar output, in display order.
inline constexpr std::array<WongReeceField, 12> wong_reece_fields{{
    {"slip", &WongReeceResult::slip, "-", "signed slip (R omega - V)/max(|V|, |R omega|); braked below 0"},
    {"load", &WongReeceResult::load, "N", "axle load W"},
    {"theta_f", &WongReeceResult::theta_f, "rad", "entry angle theta_1, in front of the bottom-dead-centre"},
    {"theta_m", &WongReeceResult::theta_m, "rad", "angle of the largest normal stress"},
    {"theta_r", &WongReeceResult::theta_r, "rad", "rear (exit) angle behind the bottom-dead-centre"},
    {"sigma_max", &WongReeceResult::sigma_max, "Pa", "largest normal stress, at theta_m"},
    {"td", &WongReeceResult::td, "N", "drawbar pull DP (negative: braking force or towing resistance)"},
    {"qd", &WongReeceResult::qd, "N m", "torque on the axle (negative: braking torque)"},
    {"driving_force", &WongReeceResult::driving_force, "N", "torque over the radius"},
    {"lcd", &WongReeceResult::lcd, "N", "compaction resistance b (kc/b + kphi) z0^(n+1)/(n+1) at this sinkage"},
    {"wheel_sinkage", &WongReeceResult::wheel_sinkage, "m", "the wheel's lowest point below the surface, z0"},
    {"s", &WongReeceResult::s, "m", "rut depth R (cos theta_r - cos theta_f) (z0 without rebound)"},
}};

namespace detail {

/// x^e for x > 0, else 0 (the soil takes no tension).
template <class T, class E>
T positive_power(const T& x, const E& e) {
  using std::pow;
  return x > 0.0 ? T(pow(x, e)) : T(0.0);
}

/// Janosi-Hanamoto's mobilised fraction for a signed shear displacement j: sgn(j) (1 - exp(-|j|/K)), odd and
/// continuously differentiable through j = 0 (the shear reverses where a skidding rim's slip does).
template <class T>
T mobilised(const T& j, const T& k) {
  using std::exp;
  return j >= 0.0 ? T(1.0 - exp(-j / k)) : T(exp(j / k) - 1.0);
}

/// The forces of a trial entry angle.
template <class T>
struct WongReeceForces {
  T w, td, qd, lcd, theta_m, theta_r, sigma_max;
};

/// V / (R omega) of a signed slip i: 1 - i when driven (i >= 0), 1/(1 + i) when braked.
template <class T>
T travel_ratio(const T& i) {
  return i >= 0.0 ? T(1.0 - i) : T(1.0 / (1.0 + i));
}

/// The rim angle in (lo, hi) where a skidding rim's shear displacement changes sign, or NaN.
inline double shear_reversal(double tf, double v, double lo, double hi) {
  const auto j = [&](double t) { return (tf - t) - v * (std::sin(tf) - std::sin(t)); };
  // j vanishes at the entry; just behind it, its sign is that of 1 - v cos(theta_f)
  const double sign_hi = hi < tf ? j(hi) : 1.0 - v * std::cos(tf);
  if (!(j(lo) * sign_hi < 0.0)) return NAN;
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    (j(mid) * sign_hi < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// The stresses integrated along the rim for an entry angle theta_f (Wong & Reece 1967, Part I; docs/wong_reece.md).
/// S is BasicBekkerSoil<T> or BasicReeceSoil<T>.
template <class T, class S>
WongReeceForces<T> wong_reece_forces(const Wheel& wheel, const S& soil, const T& theta_f, const T& slip,
                                     const T& c1, const T& c2, const WongReeceOptions& o) {
  using std::cos;
  using std::sin;
  const double r = wheel.radius, b = wheel.width;
  const T k = pressure_coefficient(soil, b);  // p = k z^n
  const T v = travel_ratio(slip);
  const T slip_term = slip >= 0.0 ? slip : (o.skid_transition == SkidTransition::SlipMagnitude ? T(-slip) : T(0.0));
  const T theta_m = (c1 + c2 * slip_term) * theta_f;  // Part I, eqs. 10-11 (driven); docs/wong_reece.md (skid)
  const T theta_r = o.rear_angle_ratio * theta_f;
  const T theta_2 = -theta_r;
  const T cos_f = cos(theta_f), sin_f = sin(theta_f);
  const T tan_phi = sin(soil.friction_angle) / cos(soil.friction_angle);
  // the rim's depth below the surface at theta: in front of theta_m its own, behind it the depth at the angle
  // mapped linearly from [theta_2, theta_m] onto [theta_f, theta_m] (Part I)
  const auto depth = [&](const T& t) {
    if (t >= theta_m) return T(r * (cos(t) - cos_f));
    const T mapped = theta_f - (t - theta_2) / (theta_m - theta_2) * (theta_f - theta_m);
    return T(r * (cos(mapped) - cos_f));
  };
  struct Sums {
    T w, dp, torque;
  };
  const auto add = [&](Sums& sums, const T& a, const T& bnd) {
    const QuadratureRule& rule = smoothed_gauss_legendre(o.quadrature_nodes);
    const T h = bnd - a;
    for (int q = 0; q < rule.size(); ++q) {
      const T t = a + h * rule.x(q);
      const T sigma = k * positive_power(depth(t), soil.n);                         // p = k z^n (Bekker / Reece)
      const T j = r * ((theta_f - t) - v * (sin_f - sin(t)));                        // shear displacement; braked: docs
      // Janosi-Hanamoto
      const T tau = (soil.cohesion + sigma * tan_phi) * mobilised(j, soil.shear_deformation_modulus);
      const T c = cos(t), s = sin(t), wq = rule.w(q) * h;
      sums.w += wq * (sigma * c + tau * s);   // vertical force
      sums.dp += wq * (tau * c - sigma * s);  // drawbar pull
      sums.torque += wq * tau;                // torque
    }
  };
  Sums sums{T(0.0), T(0.0), T(0.0)};
  // smooth pieces: the front [theta_m, theta_f], the rear [theta_2, theta_m], each split where a skidding rim's
  // shear reverses
  const auto piece = [&](const T& a, const T& bnd) {
    if (!(bnd > a)) return;
    const double split = slip < 0.0 ? shear_reversal(value(theta_f), value(v), value(a), value(bnd)) : NAN;
    if (std::isnan(split)) {
      add(sums, a, bnd);
    } else {
      add(sums, a, T(split));
      add(sums, T(split), bnd);
    }
  };
  piece(theta_m, theta_f);
  piece(theta_2, theta_m);
  WongReeceForces<T> out;
  out.w = r * b * sums.w;
  out.td = r * b * sums.dp;
  out.qd = r * r * b * sums.torque;
  const T z0 = r * (1.0 - cos_f);
  out.lcd = b * k * positive_power(z0, soil.n + 1.0) / (soil.n + 1.0);  // Part II: b (kc/b + kphi) z0^(n+1)/(n+1)
  out.theta_m = theta_m;
  out.theta_r = theta_r;
  out.sigma_max = k * positive_power(depth(theta_m), soil.n);
  return out;
}

}  // namespace detail

/// The Wong-Reece wheel on a soil of form S (BasicBekkerSoil or BasicReeceSoil). Stateless and const: one model
/// serves any number of threads.
template <template <class> class S>
class WongReeceModel {
 public:
  using Soil = S<double>;

  /// Throws std::invalid_argument naming the first invalid field of the wheel, the soil or the options.
  WongReeceModel(const Wheel& wheel, const Soil& soil, const WongReeceOptions& options = {})
      : wheel_(wheel), soil_(soil), options_(options) {
    validate(wheel_);
    validate(soil_);
    validate(options_);
  }

  const Wheel& wheel() const noexcept { return wheel_; }
  const Soil& soil() const noexcept { return soil_; }
  const WongReeceOptions& options() const noexcept { return options_; }

  /// The wheel at signed slip i in (-1, 1) (braked below 0) and load W [N]; never throws: a failure has its status
  /// and reason. Sensitivities other than None fill WongReeceResult::sensitivity (slip and load; with All, the soil
  /// constants and c1, c2 too).
  WongReeceResult try_solve(double slip, double load, Sensitivities want = Sensitivities::None) const noexcept {
    WongReeceResult out;
    out.slip = slip;
    out.load = load;
    if (const char* why = invalid_input(slip, load)) {
      out.status = Status::InvalidInput;
      out.reason = why;
      return out;
    }
    const auto residual = [&](double tf) {
      ++out.iterations;
      return detail::wong_reece_forces<double>(wheel_, soil_, tf, slip, options_.c1, options_.c2, options_).w - load;
    };
    // bracket the first root of W(theta_f) = load from the contact's start, then safeguarded Newton
    constexpr int scan = 32;
    const double top = 1.57079632679489661923;  // pi/2: the rim's lowest point at the axle's depth
    double lo = 0.0, hi = NAN;
    for (int k = 1; k <= scan; ++k) {
      const double t = top * k / scan, f = residual(t);
      if (!std::isfinite(f)) break;
      if (f >= 0.0) {
        hi = t;
        break;
      }
      lo = t;
    }
    if (std::isnan(hi)) {
      out.status = Status::SinksPastRadius;
      out.reason = "the soil cannot carry the load before the wheel sinks to its axle (theta_f = pi/2)";
      return out;
    }
    double t = hi;
    bool converged = false;
    for (int it = 0; it < 100 && !converged; ++it) {
      using D = detail::Dual<1>;
      const D w = detail::wong_reece_forces<D>(wheel_, rebind<D>(), D::variable(t, 0), D(slip), D(options_.c1),
                                               D(options_.c2), options_).w;
      ++out.iterations;
      const double f = w.v - load;
      converged = std::fabs(f) <= 1e-12 * load;
      if (converged) break;
      (f > 0.0 ? hi : lo) = t;
      if (hi - lo <= 1e-15 * hi) break;
      const double next = w.g[0] > 0.0 ? t - f / w.g[0] : NAN;
      t = next > lo && next < hi ? next : 0.5 * (lo + hi);
    }
    if (!converged) {
      out.status = Status::SolverFailure;
      out.reason = "the vertical balance did not converge";
      return out;
    }
    fill(out, t, want);
    return out;
  }

  /// As try_solve, but throws: std::invalid_argument for bad input, NoEquilibriumError (SinksPastRadius) when the
  /// soil cannot carry the load, SolverError otherwise.
  WongReeceResult solve(double slip, double load, Sensitivities want = Sensitivities::None) const {
    if (!(std::isfinite(slip) && slip > -1.0 && slip < 1.0)) detail::throw_invalid("slip", slip, slip_range);
    detail::require_positive("load", load);
    const WongReeceResult r = try_solve(slip, load, want);
    if (r.converged()) return r;
    if (r.status == Status::SinksPastRadius)
      throw NoEquilibriumError(Status::SinksPastRadius, slip, NAN, r.reason);
    throw SolverError(0, r.reason);
  }

 private:
  Wheel wheel_;
  Soil soil_;
  WongReeceOptions options_;

  static constexpr const char* slip_range =
      "finite and in (-1, 1) (-1: the locked wheel, 1: the wheel spinning in place)";

  static const char* invalid_input(double slip, double load) {
    if (!(std::isfinite(slip) && slip > -1.0 && slip < 1.0))
      return "slip out of range: must be finite and in (-1, 1) (-1: the locked wheel, 1: spinning in place)";
    if (!(std::isfinite(load) && load > 0.0)) return "load out of range: must be finite and > 0";
    return nullptr;
  }

  /// The soil in scalar T, each constant a constant (no derivatives).
  template <class T>
  S<T> rebind() const {
    S<T> out{};
    for (int k = 0; k < soil_constant_count; ++k) out.*members<T>()[k] = T(soil_.*members<double>()[k]);
    return out;
  }

  template <class T>
  static auto members() {
    if constexpr (std::is_same_v<S<double>, BekkerSoil>) return bekker_constants<T>;
    else return reece_constants<T>;
  }

  /// Every output at the solution theta_f; with sensitivities, one dual-number evaluation in (theta_f, slip, load,
  /// soil constants, c1, c2) and the implicit function theorem through the vertical balance.
  void fill(WongReeceResult& out, double theta_f, Sensitivities want) const {
    constexpr int np = wong_reece_parameter_count;
    using D = detail::Dual<1 + np>;
    S<D> soil{};
    for (int k = 0; k < soil_constant_count; ++k)
      soil.*members<D>()[k] = D::variable(soil_.*members<double>()[k], 3 + k);
    const D tf = D::variable(theta_f, 0), slip = D::variable(out.slip, 1);
    const D c1 = D::variable(options_.c1, 3 + soil_constant_count);
    const D c2 = D::variable(options_.c2, 4 + soil_constant_count);
    const auto f = detail::wong_reece_forces<D>(wheel_, soil, tf, slip, c1, c2, options_);
    const double r = wheel_.radius;
    const D z0 = r * (1.0 - cos(tf));
    const D rut = r * (cos(f.theta_r) - cos(tf));
    const std::array<D, wong_reece_output_count> y{{f.td, f.qd, f.qd / r, f.lcd, tf, f.theta_m, rut, z0, f.sigma_max}};
    out.status = Status::Converged;
    out.theta_f = theta_f;
    out.theta_m = f.theta_m.v;
    out.theta_r = f.theta_r.v;
    out.sigma_max = f.sigma_max.v;
    out.td = f.td.v;
    out.qd = f.qd.v;
    out.driving_force = f.qd.v / r;
    out.lcd = f.lcd.v;
    out.wheel_sinkage = z0.v;
    out.s = rut.v;
    if (want == Sensitivities::None) return;
    const int columns = want == Sensitivities::All ? np : 2;
    // F = W(theta_f, p) - load = 0: d theta_f / dp = -(dF/dp) / (dF/d theta_f); the load enters F as -load
    for (int p = 0; p < columns; ++p) {
      const double dfdp = f.w.g[1 + p] - (p == 1 ? 1.0 : 0.0);
      const double dtf = -dfdp / f.w.g[0];
      for (int o = 0; o < wong_reece_output_count; ++o) out.sensitivity[o][p] = y[o].g[1 + p] + y[o].g[0] * dtf;
    }
  }
};

using WongReeceBekker = WongReeceModel<BasicBekkerSoil>;
using WongReeceReece = WongReeceModel<BasicReeceSoil>;

/// Solves independent (slip, load) points on `threads` threads (1: serial); the result does not depend on the
/// thread count. An invalid point is marked Status::InvalidInput and the others are solved.
template <class Model>
std::vector<WongReeceResult> solve_batch(const Model& model, const std::vector<double>& slips,
                                         const std::vector<double>& loads, int threads,
                                         Sensitivities want = Sensitivities::None) {
  if (slips.size() != loads.size()) throw std::invalid_argument("slips and loads must have the same length");
  std::vector<WongReeceResult> out(slips.size());
  const auto work = [&](std::size_t begin, std::size_t step) {
    for (std::size_t k = begin; k < slips.size(); k += step) out[k] = model.try_solve(slips[k], loads[k], want);
  };
  const std::size_t n = std::max<std::size_t>(1, std::min<std::size_t>(threads > 0 ? threads : 1, slips.size()));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < n; ++t) {
    try {
      pool.emplace_back(work, t, n);
    } catch (const std::system_error&) {  // no thread to be had: this share of the points on the calling thread
      work(t, n);
    }
  }
  work(0, n);
  for (auto& th : pool) th.join();
  return out;
}

}  // namespace terrawheel
