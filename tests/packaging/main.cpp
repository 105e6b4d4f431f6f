// SPDX-License-Identifier: MIT
// Solves the paper's case at 10 % slip through the installed package, then a braking wheel in motion as the README's
// simulator loop calls it (the Solvers in a vector: movable); exit 0 only for converged, sane results.
#include <cmath>
#include <cstdio>
#include <vector>

#include <terrawheel/terrawheel.hpp>
#include <terrawheel/version.hpp>
#include <terrawheel/wheel_slip.hpp>

int main() {
  using namespace terrawheel;
  Solver solver(presets::muro1993_wheel(), presets::muro1993_terrain());
  const double slip = slip_ratio(/*V=*/0.9, /*R omega=*/1.0);  // eq. 2: 10 %
  const Result r = solver.try_solve(slip, solver.wheel().load);
  std::printf("terrawheel %s: i_d = %.3f: %s, Td = %.2f N, Qd = %.3f N m, s = %.2f mm\n", TERRAWHEEL_VERSION,
              r.slip, to_string(r.status), r.td, r.qd, 1e3 * r.s);
  const bool ok = r.converged() && std::abs(r.slip - 0.1) < 1e-12 && std::isfinite(r.td) && r.td > 0.0 &&
                  r.td < r.load && r.qd > 0.0 && r.s > 0.0 && r.s < solver.wheel().radius;
  if (!ok) {
    std::fprintf(stderr, "unexpected result (KINSOL flag %d: %s)\n", r.kinsol_flag, r.reason);
    return 1;
  }
  std::vector<Solver> wheels;
  for (int k = 0; k < 4; ++k) wheels.emplace_back(presets::muro1993_wheel(), presets::muro1993_terrain());
  const double V = 0.07, omega = 0.9 * V / wheels[0].wheel().radius;  // braking: slip 0.9 - 1 = -0.1
  const Result m = wheels[3].try_solve_motion(V, omega, wheels[3].wheel().load, Sensitivities::OperatingParameters);
  const double dtd_dv = m.derivative(Output::Td, Input::TravelSpeed);
  std::printf("braking at V = %.3f m/s, R omega = %.4f m/s: %s, slip %.3f, Td = %.2f N, dTd/dV = %.1f N s/m\n", V,
              omega * wheels[3].wheel().radius, to_string(m.status), m.slip, m.td, dtd_dv);
  if (!(m.ok() && std::abs(m.slip + 0.1) < 1e-12 && m.td < 0.0 && std::isfinite(dtd_dv))) {
    std::fprintf(stderr, "unexpected braked result: %s\n", m.reason);
    return 1;
  }
  return 0;
}
