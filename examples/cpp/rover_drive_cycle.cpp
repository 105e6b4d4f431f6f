// SPDX-License-Identifier: MIT
// rover_drive_cycle: the four-wheel rover of rover_on_sand.cpp on the sand of Muro (1993), Table 1, through a
// whole drive cycle from what a simulator has each step: it drives off from rest, climbs a 10 degree hill, coasts,
// brakes to a stop and stands still (docs/model.md, "The wheel in motion").
//
// Each wheel has one terrawheel::Solver, called every step with
//     r = solver.try_solve_motion(V, omega_k, W_k, Sensitivities::OperatingParameters)
// the rover's travel speed, the wheel's angular velocity and load: the signed slip, the static state at rest and the
// low-speed treatment below 1 mm/s are the Solver's. The derivatives d/dV and d/domega of Td and Qd
// (Result::motion_sensitivity) make the linearly implicit Euler step; past the end of a wheel's branch the wheel
// saturates at the end's forces (Result::end_state[2], Result::end_qd), which the Solver tracks in load and speed.
//
// Dynamics (longitudinal): m dV/dt = sum_k Td_k - m g sin(beta(x)),  I domega_k/dt = T_k - Qd_k, where T_k is the
// motor (a geared DC motor, T = T_stall (u - omega/omega_0), u ramped 0 -> 1 over --ramp s) until --coast s, none
// while coasting, and a brake from --brake s: dry friction of capacity T_brake = 60 N m, -T_brake sgn(omega) on a
// turning wheel and, on a locked one (omega = 0), the reaction that holds it up to T_brake (a stick state). A
// friction torque cannot reverse a wheel: the step that would carry omega through 0 locks the wheel instead (so a
// braked wheel never turns against the rover's travel, which the model refuses beyond the low-speed band). A locked
// wheel skids past the end of its braked branch (the paper's sand ends it at a skid of about -0.78 on these wheels)
// and saturates at the end's forces, which have no slopes: the step that would carry V through 0 on such a skid
// ends at rest instead, the skid force its reaction (the same dry-friction rule for the travel). The hill:
// beta = --slope degrees for x in [0.05, 0.20) m, flat elsewhere. Loads: static split with the load transfer of the
// previous step's acceleration (cg 0.3 m high, wheelbase 0.8 m). With the defaults the rover coasts on level ground
// for 0.1 s (the soil alone would stop it in about 0.25 s) and the brakes stop it from 3.3 cm/s in 9 ms.
// Standing on the slope is out of reach: the static state has no force along the ground, so braked on the hill the
// rover creeps down at about 1 mm/s (docs/model.md, "Low speeds"; docs/embedding.md).
//
// The energy ledger: the motors' work equals the work dissipated in the soil, sum (Qd omega - Td V), plus that of
// the brakes, plus the kinetic and potential energy gained. The work of each step is taken with the forces the
// implicit step applied (the forces at the step's start plus their linear change over it) and the mean speeds of
// the step (a locked wheel's brake torque and a stopping step's skid force: the reactions it applied), so the
// ledger closes to round-off whatever the step; it is printed with each term.
//
// Usage: rover_drive_cycle [--duration s] [--rate Hz] [--slope deg] [--coast s] [--brake s] [--ramp s] [out.csv]
// Prints the phases, the ledger, and the wall time per step (median, p99, max: 4 wheels solved). Exit status 0;
// 1 if a wheel's state is outside the model (the reason printed) or the state became non-finite; 2 for bad options.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>

namespace {

using terrawheel::Output;
using terrawheel::Result;

constexpr double pi = 3.14159265358979323846;
constexpr int wheels = 4;
constexpr int td_row = static_cast<int>(Output::Td), qd_row = static_cast<int>(Output::Qd);

struct Config {
  double duration = 10.0, rate = 1000.0, slope = 10.0, coast = 5.0, brake = 5.1, ramp = 1.0;
  std::string csv = "rover_drive_cycle.csv";
};

double number(const char* flag, const char* text) {
  char* end = nullptr;
  const double v = text ? std::strtod(text, &end) : NAN;
  if (!text || end == text || *end != '\0' || !std::isfinite(v)) {
    std::fprintf(stderr, "rover_drive_cycle: %s needs a number\n", flag);
    std::exit(2);
  }
  return v;
}

Config parse(int argc, char** argv) {
  Config c;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&] {
      const char* flag = argv[k];
      return number(flag, k + 1 < argc ? argv[++k] : nullptr);
    };
    if (a == "--duration") c.duration = value();
    else if (a == "--rate") c.rate = value();
    else if (a == "--slope") c.slope = value();
    else if (a == "--coast") c.coast = value();
    else if (a == "--brake") c.brake = value();
    else if (a == "--ramp") c.ramp = value();
    else if (!a.empty() && a[0] != '-') c.csv = a;
    else {
      std::fprintf(stderr, "usage: rover_drive_cycle [--duration s] [--rate Hz] [--slope deg] [--coast s] "
                           "[--brake s] [--ramp s] [out.csv]\n");
      std::exit(2);
    }
  }
  if (!(c.duration > 0.0 && c.rate > 0.0 && c.slope >= 0.0 && c.slope < 30.0 && c.coast >= 0.0 &&
        c.brake >= c.coast && c.ramp >= 0.0)) {
    std::fprintf(stderr, "rover_drive_cycle: need duration, rate > 0, slope in [0, 30), brake >= coast >= 0\n");
    std::exit(2);
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const Config cfg = parse(argc, argv);
  // the rover (rover_on_sand.cpp): 100 kg, wheels R 0.15 m, B 0.12 m, I 0.5 kg m^2; motors 50 N m, 6 cm/s
  const double m = 100.0, g = 9.81, I = 0.5, R = 0.15, B = 0.12, L = 0.8, h = 0.3;
  const double stall = 50.0, omega_0 = 0.06 / R, brake_torque = 60.0;
  const terrawheel::Terrain terrain = terrawheel::presets::muro1993_terrain();
  const terrawheel::Wheel wheel{0.25 * m * g, R, B, 0.06};
  std::array<std::unique_ptr<terrawheel::Solver>, wheels> solver;
  for (auto& s : solver) s = std::make_unique<terrawheel::Solver>(wheel, terrain);
  auto slope_at = [&](double x) { return x >= 0.05 && x < 0.20 ? cfg.slope * pi / 180.0 : 0.0; };

  std::FILE* csv = std::fopen(cfg.csv.c_str(), "w");
  if (!csv) {
    std::perror(cfg.csv.c_str());
    return 2;
  }
  std::fprintf(csv, "t,x,V,beta,omega_f,omega_r,slip_f,slip_r,Td_f,Td_r,Qd_f,Qd_r,s_f,s_r,T_f,T_r,step_us\n");
  const double dt = 1.0 / cfg.rate;
  const long steps = std::lround(cfg.duration * cfg.rate);
  double V = 0.0, x = 0.0, accel = 0.0;
  std::array<double, wheels> omega{};
  double e_motor = 0.0, e_brake = 0.0, e_soil = 0.0, e_potential = 0.0;
  long saturated = 0, stops = 0;
  std::vector<double> step_us, cpu_us;  // wall and CPU time per step
  step_us.reserve(static_cast<std::size_t>(steps));
  cpu_us.reserve(static_cast<std::size_t>(steps));
  const char* phase = "";
  std::vector<const char*> seen;
  for (long n = 0; n < steps; ++n) {
    const double t = n * dt, beta = slope_at(x);
    const char* now = t < cfg.coast ? (x < 0.05 ? "drive off" : beta > 0.0 ? "climb" : "drive") : t < cfg.brake
                      ? "coast" : std::abs(V) > 1e-6 ? "brake" : "stand";
    if (now != phase && std::find(seen.begin(), seen.end(), now) == seen.end()) {  // each phase's first entry
      std::printf("t = %6.3f s: %-9s x = %.4f m, V = %.5f m/s\n", t, now, x, V);
      seen.push_back(now);
    }
    phase = now;
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    const double normal = m * g * std::cos(beta), downhill = m * g * std::sin(beta);
    const double front = std::max(0.5 * (normal * 0.5 * L - (downhill + m * accel) * h) / (0.5 * L), 0.05 * normal);
    std::array<double, wheels> T{}, dT{}, td{}, qd{}, td_v{}, td_w{}, qd_v{}, qd_w{}, slip{}, sink{};
    std::array<bool, wheels> skids{};  // saturated at the end of the branch
    const double u = cfg.ramp > 0.0 ? std::min(1.0, t / cfg.ramp) : 1.0;
    const bool braking = t >= cfg.brake;
    for (int k = 0; k < wheels; ++k) {
      const double load = k < 2 ? 0.5 * front : 0.5 * (normal - front);
      const Result r = solver[k]->try_solve_motion(V, omega[k], load, terrawheel::Sensitivities::OperatingParameters);
      if (r.converged()) {
        td[k] = r.td, qd[k] = r.qd, sink[k] = r.s;
        td_v[k] = r.motion_sensitivity[td_row][0], td_w[k] = r.motion_sensitivity[td_row][1];
        qd_v[k] = r.motion_sensitivity[qd_row][0], qd_w[k] = r.motion_sensitivity[qd_row][1];
      } else if (terrawheel::no_equilibrium(r.status) && std::isfinite(r.end_qd)) {
        td[k] = r.end_state[2], qd[k] = r.end_qd, sink[k] = r.end_s;  // saturated at the end of the branch
        skids[k] = true, ++saturated;
      } else {
        std::fprintf(stderr, "rover_drive_cycle: t = %.3f s, wheel %d (V %.6g m/s, omega %.6g rad/s, W %.1f N): %s "
                             "(%s)\n", t, k, V, omega[k], load, to_string(r.status), r.reason);
        return 1;
      }
      slip[k] = r.slip;
      if (t < cfg.coast) T[k] = stall * (u - omega[k] / omega_0), dT[k] = -stall / omega_0;
      // the soil's slopes only where they damp (dQd/domega >= 0, dTd/dV <= 0): elsewhere the mode is physically
      // unstable and stays explicit
      qd_w[k] = std::max(qd_w[k], 0.0), td_v[k] = std::min(td_v[k], 0.0);
    }
    // (1 - dt J) dx = dt f for x = (omega_1..4, V), J = [[diag(a), b], [c^T, d]], by elimination: each wheel's
    // d omega_k = p_k + q_k dV, then dV; a locked wheel's row is d omega = -omega (it stops within the step, its
    // brake torque the reaction), and a stopping step's is dV = -V (below)
    std::array<double, wheels> dw{}, p{}, q{};
    std::array<double, wheels> turn{};  // the sense a braked wheel turns in over the step
    std::array<bool, wheels> locked{};
    bool stop = false, tried_stop = false;
    double dv = 0.0, skid = 1.0;
    auto step = [&] {
      for (int k = 0; k < wheels; ++k) {
        if (locked[k]) {
          p[k] = -omega[k], q[k] = 0.0;
        } else {
          const double diag = 1.0 - dt * (dT[k] - qd_w[k]) / I;
          p[k] = dt * (T[k] - qd[k]) / I / diag, q[k] = -dt * qd_v[k] / I / diag;
        }
      }
      if (stop) {  // the saturated wheels' force that ends the step at rest, as a fraction of their skid force
        dv = -V;
        double need = m * dv / dt + downhill, have = 0.0;
        for (int k = 0; k < wheels; ++k) {
          dw[k] = p[k] + q[k] * dv;
          if (skids[k]) have += td[k];
          else need -= td[k] + td_w[k] * dw[k] + td_v[k] * dv;
        }
        skid = need / have;
        return;
      }
      double num = -downhill, den = 1.0;
      for (int k = 0; k < wheels; ++k) {
        num += td[k] + td_w[k] * p[k];
        den -= dt * (td_v[k] + td_w[k] * q[k]) / m;
      }
      dv = num * dt / m / den, skid = 1.0;
      for (int k = 0; k < wheels; ++k) dw[k] = p[k] + q[k] * dv;
    };
    // the torque a locked wheel's brake exerts: the soil's torque as the step applies it, plus the wheel's inertia
    auto reaction = [&](int k) { return qd[k] + qd_w[k] * dw[k] + qd_v[k] * dv + I * dw[k] / dt; };
    // The brake is dry friction of capacity brake_torque: a turning wheel feels -brake_torque sgn(omega); a wheel
    // whose step would carry omega through 0 locks instead (a friction torque cannot reverse the wheel); a locked
    // wheel stays locked while the torque that holds it is within the capacity, and turns under -brake_torque
    // sgn(omega) otherwise. Likewise the travel: past the end of its branch a wheel's force (saturated, without
    // slopes) is the skid of a sliding wheel, which cannot reverse the travel either, so a step that would carry V
    // through 0 with a saturated wheel ends at rest, their force the reaction that stops it (a fraction skid in
    // [0, 1] of it; otherwise, e.g. on a slope steep enough to reverse the rover by itself, the step stands). The
    // next step starts from the static state. The modes settle in a few passes.
    for (int k = 0; k < wheels; ++k) locked[k] = braking && omega[k] == 0.0, turn[k] = omega[k] > 0.0 ? 1.0 : -1.0;
    for (int pass = 0; pass <= wheels + 2; ++pass) {
      for (int k = 0; k < wheels; ++k)
        if (braking && !locked[k]) T[k] = -brake_torque * turn[k];
      step();
      bool changed = false;
      for (int k = 0; k < wheels && braking; ++k) {
        if (!locked[k] && !(turn[k] * (omega[k] + dw[k]) > 0.0)) {
          locked[k] = true, changed = true;  // it reaches 0 within the step
        } else if (locked[k] && omega[k] == 0.0 && std::abs(reaction(k)) > brake_torque) {
          locked[k] = false, changed = true;  // the brake slips: the wheel turns the way the soil drives it
          turn[k] = reaction(k) > 0.0 ? -1.0 : 1.0;
        }
      }
      const bool skidding = std::find(skids.begin(), skids.end(), true) != skids.end();
      if (!stop && !tried_stop && skidding && V * (V + dv) < 0.0) stop = tried_stop = changed = true;
      else if (stop && !(skid >= 0.0 && skid <= 1.0)) stop = false, changed = true;
      if (!changed) break;
    }
    stops += stop;
    const double V_old = V;
    V = stop ? 0.0 : V + dv;
    for (int k = 0; k < wheels; ++k) {
      if (locked[k]) T[k] = reaction(k);
      const double mean = omega[k] + 0.5 * dw[k];
      // the torques and forces the step applied: their values at its start plus their linear change over it
      const double T_applied = locked[k] ? T[k] : T[k] + dT[k] * dw[k];
      const double qd_applied = qd[k] + qd_w[k] * dw[k] + qd_v[k] * dv;
      const double td_applied = skids[k] ? skid * td[k] : td[k] + td_w[k] * dw[k] + td_v[k] * dv;
      (braking ? e_brake : e_motor) += (braking ? -1.0 : 1.0) * T_applied * mean * dt;
      e_soil += (qd_applied * mean - td_applied * 0.5 * (V_old + V)) * dt;
      omega[k] = locked[k] ? 0.0 : omega[k] + dw[k];
    }
    e_potential += downhill * 0.5 * (V_old + V) * dt;
    x += 0.5 * (V_old + V) * dt;
    accel = dv / dt;
    step_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    cpu_us.push_back(1e6 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    std::fprintf(csv, "%.4f,%.9g,%.9g,%.6g,%.9g,%.9g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.1f\n", t, x,
                 V, beta, omega[0], omega[2], slip[0], slip[2], td[0], td[2], qd[0], qd[2], sink[0], sink[2], T[0], T[2],
                 step_us.back());
    if (!std::isfinite(V)) {
      std::fprintf(stderr, "rover_drive_cycle: the state became non-finite at t = %.3f s\n", t);
      return 1;
    }
  }
  std::fclose(csv);
  double kinetic = 0.5 * m * V * V;
  for (double w : omega) kinetic += 0.5 * I * w * w;
  const double ledger = e_motor - e_soil - e_brake - kinetic - e_potential;
  std::printf("end: t = %.3f s, x = %.4f m, V = %.3g m/s, omega front %.3g rad/s, rear %.3g rad/s\n", steps * dt, x, V,
              omega[0], omega[2]);
  std::printf("energy: motors %.4f J = soil %.4f J + brakes %.4f J + kinetic %.4f J + potential %.4f J; "
              "residual %.3g J (%.2g of the motors' work)\n",
              e_motor, e_soil, e_brake, kinetic, e_potential, ledger, ledger / e_motor);
  std::printf("wheel steps saturated at the end of the branch: %ld; steps ended at rest by a skid: %ld\n", saturated,
              stops);
  auto quantiles = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))]; };
    return std::array<double, 3>{{at(0.5), at(0.99), v.back()}};
  };
  const std::array<double, 3> wall = quantiles(step_us), cpu = quantiles(cpu_us);
  std::printf("wall time per step (4 wheels solved): median %.1f us, p99 %.1f us, max %.1f us over %zu steps\n",
              wall[0], wall[1], wall[2], step_us.size());
  std::printf("CPU time per step: median %.1f us, p99 %.1f us, max %.1f us (wall minus CPU: time the process "
              "waited for a core)\n", cpu[0], cpu[1], cpu[2]);
  std::printf("CSV: %s\n", cfg.csv.c_str());
  return 0;
}
