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

#include "terrawheel/detail/dual.hpp"
#include "terrawheel/detail/search.hpp"
#include "terrawheel/errors.hpp"
#include "terrawheel/forces.hpp"
#include "terrawheel/motion.hpp"
#include "terrawheel/results.hpp"
#include "terrawheel/solver.hpp"

#include "kinsol.hpp"

namespace terrawheel {

namespace detail {

using Vec3 = std::array<double, 3>;

/// One state of the branch: slip, x = (theta_f, theta_r, Td/W), its tangent dx/d(slip), and the depth s0 + s_s of
/// the rim's lowest point with its derivative along the branch (for the end where the wheel sinks to its axle).
struct BranchPoint {
  double slip = NAN;
  Vec3 x{}, dx{};
  double depth = NAN, ddepth = NAN;
  Eigen::Matrix3d fx = Eigen::Matrix3d::Zero();  ///< dF/dx there: the first Jacobian of a corrector from it
};

/// One half of the equilibrium branch at one (load, reference speed), as far as it has been followed: fixed storage,
/// no allocation. Its parameter is |slip| (slip = dir |slip|): points are in increasing |slip| from the slip-0
/// state; the end, once located, answers every larger |slip| at once. Point slips and tangents are in |slip|.
struct Branch {
  static constexpr int capacity = 96;
  double dir = 1.0;  ///< +1: the driving half (slip >= 0); -1: the braking half (slip <= 0)
  double load = NAN, speed = NAN;
  Status start = Status::SolverFailure;  ///< Converged when the branch exists (a state at slip 0 was found)
  const char* start_reason = "";
  double sign = 0.0;                     ///< sign of det(dF/dx) along the branch
  int count = 0;
  std::array<BranchPoint, capacity> points{};
  double step = 0.02;                    ///< the next continuation step in slip
  Status end = Status::Converged;        ///< how the branch ends; Converged while not located
  double end_slip = INFINITY;
  Vec3 end_state{{NAN, NAN, NAN}};
  bool at(double l, double v) const noexcept { return load == l && speed == v; }
};

/// Both halves of the branch through slip 0 (their first points are the same state, with the one-sided
/// tangents).
struct Branches {
  std::array<Branch, 2> half{{Branch{}, braking_half()}};
  static Branch braking_half() noexcept {
    Branch b;
    b.dir = -1.0;
    return b;
  }
};

/// The predictor at `slip` from two states a, b of one (load, speed) with their tangents in slip, `from` being one
/// of them: the cubic through both (Hermite; its error falls as h^4 where the tangent's falls as h^2), with dF/dx
/// linear in slip between theirs, where the cubic stays within half the tangent's step of the tangent's prediction
/// xt from `from`; else xt itself with dF/dx at `from` (near a fold the cubic extrapolates the steepening too far).
inline void predict(const BranchPoint& a, const BranchPoint& b, const BranchPoint& from, double slip, Vec3& xp,
                    Vec3& xt, Eigen::Matrix3d& fx) noexcept {
  const double h = b.slip - a.slip, t = (slip - a.slip) / h, t2 = t * t, t3 = t2 * t;
  const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0, h10 = t3 - 2.0 * t2 + t, h01 = 3.0 * t2 - 2.0 * t3, h11 = t3 - t2;
  double step = 0.0, apart = 0.0;
  for (int k = 0; k < 3; ++k) {
    xt[k] = from.x[k] + from.dx[k] * (slip - from.slip);
    xp[k] = h00 * a.x[k] + h10 * h * a.dx[k] + h01 * b.x[k] + h11 * h * b.dx[k];
    step = std::max(step, std::abs(xt[k] - from.x[k]));
    apart = std::max(apart, std::abs(xp[k] - xt[k]));
  }
  if (apart <= 0.5 * step) {
    fx = a.fx + (b.fx - a.fx) * t;
  } else {
    xp = xt;
    fx = from.fx;
  }
}

/// The previous solution of a Solver with its tangent dx/dp, p = (slip, load, speed): the warm start of the next;
/// and the solution before it where that had the same load and speed (the cubic predictor in slip).
struct WarmStart {
  bool valid = false;
  OperatingPoint op{};
  Vec3 x{};
  std::array<Vec3, 3> dxdp{};  ///< dxdp[j][k] = d x_k / d p_j
  Eigen::Matrix3d fx = Eigen::Matrix3d::Zero();  ///< dF/dx at x
  double sign = 0.0;
  bool has_before = false;
  BranchPoint before;  ///< the solution before, at op.load and op.speed and another slip
  BranchPoint last() const noexcept { return {op.slip, x, dxdp[0], NAN, NAN, fx}; }
};

/// The linear model of the equilibrium at a state: residuals F, dF/dx, dF/dp, and the forces in dual numbers with
/// gradient components (x, p): N = 6 for the operating point, 21 with the terrain constants.
template <int N>
struct Linearisation {
  static constexpr int parameters = N - 3;
  Eigen::Matrix3d fx;
  Eigen::Matrix<double, 3, parameters> fp;
  Eigen::Matrix<double, 3, parameters> dxdp;  ///< -fx^-1 fp
  BasicContactForces<Dual<N>> forces;
  Dual<N> td;
  bool ok = false;
};

}  // namespace detail

namespace engine {

/// Solves the driven-wheel equilibrium of one wheel on one terrain. Construct once (per wheel, per thread), then
/// call try_solve() or solve() at each operating point (slip, load, peripheral speed).
class Solver {
 public:
  explicit Solver(const Problem& problem)
      : pb_(checked(problem)), rule_(&smoothed_gauss_legendre(problem.numerics.quadrature_nodes)),
        newton_(3, &Solver::residual3, &Solver::jacobian3, this, problem.numerics.tolerance, max_newton_step),
        arclength_(4, &Solver::residual4, &Solver::jacobian4, this, problem.numerics.tolerance, max_newton_step) {}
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
    half_ = &branches_.half[0];
    tracked_ = TrackedEnd{};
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
    half_ = &branches_.half[0];
    warm_.valid = false;
    tracked_ = TrackedEnd{};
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
  using Dual3 = detail::Dual<3>;

  /// Largest scaled Newton step (KINSOL), largest and smallest continuation steps in slip, and the warm-start
  /// reach: beyond it a call goes through the branch instead of starting from the previous solution.
  static constexpr double max_newton_step = 0.25, max_step = 0.05, min_step = 1e-9;
  static constexpr double warm_slip_reach = 0.05, warm_relative_reach = 0.25;
  static constexpr int corrector_iterations = 8;
  static constexpr double jacobian_reuse = 0.1;
  static constexpr double max_correction = 0.05;
  /// The ends are located where Td/W = -1 + margin, depth = R (1 - margin), theta_f = min_entry_angle.
  static constexpr double end_margin = 1e-12;

  template <class T>
  static const T& checked(const T& value) {
    validate(value);
    return value;
  }

  static const char* invalid(const OperatingPoint& op) noexcept {
    if (!(op.slip >= -1.0 && op.slip < 1.0)) return "slip must be in [-1, 1)";
    if (!(std::isfinite(op.load) && op.load > 0.0)) return "load must be finite and > 0";
    if (!(std::isfinite(op.speed) && op.speed > 0.0)) return "peripheral_speed must be finite and > 0";
    return nullptr;
  }

  // ---- evaluations ---------------------------------------------------------------------------------------------

  bool out_of_work() const noexcept { return work_.cost >= pb_.numerics.max_evaluations; }
  /// One evaluation of the residuals: a dual-number pass costs 1 of the work bound, one in doubles a third.
  void count(bool dual) noexcept {
    ++work_.evaluations;
    work_.cost += dual ? 1.0 : 1.0 / 3.0;
  }

  /// Residuals at x = (theta_f, theta_r, Td/W), in doubles. False outside the physical domain.
  bool evaluate3(const double* x, double* f) noexcept {
    count(false);
    const ContactForces r = detail::evaluate_forces<double, double>(pb_.wheel, ws_.op, pb_.terrain, pb_.options,
                                                                    *rule_, x[0], x[1], x[2] * ws_.op.load);
    ws_.domain = r.domain;
    if (r.domain != Domain::Inside) return false;
    for (int i = 0; i < 3; ++i) f[i] = r.residual[i];
    return true;
  }

  /// dF/dx at x in one Dual<3> pass (the same residual values as evaluate3). False outside the domain.
  bool jacobian_at(const double* x) noexcept {
    count(true);
    const BasicContactForces<Dual3> r = detail::evaluate_forces<Dual3, double>(
        pb_.wheel, ws_.op, pb_.terrain, pb_.options, *rule_, Dual3::variable(x[0], 0), Dual3::variable(x[1], 1),
        Dual3::variable(x[2], 2) * ws_.op.load);
    if (r.domain != Domain::Inside) return false;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) ws_.jacobian(i, j) = r.residual[i].g[j];
    ws_.has_jacobian = true;
    return true;
  }

  /// Where the next iterate is predicted to converge, its residuals come from linearised(): that pass gives the
  /// same values as evaluate3 and the linearisation the solution needs anyway, so a converged corrector ends with
  /// no evaluation in doubles that the dual-number pass repeats.
  static int residual3(N_Vector u, N_Vector fu, void* self_ptr) {
    auto* self = static_cast<Solver*>(self_ptr);
    if (self->out_of_work()) return -1;  // unrecoverable: the work bound of this call is reached
    const double* x = N_VGetArrayPointer(u);
    double* f = N_VGetArrayPointer(fu);
    if (!self->ws_.last_expected) return self->evaluate3(x, f) ? 0 : 1;  // 1: KINSOL shortens the step
    self->ws_.dual_tried = true;
    const detail::Linearisation<6>& lin = self->linearised(self->ws_.op, {x[0], x[1], x[2]});
    self->ws_.domain = lin.forces.domain;
    if (lin.forces.domain != Domain::Inside) return 1;
    for (int i = 0; i < 3; ++i) f[i] = lin.forces.residual[i].v;
    return 0;
  }

  /// KINSOL asks at every iteration (KINSetMaxSetupCalls 1). The corrector's Jacobian, seeded with dF/dx at the
  /// state it predicts from, is kept with Broyden's update by the last step while each iteration divides the
  /// residual by 1 / jacobian_reuse or more, and evaluated afresh at the iterate otherwise: Newton's convergence
  /// at the cost of residuals in doubles.
  static int jacobian3(N_Vector u_vec, N_Vector fu, SUNMatrix jac, void* self_ptr, N_Vector, N_Vector) {
    auto* self = static_cast<Solver*>(self_ptr);
    Workspace& ws = self->ws_;
    const Eigen::Map<const Eigen::Vector3d> u(N_VGetArrayPointer(u_vec)), f(N_VGetArrayPointer(fu));
    const double norm = f.cwiseAbs().maxCoeff();
    if (self->is_linearised(ws.op, {u[0], u[1], u[2]})) {
      ws.jacobian = self->lin_.fx;  // this iterate was evaluated by linearised(): its exact dF/dx
      ws.has_jacobian = true;
    } else if (!ws.exact && ws.has_jacobian && norm <= jacobian_reuse * ws.last_norm) {
      const Eigen::Vector3d s = u - ws.last_u;
      const double ss = s.squaredNorm();
      if (ss > 0.0 && ws.last_norm < INFINITY) ws.jacobian += (f - ws.last_f - ws.jacobian * s) * (s.transpose() / ss);
    } else if (!self->jacobian_at(u.data())) {
      return 1;
    }
    // the next iterate is expected to converge if the residual falling by the same factor again (linear
    // convergence, the least the kept Jacobian gives) brings it near the tolerance: Broyden's update does better
    // (once per corrector: where the residuals stall at their rounding floor every iteration would be predicted so)
    ws.last_expected = !ws.dual_tried && ws.last_norm < INFINITY &&
                       norm * (norm / ws.last_norm) <= 4.0 * self->pb_.numerics.tolerance;
    ws.last_norm = norm;
    ws.last_u = u;
    ws.last_f = f;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) SM_ELEMENT_D(jac, i, j) = ws.jacobian(i, j);
    return 0;
  }

  bool is_linearised(const OperatingPoint& op, const Vec3& x) const noexcept {
    // slip -0.0 is not +0.0: the braked side's one-sided derivatives (speed_ratios)
    return lin_valid_ && lin_x_ == x && lin_op_.slip == op.slip && braking(lin_op_.slip) == braking(op.slip) &&
           lin_op_.load == op.load && lin_op_.speed == op.speed;
  }
  /// linearise<6> at (op, x), kept for the rest of the call: correct() checks the solution with it, and the
  /// branch point or the Result at that solution is made from it.
  const detail::Linearisation<6>& linearised(const OperatingPoint& op, const Vec3& x) noexcept {
    if (!is_linearised(op, x)) {
      lin_ = linearise<6>(op, x);
      lin_op_ = op, lin_x_ = x, lin_valid_ = true;
    }
    return lin_;
  }

  /// The forces in Dual<N> at x and the operating point, gradients with respect to (x, slip, load, speed[, the 15
  /// terrain constants]), and dx/dp by the implicit function theorem.
  template <int N>
  detail::Linearisation<N> linearise(const OperatingPoint& op, const Vec3& x) noexcept {
    using D = detail::Dual<N>;
    count(true);
    detail::Linearisation<N> lin;
    const BasicOperatingPoint<D> dop{D::variable(op.slip, 3), D::variable(op.load, 4), D::variable(op.speed, 5)};
    BasicTerrain<D> t;
    for (int k = 0; k < terrain_constant_count; ++k) {
      const double v = pb_.terrain.*terrain_constants<double>[k];
      t.*terrain_constants<D>[k] = 6 + k < N ? D::variable(v, 6 + k) : D(v);
    }
    t.rate_speed_min = pb_.terrain.rate_speed_min;
    t.rate_speed_max = pb_.terrain.rate_speed_max;
    lin.td = D::variable(x[2], 2) * dop.load;
    lin.forces = detail::evaluate_forces<D, D>(pb_.wheel, dop, t, pb_.options, *rule_, D::variable(x[0], 0),
                                               D::variable(x[1], 1), lin.td);
    if (lin.forces.domain != Domain::Inside) return lin;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) lin.fx(i, j) = lin.forces.residual[i].g[j];
      for (int j = 0; j < N - 3; ++j) lin.fp(i, j) = lin.forces.residual[i].g[3 + j];
    }
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(lin.fx);
    lin.dxdp = -lu.solve(lin.fp);
    lin.ok = lin.dxdp.allFinite();
    return lin;
  }

  /// Depth s0 + s_s of the rim's lowest point and its total derivative along the branch (in its parameter
  /// |slip|: `dir` = d slip / d|slip|).
  template <int N>
  static void depth_along(const detail::Linearisation<N>& lin, double dir, detail::BranchPoint& p) noexcept {
    const auto depth = lin.forces.s0 + lin.forces.slip_sinkage;
    p.depth = depth.v;
    p.ddepth = depth.g[3] * dir;
    for (int k = 0; k < 3; ++k) p.ddepth += depth.g[k] * lin.dxdp(k, 0) * dir;
  }

  // ---- correctors ----------------------------------------------------------------------------------------------

  /// KINSOL from the predictor xp at op. Accepts the solution only on the branch it was predicted from: inside the
  /// domain with theta_f above min_entry_angle, no farther from xp than half the predicted step or
  /// max_correction (reach / 1)^min(c2, 1), reach being the step as a fraction of the largest (near slip 0 the slip
  /// sinkage grows as slip^c2, faster than any tangent when c2 < 1), and with
  /// det(dF/dx) of the branch's sign (it changes sign at a fold: beyond it lies the other half of the fold).
  /// reach = INFINITY (the first solve, from the rest state) leaves the correction unbounded.
  /// xt: the tangent's prediction where xp is a cubic's (predict()); the step that bounds the correction is then
  /// xt's, so that a cubic's curvature does not widen the bound.
  bool correct(const OperatingPoint& op, const Vec3& xp, const Vec3& from, double sign, double reach, Vec3& x,
               const Eigen::Matrix3d* seed, int iterations = corrector_iterations,
               const Vec3* xt = nullptr) noexcept {
    // the kept Jacobian first; where that fails (near a fold it may converge too slowly, or elsewhere), exact
    // Newton from the same predictor; not where the kept Jacobian met a root far beyond the distance bound (a step
    // too long for its predictor, e.g. the first from slip 0: Newton meets the same root; a shorter step is next)
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (attempt > 0 && out_of_work()) return false;
      switch (correct_once(op, xp, from, sign, reach, x, attempt == 0 ? seed : nullptr, attempt > 0, iterations,
                           xt ? *xt : xp)) {
        case Correction::Accepted: return true;
        case Correction::FarBeyond: return false;
        case Correction::Rejected: break;
      }
    }
    return false;
  }

  /// Rejected: no root, or one off the branch; FarBeyond: a root at more than twice the distance bound.
  enum class Correction { Accepted, Rejected, FarBeyond };
  Correction correct_once(const OperatingPoint& op, const Vec3& xp, const Vec3& from, double sign, double reach,
                          Vec3& x, const Eigen::Matrix3d* seed, bool exact, int iterations,
                          const Vec3& xt) noexcept {
    ws_.op = op;
    ws_.exact = exact;
    ws_.has_jacobian = seed;
    if (seed) ws_.jacobian = *seed;
    ws_.last_norm = INFINITY;
    ws_.last_expected = false;
    ws_.dual_tried = false;
    double* u = newton_.u();
    std::copy(xp.begin(), xp.end(), u);
    work_.flag = newton_.solve(iterations, work_.iterations);
    // the line search finds no decrease where the residual is already within tolerance but not 100 times below
    // it (KINSOL's test of a first guess): converged, as at a state solved before
    double f[3];
    if (work_.flag == KIN_LINESEARCH_NONCONV && !out_of_work() && evaluate3(u, f) &&
        std::max({std::abs(f[0]), std::abs(f[1]), std::abs(f[2])}) <= pb_.numerics.tolerance)
      work_.flag = KIN_SUCCESS;
    if (work_.flag < 0) return Correction::Rejected;
    std::copy(u, u + 3, x.begin());
    if (!(x[0] >= min_entry_angle)) return Correction::Rejected;
    double step = 0.0, change = 0.0;
    for (int k = 0; k < 3; ++k) {
      step = std::max(step, std::abs(xt[k] - from[k]));
      change = std::max(change, std::abs(x[k] - xp[k]));
    }
    // the bound on the correction scales with the step as the branch near slip 0 does (slip^c2)
    const double floor = max_correction * std::pow(std::min(reach, 1.0), std::min(pb_.terrain.c2, 1.0));
    const double bound = std::max({floor, 0.5 * step, 1e-9});
    if (std::isfinite(reach) && !(change <= bound))
      return change > 2.0 * bound ? Correction::FarBeyond : Correction::Rejected;
    const detail::Linearisation<6>& lin = linearised(op, x);
    if (lin.forces.domain != Domain::Inside || !(std::abs(lin.forces.ed.v) < pb_.wheel.radius))
      return Correction::Rejected;
    return sign == 0.0 || lin.fx.determinant() * sign > 0.0 ? Correction::Accepted : Correction::Rejected;
  }

  // ---- the branch ----------------------------------------------------------------------------------------------

  /// The rest state of the flow chart (i_d = 0, alpha = 0) at the branch's load and speed: theta_r from the exit
  /// condition for each theta_f, theta_f from the vertical balance, both by bracketed root finding.
  bool rest_state(Vec3& rest) noexcept {
    const OperatingPoint op = op_at(0.0);
    constexpr double half_pi = 0.5 * M_PI, tiny = 1e-9;
    auto theta_r_for = [&](double theta_f) -> double {
      auto exit = [&](double tr) {
        return ContactStress(pb_.wheel, op, pb_.terrain, pb_.options, theta_f, tr, 0.0).exit_residual();
      };
      const double sw = ContactStress(pb_.wheel, op, pb_.terrain, pb_.options, theta_f, 0.0, 0.0).theta_switch();
      const double lo = std::max(-sw, -theta_f) + tiny;
      double hi = half_pi - tiny, flo = exit(lo), fhi = exit(hi);
      if (std::isnan(fhi) && std::isfinite(flo)) {  // the stress state ends before pi/2 (at the exit: stress.hpp)
        double in = lo;
        for (int it = 0; it < 60 && hi - in > 1e-12; ++it) {
          const double mid = 0.5 * (in + hi);
          (std::isnan(exit(mid)) ? hi : in) = mid;
        }
        hi = in, fhi = exit(hi);
      }
      if (!(flo > 0.0) || !(fhi < 0.0)) return NAN;
      return detail::illinois(exit, lo, hi, flo, fhi, 1e-13);
    };
    bool no_exit = false;  // at the last theta_f tried, no exit angle below pi/2 closes the unloading curve
    auto vertical = [&](double theta_f) -> double {
      const double theta_r = theta_r_for(theta_f);
      no_exit = std::isnan(theta_r);
      count(false);
      const ContactForces f = evaluate(op, theta_f, theta_r, 0.0);
      return f.domain == Domain::Inside ? f.residual[0] : NAN;
    };
    // bracket the vertical balance from Bekker's rigid-wheel sinkage z0 = (3W / ((3 - n) B k sqrt(2R)))^(2/(2n+1))
    // (front contact only, so somewhat deeper than this model's), stepping by 0.8x or 1.25x; a grid of shallow to
    // deep contacts is the fallback.
    double lo = NAN, flo = NAN, hi = NAN, fhi = NAN;
    {
      const double R = pb_.wheel.radius, B = pb_.wheel.width, n = pb_.terrain.n1;
      const double k = pb_.terrain.kc1 / B + pb_.terrain.kphi1;
      const double z0 = std::pow(3.0 * op.load / ((3.0 - n) * B * k * std::sqrt(2.0 * R)), 2.0 / (2.0 * n + 1.0));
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
      if (fhi <= 0.0) {
        half_->start = Status::SinksPastRadius;
        half_->start_reason = "the wheel sinks to its axle at rest: the soil cannot carry the load";
      } else {
        half_->start = Status::NoRestState;
        half_->start_reason = no_exit ? no_exit_message : "no rest state (slip 0, alpha 0): the vertical balance "
                                                           "has no root";
      }
      return false;
    }
    const double tf = detail::illinois(vertical, lo, hi, flo, fhi, 1e-10);
    rest = {tf, theta_r_for(tf), 0.0};
    if (std::isfinite(rest[1])) return true;
    half_->start = Status::NoRestState;
    half_->start_reason = no_exit_message;
    return false;
  }

  /// Starts both halves of the branch at (load, speed): the driving half from the rest state (start_driving), the
  /// braking half at the same slip-0 state with the tangent of slip -> 0- (slip -0.0 takes the braked side's
  /// kinematics, speed_ratios). Leaves the half of `dir` current.
  void start_branch(double load, double speed, double dir) noexcept {
    branches_ = detail::Branches{};
    half_ = &branches_.half[0];
    start_driving(load, speed);
    detail::Branch& back = branches_.half[1];
    back.load = load, back.speed = speed;
    back.start = half_->start, back.start_reason = half_->start_reason, back.sign = half_->sign;
    if (half_->start == Status::Converged) {
      const Vec3 x = half_->points[0].x;
      half_ = &back;
      detail::BranchPoint p;
      if (make_point(0.0, x, p)) {
        push(p);
      } else {
        back.start = Status::SolverFailure;
        back.start_reason = "the Jacobian is singular at slip 0";
      }
    }
    half_ = &branches_.half[dir > 0.0 ? 0 : 1];
  }

  /// The driving half: the rest state, then Newton from it at slip 0 (the rest state is only a start: at slip 0
  /// the equilibrium has alpha != 0).
  void start_driving(double load, double speed) noexcept {
    half_->load = load;
    half_->speed = speed;
    half_->start_reason = "";
    Vec3 rest{}, x{};
    if (!rest_state(rest)) return;
    if (!correct({0.0, load, speed}, rest, rest, 0.0, INFINITY, x, nullptr, pb_.numerics.max_iterations) &&
        !(work_.flag >= 0 && x[0] >= min_entry_angle) && !rest_homotopy(rest, x))
      return;
    detail::BranchPoint p;
    if (!make_point(0.0, x, p)) {
      half_->start = Status::SolverFailure;
      half_->start_reason = "the Jacobian is singular at slip 0";
      return;
    }
    half_->sign = p.fx.determinant() > 0.0 ? 1.0 : -1.0;
    half_->start = Status::Converged;
    push(p);
  }

  /// The slip-0 equilibrium connected to the rest state, where Newton from the rest state does not reach it: the
  /// homotopy Td = h Td_model (eq. 35), h from 0 (the rest state: Td = 0, alpha = 0) to 1, in steps of h by Newton
  /// with the exact Jacobian (at most numerics.max_iterations per step). Where the path leaves the domain there is no slip-0 equilibrium connected to rest
  /// (Status::NoRestState); where it stalls inside, a SolverFailure.
  bool rest_homotopy(const Vec3& rest, Vec3& x) noexcept {
    ws_.op = op_at(0.0);
    x = rest;
    bool boundary = false;  // a trial since the last accepted step left the domain
    double h = 0.0, dh = 0.125;
    while (h < 1.0) {
      if (out_of_work()) {
        half_->start = Status::WorkLimit;
        half_->start_reason = work_limit_message;
        return false;
      }
      const double to = std::min(1.0, h + dh);
      Vec3 y = x;
      bool ok = false;
      for (int it = 0; it < std::min(corrector_iterations, pb_.numerics.max_iterations) && !ok; ++it) {
        count(true);
        const Dual3 td = Dual3::variable(y[2], 2) * ws_.op.load;
        const BasicContactForces<Dual3> f = detail::evaluate_forces<Dual3, double>(
            pb_.wheel, ws_.op, pb_.terrain, pb_.options, *rule_, Dual3::variable(y[0], 0), Dual3::variable(y[1], 1),
            td);
        if (f.domain != Domain::Inside) {
          boundary = true;
          break;
        }
        const std::array<Dual3, 3> r{f.residual[0], f.residual[1], (td - to * f.td_model) / ws_.op.load};
        Eigen::Matrix3d j;
        Eigen::Vector3d v;
        for (int a = 0; a < 3; ++a) {
          v[a] = r[a].v;
          for (int b = 0; b < 3; ++b) j(a, b) = r[a].g[b];
        }
        ok = v.cwiseAbs().maxCoeff() <= pb_.numerics.tolerance;
        if (ok) break;
        const Eigen::Vector3d d = j.partialPivLu().solve(v);
        if (!d.allFinite() || d.cwiseAbs().maxCoeff() > max_correction) break;  // a step off the path
        for (int a = 0; a < 3; ++a) y[a] -= d[a];
      }
      if (ok && y[0] >= min_entry_angle) {
        x = y, h = to;
        dh = std::min(2.0 * dh, 0.25);
        boundary = false;
        continue;
      }
      dh *= 0.25;
      if (dh < 1e-6) {
        half_->start = boundary ? Status::NoRestState : Status::SolverFailure;
        half_->start_reason = boundary ? "no equilibrium at slip 0 connected to the rest state: raising Td from 0 "
                                         "to the model's, the state leaves the domain"
                                       : "no equilibrium at slip 0 near the rest state (KINSOL failed, and so "
                                         "did the homotopy from rest)";
        return false;
      }
    }
    return true;
  }

  /// A branch point at a converged state: its tangent in slip and the depth.
  bool make_point(double slip, const Vec3& x, detail::BranchPoint& p) noexcept {
    const detail::Linearisation<6>& lin = linearised(op_at(slip), x);
    if (!lin.ok) return false;
    point_from(lin, slip, x, p);
    return true;
  }
  /// The branch point at (slip, x) from the linearisation there.
  void point_from(const detail::Linearisation<6>& lin, double slip, const Vec3& x, detail::BranchPoint& p) noexcept {
    p.slip = slip;
    p.x = x;
    p.fx = lin.fx;
    for (int k = 0; k < 3; ++k) p.dx[k] = lin.dxdp(k, 0) * half_->dir;
    depth_along(lin, half_->dir, p);
  }

  void push(const detail::BranchPoint& p) noexcept {
    if (half_->count < detail::Branch::capacity) half_->points[half_->count++] = p;
  }

  Status end_branch(Status end, double slip, const Vec3& x) noexcept {
    half_->end = end;
    half_->end_slip = slip;
    half_->end_state = {x[0], x[1], x[2] * half_->load};
    track_end(end, half_->dir * slip, x);
    return end;
  }

  // ---- the end tracked in load and speed ------------------------------------------------------------------------

  /// The last located end of a branch with its first-order motion in load and speed (docs/model.md, "The end
  /// tracked in load and speed"): its slip and the outputs y = (theta_f, theta_r, Td, Qd, s) there, with their
  /// derivatives along the curve of ends, d/d(load, speed).
  struct TrackedEnd {
    bool valid = false;
    Status kind = Status::Converged;
    double load = NAN, speed = NAN, slip = NAN;  ///< slip: signed
    double dir = 1.0;                             ///< the half: +1 driving, -1 braking (past = beyond in dir)
    std::array<double, 2> dslip{};
    std::array<double, 5> y{};
    std::array<std::array<double, 2>, 5> dy{};
  };
  /// A try_solve_motion call moved from the tracked end by at most track_reach of its load and speed (relative)
  /// and more than track_band + |predicted move of the end's slip| past the predicted end is answered at once
  /// (try_solve answers with the located end: the same answer any way asked).
  static constexpr double track_reach = 0.05, track_band = 1e-3;

  /// The end's sensitivities from the end condition g(x, slip, p) = 0 on the branch F(x, slip, p) = 0: along the
  /// curve of ends, d slip / dp = -(g_x dx/dp + g_p) / (g_x dx/dslip + g_slip); at a fold (det F_x = 0, left null
  /// vector psi) psi^T (F_slip d slip + F_p dp) = 0, and dx the least-norm solution of F_x dx = -(F_slip d slip +
  /// F_p dp).
  void track_end(Status kind, double slip, const Vec3& x) noexcept {
    using D = detail::Dual<6>;
    tracked_ = TrackedEnd{};
    const detail::Linearisation<6> lin = linearise<6>({slip, half_->load, half_->speed}, x);
    if (lin.forces.domain != Domain::Inside) return;
    std::array<double, 2> ds{};
    std::array<Eigen::Vector3d, 2> dx;
    if (kind == Status::Fold) {
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(lin.fx, Eigen::ComputeFullU | Eigen::ComputeFullV);
      const Eigen::Vector3d psi = svd.matrixU().col(2);
      const double den = psi.dot(lin.fp.col(0));
      for (int j = 0; j < 2; ++j) {
        ds[j] = -psi.dot(lin.fp.col(1 + j)) / den;
        const Eigen::Vector3d rhs = -(lin.fp.col(1 + j) + lin.fp.col(0) * ds[j]);
        dx[j].setZero();
        for (int k = 0; k < 2; ++k)
          dx[j] += svd.matrixV().col(k) * (svd.matrixU().col(k).dot(rhs) / svd.singularValues()[k]);
      }
    } else {
      Eigen::Vector3d gx = Eigen::Vector3d::Zero();
      double gs = 0.0;
      std::array<double, 2> gp{};
      if (kind == Status::TractionLimit) {
        gx[2] = x[2] > 0.0 ? -1.0 : 1.0;
      } else if (kind == Status::ContactVanishes) {
        gx[0] = 1.0;
      } else {
        const D depth = lin.forces.s0 + lin.forces.slip_sinkage;
        for (int c = 0; c < 3; ++c) gx[c] = -depth.g[c];
        gs = -depth.g[3], gp = {{-depth.g[4], -depth.g[5]}};
      }
      const double den = gx.dot(lin.dxdp.col(0)) + gs;
      for (int j = 0; j < 2; ++j) {
        ds[j] = -(gx.dot(lin.dxdp.col(1 + j)) + gp[j]) / den;
        dx[j] = lin.dxdp.col(0) * ds[j] + lin.dxdp.col(1 + j);
      }
    }
    const std::array<D, 5> ys{{D::variable(x[0], 0), D::variable(x[1], 1), lin.td, lin.forces.torque,
                               lin.forces.sinkage}};
    TrackedEnd t;
    t.kind = kind, t.load = half_->load, t.speed = half_->speed, t.slip = slip, t.dslip = ds, t.dir = half_->dir;
    bool finite = std::isfinite(ds[0]) && std::isfinite(ds[1]);
    for (int k = 0; k < 5; ++k) {
      t.y[k] = ys[k].v;
      for (int j = 0; j < 2; ++j) {
        double d = ys[k].g[3] * ds[j] + ys[k].g[4 + j];
        for (int c = 0; c < 3; ++c) d += ys[k].g[c] * dx[j][c];
        t.dy[k][j] = d;
        finite = finite && std::isfinite(d);
      }
    }
    t.valid = finite && std::isfinite(t.y[3]) && std::isfinite(t.y[4]);
    if (t.valid) tracked_ = t;
  }

  /// A call clearly past the tracked end (track_reach, track_band) answered at once: the end's status, and its
  /// slip and state to first order in the move of load and speed. False otherwise (the call is solved).
  bool past_tracked_end(const OperatingPoint& op, Result& out) const noexcept {
    const TrackedEnd& t = tracked_;
    if (!t.valid) return false;
    const double dp[2] = {op.load - t.load, op.speed - t.speed};
    if (!(std::abs(dp[0]) <= track_reach * t.load && std::abs(dp[1]) <= track_reach * t.speed)) return false;
    const double end = t.slip + t.dslip[0] * dp[0] + t.dslip[1] * dp[1];
    if (!(t.dir * (op.slip - end) > track_band + std::abs(end - t.slip))) return false;
    std::array<double, 5> y;
    for (int k = 0; k < 5; ++k) y[k] = t.y[k] + t.dy[k][0] * dp[0] + t.dy[k][1] * dp[1];
    out.status = t.kind;
    out.last_solved_slip = end;
    out.end_state = {y[0], y[1], y[2]};
    out.end_qd = y[3];
    out.end_s = y[4];
    return true;
  }

  /// How far the branch may go from p in slip before an end condition g >= 0 is crossed (linear prediction):
  /// Td/W > -1, Td/W < 1, theta_f > min_entry_angle, depth < R.
  struct Event {
    Status kind = Status::Converged;
    double slip = INFINITY;
  };
  Event next_event(const detail::BranchPoint& p) const noexcept {
    Event e;
    auto consider = [&](Status kind, double g, double dg) {
      if (dg < 0.0) {
        const double s = p.slip - g / dg;
        if (s < e.slip) e = {kind, s};
      }
    };
    consider(Status::TractionLimit, p.x[2] + 1.0 - end_margin, p.dx[2]);
    consider(Status::TractionLimit, 1.0 - end_margin - p.x[2], -p.dx[2]);
    consider(Status::ContactVanishes, p.x[0] - min_entry_angle, p.dx[0]);
    consider(Status::SinksPastRadius, pb_.wheel.radius * (1.0 - end_margin) - p.depth, -p.ddepth);
    return e;
  }
  double event_value(Status kind, const detail::BranchPoint& p, bool upper) const noexcept {
    switch (kind) {
      case Status::TractionLimit:
        return upper ? 1.0 - end_margin - p.x[2] : p.x[2] + 1.0 - end_margin;
      case Status::ContactVanishes: return p.x[0] - min_entry_angle;
      default: return pb_.wheel.radius * (1.0 - end_margin) - p.depth;
    }
  }
  double event_slope(Status kind, const detail::BranchPoint& p, bool upper) const noexcept {
    switch (kind) {
      case Status::TractionLimit: return upper ? -p.dx[2] : p.dx[2];
      case Status::ContactVanishes: return p.dx[0];
      default: return -p.ddepth;
    }
  }

  /// Locates where the end condition `kind` is met after p, by Newton in slip along the branch (the corrector at
  /// each slip, the tangent for the slope), approaching from inside: a slip the corrector cannot reach halves the
  /// step. Returns the branch point there (g <= 1e-13).
  bool locate_event(const detail::BranchPoint& p, Status kind, detail::BranchPoint& at) noexcept {
    const bool upper = kind == Status::TractionLimit && p.x[2] > 0.0;
    if (meet_condition(p, kind, upper, at)) return true;
    detail::BranchPoint base = p, trial;
    double step = -event_value(kind, p, upper) / event_slope(kind, p, upper);
    for (int it = 0; it < 60 && !out_of_work(); ++it) {
      if (!(step > 0.0) || !std::isfinite(step)) return false;
      const double s = std::min(base.slip + step, reach_max());
      Vec3 xp, x;
      for (int k = 0; k < 3; ++k) xp[k] = base.x[k] + base.dx[k] * (s - base.slip);
      if (!correct(op_at(s), xp, base.x, half_->sign, (s - base.slip) / max_step, x,
                   &base.fx) ||
          !make_point(s, x, trial)) {
        step *= 0.5;  // beyond the condition, or too far for the corrector
        continue;
      }
      base = trial;
      const double g = event_value(kind, trial, upper);
      if (g <= 1e-13) {
        at = trial;
        return g >= 0.0;
      }
      if (meet_condition(trial, kind, upper, at)) return true;
      step = -g / event_slope(kind, trial, upper);
    }
    return false;
  }

  /// The end condition g = 0 met exactly (Td/W = -+(1 - end_margin), theta_f = min_entry_angle, or s0 + s_s =
  /// R (1 - end_margin)): Newton on the four equations F(x, slip) = 0, g(x, slip) = 0 in (x, slip), from the
  /// tangent's prediction at p, with the exact Jacobian of both (one Dual<6> evaluation per iteration). Newton in
  /// slip alone converges only linearly there: wherever the branch steepens towards the condition its steps overshoot
  /// into the outside of the domain (|Td| > W, s0 + s_s > R). Accepted on the branch only (ahead of p, inside the
  /// domain, det(dF/dx) of the branch's sign).
  bool meet_condition(const detail::BranchPoint& p, Status kind, bool upper, detail::BranchPoint& at) noexcept {
    const double slope = event_slope(kind, p, upper);
    if (!(slope < 0.0)) return false;
    double slip = p.slip - event_value(kind, p, upper) / slope;
    Vec3 x;
    for (int k = 0; k < 3; ++k) x[k] = p.x[k] + p.dx[k] * (slip - p.slip);
    const double scale = kind == Status::SinksPastRadius ? pb_.wheel.radius : 1.0;
    for (int it = 0; it < corrector_iterations && !out_of_work(); ++it) {
      if (!(slip > p.slip && in_reach(slip))) return false;
      const detail::Linearisation<6> lin = linearise<6>(op_at(slip), x);
      if (lin.forces.domain != Domain::Inside) return false;
      Eigen::Matrix4d j = Eigen::Matrix4d::Zero();
      Eigen::Vector4d r;
      for (int i = 0; i < 3; ++i) {
        r[i] = lin.forces.residual[i].v;
        for (int c = 0; c < 3; ++c) j(i, c) = lin.fx(i, c);
        j(i, 3) = lin.fp(i, 0) * half_->dir;
      }
      switch (kind) {  // g >= 0 inside, as event_value
        case Status::TractionLimit:
          r[3] = upper ? 1.0 - end_margin - x[2] : x[2] + 1.0 - end_margin;
          j(3, 2) = upper ? -1.0 : 1.0;
          break;
        case Status::ContactVanishes:
          r[3] = x[0] - min_entry_angle;
          j(3, 0) = 1.0;
          break;
        default: {
          const auto depth = lin.forces.s0 + lin.forces.slip_sinkage;
          r[3] = pb_.wheel.radius * (1.0 - end_margin) - depth.v;
          for (int c = 0; c < 4; ++c) j(3, c) = -depth.g[c] * (c == 3 ? half_->dir : 1.0);
        }
      }
      if (r.head<3>().cwiseAbs().maxCoeff() <= pb_.numerics.tolerance && std::abs(r[3]) <= 1e-13 * scale) {
        if (!lin.ok || !(lin.fx.determinant() * half_->sign > 0.0) || !(x[0] >= min_entry_angle - 1e-13) ||
            !(std::abs(lin.forces.ed.v) < pb_.wheel.radius))
          return false;
        point_from(lin, slip, x, at);
        return true;
      }
      const Eigen::Vector4d d = j.partialPivLu().solve(r);
      if (!d.allFinite()) return false;
      for (int k = 0; k < 3; ++k) x[k] -= d[k];
      slip -= d[3];
    }
    return false;
  }

  /// Follows the branch in slip from its last point to `target`, recording the points, and locates its end on the
  /// way. Returns Converged with x at target, or the end's status.
  Status follow(double target, Vec3& x) noexcept {
    detail::BranchPoint cur = half_->points[half_->count - 1];
    double h = half_->step;
    bool record = true;  // false after a restart from the first point: its points would not be in slip order
    while (true) {
      if (out_of_work()) return Status::WorkLimit;
      double next = std::min(target, cur.slip + h);
      const Event e = next_event(cur);
      if (e.slip <= next) {  // an end condition would be crossed within this step: locate it
        detail::BranchPoint at;
        if (locate_event(cur, e.kind, at)) {
          if (record) push(at);
          const Status end = end_branch(e.kind, at.slip, at.x);
          if (at.slip < target) return end;
          // the end lies at or beyond the target: from the nearer point (steep near the end: from the end back)
          const bool nearer_end = at.slip - target < target - cur.slip;
          if (from_point(nearer_end ? at : cur, target, x) || from_point(nearer_end ? cur : at, target, x))
            return Status::Converged;
          record = false;  // the end is recorded: points stepped to the target now would not be in slip order
          next = target;
        } else if (out_of_work()) {
          return Status::WorkLimit;
        }
        // the linear prediction was pessimistic, or the event could not be reached: step carefully
        next = std::min(next, cur.slip + std::max(0.5 * (e.slip - cur.slip), min_step));
      }
      if (cur.slip > 0.0 && steep(cur)) return follow_fold(cur, target, x);  // a turning point may be near
      // at slip 0 the slip sinkage grows as slip^c2: with c2 < 1 the branch leaves with an infinite slope, with
      // 1 <= c2 < 2 its slope jumps from the tangent's at 0 to ~ slip^(c2-1) within any practical step; either way
      // no tangent at 0 predicts the first step
      const bool singular_start = cur.slip == 0.0 && pb_.terrain.c2 < 2.0;
      Vec3 xp, xc;
      for (int k = 0; k < 3; ++k) xp[k] = cur.x[k] + (singular_start ? 0.0 : cur.dx[k] * (next - cur.slip));
      const int before = work_.iterations;
      detail::BranchPoint np;
      const double reach = singular_start ? 1.0 : (next - cur.slip) / max_step;
      if (correct(op_at(next), xp, cur.x, half_->sign, reach, xc, &cur.fx) &&
          make_point(next, xc, np)) {
        const int used = work_.iterations - before;
        if (used <= 5) h = std::min(2.0 * h, max_step);
        cur = np;
        if (record) push(np), half_->step = h;
        if (next >= target) {
          x = xc;
          return Status::Converged;
        }
        continue;
      }
      if (out_of_work()) return Status::WorkLimit;
      h = 0.25 * (next - cur.slip);
      if (h < 1e-4 && cur.slip > 0.0 && fold_ahead(cur)) return follow_fold(cur, target, x);
      if (h < min_step) {
        if (record && half_->count > 1) {  // the steps from this point stall: follow again from the start
          record = false;
          cur = half_->points[0];
          h = 0.02;
          continue;
        }
        work_.reason = "the continuation in slip stalled (the corrector failed for every step)";
        return Status::SolverFailure;
      }
    }
  }

  /// A fold is ahead when the tangent in slip is steep: the corrector in slip fails there because the branch turns.
  static double steepness(const detail::BranchPoint& p) noexcept {
    return std::max({std::abs(p.dx[0]), std::abs(p.dx[1]), std::abs(p.dx[2])});
  }
  static bool fold_ahead(const detail::BranchPoint& p) noexcept { return steepness(p) > 1.0; }
  /// So steep (more than 0.03 rad or W per 1e-3 in slip) that arclength is the better parameter.
  static bool steep(const detail::BranchPoint& p) noexcept { return steepness(p) > 30.0; }

  // ---- pseudo-arclength near a fold ------------------------------------------------------------------------------

  /// Residuals of the arclength corrector: F(x, slip) = 0 and t . (y - y0) = ds, y = (x, slip).
  bool evaluate4(const double* y, double* f) noexcept {
    if (!(y[3] >= 0.0 && in_reach(y[3]))) return false;
    const detail::Linearisation<6> lin = linearise<6>(op_at(y[3]), {y[0], y[1], y[2]});
    if (lin.forces.domain != Domain::Inside) return false;
    double c = -ws_.ds;
    for (int k = 0; k < 4; ++k) c += ws_.tangent[k] * (y[k] - ws_.y0[k]);
    for (int i = 0; i < 3; ++i) {
      if (f) f[i] = lin.forces.residual[i].v;
      for (int j = 0; j < 3; ++j) ws_.jacobian4(i, j) = lin.fx(i, j);
      ws_.jacobian4(i, 3) = lin.fp(i, 0) * half_->dir;
    }
    if (f) f[3] = c;
    for (int k = 0; k < 4; ++k) ws_.jacobian4(3, k) = ws_.tangent[k], ws_.jacobian4_at[k] = y[k];
    ws_.has_jacobian4 = true;
    return true;
  }

  static int residual4(N_Vector u, N_Vector fu, void* self_ptr) {
    auto* self = static_cast<Solver*>(self_ptr);
    if (self->out_of_work()) return -1;
    return self->evaluate4(N_VGetArrayPointer(u), N_VGetArrayPointer(fu)) ? 0 : 1;
  }

  static int jacobian4(N_Vector u, N_Vector, SUNMatrix jac, void* self_ptr, N_Vector, N_Vector) {
    auto* self = static_cast<Solver*>(self_ptr);
    const double* y = N_VGetArrayPointer(u);
    const bool cached = self->ws_.has_jacobian4 && std::equal(y, y + 4, self->ws_.jacobian4_at.begin());
    if (!cached && !self->evaluate4(y, nullptr)) return 1;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) SM_ELEMENT_D(jac, i, j) = self->ws_.jacobian4(i, j);
    return 0;
  }

  using Vec4 = std::array<double, 4>;

  /// Unit tangent of the solution curve at y: [dF/dx dF/dslip; t0^T] t = (0, 0, 0, 1), normalised, oriented
  /// along t0. False where the state is outside the domain.
  bool arc_tangent(const Vec4& y, const Vec4& t0, Vec4& t, detail::BranchPoint& p) noexcept {
    const detail::Linearisation<6> lin = linearise<6>(op_at(y[3]), {y[0], y[1], y[2]});
    if (lin.forces.domain != Domain::Inside) return false;
    Eigen::Matrix4d a;
    a.topLeftCorner<3, 3>() = lin.fx;
    a.topRightCorner<3, 1>() = lin.fp.col(0) * half_->dir;
    for (int k = 0; k < 4; ++k) a(3, k) = t0[k];
    const Eigen::Vector4d z = a.fullPivLu().solve(Eigen::Vector4d(0.0, 0.0, 0.0, 1.0));
    const double n = z.norm();
    if (!(n > 0.0) || !z.allFinite()) return false;
    for (int k = 0; k < 4; ++k) t[k] = z[k] / n;
    p.slip = y[3];
    p.x = {y[0], y[1], y[2]};
    p.fx = lin.fx;
    for (int k = 0; k < 3; ++k) p.dx[k] = lin.dxdp(k, 0) * half_->dir;
    const auto depth = lin.forces.s0 + lin.forces.slip_sinkage;
    p.depth = depth.v;
    p.ddepth = t[3] != 0.0
                   ? (depth.g[0] * t[0] + depth.g[1] * t[1] + depth.g[2] * t[2]) / t[3] + depth.g[3] * half_->dir
                   : NAN;
    return true;
  }

  /// The arclength corrector: from y0 along t0 by ds.
  bool arc_correct(const Vec4& y0, const Vec4& t0, double ds, Vec4& y) noexcept {
    ws_.y0 = y0;
    ws_.tangent = t0;
    ws_.ds = ds;
    ws_.has_jacobian4 = false;
    double* u = arclength_.u();
    for (int k = 0; k < 4; ++k) u[k] = y0[k] + ds * t0[k];
    work_.flag = arclength_.solve(corrector_iterations, work_.iterations);
    if (work_.flag < 0) return false;
    for (int k = 0; k < 4; ++k) y[k] = u[k];
    return y[0] >= min_entry_angle;
  }

  /// Past a steep point the branch is followed in arclength; a turning point (the slip component of the tangent
  /// changing sign) is the end Status::Fold, located by regula falsi on that component. The other ends are located
  /// along the arc by regula falsi on their conditions.
  Status follow_fold(const detail::BranchPoint& from, double target, Vec3& x) noexcept {
    Vec4 y{from.x[0], from.x[1], from.x[2], from.slip}, t{};
    detail::BranchPoint p;
    if (!arc_tangent(y, {from.dx[0], from.dx[1], from.dx[2], 1.0}, t, p)) return Status::SolverFailure;
    double ds = 1e-3;
    for (int step = 0; step < 400; ++step) {
      if (out_of_work()) return Status::WorkLimit;
      // an end condition g(y) >= 0 predicted to be crossed within ds: locate it along the arc
      const Event e = arc_event(p, t);
      if (e.slip < ds) {
        const double hi = std::min(ds, 2.0 * e.slip);
        Vec4 ye;
        const double sigma = locate_arc_event(y, t, hi, e.kind, ye);
        if (std::isfinite(sigma)) {
          Vec4 te;  // met past a turning point (the slip going back): the fold is the end
          if (!arc_tangent(ye, t, te, p)) return end_branch(e.kind, ye[3], {ye[0], ye[1], ye[2]});
          if (te[3] <= 0.0) {
            double sigma_fold;
            const Status end = locate_fold(y, t, sigma, sigma_fold);
            if (half_->end_slip < target) return end;
            if (arc_to_target(y, t, sigma_fold, target, x) || fold_answers(target, x)) return Status::Converged;
            work_.reason = "the correctors failed just before a located fold of the branch";
            return Status::SolverFailure;
          }
          // the bisection ends where the corrector stops reaching, near the condition: Newton in slip meets it
          detail::BranchPoint at;
          const bool met = locate_event(p, e.kind, at);
          const Status end = met ? end_branch(e.kind, at.slip, at.x) : end_branch(e.kind, ye[3], {ye[0], ye[1], ye[2]});
          if (half_->end_slip < target) return end;
          // the end lies at or beyond the target
          if (arc_to_target(y, t, sigma, target, x) || (met && from_point(at, target, x))) return Status::Converged;
          work_.reason = "the correctors failed just before a located end of the branch";
          return Status::SolverFailure;
        }
        ds = hi;  // not crossed within hi after all
      }
      // the corrector in slip at the target from the arc point y below it
      auto at_target = [&] {
        Vec3 xp;
        for (int k = 0; k < 3; ++k) xp[k] = y[k] + t[k] / t[3] * (target - y[3]);
        return correct(op_at(target), xp, {y[0], y[1], y[2]}, half_->sign, (target - y[3]) / max_step, x, &p.fx);
      };
      Vec4 yc, tc;
      detail::BranchPoint pc;
      if (!arc_correct(y, t, ds, yc) || !arc_tangent(yc, t, tc, pc)) {
        // a step past the target may leave the slip range (the braked half ends at slip -1, the locked wheel): the
        // arc point past it does not exist, so the target is met from y
        if (t[3] > 0.0 && y[3] + ds * t[3] >= target && at_target()) return Status::Converged;
        ds *= 0.5;
        if (ds < 1e-12) {
          work_.reason = "the continuation in arclength stalled near a steep part of the branch";
          return Status::SolverFailure;
        }
        continue;
      }
      if (tc[3] <= 0.0) {  // the slip turned back between y and yc
        double sigma_fold;
        const Status end = locate_fold(y, t, ds, sigma_fold);
        if (half_->end_slip < target) return end;
        if (arc_to_target(y, t, sigma_fold, target, x) || fold_answers(target, x)) return Status::Converged;
        work_.reason = "the correctors failed just before a located fold of the branch";
        return Status::SolverFailure;
      }
      if (yc[3] >= target) {  // passed the target going forward: the corrector in slip from the arc point below
        if (at_target()) return Status::Converged;
        ds *= 0.5;
        continue;
      }
      if (yc[3] > half_->points[half_->count - 1].slip + 1e-6) push(pc);
      y = yc, t = tc, p = pc;
      ds = std::min(2.0 * ds, 0.05);
    }
    work_.reason = "the continuation in arclength took too many steps";
    return Status::SolverFailure;
  }

  /// The first end condition predicted to be crossed along the arc from p with unit tangent t; Event::slip holds
  /// the arclength to it.
  Event arc_event(const detail::BranchPoint& p, const Vec4& t) const noexcept {
    Event e;
    auto consider = [&](Status kind, double g, double dg) {
      if (dg < 0.0 && -g / dg < e.slip) e = {kind, -g / dg};
    };
    consider(Status::TractionLimit, p.x[2] + 1.0 - end_margin, t[2]);
    consider(Status::TractionLimit, 1.0 - end_margin - p.x[2], -t[2]);
    consider(Status::ContactVanishes, p.x[0] - min_entry_angle, t[0]);
    consider(Status::SinksPastRadius, pb_.wheel.radius * (1.0 - end_margin) - p.depth, -p.ddepth * t[3]);
    return e;
  }

  /// Arclength in (0, hi] from y along t where the end condition `kind` is met, by bisection (an arc point the
  /// corrector cannot reach counts as beyond it: past the condition the state leaves the domain), with the state
  /// there in ye; NaN if it is not crossed by hi.
  double locate_arc_event(const Vec4& y, const Vec4& t, double hi, Status kind, Vec4& ye) noexcept {
    const bool upper = kind == Status::TractionLimit && y[2] > 0.0;
    auto inside = [&](double sigma, Vec4& yc) {
      Vec4 tc;
      detail::BranchPoint pc;
      return arc_correct(y, t, sigma, yc) && arc_tangent(yc, t, tc, pc) && event_value(kind, pc, upper) >= 0.0;
    };
    Vec4 yc;
    if (inside(hi, yc)) return NAN;
    double lo = 0.0;
    ye = y;
    for (int it = 0; it < 60 && hi - lo > 1e-15 * (1.0 + hi) && !out_of_work(); ++it) {
      const double mid = 0.5 * (lo + hi);
      if (inside(mid, yc)) lo = mid, ye = yc;
      else hi = mid;
    }
    return lo;
  }

  /// The turning point between y (tangent slip component > 0) and the arc point at distance ds (< 0), and its
  /// arclength from y in sigma_fold.
  Status locate_fold(const Vec4& y, const Vec4& t, double ds, double& sigma_fold) noexcept {
    Vec4 best = y;
    sigma_fold = 0.0;
    auto component = [&](double sigma) -> double {
      Vec4 yc, tc;
      detail::BranchPoint pc;
      if (!arc_correct(y, t, sigma, yc) || !arc_tangent(yc, t, tc, pc)) return NAN;
      if (yc[3] > best[3]) best = yc, sigma_fold = sigma;
      return tc[3];
    };
    // near the turning point slip(sigma) = slip_fold - c (sigma - sigma*)^2: sigma* to 1e-5 ds gives the slip of
    // the fold to c 1e-10 ds^2
    double a = 0.0, b = ds, fa = t[3], fb = component(b);
    if (std::isfinite(fb) && fb < 0.0) {
      detail::illinois([&](double s) { const double v = component(s); return std::isfinite(v) ? v : -1.0; }, a, b,
                       fa, fb, 1e-5 * ds, 30);
    }
    polish_fold(best);
    return end_branch(Status::Fold, best[3], {best[0], best[1], best[2]});
  }

  /// The fold near y = (x, |slip|) exactly, whatever the arc it was bracketed on: Newton on the fold system
  /// F(x, s) = 0, F_x phi = 0, phi0 . phi = 1 (phi the null vector of dF/dx), with the derivatives of F_x phi taken
  /// as central differences of the exact F_x and F_s along phi (d/de F_x(x + e phi) = F_xx phi, by the symmetry of
  /// second derivatives). The slip of the fold then agrees to rounding between calls that bracketed it on
  /// different arcs, so a cold call just past it answers Fold. Keeps y where Newton does not converge nearby.
  void polish_fold(Vec4& y) noexcept {
    using Vec7 = Eigen::Matrix<double, 7, 1>;
    auto jacobians = [&](const Eigen::Vector3d& x, double s, Eigen::Matrix3d& fx, Eigen::Vector3d& fs,
                         Eigen::Vector3d* f) {
      const detail::Linearisation<6> lin = linearise<6>(op_at(s), {x[0], x[1], x[2]});
      if (lin.forces.domain != Domain::Inside) return false;
      fx = lin.fx;
      fs = lin.fp.col(0) * half_->dir;
      if (f)
        for (int i = 0; i < 3; ++i) (*f)[i] = lin.forces.residual[i].v;
      return true;
    };
    Eigen::Vector3d x(y[0], y[1], y[2]), f, fs;
    double s = y[3];
    Eigen::Matrix3d fx;
    if (!jacobians(x, s, fx, fs, &f)) return;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(fx, Eigen::ComputeFullV);
    Eigen::Vector3d phi = svd.matrixV().col(2);
    const Eigen::Vector3d l = phi;
    constexpr double h = 1e-6;
    for (int it = 0; it < 8 && !out_of_work(); ++it) {
      Eigen::Matrix3d fx_p, fx_m;
      Eigen::Vector3d fs_p, fs_m;
      if (!jacobians(x + h * phi, s, fx_p, fs_p, nullptr) || !jacobians(x - h * phi, s, fx_m, fs_m, nullptr)) return;
      Eigen::Matrix<double, 7, 7> j = Eigen::Matrix<double, 7, 7>::Zero();
      Vec7 g;
      g << f, fx * phi, l.dot(phi) - 1.0;
      j.block<3, 3>(0, 0) = fx;
      j.block<3, 1>(0, 3) = fs;
      j.block<3, 3>(3, 0) = (fx_p - fx_m) / (2.0 * h);
      j.block<3, 1>(3, 3) = (fs_p - fs_m) / (2.0 * h);
      j.block<3, 3>(3, 4) = fx;
      j.block<1, 3>(6, 4) = l.transpose();
      const Vec7 d = j.fullPivLu().solve(g);
      if (!d.allFinite()) return;
      x -= d.head<3>();
      s -= d[3];
      phi -= d.tail<3>();
      if (!(std::abs(s - y[3]) <= 1e-8) || !((x - Eigen::Vector3d(y[0], y[1], y[2])).cwiseAbs().maxCoeff() <= 1e-3) ||
          !(s >= 0.0 && in_reach(s)) || !jacobians(x, s, fx, fs, &f))
        return;
      if (std::abs(d[3]) <= 1e-15 * (1.0 + s) && f.cwiseAbs().maxCoeff() <= pb_.numerics.tolerance) {
        y = {x[0], x[1], x[2], s};
        return;
      }
    }
  }

  /// Where the correctors cannot reach a target within the fold's rounding of it (the branch is flat in slip
  /// there), the fold's state answers it if it meets the tolerance at the target.
  bool fold_answers(double target, Vec3& x) noexcept {
    if (!(target <= half_->end_slip && target >= half_->end_slip - 1e-9)) return false;
    double f[3];
    const Vec3 xf{half_->end_state[0], half_->end_state[1], half_->end_state[2] / half_->load};
    ws_.op = op_at(target);
    if (!evaluate3(xf.data(), f) || !(std::max({std::abs(f[0]), std::abs(f[1]), std::abs(f[2])}) <=
                                      pb_.numerics.tolerance))
      return false;
    x = xf;
    return true;
  }

  /// The state at `target` on the arc from y along t, where y[3] <= target <= slip(hi) and the slip grows along
  /// [0, hi] (before a fold or a located end): regula falsi on slip(sigma) - target, then the corrector in slip.
  bool arc_to_target(const Vec4& y, const Vec4& t, double hi, double target, Vec3& x) noexcept {
    Vec4 best = y;
    auto gap = [&](double sigma) -> double {
      Vec4 yc;
      if (!arc_correct(y, t, sigma, yc)) return NAN;
      if (std::abs(yc[3] - target) < std::abs(best[3] - target)) best = yc;
      return yc[3] - target;
    };
    const double fa = y[3] - target, fb = gap(hi);
    if (!(fa <= 0.0) || !(fb >= 0.0)) return false;
    if (fa < 0.0 && fb > 0.0)
      detail::illinois([&](double sg) { const double v = gap(sg); return std::isfinite(v) ? v : 1.0; }, 0.0, hi, fa,
                       fb, 1e-15 * (1.0 + hi), 60);
    const Vec3 xp{best[0], best[1], best[2]};
    return correct(op_at(target), xp, xp, half_->sign, 1e-3, x, nullptr);
  }

  /// The state at `slip` by the corrector from the branch point p and its tangent (either side of p).
  bool from_point(const detail::BranchPoint& p, double slip, Vec3& x) noexcept {
    Vec3 xp;
    for (int k = 0; k < 3; ++k) xp[k] = p.x[k] + p.dx[k] * (slip - p.slip);
    return correct(op_at(slip), xp, p.x, half_->sign, std::abs(slip - p.slip) / max_step, x,
                   &p.fx);
  }

  /// The state of the branch at `slip` (the branch of (load, speed) is current).
  Status on_branch(double slip, Vec3& x) noexcept {
    if (slip > half_->end_slip) return half_->end;
    int k = half_->count - 1;
    while (k > 0 && half_->points[k].slip > slip) --k;
    const detail::BranchPoint& p = half_->points[k];
    if (slip == p.slip) {
      x = p.x;
      return Status::Converged;
    }
    if (k + 1 < half_->count || slip <= p.slip) {  // within the followed range: one corrector from the point below
      Vec3 xp, xt;
      Eigen::Matrix3d seed = p.fx;
      const detail::BranchPoint* q = k + 1 < half_->count ? &half_->points[k + 1] : nullptr;
      if (q && q->slip > slip && !steep(p) && !steep(*q))
        detail::predict(p, *q, p, slip, xp, xt, seed);  // between the points below and above
      else
        for (int i = 0; i < 3; ++i) xp[i] = xt[i] = p.x[i] + p.dx[i] * (slip - p.slip);
      if (correct(op_at(slip), xp, p.x, half_->sign, (slip - p.slip) / max_step, x, &seed,
                  corrector_iterations, &xt))
        return Status::Converged;
      // rare (near a fold): small steps from the point below, not recorded
      const detail::Branch saved = *half_;
      half_->count = k + 1;
      half_->step = std::min(half_->step, 0.25 * (slip - p.slip));
      half_->end = Status::Converged;
      half_->end_slip = INFINITY;
      const Status s = follow(slip, x);
      *half_ = saved;
      return s;
    }
    return follow(slip, x);
  }

  /// track: a call clearly past the end tracked from another load and speed is answered at once (try_solve_motion)
  Result solve_locked(const OperatingPoint& op, Sensitivities want, bool use_warm, bool track = false) noexcept {
    Result out;
    out.slip = op.slip;
    out.load = op.load;
    out.peripheral_speed = op.speed;
    if (const char* bad = invalid(op)) {
      out.status = Status::InvalidInput;
      out.reason = bad;
      return out;
    }
    work_ = Work{};
    lin_valid_ = false;
    Vec3 x{};
    Status status = Status::SolverFailure;
    bool done = false;
    // the half of the branch: driving for slip >= +0, braking for slip <= -0 (std::signbit, as speed_ratios)
    const double dir = std::signbit(op.slip) ? -1.0 : 1.0, sigma = std::abs(op.slip);
    half_ = &branches_.half[dir > 0.0 ? 0 : 1];
    const bool same = half_->at(op.load, op.speed);
    if (same && (half_->start != Status::Converged || sigma > half_->end_slip)) {
      done = true;  // answered at once by the known start or end of this branch
      status = half_->start != Status::Converged ? half_->start : half_->end;
    }
    if (!done && track && past_tracked_end(op, out)) {  // clearly past the end tracked from another load, speed
      out.reason = reason_of(out.status);
      return out;
    }
    if (!done && use_warm && warm_.valid && near(warm_.op, op)) {
      Vec3 xp = warm_.x, xt = warm_.x;
      Eigen::Matrix3d seed = warm_.fx;
      const double dp[3] = {op.slip - warm_.op.slip, op.load - warm_.op.load, op.speed - warm_.op.speed};
      if (warm_.has_before && dp[1] == 0.0 && dp[2] == 0.0 &&
          std::abs(dp[0]) <= 2.0 * std::abs(warm_.op.slip - warm_.before.slip)) {
        const detail::BranchPoint last = warm_.last();
        detail::predict(warm_.before, last, last, op.slip, xp, xt, seed);  // along a sweep in slip
      } else {
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k) xp[k] += warm_.dxdp[j][k] * dp[j];
        xt = xp;
      }
      const double reach = std::max({std::abs(dp[0]) / warm_slip_reach,
                                     std::abs(dp[1]) / (warm_relative_reach * warm_.op.load),
                                     std::abs(dp[2]) / (warm_relative_reach * warm_.op.speed)});
      if (correct(op, xp, warm_.x, warm_.sign, reach, x, &seed, corrector_iterations, &xt))
        status = Status::Converged, done = true;
    }
    if (!done) {
      if (!same) start_branch(op.load, op.speed, dir);
      if (half_->start != Status::Converged) status = half_->start;
      else status = on_branch(sigma, x);
    }
    out.iterations = work_.iterations;
    out.evaluations = work_.evaluations;
    out.kinsol_flag = work_.flag;
    if (status == Status::Converged) {
      if (fill(out, op, x, want)) {
        out.status = status;
        return out;
      }
      status = out_of_work() ? Status::WorkLimit : Status::SolverFailure;
      work_.reason = "the Jacobian is singular or an output is not finite at the solution";
      const Result counts = out;
      out = Result{};  // no partly filled outputs in a failed Result
      out.slip = op.slip, out.load = op.load, out.peripheral_speed = op.speed;
      out.iterations = counts.iterations, out.evaluations = counts.evaluations, out.kinsol_flag = counts.kinsol_flag;
    }
    out.status = status;
    out.reason = reason_of(status);
    if (half_->at(op.load, op.speed) && status == half_->end) {
      out.last_solved_slip = half_->dir * half_->end_slip;
      out.end_state = half_->end_state;
      if (tracked_.valid && tracked_.load == op.load && tracked_.speed == op.speed &&
          tracked_.slip == out.last_solved_slip)
        out.end_qd = tracked_.y[3], out.end_s = tracked_.y[4];
    }
    return out;
  }

  const char* reason_of(Status s) const noexcept {
    switch (s) {
      case Status::Fold: return "past a turning point (fold) of the equilibrium branch";
      case Status::TractionLimit: return "past where Td reaches the bound |Td| < W of the model";
      case Status::ContactVanishes: return "past where the entry angle falls to zero (the contact vanishes)";
      case Status::SinksPastRadius:
      case Status::NoRestState:
        return half_->start != Status::Converged ? half_->start_reason
                                                  : "past where the wheel sinks to its axle (s0 + s_s reaches R)";
      case Status::WorkLimit: return work_limit_message;
      case Status::SolverFailure: return *work_.reason ? work_.reason : half_->start_reason;
      default: return "";
    }
  }

  static bool near(const OperatingPoint& a, const OperatingPoint& b) noexcept {
    return std::abs(a.slip - b.slip) <= warm_slip_reach &&
           std::abs(a.load - b.load) <= warm_relative_reach * a.load &&
           std::abs(a.speed - b.speed) <= warm_relative_reach * a.speed;
  }

  /// Where the power of a state comes from: the axle (Qd > 0, eq. 43), the vehicle (braking, Qd <= 0 and Td < 0,
  /// with BrakingEfficiency::AxleOverDrawbar), or nowhere (Warning::NoInputPower).
  enum class Input { Axle, Vehicle, None };
  Input input_of(double qd, double td) const noexcept {
    if (qd > 0.0) return Input::Axle;
    const bool vehicle = td < 0.0 && pb_.options.braking_efficiency == BrakingEfficiency::AxleOverDrawbar;
    return vehicle ? Input::Vehicle : Input::None;
  }

  /// Every output of Result at a converged state, the warm start of the next call, and the sensitivities if asked.
  bool fill(Result& out, const OperatingPoint& op, const Vec3& x, Sensitivities want) noexcept {
    if (want == Sensitivities::All) {
      const detail::Linearisation<21> lin = linearise<21>(op, x);
      return lin.ok && fill_from(out, op, x, lin, true);
    }
    const detail::Linearisation<6>& lin = linearised(op, x);
    return lin.ok && fill_from(out, op, x, lin, want == Sensitivities::OperatingParameters);
  }

  template <int N>
  bool fill_from(Result& out, const OperatingPoint& op, const Vec3& x, const detail::Linearisation<N>& lin,
                 bool sensitivities) noexcept {
    using D = detail::Dual<N>;
    const double R = pb_.wheel.radius;
    const BasicContactForces<D>& f = lin.forces;
    warm_.has_before = warm_.valid && warm_.op.load == op.load && warm_.op.speed == op.speed &&
                       warm_.op.slip != op.slip;
    if (warm_.has_before) warm_.before = warm_.last();
    warm_.valid = true;
    warm_.op = op;
    warm_.x = x;
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) warm_.dxdp[j][k] = lin.dxdp(k, j);
    warm_.fx = lin.fx;
    warm_.sign = lin.fx.determinant() > 0.0 ? 1.0 : -1.0;

    const double td = x[2] * op.load;
    const ContactStress c(pb_.wheel, op, pb_.terrain, pb_.options, x[0], x[1], td);
    out.theta_f = x[0];
    out.theta_r = x[1];
    out.theta_switch = c.theta_switch();
    out.td = td;
    out.alpha = c.alpha();
    out.qd = f.torque.v;
    out.driving_force = f.torque.v / R;
    out.lcd = f.compaction.v;
    out.s0 = f.s0.v;
    out.u0 = f.u0.v;
    out.ss = f.slip_sinkage.v;
    out.s = f.sinkage.v;
    out.wheel_sinkage = f.s0.v + f.slip_sinkage.v;
    out.ed0 = f.ed0.v;
    out.ed = f.ed.v;
    out.ld = f.ld.v;
    out.theta_ed = f.theta_ed.v;
    out.contact_length = c.contact_length();
    for (int i = 0; i < 3; ++i) out.residual[i] = f.residual[i].v;
    const SpeedRatios<double> ratio = speed_ratios(op.slip);
    const double omega = op.speed * ratio.rim / R;
    out.speed = op.speed * ratio.travel;              // eq. 2 (braking: V = u)
    out.e1 = out.qd * omega;                          // eq. 39
    out.e2 = out.lcd * out.speed;                     // eq. 40
    out.e3 = out.qd * (op.speed / R) * op.slip;       // eq. 41: (Qd/R)(R omega - V), R omega - V = u i
    out.e4 = td * out.speed;                          // eq. 42
    out.energy_residual = out.e1 - out.e2 - out.e3 - out.e4;
    const Input input = input_of(out.qd, td);
    out.efficiency = input == Input::Axle      ? td * R * ratio.travel / (ratio.rim * out.qd)  // eq. 43: E4/E1
                     : input == Input::Vehicle ? out.qd * ratio.rim / (td * R * ratio.travel)  // A10: E1/E4
                                               : 0.0;
    out.max_loading_speed = c.kinematics().loading_speed(x[0]);
    out.warnings = 0;
    if (input == Input::None) out.warnings |= Warning::NoInputPower;
    if (!(out.lcd > 0.0)) out.warnings |= Warning::NoCompaction;
    if (out.max_loading_speed > pb_.terrain.rate_speed_max) out.warnings |= Warning::RateLawExtrapolated;
    // largest normal stress: the best of a uniform scan, refined by Brent's method between its neighbours
    constexpr int scan = 32;
    const double lo = -x[1], h = (x[0] + x[1]) / scan;
    int best = 0;
    double best_sigma = -1.0;
    for (int k = 0; k <= scan; ++k) {
      const double sigma = c.stresses(lo + h * k).sigma;
      if (sigma > best_sigma) best_sigma = sigma, best = k;
    }
    const double a = lo + h * std::max(best - 1, 0), b = lo + h * std::min(best + 1, scan);
    out.theta_n = detail::brent_max([&](double th) { return c.stresses(th).sigma; }, a, b, 1e-9);
    out.sigma_max = c.stresses(out.theta_n).sigma;

    bool finite = true;
    for (const ResultField& field : result_fields) finite = finite && std::isfinite(out.*field.member);
    if (!finite) return false;
    if (!sensitivities) return true;
    // outputs as duals of (x, p); total derivatives d y / d p = dy/dp + dy/dx dx/dp
    const D slip_d = D::variable(op.slip, 3), speed_d = D::variable(op.speed, 5);
    const D theta_f = D::variable(x[0], 0), theta_r = D::variable(x[1], 1);
    const SpeedRatios<D> ratio_d = speed_ratios(slip_d);
    const D e4 = lin.td * speed_d * ratio_d.travel;
    const D eff = input == Input::Axle      ? lin.td * R * ratio_d.travel / (ratio_d.rim * f.torque)
                  : input == Input::Vehicle ? f.torque * ratio_d.rim / (lin.td * R * ratio_d.travel)
                                            : D(0.0);
    const std::array<const D*, output_count> ys{{&lin.td, &f.torque, nullptr, &f.compaction, &theta_f, &theta_r,
                                                 &f.sinkage, &f.slip_sinkage, &e4, &eff}};
    for (int i = 0; i < output_count; ++i) {
      const D y = ys[i] ? *ys[i] : f.torque / R;
      for (int j = 0; j < N - 3; ++j) {
        double d = y.g[3 + j];
        for (int k = 0; k < 3; ++k) d += y.g[k] * lin.dxdp(k, j);
        out.sensitivity[i][j] = d;
      }
    }
    return true;
  }

  /// State of one call's correctors (what the KINSOL callbacks read and write).
  struct Workspace {
    OperatingPoint op{};                  ///< the operating point of the 3-unknown corrector
    Domain domain = Domain::Inside;       ///< of the last evaluation
    bool exact = false;                   ///< a fresh Jacobian at every iteration
    bool has_jacobian = false;            ///< jacobian is the corrector's (seeded or evaluated)
    bool last_expected = false;           ///< the next iterate is expected to converge (see residual3)
    bool dual_tried = false;              ///< an iterate of this corrector was evaluated by linearised()
    Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();
    double last_norm = INFINITY;          ///< max-norm of the residual at the previous iteration (inf: none)
    Eigen::Vector3d last_u = Eigen::Vector3d::Zero(), last_f = Eigen::Vector3d::Zero();  ///< that iterate
    Vec4 y0{}, tangent{};                 ///< the arclength constraint
    double ds = 0.0;
    bool has_jacobian4 = false;
    Vec4 jacobian4_at{};
    Eigen::Matrix4d jacobian4 = Eigen::Matrix4d::Zero();
  };
  /// The work of one call.
  struct Work {
    int evaluations = 0, iterations = 0, flag = 0;
    double cost = 0.0;  ///< against numerics.max_evaluations (see count())
    const char* reason = "";
  };

  static constexpr const char* no_exit_message =
      "no rest state (slip 0, alpha 0): the unloading curve (kc2, kphi2, n2) does not bring the stress back to 0 "
      "before the exit angle reaches pi/2";
  static constexpr const char* work_limit_message =
      "the solve reached numerics.max_evaluations residual evaluations";

  mutable std::mutex mutex_;  // serialises calls on one Solver
  Problem pb_;
  const QuadratureRule* rule_;
  detail::Kinsol newton_;     // 3 unknowns: the corrector in slip
  detail::Kinsol arclength_;  // 4 unknowns: the corrector in arclength near a fold
  Workspace ws_;
  Work work_;
  detail::Linearisation<6> lin_;  // linearised(): valid within one call
  OperatingPoint lin_op_{};
  Vec3 lin_x_{};
  bool lin_valid_ = false;
  detail::WarmStart warm_;
  detail::Branches branches_;
  detail::Branch* half_ = &branches_.half[0];  ///< the half of the current call

  /// The operating point at |slip| = sigma on the current half (at sigma = 0 of the braking half, slip -0.0).
  OperatingPoint op_at(double sigma) const noexcept { return {half_->dir * sigma, half_->load, half_->speed}; }
  /// The largest |slip| of the current half: below 1 when driving; the locked wheel, 1, when braking.
  double reach_max() const noexcept { return half_->dir > 0.0 ? 1.0 - 1e-12 : 1.0; }
  /// |slip| = sigma is a valid slip of the current half: below 1 driving, up to 1 braking.
  bool in_reach(double sigma) const noexcept { return half_->dir > 0.0 ? sigma < 1.0 : sigma <= 1.0; }
  TrackedEnd tracked_;
};

inline Result Solver::solve(const OperatingPoint& op, Sensitivities want) {
  detail::require(op.slip >= -1.0 && op.slip < 1.0, "slip", op.slip, "in [-1, 1)");
  detail::require_positive("load", op.load);
  detail::require_positive("peripheral_speed", op.speed);
  Result r = try_solve(op, want);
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
  if (m.weight == 1.0) {
    out = roll;
  } else {
    const Result rest = detail::static_result(pb_.wheel, pb_.terrain, *rule_, load, sens);
    if (!rest.converged() || (m.weight == 0.0 && !roll.converged())) {
      out = rest;  // at rest the rolling state only gives the speed derivatives
    } else if (!roll.converged()) {
      out = roll;
    } else {
      out = roll;
      const double w = m.weight;
      for (const ResultField& f : result_fields) out.*f.member = w * (roll.*f.member) + (1.0 - w) * (rest.*f.member);
      const double omega_b = m.r_omega / R;  // in the branch's frame
      out.e1 = out.qd * omega_b;
      out.e2 = out.lcd * m.v;
      out.e3 = out.qd / R * (m.r_omega - m.v);  // eq. 41: (Qd/R)(R omega - V)
      out.e4 = out.td * m.v;
      out.energy_residual = out.e1 - out.e2 - out.e3 - out.e4;
      out.warnings = Warning::LowSpeed | (roll.warnings & Warning::RateLawExtrapolated) |
                     (out.qd > 0.0 ? 0u : unsigned{Warning::NoInputPower}) |
                     (out.lcd > 0.0 ? 0u : unsigned{Warning::NoCompaction});
      if (sens) {
        const double ve = m.ue;
        for (int i = 0; i < output_count; ++i) {
          const double fr = roll.*output_members[i], fs = rest.*output_members[i], fi = roll.sensitivity[i][0];
          out.motion_sensitivity[i][0] = m.du_dv / ve * (fr - fs) - w * fi / ve;       // d/dV
          out.motion_sensitivity[i][1] = R * (m.du_dr / ve * (fr - fs) + w * fi / ve);  // d/d omega
          out.sensitivity[i].fill(NAN);
          out.sensitivity[i][1] = w * roll.sensitivity[i][1] + (1.0 - w) * rest.sensitivity[i][1];
        }
        // E4 = Td V (recomputed, not blended)
        auto& e4 = out.motion_sensitivity[static_cast<int>(Output::E4)];
        const auto& td = out.motion_sensitivity[static_cast<int>(Output::Td)];
        e4 = {{td[0] * m.v + out.td, td[1] * m.v}};
        out.sensitivity[static_cast<int>(Output::E4)][1] = out.sensitivity[static_cast<int>(Output::Td)][1] * m.v;
      }
    }
  }
  if (m.weight == 1.0 && sens && out.converged()) {
    // the chain rule through i = (R omega - V)/u and u = max(|V|, |R omega|)
    const double di_dv = (-1.0 - m.slip * m.du_dv) / m.u, di_dr = (1.0 - m.slip * m.du_dr) / m.u;
    for (int i = 0; i < output_count; ++i) {
      const double fi = out.sensitivity[i][0], fu = out.sensitivity[i][2];
      out.motion_sensitivity[i][0] = fi * di_dv + fu * m.du_dv;
      out.motion_sensitivity[i][1] = R * (fi * di_dr + fu * m.du_dr);
    }
  }
  out.slip = m.slip;
  out.load = load;
  out.speed = V;
  out.peripheral_speed = m.u;
  if (m.mirrored) {  // x -> -x: the longitudinal force and torque change sign, and d/dV, d/d omega once more
    for (double Result::*f : {&Result::td, &Result::alpha, &Result::qd, &Result::driving_force}) out.*f = -(out.*f);
    out.end_state[2] = -out.end_state[2];
    out.end_qd = -out.end_qd;
    for (int i = 0; i < output_count; ++i) {
      const bool flips = i == static_cast<int>(Output::Td) || i == static_cast<int>(Output::Qd) ||
                         i == static_cast<int>(Output::DrivingForce);
      for (double& d : out.sensitivity[i]) d = flips ? -d : d;
      for (double& d : out.motion_sensitivity[i]) d = flips ? d : -d;
    }
  }
  return out;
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
