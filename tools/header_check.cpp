// SPDX-License-Identifier: MIT
// What an embedder compiles: the public header and its main calls (a solve with sensitivities, a sweep, a
// tabulated wheel), so the templates behind them are instantiated under tools/check_headers.sh's warnings.
#include <terrawheel/terrawheel.hpp>

int main() {
  const terrawheel::Problem problem{terrawheel::presets::muro1993_wheel(), terrawheel::presets::muro1993_terrain()};
  terrawheel::Solver solver(problem);
  const terrawheel::Result r = solver.try_solve(0.1, problem.wheel.load, problem.wheel.peripheral_speed,
                                                terrawheel::Sensitivities::All);
  const terrawheel::SweepResult sweep = terrawheel::sweep(problem, {0.0, 0.1});
  terrawheel::TableBox box;
  box.load_min = 0.9 * problem.wheel.load;
  box.load_max = 1.1 * problem.wheel.load;
  box.speed_min = 0.9 * problem.wheel.peripheral_speed;
  box.speed_max = 1.1 * problem.wheel.peripheral_speed;
  const auto table = terrawheel::TabulatedWheel::build(problem, box);
  const auto t = table.evaluate(0.1, problem.wheel.load, problem.wheel.peripheral_speed);
  return r.converged() && !sweep.points.empty() && t.ok() ? 0 : 1;
}
