// SPDX-License-Identifier: MIT
#pragma once
/// \file solver.hpp
/// The coupled equilibrium of theta_f, theta_r and Td (eqs. 21, 17, 35), solved by KINSOL.
///
/// Thread safety: distinct Solvers share nothing mutable (the quadrature cache is read-only once built, and locked
/// while it is built) and run concurrently on distinct threads. A Solver keeps mutable state (its KINSOL memory and
/// the last solution): calls on one Solver from several threads are serialised by its mutex, so they are safe, but
/// each starts from whichever solve ran before it. Use one Solver per thread (per wheel) for reproducible results.

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <string>

#include "terrawheel/detail/dual.hpp"
#include "terrawheel/detail/kinsol.hpp"
#include "terrawheel/errors.hpp"
#include "terrawheel/forces.hpp"
#include "terrawheel/results.hpp"

namespace terrawheel {


/// Solves the driven-wheel equilibrium for one wheel on one terrain. Construct once (per wheel, per thread),
/// then call solve() for each slip (and load): each solve starts from the previous solution of this Solver.
class Solver {
 public:
  Solver(const Wheel& wheel, const Terrain& terrain, const ModelOptions& options = {},
         const NumericalOptions& numerics = {})
      : wheel_(checked(wheel)), current_(wheel), terrain_(checked(terrain)), options_(checked(options)),
        numerics_(checked(numerics)),
        rule_(&smoothed_gauss_legendre(numerics.quadrature_nodes)), kinsol_(3, &Solver::residual_callback, this) {
    kinsol_.set_jacobian(&Solver::jacobian_callback);
    void* mem = kinsol_.mem();
    KINSetFuncNormTol(mem, numerics_.tolerance);
    KINSetScaledStepTol(mem, 1e-15);
    KINSetNumMaxIters(mem, numerics_.max_iterations);
    KINSetMaxSetupCalls(mem, 1);     // exact Newton: the Jacobian comes with every residual evaluation
    KINSetMaxNewtonStep(mem, 0.25);  // small steps keep the iterates on the physical branch
  }
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  /// The wheel as constructed (its load is the default of solve(slip); solve(slip, load) does not change it).
  const Wheel& wheel() const noexcept { return wheel_; }
  const Terrain& terrain() const noexcept { return terrain_; }
  const ModelOptions& options() const noexcept { return options_; }
  const NumericalOptions& numerics() const noexcept { return numerics_; }

  /// Forget the previous solution, the rest state and the end of the branch: the next solve does exactly what it
  /// would do on a new Solver.
  void reset() noexcept {
    has_state_ = false;
    has_previous_ = false;
    has_rest_ = false;
    branch_end_ = INFINITY;
  }

  /// Equilibrium at slip i_d in [0, 1) for the wheel's load. Never throws and does not allocate: failures are
  /// reported in Result::status.
  Result try_solve(double slip) noexcept { return try_solve(slip, wheel_.load); }

  /// Equilibrium at slip i_d and axle load W [N] (a vehicle's load changes every step; as cheap as a slip change).
  Result try_solve(double slip, double load) noexcept {
    const std::lock_guard<std::mutex> lock(mutex_);
    Result out;
    out.slip = slip;
    out.load = load;
    if (!(slip >= 0.0 && slip < 1.0) || !(std::isfinite(load) && load > 0.0)) {
      out.status = Status::InvalidInput;
      return out;
    }
    if (load != current_.load) {
      current_.load = load;
      has_previous_ = false;  // the predictor extrapolates along slip at one load
      has_rest_ = false;
      branch_end_ = INFINITY;
    }
    iterations_ = 0;
    evaluations_ = 0;
    flag_ = 0;  // the flag of this call's KINSOL solves only
    failure_ = "";
    std::array<double, 3> x{};
    Status status = Status::SolverFailure;
    const bool near = has_state_ && std::abs(slip - state_slip_) <= max_slip_step;  // one continuation step away
    if (near && has_previous_ && predict(slip, x) && newton(slip, x, x)) {
      status = Status::Converged;  // from the secant through the last two solutions
    } else if (near && newton(slip, state_, x)) {
      status = Status::Converged;
    } else if (!rest_state()) {
      status = rest_status_;
      failure_ = rest_failure_;
    } else if (slip <= max_slip_step && newton(slip, rest_, x, /*guarded=*/false)) {
      status = Status::Converged;  // the rest state is only a start: no solved state to stay near
    } else if (slip > branch_end_) {  // found before by continuation from the rest state at this load
      status = branch_end_status_;
      out.last_solved_slip = branch_end_;
    } else {
      status = continuation(slip, x, out.last_solved_slip);
      if (status == Status::NoEquilibrium || status == Status::SinksPastRadius) {
        branch_end_ = out.last_solved_slip;
        branch_end_status_ = status;
      }
    }
    out.kinsol_flag = flag_;
    out.iterations = iterations_;
    out.evaluations = evaluations_;
    out.status = status;
    if (status != Status::Converged) return out;
    has_previous_ = has_state_ && state_slip_ != slip;
    if (has_previous_) previous_ = state_, previous_slip_ = state_slip_;
    state_ = x;
    state_slip_ = slip;
    has_state_ = true;
    fill(out, x);
    return out;
  }

  /// As try_solve(), but throws: std::invalid_argument for bad input, NoEquilibriumError, SolverError.
  Result solve(double slip) { return solve(slip, wheel_.load); }
  Result solve(double slip, double load) {
    detail::require(slip >= 0.0 && slip < 1.0, "slip", slip, "in [0, 1)");
    detail::require_positive("load", load);
    Result r = try_solve(slip, load);
    raise_if_failed(r);
    return r;
  }

  /// Throws the error that matches a failed Result (nothing for a converged one).
  void raise_if_failed(const Result& r) const {
    char buf[160];
    switch (r.status) {
      case Status::Converged: return;
      case Status::InvalidInput:
        detail::require(r.slip >= 0.0 && r.slip < 1.0, "slip", r.slip, "in [0, 1)");
        detail::require_positive("load", r.load);
        return;
      case Status::NoEquilibrium:
        std::snprintf(buf, sizeof buf, "no equilibrium at slip %.6g: the equilibrium branch ends at slip %.6g "
                      "(the wheel cannot move without being pushed)", r.slip, r.last_solved_slip);
        throw NoEquilibriumError(NoEquilibriumReason::Fold, r.slip, r.last_solved_slip, buf);
      case Status::SinksPastRadius:
        std::snprintf(buf, sizeof buf, "no equilibrium at slip %.6g: the wheel sinks past its radius "
                      "(load %.6g N is more than the soil can carry above the axle)", r.slip, r.load);
        throw NoEquilibriumError(NoEquilibriumReason::SinksPastRadius, r.slip, r.last_solved_slip, buf);
      case Status::SolverFailure: {
        std::string message;  // copied under the lock: another thread's solve may be writing it
        {
          const std::lock_guard<std::mutex> lock(mutex_);
          message = *failure_ ? failure_ : *kinsol_.message() ? kinsol_.message() : "no KINSOL message";
        }
        throw SolverError(r.kinsol_flag, "solver did not converge at slip " + std::to_string(r.slip) + ": " + message);
      }
    }
  }

  /// KINSOL's message for the last error or warning of this Solver ("" if none).
  const char* last_message() const noexcept { return kinsol_.message(); }

  /// Forces and residuals at any trial state (theta_f, theta_r, Td) for slip i_d; for tests and diagnostics.
  /// Uses the wheel's load as constructed.
  ContactForces evaluate(double slip, double theta_f, double theta_r, double td) const {
    return evaluate_forces(wheel_, terrain_, options_, *rule_, slip, theta_f, theta_r, td);
  }

  /// Stresses of a converged Result on `points` angles evenly spaced from -theta_r to theta_f.
  Distribution distribution(const Result& r, int points = 101) const {
    if (!r.converged()) throw std::invalid_argument("distribution: the result did not converge");
    detail::require(points >= 2 && points <= 1000000, "points", points, "an integer in [2, 1000000]");
    Wheel w = wheel_;
    w.load = r.load;
    const ContactStress c(w, terrain_, options_, r.slip, r.theta_f, r.theta_r, r.td);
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
  template <class T>
  static const T& checked(const T& value) {
    validate(value);
    return value;
  }

  ContactForces forces(double slip, double theta_f, double theta_r, double td) const {
    return evaluate_forces(current_, terrain_, options_, *rule_, slip, theta_f, theta_r, td);
  }

  using Dual3 = detail::Dual<3>;

  /// Forces at the state x = (theta_f, theta_r, Td/W): those of KINSOL's last evaluation when it was at this
  /// very point (it is, at a converged iterate), else computed.
  ContactForces forces_at(double slip, const std::array<double, 3>& x) const {
    if (has_last_forces_ && slip == slip_ && x == last_forces_at_) return last_forces_;
    return forces(slip, x[0], x[1], x[2] * current_.load);
  }

  /// Residuals and their exact Jacobian in one dual-number pass; the Jacobian is kept for jacobian_callback,
  /// which KINSOL calls at the point it has just evaluated. Returns false outside the physical domain.
  bool evaluate_with_jacobian(const double* x, double* f) noexcept {
    ++evaluations_;
    const BasicContactForces<Dual3> r = detail::evaluate_forces<Dual3>(
        current_, terrain_, options_, *rule_, slip_, Dual3::variable(x[0], 0), Dual3::variable(x[1], 1),
        Dual3::variable(x[2], 2) * current_.load);
    last_domain_ = r.domain;
    if (r.domain != Domain::Inside) return false;
    last_forces_ = detail::values_of(r);
    last_forces_at_ = {x[0], x[1], x[2]};
    has_last_forces_ = true;
    for (int i = 0; i < 3; ++i) {
      if (f) f[i] = r.residual[i].v;
      jacobian_[i] = r.residual[i].g;
      jacobian_at_[i] = x[i];
    }
    jacobian_valid_ = true;
    return true;
  }

  static int residual_callback(N_Vector u, N_Vector fu, void* self) {
    // recoverable (1) outside the domain: KINSOL shortens the step
    return static_cast<Solver*>(self)->evaluate_with_jacobian(N_VGetArrayPointer(u), N_VGetArrayPointer(fu)) ? 0 : 1;
  }

  static int jacobian_callback(N_Vector u, N_Vector, SUNMatrix jac, void* self_ptr, N_Vector, N_Vector) {
    auto* self = static_cast<Solver*>(self_ptr);
    const double* x = N_VGetArrayPointer(u);
    const bool cached = self->jacobian_valid_ && std::equal(x, x + 3, self->jacobian_at_.begin());
    if (!cached && !self->evaluate_with_jacobian(x, nullptr)) return 1;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) SM_ELEMENT_D(jac, i, j) = self->jacobian_[i][j];
    return 0;
  }

  /// Secant predictor along slip from the last two solutions; false unless slip is within two of their steps.
  bool predict(double slip, std::array<double, 3>& x) const noexcept {
    const double step = state_slip_ - previous_slip_;
    if (!(std::abs(slip - state_slip_) <= 2.0 * std::abs(step))) return false;
    const double r = (slip - state_slip_) / step;
    for (int i = 0; i < 3; ++i) x[i] = state_[i] + r * (state_[i] - previous_[i]);
    return true;
  }

  /// One KINSOL solve at `slip` from x0 = (theta_f, theta_r, Td/W); true if it converged inside the domain.
  bool newton(double slip, const std::array<double, 3>& x0, std::array<double, 3>& x, bool guarded = true) noexcept {
    const std::array<double, 3> start = x0;  // x0 may be x
    slip_ = slip;
    jacobian_valid_ = false;
    has_last_forces_ = false;
    double* u = kinsol_.u();
    std::copy(start.begin(), start.end(), u);
    flag_ = kinsol_.solve();
    long int nni = 0;
    KINGetNumNonlinSolvIters(kinsol_.mem(), &nni);
    iterations_ += static_cast<int>(nni);
    if (flag_ < 0) return false;
    std::copy(u, u + 3, x.begin());
    const ContactForces r = forces_at(slip, x);
    if (r.domain != Domain::Inside || !(std::abs(r.ed) < current_.radius)) return false;
    for (int i = 0; guarded && i < 3; ++i)  // a larger change means Newton left the start's branch for another root
      if (!(std::abs(x[i] - start[i]) <= max_change[i])) return false;
    double worst = 0.0;
    for (double v : r.residual) worst = std::max(worst, std::abs(v));
    return worst <= 10.0 * numerics_.tolerance;  // KIN_STEP_LT_STPTOL can stop short of the tolerance
  }

  /// The rest state of the flow chart (i_d = 0, alpha = 0): theta_r from the exit condition for each theta_f,
  /// theta_f from the vertical balance, both by bracketed root finding. Cached until the load changes.
  bool rest_state() noexcept {
    if (has_rest_) return rest_status_ == Status::Converged;
    has_rest_ = true;
    constexpr double half_pi = 0.5 * M_PI, tiny = 1e-9;
    auto theta_r_for = [&](double theta_f) -> double {
      auto exit = [&](double tr) {
        return ContactStress(current_, terrain_, options_, 0.0, theta_f, tr, 0.0).exit_residual();
      };
      const double lo = std::max(-ContactStress(current_, terrain_, options_, 0.0, theta_f, 0.0, 0.0).theta_switch(),
                                 -theta_f) + tiny;
      const double hi = half_pi - tiny;
      const double flo = exit(lo), fhi = exit(hi);
      if (!(flo > 0.0) || !(fhi < 0.0)) return NAN;
      return detail::illinois(exit, lo, hi, flo, fhi, 1e-13);
    };
    bool no_exit = false;  // at the last theta_f tried, no exit angle below pi/2 closes the unloading curve
    auto vertical = [&](double theta_f) -> double {
      const double theta_r = theta_r_for(theta_f);
      no_exit = std::isnan(theta_r);
      const ContactForces f = forces(0.0, theta_f, theta_r, 0.0);
      evaluations_++;
      return f.domain == Domain::Inside ? f.residual[0] : NAN;
    };
    // bracket the vertical balance from Bekker's rigid-wheel sinkage z0 = (3W / ((3 - n) B k sqrt(2R)))^(2/(2n+1))
    // (front contact only, so somewhat deeper than this model's), stepping by 0.8x or 1.25x: 2-3 evaluations
    // instead of 7. A function of the inputs only, so results do not depend on the call history. The grid of
    // shallow-to-deep contacts stays as the fallback.
    double lo = NAN, flo = NAN, hi = NAN, fhi = NAN;
    {
      const double R = current_.radius, B = current_.width, n = terrain_.n1, k = terrain_.kc1 / B + terrain_.kphi1;
      const double z0 = std::pow(3.0 * current_.load / ((3.0 - n) * B * k * std::sqrt(2.0 * R)), 2.0 / (2.0 * n + 1.0));
      double a = z0 < R ? 0.85 * std::acos(1.0 - z0 / R) : 1.0, fa = vertical(a);
      for (int it = 0; it < 8 && std::isfinite(fa); ++it) {
        const double b = fa > 0.0 ? 0.8 * a : std::min(1.25 * a, half_pi - 1e-6), fb = vertical(b);
        if (!std::isfinite(fb)) break;
        if ((fa > 0.0) != (fb > 0.0)) {
          if (fa < 0.0) lo = a, flo = fa, hi = b, fhi = fb;
          else lo = b, flo = fb, hi = a, fhi = fa;
          break;
        }
        a = b, fa = fb;
      }
    }
    if (!(flo < 0.0) || !(fhi > 0.0)) {
      constexpr std::array<double, 9> grid{{1e-4, 0.05, 0.1, 0.2, 0.35, 0.6, 0.9, 1.25, half_pi - 1e-6}};
      lo = grid[0], flo = vertical(lo), hi = lo, fhi = flo;
      for (std::size_t k = 1; k < grid.size() && !(fhi > 0.0) && !std::isnan(fhi); ++k) {
        lo = hi, flo = fhi;
        hi = grid[k], fhi = vertical(hi);
      }
    }
    if (!(flo < 0.0) || !(fhi > 0.0)) {  // at theta_f -> pi/2 the soil still cannot carry the load, or no state
      rest_status_ = fhi <= 0.0 ? Status::SinksPastRadius : Status::SolverFailure;
      rest_failure_ = no_exit ? no_exit_message : "no rest state (slip 0, alpha 0): the vertical balance has no root";
      return false;
    }
    const double tf = detail::illinois(vertical, lo, hi, flo, fhi, 1e-10);
    rest_ = {tf, theta_r_for(tf), 0.0};
    rest_status_ = std::isfinite(rest_[1]) ? Status::Converged : Status::SolverFailure;
    if (rest_status_ != Status::Converged) rest_failure_ = no_exit_message;
    return rest_status_ == Status::Converged;
  }

  /// Continuation in slip from the rest state; the branch ending before `slip` means no equilibrium.
  Status continuation(double slip, std::array<double, 3>& x, double& last_solved) noexcept {
    std::array<double, 3> at = rest_;
    double done = -1.0, step = 0.05;
    constexpr double min_step = 1e-4;
    constexpr int max_attempts = 100;  // bounds the work: at most 100 Newton solves of max_iterations each
    for (int attempt = 0; done < slip; ++attempt) {
      if (attempt == max_attempts) {  // still on the branch, but too slowly to follow it
        last_solved = done < 0.0 ? NAN : done;
        return Status::SolverFailure;
      }
      const double target = done < 0.0 ? 0.0 : std::min(slip, done + step);
      if (newton(target, at, x, /*guarded=*/done >= 0.0)) {  // the rest state is only a start
        at = x;
        done = target;
        step = std::min(1.5 * step, max_slip_step);
      } else if (done < 0.0 || (step *= 0.5) < min_step) {
        last_solved = done < 0.0 ? NAN : done;
        if (last_domain_ == Domain::SinksPastRadius) return Status::SinksPastRadius;
        return done < 0.0 ? Status::SolverFailure : Status::NoEquilibrium;
      }
    }
    return Status::Converged;
  }

  /// Every output of Result from a converged state.
  void fill(Result& out, const std::array<double, 3>& x) const {
    const double R = current_.radius, slip = out.slip, td = x[2] * current_.load;
    const ContactForces f = forces_at(slip, x);
    const ContactStress c(current_, terrain_, options_, slip, x[0], x[1], td);
    out.theta_f = x[0];
    out.theta_r = x[1];
    out.theta_switch = c.theta_switch();
    out.td = td;
    out.alpha = c.alpha();
    out.qd = f.torque;
    out.driving_force = f.torque / R;
    out.lcd = f.compaction;
    out.s0 = f.s0;
    out.u0 = f.u0;
    out.ss = f.slip_sinkage;
    out.s = f.sinkage;
    out.ed0 = f.ed0;
    out.ed = f.ed;
    out.ld = f.ld;
    out.theta_ed = f.theta_ed;
    out.contact_length = c.contact_length();
    out.residual = f.residual;
    const double omega = current_.peripheral_speed / R;
    out.speed = current_.peripheral_speed * (1.0 - slip);  // eq. 2
    out.e1 = f.torque * omega;                           // eq. 39
    out.e2 = f.compaction * out.speed;                   // eq. 40
    out.e3 = f.torque * omega * slip;                    // eq. 41
    out.e4 = td * out.speed;                             // eq. 42
    out.energy_residual = out.e1 - out.e2 - out.e3 - out.e4;
    out.efficiency = td * R * (1.0 - slip) / f.torque;   // eq. 43
    // largest normal stress: the best of a uniform scan, refined by golden section between its neighbours
    constexpr int scan = 32;
    const double lo = -x[1], h = (x[0] + x[1]) / scan;
    int best = 0;
    double best_sigma = -1.0;
    for (int k = 0; k <= scan; ++k) {
      const double sigma = c.stresses(lo + h * k).sigma;
      if (sigma > best_sigma) best_sigma = sigma, best = k;
    }
    const double a = lo + h * std::max(best - 1, 0), b = lo + h * std::min(best + 1, scan);
    out.theta_n = detail::golden_max([&](double th) { return c.stresses(th).sigma; }, a, b, 80, 1e-9);
    out.sigma_max = c.stresses(out.theta_n).sigma;
  }

  mutable std::mutex mutex_;  // serialises calls on one Solver
  Wheel wheel_;               // as constructed
  Wheel current_;             // with the load of the current solve
  Terrain terrain_;
  ModelOptions options_;
  NumericalOptions numerics_;
  const QuadratureRule* rule_;
  detail::Kinsol kinsol_;
  double slip_ = 0.0;
  /// Largest change of theta_f, theta_r [rad] and Td/W that one Newton solve may make from a solved state, and the
  /// largest slip step from one: the continuation's. Farther, Newton can land on another root of the same equations
  /// (e.g. a deep contact where the branch's entry angle tends to 0); the solve continues in slip instead.
  static constexpr std::array<double, 3> max_change{{0.05, 0.05, 0.1}};
  static constexpr double max_slip_step = 0.05;
  std::array<double, 3> state_{}, rest_{}, previous_{};
  double state_slip_ = 0.0, previous_slip_ = 0.0;
  bool has_previous_ = false;
  bool has_state_ = false, has_rest_ = false;
  bool has_last_forces_ = false;  // last_forces_: values of the last in-domain evaluation, at last_forces_at_
  std::array<double, 3> last_forces_at_{};
  ContactForces last_forces_;
  bool jacobian_valid_ = false;     // jacobian_ belongs to jacobian_at_
  std::array<double, 3> jacobian_at_{};
  std::array<std::array<double, 3>, 3> jacobian_{};
  Status rest_status_ = Status::SolverFailure;
  static constexpr const char* no_exit_message =
      "no rest state (slip 0, alpha 0): the unloading curve (kc2, kphi2, n2) does not bring the stress back to 0 "
      "before the exit angle reaches pi/2";
  const char* rest_failure_ = "";  // why the rest state does not exist
  const char* failure_ = "";       // why the last solve failed when KINSOL did not say
  double branch_end_ = INFINITY;  // largest slip the continuation from rest reached before the branch ended
  Status branch_end_status_ = Status::NoEquilibrium;
  Domain last_domain_ = Domain::Inside;
  int flag_ = 0, iterations_ = 0, evaluations_ = 0;
};

}  // namespace terrawheel
