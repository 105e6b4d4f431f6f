// SPDX-License-Identifier: MIT
#pragma once
/// \file engine.hpp
/// The engine behind terrawheel::Solver (compiled into the library, not installed): the equilibrium branch of
/// eqs. 21, 17 and 35 in theta_f, theta_r and Td, followed in slip from the rest state by predictor-corrector
/// continuation (KINSOL correctors, exact dual-number Jacobians), with its ends located, and the sensitivities of a
/// solution by the implicit function theorem (docs/model.md, "The equilibrium branch").
///
/// Thread safety: distinct engines share nothing mutable (the quadrature cache is read-only once built, and locked
/// while it is built) and run concurrently on distinct threads. Calls on one engine from several threads are
/// serialised by its mutex. Every call returns the state of the branch at its operating point, whatever was
/// solved before (to the solver tolerance), so the order of calls does not change the answers.

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "branch.hpp"
#include "continuation.hpp"
#include "corrector.hpp"
#include "linearisation.hpp"
#include "operating_point.hpp"
#include "result_assembly.hpp"
#include "terrawheel/detail/search.hpp"
#include "terrawheel/errors.hpp"
#include "terrawheel/forces.hpp"
#include "terrawheel/motion.hpp"
#include "terrawheel/results.hpp"
#include "terrawheel/solver.hpp"
#include "tracked_end.hpp"
#include "tuning.hpp"
#include "wheel_in_motion.hpp"

namespace terrawheel {

namespace engine {

/// Solves the driven-wheel equilibrium of one wheel on one terrain. Construct once (per wheel, per thread), then
/// call try_solve() or solve() at each operating point (slip, load, peripheral speed).
class Solver {
 public:
  explicit Solver(const Problem& problem)
      : pb_(checked(problem)), rule_(&smoothed_gauss_legendre(problem.numerics.quadrature_nodes)),
        corrector_(pb_, *rule_) {}
  Solver(const Wheel& wheel, const Terrain& terrain, const ModelOptions& options = {},
         const NumericalOptions& numerics = {})
      : Solver(Problem{wheel, terrain, options, numerics}) {}
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  const Problem& problem() const noexcept { return pb_; }
  /// The wheel as constructed: its load and peripheral speed are the defaults of try_solve(slip).
  const Wheel& wheel() const noexcept { return pb_.wheel; }
  const Terrain& terrain() const noexcept { return pb_.terrain; }
  const ModelOptions& options() const noexcept { return pb_.options; }
  const NumericalOptions& numerics() const noexcept { return pb_.numerics; }

  /// Forgets the previous solution and the branch: the next call does exactly what it would do on a new Solver.
  void reset() noexcept {
    const std::lock_guard<std::mutex> lock(mutex_);  // another thread may be inside a call on this Solver
    warm_.valid = false;
    branches_ = detail::Branches{};
    continuation_.select(1.0);
    tracked_ = detail::TrackedEnd{};
  }

  /// The equilibrium at signed slip i in [-1, 1) (docs/model.md, "Braking") for the wheel's load and reference
  /// speed u (the peripheral speed R omega when driving, i >= 0; the travel speed V when braking, i < 0; i = -1 is
  /// the locked wheel). Never throws, never allocates: failures are reported in Result::status and Result::reason.
  Result try_solve(double slip, Sensitivities want = Sensitivities::None) noexcept {
    return try_solve(OperatingPoint{slip, pb_.wheel.load, pb_.wheel.peripheral_speed}, want);
  }
  /// At slip i_d and axle load W [N].
  Result try_solve(double slip, double load, Sensitivities want = Sensitivities::None) noexcept {
    return try_solve(OperatingPoint{slip, load, pb_.wheel.peripheral_speed}, want);
  }
  /// At slip i, axle load W [N] and reference speed u = max(V, R omega) [m/s]: a simulator's call at every step.
  Result try_solve(double slip, double load, double peripheral_speed,
                   Sensitivities want = Sensitivities::None) noexcept {
    return try_solve(OperatingPoint{slip, load, peripheral_speed}, want);
  }
  Result try_solve(const OperatingPoint& op, Sensitivities want = Sensitivities::None) noexcept {
    const std::lock_guard<std::mutex> lock(mutex_);
    return solve_locked(op, want, /*use_warm=*/true);
  }

  /// As try_solve(), but throws (see throw_if_failed).
  Result solve(double slip, Sensitivities want = Sensitivities::None) {
    return solve(OperatingPoint{slip, pb_.wheel.load, pb_.wheel.peripheral_speed}, want);
  }
  Result solve(double slip, double load, Sensitivities want = Sensitivities::None) {
    return solve(OperatingPoint{slip, load, pb_.wheel.peripheral_speed}, want);
  }
  Result solve(double slip, double load, double peripheral_speed, Sensitivities want = Sensitivities::None) {
    return solve(OperatingPoint{slip, load, peripheral_speed}, want);
  }
  Result solve(const OperatingPoint& op, Sensitivities want = Sensitivities::None);

  /// The wheel in motion, what a simulator has each step: travel speed V [m/s], angular velocity omega [rad/s] and
  /// axle load W [N] (docs/model.md, "The wheel in motion"). The slip is the signed slip_ratio(V, R omega), the
  /// branch is solved at the reference speed u = max(|V|, |R omega|) (Result::peripheral_speed); Result::speed is
  /// V. Reversing (V + R omega < 0) is the mirrored forward motion: Td, alpha, Qd and Qd/R change sign, every
  /// other output (angles and eccentricities towards the direction of travel, sinkages, energies) is the mirrored
  /// motion's. Below u = low_speed (v_eps) the result is the static state blended with the rolling state at
  /// u = v_eps and the regularised slip (R omega - V)/v_eps, with weight u/v_eps (Warning::LowSpeed): continuous
  /// in (V, omega) through rest, and the static state itself at V = omega = 0. Sensitivities: the load column of
  /// Result::sensitivity and the columns of Result::motion_sensitivity (d/dV, d/d omega), exact (the chain rule
  /// through slip and u); in the low-speed band the slip, peripheral-speed and terrain columns are NaN.
  /// Invalid (Status::InvalidInput, with the reason): non-finite speeds, a load that is not finite and > 0, V and
  /// omega of opposite signs beyond the band, a wheel spinning in place (V = 0, R omega >= v_eps: slip 1).
  Result try_solve_motion(double travel_speed, double angular_velocity, Sensitivities want = Sensitivities::None,
                          double low_speed = default_low_speed) noexcept {
    return try_solve_motion(travel_speed, angular_velocity, pb_.wheel.load, want, low_speed);
  }
  Result try_solve_motion(double travel_speed, double angular_velocity, double load,
                          Sensitivities want = Sensitivities::None, double low_speed = default_low_speed) noexcept;
  /// As try_solve_motion(), but throws (see throw_if_failed).
  Result solve_motion(double travel_speed, double angular_velocity, double load,
                      Sensitivities want = Sensitivities::None, double low_speed = default_low_speed);
  /// The towed (free-rolling) wheel at travel speed V [m/s] and axle load W [N]: the state of the branch with
  /// Qd = 0 (docs/model.md, "The towed wheel"), found by Newton's method in slip with the exact dQd/dslip,
  /// safeguarded by the bracket it builds; its rolling resistance is -Td. The reference speed follows the slip
  /// (u = V braking, V / (1 - i) driving). Defaults: the wheel's load and its peripheral speed as V. With
  /// sensitivities as asked (the columns of try_solve). Fails with the status of the first solve that fails on the
  /// way (e.g. past an end of the branch before Qd reaches 0).
  Result try_solve_towed(Sensitivities want = Sensitivities::None) noexcept {
    return try_solve_towed(pb_.wheel.peripheral_speed, pb_.wheel.load, want);
  }
  Result try_solve_towed(double travel_speed, double load, Sensitivities want = Sensitivities::None) noexcept;
  /// As try_solve_towed(), but throws (see throw_if_failed).
  Result solve_towed(double travel_speed, double load, Sensitivities want = Sensitivities::None);

  /// The static state (V = omega = 0) at axle load W [N]: the wheel pressed into the soil without rolling
  /// (docs/model.md, "The static state"); with d/d load if `want` is not None.
  Result static_state(double load, Sensitivities want = Sensitivities::None) const noexcept {
    if (!(std::isfinite(load) && load > 0.0)) {
      Result r;
      r.load = load;
      r.status = Status::InvalidInput;
      r.reason = "load must be finite and > 0";
      return r;
    }
    return detail::static_result(pb_.wheel, pb_.terrain, *rule_, load, want != Sensitivities::None);
  }

  /// The branch this Solver followed last, both halves (for seeding other Solvers with seed()).
  const detail::Branches& branch() const noexcept { return branches_; }
  /// Adopts a branch followed by another Solver of the same problem, and forgets the previous solution.
  void seed(const detail::Branches& b) noexcept {
    const std::lock_guard<std::mutex> lock(mutex_);
    branches_ = b;
    continuation_.select(1.0);
    warm_.valid = false;
    tracked_ = detail::TrackedEnd{};
  }

  /// Forces and residuals at any trial state (theta_f, theta_r, Td), for tests and diagnostics.
  ContactForces evaluate(double slip, double theta_f, double theta_r, double td) const {
    return evaluate(OperatingPoint{slip, pb_.wheel.load, pb_.wheel.peripheral_speed}, theta_f, theta_r, td);
  }
  ContactForces evaluate(const OperatingPoint& op, double theta_f, double theta_r, double td) const {
    return detail::evaluate_forces<double, double>(pb_.wheel, op, pb_.terrain, pb_.options, *rule_, theta_f,
                                                   theta_r, td);
  }

  /// Stresses of a converged Result of this problem on `points` angles evenly spaced from -theta_r to theta_f.
  /// Throws std::invalid_argument if the Result did not converge or is not an equilibrium of this problem.
  Distribution distribution(const Result& r, int points = 101) const {
    if (!r.converged()) throw std::invalid_argument("distribution: the result did not converge");
    detail::require(points >= 2 && points <= 1000000, "points", points, "an integer in [2, 1000000]");
    const OperatingPoint op{r.slip, r.load, r.peripheral_speed};
    const ContactForces f = evaluate(op, r.theta_f, r.theta_r, r.td);
    double worst = f.domain == Domain::Inside ? 0.0 : INFINITY;
    for (double v : f.residual) worst = std::max(worst, std::abs(v));
    if (!(worst <= std::max(1e-6, 100.0 * pb_.numerics.tolerance)))  // converged to this tolerance
      throw std::invalid_argument("distribution: the result is not an equilibrium of this solver's problem "
                                  "(another wheel, terrain or reading?)");
    const ContactStress c(pb_.wheel, op, pb_.terrain, pb_.options, r.theta_f, r.theta_r, r.td);
    Distribution out;
    for (auto* v : {&out.theta, &out.sigma, &out.tau, &out.p, &out.q, &out.delta, &out.d, &out.jd, &out.vp})
      v->resize(points);
    for (int k = 0; k < points; ++k) {
      const double th = k + 1 == points ? r.theta_f : -r.theta_r + (r.theta_f + r.theta_r) * k / (points - 1);
      const StressPoint s = c.at(th);
      out.theta[k] = th; out.sigma[k] = s.sigma; out.tau[k] = s.tau; out.p[k] = s.p; out.q[k] = s.q;
      out.delta[k] = s.delta; out.d[k] = s.d; out.jd[k] = s.jd; out.vp[k] = s.vp;
    }
    return out;
  }

 private:
  friend std::vector<Result> detail_solve_on_branch(Solver&, const std::vector<OperatingPoint>&, std::size_t,
                                                    std::size_t, Sensitivities);
  using Vec3 = detail::Vec3;

  template <class T>
  static const T& checked(const T& value) {
    validate(value);
    return value;
  }

  /// track: a call clearly past the end tracked from another load and speed is answered at once (try_solve_motion)
  Result solve_locked(const OperatingPoint& op, Sensitivities want, bool use_warm, bool track = false) noexcept {
    Result out;
    out.slip = op.slip;
    out.load = op.load;
    out.peripheral_speed = op.speed;
    if (const char* bad = detail::invalid(op)) {
      out.status = Status::InvalidInput;
      out.reason = bad;
      return out;
    }
    if (use_warm && warm_.answers(op, want)) {  // the previous call's point again: its Result, without a solve
      out = warm_.result;
      out.iterations = 0, out.evaluations = 0, out.kinsol_flag = KIN_SUCCESS;  // the work of this call: none
      return out;
    }
    corrector_.begin_call();
    Vec3 x{};
    Status status = Status::SolverFailure;
    bool done = false, warm_path = false;
    // the half of the branch: driving for slip >= +0, braking for slip <= -0 (std::signbit, as speed_ratios)
    const double dir = std::signbit(op.slip) ? -1.0 : 1.0, sigma = std::abs(op.slip);
    continuation_.select(dir);
    const detail::Branch* half = &continuation_.half();
    const bool same = half->at(op);
    if (same && (half->start != Status::Converged || sigma > half->end_slip)) {
      done = true;  // answered at once by the known start or end of this branch
      status = half->start != Status::Converged ? half->start : half->end;
    }
    if (!done && track && past_tracked_end(tracked_, op, out)) {  // clearly past the end tracked from elsewhere
      out.reason = reason_of(out.status);
      return out;
    }
    if (!done && use_warm && warm_.valid && near(warm_.op, op)) {
      detail::Prediction pr;
      Vec3& xp = pr.x;
      xp = warm_.x;
      Vec3 xt = warm_.x;
      Eigen::Matrix3d seed = warm_.fx;
      const double dp[3] = {op.slip - warm_.op.slip, op.load - warm_.op.load, op.speed - warm_.op.speed};
      const bool in_slip = dp[1] == 0.0 && dp[2] == 0.0;
      if (!in_slip && !warm_.full) warm_.complete(corrector_.linearise<6>(warm_.op, warm_.x));  // load or speed moves
      if (warm_.has_before && in_slip &&
          std::abs(dp[0]) <= 2.0 * std::abs(warm_.op.slip - warm_.before.slip)) {
        const detail::BranchPoint last = warm_.last();
        detail::predict(warm_.before, last, last, op.slip, xp, xt, seed);  // along a sweep in slip
      } else {
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k) xp[k] += warm_.dxdp[j][k] * dp[j];
        xt = xp;
      }
      using tuning::warm_relative_reach;
      pr.from = warm_.x;
      pr.reach = std::max({std::abs(dp[0]) / tuning::warm_slip_reach,
                           std::abs(dp[1]) / (warm_relative_reach * warm_.op.load),
                           std::abs(dp[2]) / (warm_relative_reach * warm_.op.speed)});
      pr.sign = warm_.sign;
      pr.seed = &seed;
      pr.tangent = &xt;
      // along a sweep in slip at fixed load and speed the next call needs only the slip's tangent (Linearisation<4>)
      corrector_.linearise_slip_only(in_slip && want == Sensitivities::None);
      pr.expect_converged = warm_.at_prediction;  // a simulator's small steps: the next prediction is as good
      if (corrector_.correct(op, pr, x)) status = Status::Converged, done = true, warm_path = true;
      else corrector_.linearise_slip_only(false);
    }
    if (!done) {
      // the branch points need only the slip's tangent; so does the Result, unless sensitivities are wanted
      corrector_.linearise_slip_only(want == Sensitivities::None);
      if (!same) continuation_.start_branch(op, dir);
      half = &continuation_.half();
      if (half->start != Status::Converged) status = half->start;
      else status = continuation_.on_branch(sigma, x);
    }
    const detail::Corrector::Work& work = corrector_.work();
    out.iterations = work.iterations;
    out.evaluations = work.evaluations;
    out.kinsol_flag = work.flag;
    if (status == Status::Converged) {
      if (fill(out, op, x, want)) {
        out.status = status;
        warm_.keep(out, want);
        warm_.at_prediction = warm_path && work.iterations == 0;
        return out;
      }
      status = corrector_.out_of_work() ? Status::WorkLimit : Status::SolverFailure;
      corrector_.fail("the Jacobian is singular or an output is not finite at the solution");
      const Result counts = out;
      out = Result{};  // no partly filled outputs in a failed Result
      out.slip = op.slip, out.load = op.load, out.peripheral_speed = op.speed;
      out.iterations = counts.iterations, out.evaluations = counts.evaluations, out.kinsol_flag = counts.kinsol_flag;
    }
    out.status = status;
    out.reason = reason_of(status);
    if (half->at(op) && status == half->end) {
      out.last_solved_slip = half->dir * half->end_slip;
      out.end_state = half->end_state;
      if (tracked_.valid && tracked_.at.load == op.load && tracked_.at.speed == op.speed &&
          tracked_.at.slip == out.last_solved_slip)
        out.end_qd = tracked_.y[3], out.end_s = tracked_.y[4];
    }
    return out;
  }

  const char* reason_of(Status s) const noexcept {
    const detail::Branch& half = continuation_.half();
    const char* failure = corrector_.work().reason;
    switch (s) {
      case Status::Fold: return "past a turning point (fold) of the equilibrium branch";
      case Status::TractionLimit: return "past where Td reaches the bound |Td| < W of the model";
      case Status::ContactVanishes: return "past where the entry angle falls to zero (the contact vanishes)";
      case Status::SinksPastRadius:
      case Status::NoRestState:
        return half.start != Status::Converged ? half.start_reason
                                                : "past where the wheel sinks to its axle (s0 + s_s reaches R)";
      case Status::WorkLimit: return detail::work_limit_message;
      case Status::SolverFailure: return *failure ? failure : half.start_reason;
      default: return "";
    }
  }

  static bool near(const OperatingPoint& a, const OperatingPoint& b) noexcept {
    using tuning::warm_relative_reach;
    return std::abs(a.slip - b.slip) <= tuning::warm_slip_reach &&
           std::abs(a.load - b.load) <= warm_relative_reach * a.load &&
           std::abs(a.speed - b.speed) <= warm_relative_reach * a.speed;
  }

  /// Every output of Result at a converged state, the warm start of the next call, and the sensitivities if asked.
  bool fill(Result& out, const OperatingPoint& op, const Vec3& x, Sensitivities want) noexcept {
    if (want == Sensitivities::All) {
      const detail::Linearisation<21> lin = corrector_.linearise<21>(op, x);
      if (!lin.ok) return false;
      warm_.update(op, x, lin);
      return detail::assemble_result(out, pb_, op, x, lin, true);
    }
    const auto assemble = [&](const auto& lin) {
      if (!lin.ok) return false;
      warm_.update(op, x, lin);
      return detail::assemble_result(out, pb_, op, x, lin, want == Sensitivities::OperatingParameters);
    };
    // the slip's linearisation where the corrector made it (and not the full one) at the solution
    if (want == Sensitivities::None && corrector_.is_linearised<4>(op, x) && !corrector_.is_linearised<6>(op, x))
      return assemble(corrector_.linearised<4>(op, x));
    return assemble(corrector_.linearised<6>(op, x));
  }

  mutable std::mutex mutex_;  // serialises calls on one Solver
  Problem pb_;
  const QuadratureRule* rule_;
  detail::Corrector corrector_;
  detail::WarmStart warm_;
  detail::Branches branches_;
  detail::TrackedEnd tracked_;
  detail::Continuation continuation_{corrector_, branches_, tracked_};
};

inline Result Solver::solve(const OperatingPoint& op, Sensitivities want) {
  Result r = try_solve(op, want);  // an invalid op throws in throw_if_failed, naming the value
  throw_if_failed(r);
  return r;
}

inline Result Solver::solve_towed(double travel_speed, double load, Sensitivities want) {
  detail::require_positive("travel_speed", travel_speed);
  detail::require_positive("load", load);
  Result r = try_solve_towed(travel_speed, load, want);
  if (r.status == Status::InvalidInput) throw std::invalid_argument(r.reason);
  throw_if_failed(r);
  return r;
}

inline Result Solver::try_solve_towed(double V, double load, Sensitivities want) noexcept {
  Result bad;
  bad.load = load;
  bad.speed = V;
  bad.status = Status::InvalidInput;
  if (!(std::isfinite(V) && V > 0.0)) return bad.reason = "travel_speed must be finite and > 0", bad;
  if (!(std::isfinite(load) && load > 0.0)) return bad.reason = "load must be finite and > 0", bad;
  const double scale = load * pb_.wheel.radius;  // of Qd
  constexpr double tolerance = 1e-10;             // |Qd| <= tolerance W R
  auto speed = [V](double i) { return i > 0.0 ? V / (1.0 - i) : V; };  // u = max(V, R omega)
  // g(i) = Qd(i, W, u(i)) and g'(i) = dQd/di + dQd/du du/di, exact
  auto at = [&](double i, Result& r) -> double {
    r = try_solve(i, load, speed(i), want == Sensitivities::All ? want : Sensitivities::OperatingParameters);
    if (!r.converged()) return NAN;
    const double du = i > 0.0 ? V / ((1.0 - i) * (1.0 - i)) : 0.0;
    return r.derivative(Output::Qd, 0) + r.derivative(Output::Qd, 2) * du;
  };
  Result r;
  double i = 0.0, slope = at(i, r);
  if (!r.converged()) return r;
  // the bracket [lo, hi] of the root, widened as Newton's steps find the signs
  double lo = -1.0, hi = max_slip_ratio, glo = NAN, ghi = NAN;
  for (int it = 0; it < 60; ++it) {
    const double g = r.qd;
    if (std::abs(g) <= tolerance * scale) return r;
    if (g > 0.0) hi = i, ghi = g;
    else lo = i, glo = g;
    double next = slope > 0.0 ? i - g / slope : NAN;
    const bool bracketed = std::isfinite(glo) && std::isfinite(ghi);
    if (!(next > lo && next < hi)) {  // Newton leaves the bracket: bisect it, or step towards the root's side
      next = bracketed ? 0.5 * (lo + hi) : g > 0.0 ? std::max(i - 0.1, 0.5 * (i + lo)) : std::min(i + 0.1,
                                                                                                  0.5 * (i + hi));
    }
    if (bracketed && hi - lo < 1e-14) return r;
    Result trial;
    const double s = at(next, trial);
    if (!trial.converged()) {  // the branch ends before Qd reaches 0 on this side, or the slip is not available
      if (bracketed && std::abs(next - i) > 1e-9) {
        (g > 0.0 ? lo : hi) = next;  // shrink towards i and retry
        continue;
      }
      return trial;
    }
    i = next, slope = s, r = trial;
  }
  r.status = Status::SolverFailure;
  r.reason = "the towed state (Qd = 0) was not found in 60 Newton steps";
  return r;
}

inline Result Solver::solve_motion(double travel_speed, double angular_velocity, double load, Sensitivities want,
                                   double low_speed) {
  Result r = try_solve_motion(travel_speed, angular_velocity, load, want, low_speed);
  if (r.status == Status::InvalidInput) throw std::invalid_argument(r.reason);
  throw_if_failed(r);
  return r;
}

inline Result Solver::try_solve_motion(double V, double omega, double load, Sensitivities want,
                                       double low_speed) noexcept {
  Result out;
  out.load = load;
  out.speed = V;
  const char* bad = !std::isfinite(V)                                ? "travel_speed must be finite"
                    : !std::isfinite(omega)                          ? "angular_velocity must be finite"
                    : !(std::isfinite(load) && load > 0.0)           ? "load must be finite and > 0"
                    : !(std::isfinite(low_speed) && low_speed > 0.0) ? "low_speed must be finite and > 0"
                                                                     : nullptr;
  const double R = pb_.wheel.radius;
  const detail::MotionPoint m = detail::motion_point(V, R * omega, low_speed);
  if (!bad) bad = m.invalid;
  if (bad) {
    out.slip = m.slip;
    out.status = Status::InvalidInput;
    out.reason = bad;
    return out;
  }
  const bool sens = want != Sensitivities::None;
  Result roll;  // the rolling state at the (regularised) slip and ue = max(u, v_eps)
  if (m.u > 0.0 || sens) {
    const std::lock_guard<std::mutex> lock(mutex_);
    roll = solve_locked({m.slip, load, m.ue}, sens ? want : Sensitivities::None, /*use_warm=*/true, /*track=*/true);
  }
  return detail::in_motion(
      m, roll, [&] { return detail::static_result(pb_.wheel, pb_.terrain, *rule_, load, sens); }, R, load, V, sens);
}

/// Solves points [begin, end) of `ops` on `solver` from its branch (seeded), each from the branch rather than
/// from the previous point, so the answers do not depend on how a sweep is split.
inline std::vector<Result> detail_solve_on_branch(Solver& solver, const std::vector<OperatingPoint>& ops,
                                                  std::size_t begin, std::size_t end, Sensitivities want) {
  std::vector<Result> out;
  out.reserve(end - begin);
  const std::lock_guard<std::mutex> lock(solver.mutex_);
  for (std::size_t k = begin; k < end; ++k) out.push_back(solver.solve_locked(ops[k], want, false));
  return out;
}

}  // namespace engine

/// The engine of a Solver (solver.cpp): for the library's own compiled parts, e.g. the sweeps seeding their workers.
engine::Solver& engine_of(Solver& solver) noexcept;

}  // namespace terrawheel
