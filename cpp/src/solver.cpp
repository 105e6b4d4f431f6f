// SPDX-License-Identifier: MIT
// terrawheel::Solver: the public face of the engine (engine.hpp), compiled once into the library.

#include "terrawheel/solver.hpp"

#include <cstdio>
#include <stdexcept>

#include "engine.hpp"

namespace terrawheel {

engine::Solver& engine_of(Solver& solver) noexcept { return *solver.engine_; }

void throw_if_failed(const Result& r) {
  char buf[320];
  switch (r.status) {
    case Status::Converged: return;
    case Status::InvalidInput:
      detail::invalid({r.slip, r.load, r.peripheral_speed}, /*raise=*/true);  // names the value where it can
      throw std::invalid_argument(r.reason);
    case Status::Fold:
    case Status::TractionLimit:
    case Status::ContactVanishes:
    case Status::SinksPastRadius:
    case Status::NoRestState: {
      if (std::isfinite(r.last_solved_slip))
        std::snprintf(buf, sizeof buf, "no equilibrium at slip %g (load %g N, peripheral speed %g m/s): %s; the "
                      "equilibrium branch ends at slip %.10g", r.slip, r.load, r.peripheral_speed, r.reason,
                      r.last_solved_slip);
      else
        std::snprintf(buf, sizeof buf, "no equilibrium at slip %g (load %g N, peripheral speed %g m/s): %s", r.slip,
                      r.load, r.peripheral_speed, r.reason);
      throw NoEquilibriumError(r.status, r.slip, r.last_solved_slip, buf);
    }
    case Status::WorkLimit:
    case Status::SolverFailure:
      std::snprintf(buf, sizeof buf, "solver did not converge at slip %g (load %g N, peripheral speed %g m/s): %s "
                    "(KINSOL flag %d)", r.slip, r.load, r.peripheral_speed, r.reason, r.kinsol_flag);
      throw SolverError(r.kinsol_flag, buf);
  }
}

Solver::Solver(const Problem& problem) : engine_(std::make_unique<engine::Solver>(problem)) {}
Solver::Solver(const Wheel& wheel, const Terrain& terrain, const ModelOptions& options,
               const NumericalOptions& numerics)
    : Solver(Problem{wheel, terrain, options, numerics}) {}
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;
Solver::~Solver() = default;

const Problem& Solver::problem() const noexcept { return engine_->problem(); }
void Solver::reset() noexcept { engine_->reset(); }

Result Solver::try_solve(const OperatingPoint& op, Sensitivities want) noexcept { return engine_->try_solve(op, want); }
Result Solver::solve(const OperatingPoint& op, Sensitivities want) { return engine_->solve(op, want); }

Result Solver::try_solve_motion(double travel_speed, double angular_velocity, double load, Sensitivities want,
                                double low_speed) noexcept {
  return engine_->try_solve_motion(travel_speed, angular_velocity, load, want, low_speed);
}
Result Solver::solve_motion(double travel_speed, double angular_velocity, double load, Sensitivities want,
                            double low_speed) {
  return engine_->solve_motion(travel_speed, angular_velocity, load, want, low_speed);
}

Result Solver::try_solve_towed(double travel_speed, double load, Sensitivities want) noexcept {
  return engine_->try_solve_towed(travel_speed, load, want);
}
Result Solver::solve_towed(double travel_speed, double load, Sensitivities want) {
  return engine_->solve_towed(travel_speed, load, want);
}

Result Solver::static_state(double load, Sensitivities want) const noexcept {
  return engine_->static_state(load, want);
}

ContactForces Solver::evaluate(const OperatingPoint& op, double theta_f, double theta_r, double td) const {
  return engine_->evaluate(op, theta_f, theta_r, td);
}

Distribution Solver::distribution(const Result& r, int points) const { return engine_->distribution(r, points); }

}  // namespace terrawheel
