// SPDX-License-Identifier: MIT
#pragma once
/// \file solver.hpp
/// The equilibrium of one wheel on one terrain: the branch of eqs. 21, 17 and 35 in theta_f, theta_r and Td,
/// followed in slip from the rest state by predictor-corrector continuation (KINSOL correctors, exact dual-number
/// Jacobians), with its ends located, and the sensitivities of a solution by the implicit function theorem
/// (docs/model.md, "The equilibrium branch"). The bodies are compiled into the library (terrawheel::terrawheel):
/// this header pulls in neither SUNDIALS nor the dual-number instantiations of the solver.
///
/// Thread safety: distinct Solvers share nothing mutable (the quadrature cache is read-only once built, and locked
/// while it is built) and run concurrently on distinct threads. Calls on one Solver from several threads are
/// serialised by its mutex. Every call returns the state of the branch at its operating point, whatever was
/// solved before (to the solver tolerance), so the order of calls does not change the answers.

#include <memory>

#include "terrawheel/forces.hpp"
#include "terrawheel/motion.hpp"
#include "terrawheel/options.hpp"
#include "terrawheel/parameters.hpp"
#include "terrawheel/results.hpp"

namespace terrawheel {

/// Everything that defines one wheel on one terrain: the wheel (its load and peripheral speed are the defaults of
/// every call), the terrain, the readings of the paper and the numerical settings.
struct Problem {
  Wheel wheel;
  Terrain terrain;
  ModelOptions options{};
  NumericalOptions numerics{};
};

/// Throws std::invalid_argument naming the first invalid field.
inline void validate(const Problem& p) {
  validate(p.wheel);
  validate(p.terrain);
  validate(p.options);
  validate(p.numerics);
}

/// Throws the error that matches a failed Result: std::invalid_argument for bad input, NoEquilibriumError past
/// the end of the branch (or without one), SolverError otherwise; nothing for a converged Result.
void throw_if_failed(const Result& r);

namespace engine {
class Solver;
}

/// Solves the wheel's equilibrium on one terrain over the signed slip range. Construct once (per wheel, per
/// thread), then call try_solve() or solve() at each operating point (slip, load, peripheral speed), or
/// try_solve_motion() with what a simulator has each step. Movable, not copyable (it holds the branch followed so
/// far); a moved-from Solver may only be assigned to or destroyed.
class Solver {
 public:
  /// Throws std::invalid_argument naming the first invalid field of the problem.
  explicit Solver(const Problem& problem);
  Solver(const Wheel& wheel, const Terrain& terrain, const ModelOptions& options = {},
         const NumericalOptions& numerics = {});
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;
  ~Solver();

  const Problem& problem() const noexcept;
  /// The wheel as constructed: its load and peripheral speed are the defaults of try_solve(slip).
  const Wheel& wheel() const noexcept { return problem().wheel; }
  const Terrain& terrain() const noexcept { return problem().terrain; }
  const ModelOptions& options() const noexcept { return problem().options; }
  const NumericalOptions& numerics() const noexcept { return problem().numerics; }

  /// Forgets the previous solution and the branch: the next call does exactly what it would do on a new Solver.
  void reset() noexcept;

  /// The equilibrium at signed slip i in [-1, 1) (docs/model.md, "Braking") for the wheel's load and reference
  /// speed u (the peripheral speed R omega when driving, i >= 0; the travel speed V when braking, i < 0; i = -1 is
  /// the locked wheel). Never throws, never allocates: failures are reported in Result::status and Result::reason.
  /// A call at the operating point of the previous call when that converged (the same slip, its sign included,
  /// load, speed and sensitivities) returns its Result again without a solve: iterations and evaluations 0.
  Result try_solve(double slip, Sensitivities want = Sensitivities::None) noexcept {
    return try_solve(OperatingPoint{slip, wheel().load, wheel().peripheral_speed}, want);
  }
  /// At slip i and axle load W [N].
  Result try_solve(double slip, double load, Sensitivities want = Sensitivities::None) noexcept {
    return try_solve(OperatingPoint{slip, load, wheel().peripheral_speed}, want);
  }
  /// At slip i, axle load W [N] and reference speed u = max(V, R omega) [m/s]: a simulator's call at every step.
  Result try_solve(double slip, double load, double peripheral_speed,
                   Sensitivities want = Sensitivities::None) noexcept {
    return try_solve(OperatingPoint{slip, load, peripheral_speed}, want);
  }
  Result try_solve(const OperatingPoint& op, Sensitivities want = Sensitivities::None) noexcept;

  /// As try_solve(), but throws (see throw_if_failed).
  Result solve(double slip, Sensitivities want = Sensitivities::None) {
    return solve(OperatingPoint{slip, wheel().load, wheel().peripheral_speed}, want);
  }
  Result solve(double slip, double load, Sensitivities want = Sensitivities::None) {
    return solve(OperatingPoint{slip, load, wheel().peripheral_speed}, want);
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
    return try_solve_motion(travel_speed, angular_velocity, wheel().load, want, low_speed);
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
    return try_solve_towed(wheel().peripheral_speed, wheel().load, want);
  }
  Result try_solve_towed(double travel_speed, double load, Sensitivities want = Sensitivities::None) noexcept;
  /// As try_solve_towed(), but throws (see throw_if_failed).
  Result solve_towed(double travel_speed, double load, Sensitivities want = Sensitivities::None);

  /// The static state (V = omega = 0) at axle load W [N]: the wheel pressed into the soil without rolling
  /// (docs/model.md, "The static state"); with d/d load if `want` is not None.
  Result static_state(double load, Sensitivities want = Sensitivities::None) const noexcept;

  /// Forces and residuals at any trial state (theta_f, theta_r, Td), for tests and diagnostics.
  ContactForces evaluate(double slip, double theta_f, double theta_r, double td) const {
    return evaluate(OperatingPoint{slip, wheel().load, wheel().peripheral_speed}, theta_f, theta_r, td);
  }
  ContactForces evaluate(const OperatingPoint& op, double theta_f, double theta_r, double td) const;

  /// Stresses of a converged Result of this problem on `points` angles evenly spaced from -theta_r to theta_f.
  /// Throws std::invalid_argument if the Result did not converge or is not an equilibrium of this problem.
  Distribution distribution(const Result& r, int points = 101) const;

 private:
  friend engine::Solver& engine_of(Solver& solver) noexcept;
  std::unique_ptr<engine::Solver> engine_;
};

}  // namespace terrawheel
