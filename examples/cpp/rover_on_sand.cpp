// SPDX-License-Identifier: MIT
// vehicle_on_sand: a four-wheel vehicle drives off from rest on the sand of Muro (1993), Table 1.
//
// Longitudinal dynamics only, every wheel driven with the same torque:
//   vehicle  m dV/dt = sum_k Td_k - 0.5 rho CdA V^2
//   wheel k  I domega_k/dt = T(t) - Qd_k
// Td_k (effective driving force, eq. 35) and Qd_k (driving torque the soil resists with, eq. 22) come from one
// terrawheel::Solver per wheel, constructed once and called every step with try_solve(slip_k, W_k): warm-started
// from that wheel's previous state, no allocation. The slip i_k = slip_ratio(V, R omega_k) (wheel_slip.hpp, eq. 2).
// The axle loads include the load transfer of the vehicle's acceleration a: W_front/rear axle =
// m g l_rear/front / L -/+ m a h / L (rigid body, no pitch dynamics), split equally between left and right.
// Defaults: the paper's wheel (R = 0.16 m, B = 0.095 m, peripheral speed 7.07 cm/s for the soil's rate effect);
// m = 620 kg, so each wheel carries the paper's W = 1.52 kN at rest; I = 0.5 kg m^2 per wheel (wheel and drivetrain);
// wheelbase 1.6 m with the centre of gravity midway, 0.5 m above the ground; CdA = 0.8 m^2; the torque is ramped
// linearly from 0 to its final value over 2 s.
//
// Integrator: linearly implicit (Rosenbrock-) Euler at 1 kHz. The wheel-spin mode is stiff: with
// i = 1 - V/(R omega), d(domega/dt)/domega = -(dQd/di)(1 - i)/(I omega) grows without bound as the wheel slows, and
// near rest, where the slip is regularised (R omega < v_eps), it reaches -(dQd/di) R/(I v_eps), of order -1e4 1/s
// for the defaults. Explicit Euler, and semi-implicit (symplectic) Euler, which is explicit in this first-order
// mode, are unstable there at dt = 1 ms (dt |lambda| >> 2): in the default run the slip then alternates between 0
// and up to ~0.12 from one step to the next for the first 0.2 s of the drive-off, held only by omega >= 0. Each
// step therefore solves (1 - dt J) dx = dt f(x) for x = (omega_1..4, V), with J built from the slopes dQd/di and
// dTd/di (a second, warm-started solve at i + 1e-4, refreshed when the slip or the load has moved) and the
// derivatives of the slip with respect to omega and V. J has the arrowhead structure of four wheels coupled through
// V, so the 5x5 system is solved in closed form. Only the stabilising part of J is kept (dTd/di clipped at 0): past
// the maximum of Td the slip mode is physically unstable (more slip, more sinkage, less Td: the wheel digs in), and
// an implicit step would damp that growth, so it stays explicit. The method is first order for any J; J only
// decides stability. Checked: the slips change smoothly from step to step, without step-to-step oscillation, and the
// final speed of the default run converges at first order in dt from 0.5 to 4 kHz.
//
// Rest and low speed. Muro's model describes a rolling, driven wheel; even at i = 0 it gives Qd > 0 and Td > 0
// (the rim slides through the contact, docs/model.md). The example therefore
//   - keeps omega >= 0 and V >= 0 as constraints of the step: the soil resists motion but does not drive it
//     backwards, so a wheel at rest starts turning only once T exceeds Qd(i = 0, W) (printed at start-up), and a
//     vehicle with negative sum Td stops rather than reverses;
//   - fades Td in with the wheel's rotation, Td_applied = min(1, R omega / v_eps) Td (v_eps = 0.01 m/s, the slip's
//     regularisation speed), so a vehicle on wheels that have not started to turn stays at rest;
//   - takes the forces at i = 0 when the vehicle runs ahead of a wheel (R omega < V: a dragged, braking wheel,
//     outside the model), with Td faded out over v_eps of overrun (factor 1 - (V - R omega)/v_eps, clamped to
//     [0, 1]), so that a dragged wheel does not push. This happens at the drive-off: the rear wheels, loaded by the
//     acceleration, start to turn later than the front ones and are overrun by up to ~1 cm/s for about 0.1 s.
// The soil's rate effect is evaluated at the paper's peripheral speed (7.07 cm/s, the plate tests' range), not at
// the vehicle's speed: Solver holds Wheel::peripheral_speed fixed, and lambda V^kappa fitted on cm/s plate speeds
// would stiffen the soil about 90-fold at 1 m/s. The wheel forces are thus quasi-static functions of slip and load.
//
// No equilibrium. The equilibrium branch of a wheel ends at a slip that depends on its load (printed at start-up for
// the static load, where Td has fallen to about -W; lighter wheels reach larger slips, with a Td that ends higher);
// past it try_solve() reports Status::NoEquilibrium (or SinksPastRadius), with the last slip that solved in
// Result::last_solved_slip. A wheel past the end is treated as spinning at the end of its branch: its forces are
// those of the branch end at its current load (solved at last_solved_slip less 2e-4), so its traction saturates at
// the branch-end Td (about -W at the static load: the wheel digs in and brakes the vehicle) and the soil resists with
// the branch-end Qd, while omega keeps its own dynamics.
// A failed try_solve() runs a continuation from rest before it reports (tens of ms), so each wheel remembers the end:
// found at start-up for its static load, and again from every NoEquilibrium report; steps past it cost one
// warm-started solve. The end moves with the load: down (heavier wheel) shows as a report at the remembered end; up
// (lighter by more than 5 %) is looked for again at most every 0.1 s. Wheel steps past the end are counted, reported
// and flagged in the CSV (state 1), as are the solves that reported no equilibrium. A SolverFailure keeps the wheel's
// last converged forces (state 2, counted; none occur in these runs). With more torque than Qd at Td = 0 (printed at
// start-up) the slip runs past the maximum of Td, the vehicle decelerates and stops, and with more than the
// branch-end Qd the wheels dig in and spin up on the stopped vehicle.
//
// Usage: vehicle_on_sand [options] [out.csv]   (default out.csv: vehicle_on_sand.csv)
//   --torque N_m     final drive torque per wheel (default 75: moderate; e.g. 110 spins the wheels up)
//   --ramp s         time to ramp the torque up from 0 (2)
//   --mass kg        vehicle mass (620)          --inertia kg_m2   wheel + drivetrain inertia per wheel (0.5)
//   --cg-height m    (0.5)   --wheelbase m (1.6)   --cg-to-front m (wheelbase / 2)   --cda m2 (0.8)
//   --duration s     (10)    --rate Hz (1000)      --v-eps m/s (0.01)
// The CSV has one row per step: t, V, a, T, then per wheel (fl, fr, rl, rr) omega, slip, W, Td, Qd, s (sinkage),
// state; the state at t, the forces acting over the step and the acceleration they give. The program prints the
// landmarks of a wheel's branch at its static load (the torque it starts to turn at, the peak of Td, Td = 0, the
// end), the state once a second, and a summary: final state, the counts above, the wall time per step (median,
// mean, max) and in total, and the CPU time of the steps. Exit status: 0; 1 if a wheel has no equilibrium even at zero
// slip or the state became non-finite; 2 for bad arguments.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>
#include <terrawheel/wheel_slip.hpp>

namespace {

using terrawheel::Result;
using terrawheel::Status;

constexpr double gravity = 9.81;      // [m/s^2]
constexpr double air_density = 1.2;   // [kg/m^3]
constexpr int wheel_count = 4;
constexpr const char* wheel_names[wheel_count] = {"fl", "fr", "rl", "rr"};

struct Config {
  double torque = 75.0;     // final drive torque per wheel [N m]
  double ramp = 2.0;        // [s]
  double mass = 620.0;      // [kg]
  double inertia = 0.5;     // per wheel [kg m^2]
  double cg_height = 0.5;   // [m]
  double wheelbase = 1.6;   // [m]
  double cg_to_front = -1;  // [m]; negative: wheelbase / 2
  double cda = 0.8;         // [m^2]
  double duration = 10.0;   // [s]
  double rate = 1000.0;     // [Hz]
  double v_eps = terrawheel::default_slip_speed;  // [m/s]
  std::string csv = "vehicle_on_sand.csv";
};

/// What a wheel's forces were taken from in one step (the CSV's state column).
enum class WheelState { OnBranch = 0, BranchEnd = 1, Held = 2 };

/// One wheel: its solver, its spin, and the forces applied in the current step.
struct Corner {
  Corner(const terrawheel::Wheel& wheel, const terrawheel::Terrain& terrain) : solver(wheel, terrain) {}

  terrawheel::Solver solver;
  double omega = 0.0;           // [rad/s]
  double load = 0.0;            // W [N]
  double slip = 0.0;            // kinematic slip i_d of this step
  Result forces;                // the forces applied this step
  WheelState state = WheelState::OnBranch;
  double dqd = 0.0, dtd = 0.0;  // slopes dQd/di [N m], dTd/di [N] at the forces' slip, for the integrator
  double slope_slip = NAN, slope_load = NAN;  // where the slopes were taken
  int slope_age = 0;
  double end = NAN, end_load = NAN;  // the end of the branch (last slip that solved, less a margin) and its load
  long last_probe = -1000000;        // step of the last look for an end that moved up
  long end_steps = 0, held_steps = 0, solves = 0, no_equilibrium_reports = 0;

  Result solve(double at_slip, double at_load) {
    ++solves;
    const Result r = solver.try_solve(at_slip, at_load);
    no_equilibrium_reports += r.status == Status::NoEquilibrium || r.status == Status::SinksPastRadius;
    return r;
  }

  /// Solves at `target`, and while that reports no equilibrium, learns the end of the branch from the report and
  /// solves there instead (the slip actually solved at is in the result).
  Result solve_learning(double target, double at_load) {
    Result r = solve(target, at_load);
    for (int k = 0; k < 3 && !r.converged(); ++k) {
      const bool past_end = r.status == Status::NoEquilibrium || r.status == Status::SinksPastRadius;
      if (!past_end || !(r.last_solved_slip < target)) break;
      end = std::max(r.last_solved_slip - 2e-4, 0.0);
      end_load = at_load;
      target = end;
      r = solve(target, at_load);
    }
    return r;
  }
};

/// The wheel's forces at `slip` and `load` in step `step`, with the policy for slips past the end of the branch
/// (header comment).
void solve_wheel(Corner& c, double slip, double load, long step) {
  constexpr double delta = 1e-4;
  bool clamped = std::isfinite(c.end) && slip > c.end;
  if (clamped && load < 0.95 * c.end_load && step - c.last_probe >= 100) {  // lighter: the end may have moved up
    clamped = false;
    c.last_probe = step;
  }
  const Result r = c.solve_learning(clamped ? c.end : slip, load);
  if (!r.converged()) {  // keep the last converged forces
    c.state = WheelState::Held;
    ++c.held_steps;
    c.dqd = c.dtd = 0.0;
    c.slope_slip = NAN;
    return;
  }
  c.forces = r;
  c.state = r.slip < slip ? WheelState::BranchEnd : WheelState::OnBranch;
  if (c.state == WheelState::OnBranch && std::isfinite(c.end) && slip > c.end) c.end = NAN;  // it moved up past slip
  if (c.state == WheelState::BranchEnd) {
    ++c.end_steps;
    c.dqd = c.dtd = 0.0;  // past the end the applied forces no longer depend on the slip
    c.slope_slip = NAN;
    return;
  }
  // slopes for the integrator's Jacobian: refreshed when the slip or the load has moved, else reused
  const bool fresh = std::abs(slip - c.slope_slip) < 2e-3 && std::abs(load - c.slope_load) < 0.01 * load &&
                     c.slope_age < 200;
  if (fresh) {
    ++c.slope_age;
    return;
  }
  const bool forward = !(std::isfinite(c.end) && slip + delta > c.end);
  const Result d = c.solve(forward ? slip + delta : std::max(slip - delta, 0.0), load);
  if (d.converged() && d.slip != slip) {
    c.dqd = (d.qd - r.qd) / (d.slip - slip);
    c.dtd = (d.td - r.td) / (d.slip - slip);
    c.slope_slip = slip;
    c.slope_load = load;
    c.slope_age = 0;
  }
}

/// Prints the landmarks of the branch Td(i), Qd(i) of one wheel at `load` that decide what a drive torque does.
void describe_branch(const terrawheel::Wheel& wheel, const terrawheel::Terrain& terrain, double load, double end) {
  terrawheel::Solver solver(wheel, terrain);
  const Result rest = solver.try_solve(0.0, load);
  Result peak = rest, zero, last = rest;
  const double top = std::isfinite(end) ? end : terrawheel::max_slip_ratio;
  const int n = 200;
  for (int k = 1; k <= n && rest.converged(); ++k) {
    const Result r = solver.try_solve(top * k / n, load);
    if (!r.converged()) break;
    if (r.td > peak.td) peak = r;
    if (!zero.converged() && last.td > 0.0 && r.td <= 0.0) zero = r;
    last = r;
  }
  std::printf("wheel at %.1f N: turns once T > Qd(i = 0) = %.1f N m; Td peaks at %.1f N at i = %.3f (Qd %.1f N m); ",
              load, rest.qd, peak.td, peak.slip, peak.qd);
  if (zero.converged())
    std::printf("Td = 0 at i = %.3f (Qd %.1f N m: more torque than this cannot accelerate the vehicle); ", zero.slip,
                zero.qd);
  std::printf("the branch %s at i = %.3f (Td %.0f N, Qd %.1f N m)\n", std::isfinite(end) ? "ends" : "goes on",
              last.slip, last.td, last.qd);
}

double parse_number(const char* flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text ? text : "", &end);
  if (!text || end == text || *end != '\0' || !std::isfinite(v)) {
    std::fprintf(stderr, "vehicle_on_sand: %s needs a number, got '%s'\n", flag, text ? text : "");
    std::exit(2);
  }
  return v;
}

void usage(FILE* out) {
  std::fprintf(out,
               "usage: vehicle_on_sand [--torque N_m] [--ramp s] [--mass kg] [--inertia kg_m2] [--cg-height m]\n"
               "                       [--wheelbase m] [--cg-to-front m] [--cda m2] [--duration s] [--rate Hz]\n"
               "                       [--v-eps m/s] [out.csv]\n"
               "A four-wheel vehicle driving off from rest on the sand of Muro (1993); writes one CSV row per step.\n"
               "Defaults: --torque 75 (moderate; 110 spins the wheels up) --ramp 2 --mass 620 --inertia 0.5\n"
               "--cg-height 0.5 --wheelbase 1.6 --cg-to-front 0.8 --cda 0.8 --duration 10 --rate 1000 --v-eps 0.01\n");
}

Config parse(int argc, char** argv) {
  Config c;
  bool have_csv = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() {
      const char* flag = argv[k];
      const char* text = k + 1 < argc ? argv[++k] : nullptr;
      return parse_number(flag, text);
    };
    if (a == "-h" || a == "--help") {
      usage(stdout);
      std::exit(0);
    } else if (a == "--torque") c.torque = value();
    else if (a == "--ramp") c.ramp = value();
    else if (a == "--mass") c.mass = value();
    else if (a == "--inertia") c.inertia = value();
    else if (a == "--cg-height") c.cg_height = value();
    else if (a == "--wheelbase") c.wheelbase = value();
    else if (a == "--cg-to-front") c.cg_to_front = value();
    else if (a == "--cda") c.cda = value();
    else if (a == "--duration") c.duration = value();
    else if (a == "--rate") c.rate = value();
    else if (a == "--v-eps") c.v_eps = value();
    else if (!a.empty() && a[0] != '-' && !have_csv) {
      c.csv = a;
      have_csv = true;
    } else {
      std::fprintf(stderr, "vehicle_on_sand: unknown argument '%s'\n", a.c_str());
      usage(stderr);
      std::exit(2);
    }
  }
  if (c.cg_to_front < 0.0) c.cg_to_front = 0.5 * c.wheelbase;
  const bool ok = c.torque >= 0.0 && c.ramp >= 0.0 && c.mass > 0.0 && c.inertia > 0.0 && c.cg_height >= 0.0 &&
                  c.wheelbase > 0.0 && c.cg_to_front >= 0.0 && c.cg_to_front <= c.wheelbase && c.cda >= 0.0 &&
                  c.duration > 0.0 && c.rate > 0.0 && c.v_eps > 0.0;
  if (!ok) {
    std::fprintf(stderr, "vehicle_on_sand: a parameter is out of range (masses, lengths, times > 0; torque >= 0; "
                         "0 <= cg-to-front <= wheelbase)\n");
    std::exit(2);
  }
  return c;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

int main(int argc, char** argv) {
  const Config cfg = parse(argc, argv);
  const terrawheel::Terrain terrain = terrawheel::presets::muro1993_terrain();
  terrawheel::Wheel wheel = terrawheel::presets::muro1993_wheel();  // R = 0.16 m, B = 0.095 m
  const double R = wheel.radius, m = cfg.mass, I = cfg.inertia, L = cfg.wheelbase;
  const double static_front = m * gravity * (L - cfg.cg_to_front) / L, static_rear = m * gravity - static_front;
  wheel.load = 0.5 * static_front;

  std::array<std::unique_ptr<Corner>, wheel_count> wheels;
  for (auto& c : wheels) c = std::make_unique<Corner>(wheel, terrain);
  for (int k = 0; k < wheel_count; ++k) {  // the state at rest: the forces a wheel holds until it turns
    Corner& c = *wheels[k];
    c.load = 0.5 * (k < 2 ? static_front : static_rear);
    c.solve_learning(terrawheel::max_slip_ratio, c.load);  // where the branch ends at the static load
    solve_wheel(c, 0.0, c.load, 0);
    c.solves = c.no_equilibrium_reports = 0;
    if (!c.forces.converged()) {
      std::fprintf(stderr, "vehicle_on_sand: no equilibrium at zero slip for a wheel load of %.1f N (%s)\n", c.load,
                   to_string(c.solver.try_solve(0.0, c.load).status));
      return 1;
    }
  }

  FILE* csv = std::fopen(cfg.csv.c_str(), "w");
  if (!csv) {
    std::perror(cfg.csv.c_str());
    return 2;
  }
  static char csv_buffer[1 << 16];
  std::setvbuf(csv, csv_buffer, _IOFBF, sizeof csv_buffer);
  std::fprintf(csv, "t,V,a,T");
  for (const char* n : wheel_names)
    std::fprintf(csv, ",omega_%s,slip_%s,W_%s,Td_%s,Qd_%s,s_%s,state_%s", n, n, n, n, n, n, n);
  std::fprintf(csv, "\n");

  const double dt = 1.0 / cfg.rate;
  const long steps = std::lround(cfg.duration * cfg.rate);
  std::vector<double> step_us;
  step_us.reserve(static_cast<std::size_t>(steps));
  double V = 0.0, accel = 0.0, distance = 0.0, cpu_seconds = 0.0;
  long branch_end_steps = 0;  // steps in which at least one wheel was past the end of its branch
  bool finite = true;
  const auto run_start = std::chrono::steady_clock::now();
  std::printf("vehicle_on_sand: m = %.0f kg (static wheel loads %.1f N front, %.1f N rear), T = %.1f N m per wheel "
              "ramped over %.1f s, %.1f s at %.0f Hz\n",
              m, 0.5 * static_front, 0.5 * static_rear, cfg.torque, cfg.ramp, cfg.duration, cfg.rate);
  describe_branch(wheel, terrain, wheels[0]->load, wheels[0]->end);
  std::printf("%7s %8s %8s %8s %8s %8s %8s %8s %8s %s\n", "t [s]", "V [m/s]", "T [N m]", "i front", "i rear",
              "Td front", "Td rear", "Qd front", "Qd rear", "state (fl fr rl rr)");

  for (long n = 0; n < steps; ++n) {
    const double t = n * dt;
    const double T = cfg.ramp > 0.0 ? cfg.torque * std::min(1.0, t / cfg.ramp) : cfg.torque;
    const auto step_start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();

    // loads from the acceleration of the previous step (rigid-body load transfer)
    const double transfer = m * accel * cfg.cg_height / L;
    std::array<double, wheel_count> f{}, a{}, b{}, cc{};
    double drive = 0.0, d = 0.0;
    bool any_end = false;
    for (int k = 0; k < wheel_count; ++k) {
      Corner& c = *wheels[k];
      const double axle = k < 2 ? static_front - transfer : static_rear + transfer;
      c.load = std::max(0.5 * axle, 0.01 * 0.5 * m * gravity);  // a wheel never lifts off in these runs
      const double r_omega = R * c.omega;
      c.slip = terrawheel::slip_ratio(V, r_omega, cfg.v_eps);
      solve_wheel(c, c.slip, c.load, n);
      any_end |= c.state == WheelState::BranchEnd;

      // Td fades in as the wheel starts to turn, and out as the vehicle runs ahead of the wheel (header comment)
      const double roll = std::min(1.0, r_omega / cfg.v_eps) * std::clamp(1.0 - (V - r_omega) / cfg.v_eps, 0.0, 1.0);
      f[k] = (T - c.forces.qd) / I;
      drive += roll * c.forces.td;
      // slip's partial derivatives (central differences of the regularised definition, kinks included)
      const double hw = 1e-6 * std::max(1.0, c.omega), hv = 1e-6 * std::max(1.0, V);
      const double s_w = (terrawheel::slip_ratio(V, R * (c.omega + hw), cfg.v_eps) -
                          terrawheel::slip_ratio(V, R * (c.omega - hw), cfg.v_eps)) / (2.0 * hw);
      const double s_v = (terrawheel::slip_ratio(V + hv, r_omega, cfg.v_eps) -
                          terrawheel::slip_ratio(V - hv, r_omega, cfg.v_eps)) / (2.0 * hv);
      const double q = std::max(c.dqd, 0.0) / I, p = roll * std::max(c.dtd, 0.0) / m;  // stabilising part only
      a[k] = -q * s_w;
      b[k] = -q * s_v;
      cc[k] = p * s_w;
      d += p * s_v;
    }
    branch_end_steps += any_end;
    const double drag = 0.5 * air_density * cfg.cda * V * V;
    const double g = (drive - drag) / m;
    d -= air_density * cfg.cda * V / m;

    // (1 - dt J) dx = dt f with J = [[diag(a), b], [cc^T, d]]: eliminate the wheels, solve for dV, back-substitute.
    // omega >= 0 and V >= 0 are constraints: a wheel that would turn backwards is held at 0 and dV solved again
    // without it; a vehicle that would reverse is held at 0, and then every wheel is solved on its own.
    std::array<bool, wheel_count> held{};
    std::array<double, wheel_count> dw{};
    double dv = 0.0;
    auto solve_dv = [&] {
      double num = dt * g, den = 1.0 - dt * d;
      for (int k = 0; k < wheel_count; ++k) {
        if (held[k]) {
          num -= dt * cc[k] * wheels[k]->omega;
        } else {
          const double diag = 1.0 - dt * a[k];
          num += dt * cc[k] * dt * f[k] / diag;
          den -= dt * cc[k] * dt * b[k] / diag;
        }
      }
      return num / den;
    };
    auto solve_dw = [&](int k) { return (dt * f[k] + dt * b[k] * dv) / (1.0 - dt * a[k]); };
    dv = solve_dv();
    bool any_held = false;
    for (int k = 0; k < wheel_count; ++k) any_held |= held[k] = wheels[k]->omega + solve_dw(k) < 0.0;
    if (any_held) dv = solve_dv();
    if (V + dv < 0.0) {
      dv = -V;
      held = {};
    }
    for (int k = 0; k < wheel_count; ++k) dw[k] = held[k] ? -wheels[k]->omega : solve_dw(k);
    const double V_old = V;
    std::array<double, wheel_count> omega_old{};
    for (int k = 0; k < wheel_count; ++k) {
      omega_old[k] = wheels[k]->omega;
      wheels[k]->omega = std::max(omega_old[k] + dw[k], 0.0);
    }
    V = std::max(V_old + dv, 0.0);
    accel = (V - V_old) / dt;
    distance += 0.5 * (V_old + V) * dt;
    step_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - step_start).count());
    cpu_seconds += static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;

    // output: the state at t, the forces that act over the step and the acceleration they give
    std::fprintf(csv, "%.4f,%.9g,%.9g,%.6g", t, V_old, accel, T);
    for (int k = 0; k < wheel_count; ++k) {
      const Corner& c = *wheels[k];
      std::fprintf(csv, ",%.9g,%.9g,%.7g,%.7g,%.7g,%.7g,%d", omega_old[k], c.slip, c.load, c.forces.td, c.forces.qd,
                   c.forces.s, static_cast<int>(c.state));
      finite = finite && std::isfinite(c.omega) && std::isfinite(c.forces.td) && std::isfinite(c.forces.qd);
    }
    std::fprintf(csv, "\n");
    finite = finite && std::isfinite(V);
    if (!finite) break;
    if (n % std::max(1L, std::lround(cfg.rate)) == 0) {
      const Corner &front = *wheels[0], &rear = *wheels[2];
      std::printf("%7.3f %8.4f %8.2f %8.4f %8.4f %8.2f %8.2f %8.3f %8.3f %d %d %d %d\n", t, V_old, T, front.slip,
                  rear.slip, front.forces.td, rear.forces.td, front.forces.qd, rear.forces.qd,
                  static_cast<int>(wheels[0]->state), static_cast<int>(wheels[1]->state),
                  static_cast<int>(wheels[2]->state), static_cast<int>(wheels[3]->state));
    }
  }
  std::fclose(csv);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();

  long solves = 0, held = 0, reports = 0;
  std::printf("\nat t = %.3f s: V = %.4f m/s, distance %.3f m; wheels (forces of the last step):\n", steps * dt, V,
              distance);
  for (int k = 0; k < wheel_count; ++k) {
    const Corner& c = *wheels[k];
    solves += c.solves;
    held += c.held_steps;
    reports += c.no_equilibrium_reports;
    std::printf("  %s: omega %8.3f rad/s, slip %.5f, W %7.1f N, Td %8.2f N, Qd %7.3f N m, sinkage %5.2f mm, "
                "steps past the branch end %ld\n",
                wheel_names[k], c.omega, terrawheel::slip_ratio(V, R * c.omega, cfg.v_eps), c.load, c.forces.td,
                c.forces.qd, 1e3 * c.forces.s, c.end_steps);
  }
  std::printf("steps with a wheel past the end of its equilibrium branch (no equilibrium at its slip): %ld of %zu\n",
              branch_end_steps, step_us.size());
  std::printf("solves that reported no equilibrium: %ld; wheel steps with forces held after a failure: %ld\n", reports,
              held);
  double sum = 0.0;
  for (double x : step_us) sum += x;
  std::printf("wall time per step (4 wheels): median %.1f us, mean %.1f us, max %.1f us; %.2f solves per step\n",
              median(step_us), sum / static_cast<double>(step_us.size()),
              *std::max_element(step_us.begin(), step_us.end()),
              static_cast<double>(solves) / static_cast<double>(step_us.size()));
  std::printf("total: %.3f s wall for %zu steps (%.3f s wall and %.3f s CPU in the steps, the rest CSV output)\n",
              total, step_us.size(), 1e-6 * sum, cpu_seconds);
  std::printf("CSV: %s\n", cfg.csv.c_str());
  if (!finite) {
    std::fprintf(stderr, "vehicle_on_sand: the state became non-finite\n");
    return 1;
  }
  return 0;
}
