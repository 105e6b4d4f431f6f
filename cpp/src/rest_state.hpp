// SPDX-License-Identifier: MIT
#pragma once
/// \file rest_state.hpp
/// The start of the branch: the rest state of the flow chart (i_d = 0, alpha = 0) and, where Newton from it does
/// not reach the slip-0 equilibrium, the homotopy in Td from rest (docs/model.md, "The equilibrium branch").

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

#include "branch.hpp"
#include "corrector.hpp"
#include "terrawheel/detail/dual.hpp"
#include "terrawheel/detail/search.hpp"
#include "terrawheel/forces.hpp"
#include "terrawheel/results.hpp"
#include "terrawheel/stress.hpp"
#include "tuning.hpp"

namespace terrawheel {
namespace detail {

constexpr const char* no_exit_message =
    "no rest state (slip 0, alpha 0): the unloading curve (kc2, kphi2, n2) does not bring the stress back to 0 "
    "before the exit angle reaches pi/2";
constexpr const char* work_limit_message = "the solve reached numerics.max_evaluations residual evaluations";

/// The rest state of the flow chart (i_d = 0, alpha = 0) at the branch's load and speed: theta_r from the exit
/// condition for each theta_f, theta_f from the vertical balance, both by bracketed root finding.
inline bool rest_state(Corrector& c, Branch& half, Vec3& rest) noexcept {
  const Problem& pb = c.problem();
  const OperatingPoint op = half.point(0.0);
  constexpr double half_pi = 0.5 * M_PI, tiny = 1e-9;
  auto theta_r_for = [&](double theta_f) -> double {
    auto exit = [&](double tr) {
      return ContactStress(pb.wheel, op, pb.terrain, pb.options, theta_f, tr, 0.0).exit_residual();
    };
    const double sw = ContactStress(pb.wheel, op, pb.terrain, pb.options, theta_f, 0.0, 0.0).theta_switch();
    double lo = std::max(-sw, -theta_f) + tiny, hi = half_pi - tiny, flo = exit(lo), fhi = exit(hi);
    // the stress state ends before pi/2 (at the exit: stress.hpp): bisect towards that end until the exit
    // residual is negative there (a bracket) or the end is located to 1e-12 with the residual still positive (no
    // exit angle closes the unloading curve)
    while (std::isnan(fhi) && flo > 0.0 && hi - lo > 1e-12) {
      const double mid = 0.5 * (lo + hi), f = exit(mid);
      if (std::isnan(f)) hi = mid;
      else if (f > 0.0) lo = mid, flo = f;
      else hi = mid, fhi = f;
    }
    if (!(flo > 0.0) || !(fhi < 0.0)) return NAN;
    return illinois(exit, lo, hi, flo, fhi, 1e-13);
  };
  bool no_exit = false;  // at the last theta_f tried, no exit angle below pi/2 closes the unloading curve
  auto vertical = [&](double theta_f) -> double {
    const double theta_r = theta_r_for(theta_f);
    no_exit = std::isnan(theta_r);
    c.count(false);
    const ContactForces f = evaluate_forces<double, double>(pb.wheel, op, pb.terrain, pb.options, c.rule(),
                                                            theta_f, theta_r, 0.0);
    return f.domain == Domain::Inside ? f.residual[0] : NAN;
  };
  // bracket the vertical balance from Bekker's rigid-wheel sinkage z0 = (3W / ((3 - n) B k sqrt(2R)))^(2/(2n+1))
  // (front contact only, so somewhat deeper than this model's), stepping by 0.8x or 1.25x; a grid of shallow to
  // deep contacts is the fallback.
  double lo = NAN, flo = NAN, hi = NAN, fhi = NAN;
  {
    const double R = pb.wheel.radius, B = pb.wheel.width, n = pb.terrain.n1;
    const double k = pb.terrain.kc1 / B + pb.terrain.kphi1;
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
      half.start = Status::SinksPastRadius;
      half.start_reason = "the wheel sinks to its axle at rest: the soil cannot carry the load";
    } else {
      half.start = Status::NoRestState;
      half.start_reason = no_exit ? no_exit_message : "no rest state (slip 0, alpha 0): the vertical balance "
                                                         "has no root";
    }
    return false;
  }
  const double tf = illinois(vertical, lo, hi, flo, fhi, 1e-10);
  rest = {tf, theta_r_for(tf), 0.0};
  if (std::isfinite(rest[1])) return true;
  half.start = Status::NoRestState;
  half.start_reason = no_exit_message;
  return false;
}

/// The slip-0 equilibrium connected to the rest state, where Newton from the rest state does not reach it: the
/// homotopy Td = h Td_model (eq. 35), h from 0 (the rest state: Td = 0, alpha = 0) to 1, in steps of h by Newton
/// with the exact Jacobian (at most numerics.max_iterations per step). Where the path leaves the domain there is
/// no slip-0 equilibrium connected to rest (Status::NoRestState); where it stalls inside, a SolverFailure.
inline bool rest_homotopy(Corrector& c, Branch& half, const Vec3& rest, Vec3& x) noexcept {
  using Dual3 = Dual<3>;
  const Problem& pb = c.problem();
  const OperatingPoint op = half.point(0.0);
  x = rest;
  bool boundary = false;  // a trial since the last accepted step left the domain
  double h = 0.0, dh = tuning::first_homotopy_step;
  while (h < 1.0) {
    if (c.out_of_work()) {
      half.start = Status::WorkLimit;
      half.start_reason = work_limit_message;
      return false;
    }
    const double to = std::min(1.0, h + dh);
    Vec3 y = x;
    bool ok = false;
    for (int it = 0; it < std::min(tuning::corrector_iterations, pb.numerics.max_iterations) && !ok; ++it) {
      c.count(true);
      const Dual3 td = Dual3::variable(y[2], 2) * op.load;
      const BasicContactForces<Dual3> f = evaluate_forces<Dual3, double>(
          pb.wheel, op, pb.terrain, pb.options, c.rule(), Dual3::variable(y[0], 0), Dual3::variable(y[1], 1),
          td);
      if (f.domain != Domain::Inside) {
        boundary = true;
        break;
      }
      const std::array<Dual3, 3> r{f.residual[0], f.residual[1], (td - to * f.td_model) / op.load};
      Eigen::Matrix3d j;
      Eigen::Vector3d v;
      for (int a = 0; a < 3; ++a) {
        v[a] = r[a].v;
        for (int b = 0; b < 3; ++b) j(a, b) = r[a].g[b];
      }
      ok = v.cwiseAbs().maxCoeff() <= pb.numerics.tolerance;
      if (ok) break;
      const Eigen::Vector3d d = j.partialPivLu().solve(v);
      if (!d.allFinite() || d.cwiseAbs().maxCoeff() > tuning::max_correction) break;  // a step off the path
      for (int a = 0; a < 3; ++a) y[a] -= d[a];
    }
    if (ok && y[0] >= min_entry_angle) {
      x = y, h = to;
      dh = std::min(2.0 * dh, tuning::max_homotopy_step);
      boundary = false;
      continue;
    }
    dh *= 0.25;
    if (dh < tuning::min_homotopy_step) {
      half.start = boundary ? Status::NoRestState : Status::SolverFailure;
      half.start_reason = boundary ? "no equilibrium at slip 0 connected to the rest state: raising Td from 0 "
                                       "to the model's, the state leaves the domain"
                                     : "no equilibrium at slip 0 near the rest state (KINSOL failed, and so "
                                       "did the homotopy from rest)";
      return false;
    }
  }
  return true;
}

}  // namespace detail
}  // namespace terrawheel
