// SPDX-License-Identifier: MIT
// Solves the paper's case at 10 % slip through the installed package; exit 0 only for a converged, sane result.
#include <cmath>
#include <cstdio>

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
  return 0;
}
