// SPDX-License-Identifier: MIT
// rover_on_sand: a four-wheel planetary-rover test bed climbs a slope of the sand of Muro (1993), Table 1.
//
// Why a rover. The soil's rate law (1 + lambda Vp^kappa, eq. 17) was fitted on plate loading speeds of cm/s, and
// the paper's wheel turns at 7.07 cm/s. Planetary rovers run in that range, on rigid wheels at rim speeds of a few
// cm/s; a road vehicle at m/s would take the law far past its data (at 1 m/s it stiffens the soil 90-fold).
// Every wheel is solved at its own slip, load and rim speed in every step, so the rate effect follows the wheel;
// the run prints the largest loading speed Vp the law was evaluated at.
//
// The rover (defaults, an Earth test bed): m = 100 kg, g = 9.81 m/s^2 (--gravity 3.71 for Mars); four rigid wheels
// of R = 0.15 m, B = 0.12 m; wheelbase 0.8 m, centre of gravity midway and 0.3 m above the ground; I = 0.5 kg m^2
// per wheel (wheel, gearbox and motor rotor, seen at the wheel). It starts from rest on a uniform slope of
// 15 degrees and drives straight uphill.
//
// Drive: every wheel has its own geared DC motor, driven at a fraction u(t) of full voltage that is ramped from 0 to
// 1 over 2 s. At the wheel the motor's torque falls linearly with speed, T = T_stall (u - omega / omega_0), with
// stall torque T_stall = 50 N m and no-load rim speed R omega_0 = 6 cm/s at full voltage: the rim speed droops as
// the soil's resistance Qd grows, and a wheel stalls where Qd exceeds the stall torque.
//
// Dynamics, longitudinal only (no aerodynamic drag: about 1e-3 N at these speeds):
//   rover    m dV/dt = sum_k Td_k - m g sin(beta)
//   wheel k  I domega_k/dt = T_k - Qd_k
// Td_k (effective driving force, eq. 35) and Qd_k (driving torque, eq. 22) come from one terrawheel::Solver per
// wheel, constructed once and called every step with try_solve(i_k, W_k, R omega_k, Sensitivities::OperatingParameters):
// warm-started from that wheel's previous state, no allocation, and one solve per wheel and step, which also gives
// the derivatives of Td and Qd with respect to slip and rim speed that the integrator needs. The slip is
// i_k = driving_slip(V, R omega_k, v_eps) (eq. 2), regularised below v_eps = 1 mm/s; below v_eps the
// rate effect is taken at R omega = v_eps (the solver needs a speed > 0). The loads carry the slope and the load
// transfer of the acceleration a of the previous step (rigid body, no pitch dynamics, no suspension):
//   W_front axle = (m g cos(beta) l_rear - m (g sin(beta) + a) h) / L,   W_rear axle = m g cos(beta) - W_front axle,
// split equally between left and right.
//
// Integrator: linearly implicit (Rosenbrock-) Euler at 1 kHz. The wheel-spin mode is stiff: with i = 1 - V/(R omega),
// dQd/domega = (dQd/di)(1 - i)/omega, and below v_eps, where i = (R omega - V)/v_eps, it is (dQd/di) R/v_eps, so
// near rest d(domega/dt)/domega reaches about -2e4 1/s for the defaults (dQd/di = 50-90 N m at i = 0), to which
// the motor adds -T_stall/(I omega_0) = -250 1/s. Explicit Euler is unstable there at dt = 1 ms (dt |lambda| >> 2).
// Each step therefore solves (1 - dt J) dx = dt f(x) for x = (omega_1..4, V), with J from the derivatives the solve
// returned (dQd/di, dTd/di, dQd/d(R omega), dTd/d(R omega)), the derivatives of the slip (central differences of the
// regularised definition, kinks included) and the motor's slope. J has the arrowhead structure of four wheels
// coupled through V, so the 5x5 system is solved in closed form. Of the slip slopes only the stabilising part is kept
// (dQd/di and dTd/di clipped at 0): where Td falls with slip the slip mode is physically unstable (more slip, less
// Td: the wheel digs in), and an implicit step would damp that growth, so it stays explicit. The loads lag one step.
// The method is first order for any J; J only decides stability. Checked: the slips change smoothly from step to
// step, and the final speed of the default run converges at first order in dt from 0.5 to 4 kHz.
//
// Rest and low speed. Muro's model describes a rolling, driven wheel. The example therefore
//   - keeps omega >= 0 and V >= 0 as constraints of the step: the soil resists motion but does not drive it
//     backwards, and a rover whose wheels cannot hold it on the slope stays where it is (as if braked: the model has
//     no wheel sliding backwards); a wheel at rest starts turning once T exceeds Qd(i = 0) (printed at start-up);
//   - fades Td in with the wheel's rotation, Td_applied = min(1, R omega / v_eps) Td, so wheels that have not started
//     to turn neither push nor hold the rover;
//   - takes the forces at i = 0 when the rover runs ahead of a wheel (R omega < V: a dragged wheel, outside the
//     model), with Td faded out over v_eps of overrun (factor 1 - (V - R omega)/v_eps, clamped to [0, 1]).
//
// The end of the branch. For these light wheels the equilibrium branch (docs/model.md) ends where the contact vanishes
// (theta_f falls to min_entry_angle), at a slip that grows with the load (0.68 front, 0.76 rear at the default static
// loads), with Td still rising, to about 0.43 W: the steepest slope the rover climbs is about atan(0.43) = 23 degrees
// (the start-up lines print the branch of a front and a rear wheel). Past the end try_solve() reports a
// terrawheel::no_equilibrium() status with the end in Result::last_solved_slip. A wheel past the end is treated as
// spinning at the end of its branch: its forces are those of the branch end at its current load and rim speed (solved
// at last_solved_slip less 2e-4), with slip slopes 0. The solver answers at once past a located end only at the load
// and speed it was located for, and both change every step, so each wheel remembers its end: found at start-up, and
// again from every report; a step past it costs one warm-started solve. The end moves with the load and the rim speed:
// down shows as a report at the remembered end; up is looked for again, at most every 0.1 s, once the load or the rim
// speed has moved by more than 5 % from where the end was found. Wheel steps past the end are counted and flagged in
// the CSV (state 1), as are the solves that reported no equilibrium. A failed solve of another kind keeps the wheel's
// last converged forces (state 2, counted; none occur in these runs). On a slope steeper than the wheels can climb
// (e.g. --slope 25) they dig to the end of their branch and spin, and the rover does not move.
//
// Tabulated wheels (--tabulated, or --table FILE to load a saved table, building and saving it if FILE is missing):
// the four wheels share one terrawheel::TabulatedWheel of the rover's wheel over slip up to 0.95 (the end of the
// branch, where the contact vanishes, is the table's boundary), loads 0.75-1.25 times the static front and rear
// wheel loads and rim speeds v_eps-1.2 times the no-load rim speed, and each step evaluates it instead of solving:
// the same Td, Qd, s and derivatives to about 1e-5 of their scales (checked against the solver every 100th step,
// printed), in a fraction of a microsecond per wheel. The table has no loading speed, so none is printed.
//
// Usage: rover_on_sand [options] [out.csv]   (default out.csv: rover_on_sand.csv)
//   --slope deg         slope climbed (default 15; 25 is too steep for the wheels)
//   --mass kg (100)     --gravity m/s2 (9.81)   --inertia kg_m2 per wheel (0.5)
//   --stall-torque N_m  motor stall torque at the wheel, full voltage (50)
//   --rim-speed m/s     no-load rim speed at full voltage (0.06)       --ramp s   voltage ramp from 0 (2)
//   --cg-height m (0.3)  --wheelbase m (0.8)  --cg-to-front m (wheelbase / 2)
//   --duration s (10)    --rate Hz (1000)     --v-eps m/s (0.001)
//   --tabulated          the forces from a TabulatedWheel   --table FILE   the same, the table loaded from FILE
// The CSV has one row per step: t, V, a, u, then per wheel (fl, fr, rl, rr) omega, slip, W, T, Td, Qd, s (rut
// depth, eq. 30), state; the state at t, the forces acting over the step and the acceleration they give. The
// program prints the landmarks of the branches at the static loads, the state once a second, and a summary: final
// state, the counts above, the largest loading speed, the wall time per step (median, mean, max) and in total, and
// the CPU time of the steps. Exit status: 0; 1 if a wheel has no equilibrium even at zero slip or the state became
// non-finite; 2 for bad arguments.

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
#include <terrawheel/tabulated_wheel.hpp>
#include <terrawheel/wheel_slip.hpp>

namespace {

using terrawheel::Output;
using terrawheel::Result;
using terrawheel::Sensitivities;

constexpr double pi = 3.14159265358979323846;
constexpr int wheel_count = 4;
constexpr const char* wheel_names[wheel_count] = {"fl", "fr", "rl", "rr"};
constexpr int slip_column = 0, speed_column = 2;  // columns of Result::derivative

struct Config {
  double slope = 15.0;         // [deg]
  double mass = 100.0;         // [kg]
  double gravity = 9.81;       // [m/s^2]
  double inertia = 0.5;        // per wheel [kg m^2]
  double stall_torque = 50.0;  // per wheel, at full voltage [N m]
  double rim_speed = 0.06;     // no-load rim speed at full voltage [m/s]
  double ramp = 2.0;           // [s]
  double cg_height = 0.3;      // [m]
  double wheelbase = 0.8;      // [m]
  double cg_to_front = -1;     // [m]; negative: wheelbase / 2
  double duration = 10.0;      // [s]
  double rate = 1000.0;        // [Hz]
  double v_eps = 1e-3;         // [m/s]
  bool tabulated = false;      // forces from a TabulatedWheel
  std::string table;           // its file ("" : built, not saved)
  std::string csv = "rover_on_sand.csv";
};

constexpr double wheel_radius = 0.15, wheel_width = 0.12;  // [m]

/// This program's slip of a driven wheel (header comment): eq. 2 where the wheel turns faster than the rover moves,
/// the slip velocity over v_eps below R omega = v_eps, 0 where the rover runs ahead of the wheel (its own policy for
/// the states it keeps on the driving half of the branch), capped below 1.
double driving_slip(double V, double r_omega, double v_eps) {
  if (!(r_omega > V)) return 0.0;
  const double slip = r_omega >= v_eps ? terrawheel::slip_ratio(V, r_omega) : (r_omega - V) / v_eps;  // eq. 2
  return std::min(slip, terrawheel::max_slip_ratio);
}

/// What a wheel's forces were taken from in one step (the CSV's state column).
enum class WheelState { OnBranch = 0, BranchEnd = 1, Held = 2 };

/// One wheel: its solver, its spin, and the forces applied in the current step with their slopes.
struct Corner {
  Corner(const terrawheel::Wheel& wheel, const terrawheel::Terrain& terrain, const terrawheel::TabulatedWheel* t)
      : solver(wheel, terrain), table(t) {}

  terrawheel::Solver solver;
  const terrawheel::TabulatedWheel* table;  // if set, the forces come from the table
  double omega = 0.0;  // [rad/s]
  double load = 0.0;   // W [N]
  double slip = 0.0;   // kinematic slip i_d of this step
  double rim = 0.0;    // rim speed the soil sees, max(R omega, v_eps) [m/s]
  Result forces;       // the forces applied this step
  WheelState state = WheelState::OnBranch;
  // slopes of the applied forces for the integrator: d/di [N m, N] and d/d(R omega) [N m s/m, N s/m]
  double dqd_di = 0.0, dtd_di = 0.0, dqd_dv = 0.0, dtd_dv = 0.0;
  double end = NAN, end_load = NAN, end_rim = NAN;  // the end of the branch (less a margin), where it was found
  long last_probe = -1000000;                       // step of the last look for an end that moved up
  long end_steps = 0, held_steps = 0, solves = 0, no_equilibrium_reports = 0;

  Result solve(double at_slip) {
    ++solves;
    const Result r = table ? from_table(at_slip) : solver.try_solve(at_slip, load, rim, Sensitivities::OperatingParameters);
    no_equilibrium_reports += terrawheel::no_equilibrium(r.status);
    return r;
  }

  /// The table's Td, Qd, s and their derivatives as a Result (the fields this program reads).
  Result from_table(double at_slip) const {
    // past slip_max, but past the branch's end too: the table's answer at slip_max is that end
    const double top = table->top_slip(load, rim), slip_max = table->box().slip_max;
    const bool past_end = at_slip > slip_max && top < slip_max;
    const terrawheel::TabulatedResult t = table->evaluate(past_end ? slip_max : at_slip, load, rim);
    Result r;
    r.status = t.status;
    r.slip = at_slip, r.load = load, r.peripheral_speed = rim;
    r.last_solved_slip = t.last_solved_slip;
    r.td = t.td, r.qd = t.qd, r.s = t.s;
    for (int j = 0; j < 3; ++j) {
      r.sensitivity[static_cast<int>(Output::Td)][j] = t.dtd[j];
      r.sensitivity[static_cast<int>(Output::Qd)][j] = t.dqd[j];
      r.sensitivity[static_cast<int>(Output::S)][j] = t.ds[j];
    }
    return r;
  }

  /// Solves at `target`, and while that reports no equilibrium, learns the end of the branch from the report and
  /// solves there instead (the slip actually solved at is in the result).
  Result solve_learning(double target) {
    Result r = solve(target);
    for (int k = 0; k < 3 && !r.converged(); ++k) {
      if (!terrawheel::no_equilibrium(r.status) || !(r.last_solved_slip < target)) break;
      end = std::max(r.last_solved_slip - 2e-4, 0.0);
      end_load = load;
      end_rim = rim;
      target = end;
      r = solve(target);
    }
    return r;
  }

  /// The forces at this step's slip, load and rim speed in step `step`, with the policy for slips past the end of
  /// the branch (header comment).
  void solve_step(long step) {
    bool clamped = std::isfinite(end) && slip > end;
    const bool moved = std::abs(load - end_load) > 0.05 * end_load || std::abs(rim - end_rim) > 0.05 * end_rim;
    if (clamped && moved && step - last_probe >= 100) {  // the end may have moved up
      clamped = false;
      last_probe = step;
    }
    const Result r = solve_learning(clamped ? end : slip);
    if (!r.converged()) {  // keep the last converged forces
      state = WheelState::Held;
      ++held_steps;
      dqd_di = dtd_di = dqd_dv = dtd_dv = 0.0;
      return;
    }
    forces = r;
    state = r.slip < slip ? WheelState::BranchEnd : WheelState::OnBranch;
    if (state == WheelState::OnBranch && std::isfinite(end) && slip > end) end = NAN;  // it moved up past slip
    dqd_dv = r.derivative(Output::Qd, speed_column);
    dtd_dv = r.derivative(Output::Td, speed_column);
    if (state == WheelState::BranchEnd) {
      ++end_steps;
      dqd_di = dtd_di = 0.0;  // past the end the applied forces no longer depend on the slip
    } else {
      dqd_di = r.derivative(Output::Qd, slip_column);
      dtd_di = r.derivative(Output::Td, slip_column);
    }
  }
};

/// Prints the landmarks of the branch Td(i), Qd(i) of one wheel at `load` and rim speed `rim`: the torque it starts
/// to turn at, the slip at which Td/W = tan(slope), and the end.
void describe_branch(const char* name, const terrawheel::Wheel& wheel, const terrawheel::Terrain& terrain,
                     double load, double rim, double slope) {
  terrawheel::Solver solver(wheel, terrain);
  const Result rest = solver.try_solve(0.0, load, rim);
  const Result past = solver.try_solve(terrawheel::max_slip_ratio, load, rim);
  const double top = std::isfinite(past.last_solved_slip) ? past.last_solved_slip : terrawheel::max_slip_ratio;
  const double need = std::tan(slope);
  Result climb, last = rest;
  const int n = 200;
  for (int k = 1; k <= n && rest.converged(); ++k) {
    const Result r = solver.try_solve(top * k / n, load, rim);
    if (!r.converged()) break;
    if (!climb.converged() && last.td < need * load && r.td >= need * load) climb = r;
    last = r;
  }
  std::printf("%s wheel at %.1f N, rim speed %.3f m/s: turns once T > Qd(i = 0) = %.2f N m (Td %.2f N); ", name,
              load, rim, rest.qd, rest.td);
  if (climb.converged())
    std::printf("Td/W = tan(slope) at i = %.3f (Qd %.2f N m); ", climb.slip, climb.qd);
  std::printf("the branch ends (%s) at i = %.4f with Td/W = %.3f (Qd %.2f N m)\n", to_string(past.status),
              last.slip, last.td / load, last.qd);
}

double parse_number(const char* flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text ? text : "", &end);
  if (!text || end == text || *end != '\0' || !std::isfinite(v)) {
    std::fprintf(stderr, "rover_on_sand: %s needs a number, got '%s'\n", flag, text ? text : "");
    std::exit(2);
  }
  return v;
}

void usage(FILE* out) {
  std::fprintf(out,
               "usage: rover_on_sand [--slope deg] [--mass kg] [--gravity m/s2] [--inertia kg_m2]\n"
               "                     [--stall-torque N_m] [--rim-speed m/s] [--ramp s] [--cg-height m]\n"
               "                     [--wheelbase m] [--cg-to-front m] [--duration s] [--rate Hz] [--v-eps m/s]\n"
               "                     [--tabulated] [--table FILE] [out.csv]\n"
               "A four-wheel rover climbing a slope of the sand of Muro (1993); writes one CSV row per step.\n"
               "Defaults: --slope 15 (25 is too steep) --mass 100 --gravity 9.81 --inertia 0.5 --stall-torque 50\n"
               "--rim-speed 0.06 --ramp 2 --cg-height 0.3 --wheelbase 0.8 --cg-to-front 0.4 --duration 10\n"
               "--rate 1000 --v-eps 0.001\n");
}

/// Exits with status 2 and a message naming the option, its value and the valid range unless `ok`.
void require(bool ok, const char* flag, double value, const char* range) {
  if (ok) return;
  std::fprintf(stderr, "rover_on_sand: %s = %g is out of range: must be %s\n", flag, value, range);
  std::exit(2);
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
    } else if (a == "--slope") c.slope = value();
    else if (a == "--mass") c.mass = value();
    else if (a == "--gravity") c.gravity = value();
    else if (a == "--inertia") c.inertia = value();
    else if (a == "--stall-torque") c.stall_torque = value();
    else if (a == "--rim-speed") c.rim_speed = value();
    else if (a == "--ramp") c.ramp = value();
    else if (a == "--cg-height") c.cg_height = value();
    else if (a == "--wheelbase") c.wheelbase = value();
    else if (a == "--cg-to-front") c.cg_to_front = value();
    else if (a == "--duration") c.duration = value();
    else if (a == "--rate") c.rate = value();
    else if (a == "--v-eps") c.v_eps = value();
    else if (a == "--tabulated") c.tabulated = true;
    else if (a == "--table") {
      if (k + 1 >= argc) {
        std::fprintf(stderr, "rover_on_sand: --table needs a file name\n");
        std::exit(2);
      }
      c.table = argv[++k];
      c.tabulated = true;
    }
    else if (!a.empty() && a[0] != '-' && !have_csv) {
      c.csv = a;
      have_csv = true;
    } else {
      std::fprintf(stderr, "rover_on_sand: unknown argument '%s'\n", a.c_str());
      usage(stderr);
      std::exit(2);
    }
  }
  if (c.cg_to_front < 0.0) c.cg_to_front = 0.5 * c.wheelbase;
  require(c.slope >= 0.0 && c.slope < 60.0, "--slope", c.slope, "in [0, 60) degrees");
  require(c.mass > 0.0, "--mass", c.mass, "> 0");
  require(c.gravity > 0.0, "--gravity", c.gravity, "> 0");
  require(c.inertia > 0.0, "--inertia", c.inertia, "> 0");
  require(c.stall_torque > 0.0, "--stall-torque", c.stall_torque, "> 0");
  require(c.rim_speed > 0.0, "--rim-speed", c.rim_speed, "> 0");
  require(c.ramp >= 0.0, "--ramp", c.ramp, ">= 0");
  require(c.cg_height >= 0.0, "--cg-height", c.cg_height, ">= 0");
  require(c.wheelbase > 0.0, "--wheelbase", c.wheelbase, "> 0");
  require(c.cg_to_front <= c.wheelbase, "--cg-to-front", c.cg_to_front, "in [0, wheelbase]");
  require(c.duration > 0.0, "--duration", c.duration, "> 0");
  require(c.rate > 0.0, "--rate", c.rate, "> 0");
  require(c.v_eps > 0.0, "--v-eps", c.v_eps, "> 0");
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
  const double R = wheel_radius, m = cfg.mass, I = cfg.inertia, L = cfg.wheelbase, h = cfg.cg_height;
  const double beta = cfg.slope * pi / 180.0, normal = m * cfg.gravity * std::cos(beta);
  const double downhill = m * cfg.gravity * std::sin(beta);  // weight along the slope [N]
  const double omega_0 = cfg.rim_speed / R, motor_slope = cfg.stall_torque / omega_0;  // -dT/domega [N m s]
  auto front_axle = [&](double accel) { return (normal * (L - cfg.cg_to_front) - (downhill + m * accel) * h) / L; };
  const double static_front = front_axle(0.0), static_rear = normal - static_front;
  const terrawheel::Wheel wheel{0.5 * static_front, R, wheel_width, cfg.rim_speed};

  // the table of the tabulated run: one for the four wheels, over their loads and rim speeds (header comment)
  std::unique_ptr<terrawheel::TabulatedWheel> table;
  if (cfg.tabulated) {
    const terrawheel::TableBox box{0.95, 0.75 * 0.5 * static_front, 1.25 * 0.5 * static_rear, cfg.v_eps,
                                   1.2 * cfg.rim_speed};
    terrawheel::TableResolution resolution;
    resolution.slip_intervals = 96;
    resolution.speed_panels = 2;  // rim speeds over a factor of 70
    const auto start = std::chrono::steady_clock::now();
    std::string origin = "built";
    try {
      std::FILE* f = cfg.table.empty() ? nullptr : std::fopen(cfg.table.c_str(), "rb");
      if (f) {
        std::fclose(f);
        table = std::make_unique<terrawheel::TabulatedWheel>(terrawheel::TabulatedWheel::load(cfg.table));
        origin = "loaded from " + cfg.table;
      } else {
        table = std::make_unique<terrawheel::TabulatedWheel>(
            terrawheel::TabulatedWheel::build({wheel, terrain, {}, {}}, box, resolution));
        if (!cfg.table.empty()) table->save(cfg.table), origin = "built and saved to " + cfg.table;
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rover_on_sand: no table: %s\n", e.what());
      return 1;
    }
    const terrawheel::TableBox& b = table->box();
    if (!(b.load_min <= box.load_min && b.load_max >= box.load_max && b.speed_min <= box.speed_min &&
          b.speed_max >= box.speed_max && table->problem().wheel.radius == R &&
          table->problem().wheel.width == wheel_width)) {
      std::fprintf(stderr, "rover_on_sand: the table in %s is not of this rover's wheel and loads\n",
                   cfg.table.c_str());
      return 1;
    }
    std::printf("table: %d loads x %d rim speeds x %d slips, slip <= %.2f (end: %s), W %.1f-%.1f N, R omega "
                "%.4f-%.4f m/s; %s in %.2f s\n",
                table->load_points(), table->speed_points(), table->slip_nodes(), b.slip_max,
                to_string(table->end()), b.load_min, b.load_max, b.speed_min, b.speed_max,
                origin.c_str(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::array<std::unique_ptr<Corner>, wheel_count> wheels;
  for (auto& c : wheels) c = std::make_unique<Corner>(wheel, terrain, table.get());
  for (int k = 0; k < wheel_count; ++k) {  // the state at rest: the forces a wheel holds until it turns
    Corner& c = *wheels[k];
    c.load = 0.5 * (k < 2 ? static_front : static_rear);
    c.rim = cfg.v_eps;
    c.solve_learning(table ? table->box().slip_max : terrawheel::max_slip_ratio);  // where the branch ends
    c.slip = 0.0;
    c.solve_step(0);
    c.solves = c.no_equilibrium_reports = 0;
    if (!c.forces.converged()) {
      std::fprintf(stderr, "rover_on_sand: no equilibrium at zero slip for a wheel load of %.1f N (%s)\n", c.load,
                   to_string(c.solver.try_solve(0.0, c.load, c.rim).status));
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
  std::fprintf(csv, "t,V,a,u");
  for (const char* n : wheel_names)
    std::fprintf(csv, ",omega_%s,slip_%s,W_%s,T_%s,Td_%s,Qd_%s,s_%s,state_%s", n, n, n, n, n, n, n, n);
  std::fprintf(csv, "\n");

  const double dt = 1.0 / cfg.rate;
  const long steps = std::lround(cfg.duration * cfg.rate);
  std::vector<double> step_us;
  step_us.reserve(static_cast<std::size_t>(steps));
  double V = 0.0, accel = 0.0, distance = 0.0, cpu_seconds = 0.0, max_loading_speed = 0.0;
  long branch_end_steps = 0;  // steps in which at least one wheel was past the end of its branch
  double table_td_error = 0.0, table_qd_error = 0.0;  // largest |table - solver| / scale (tabulated run)
  long table_checks = 0;
  bool finite = true;
  const auto run_start = std::chrono::steady_clock::now();
  std::printf("rover_on_sand: m = %.0f kg, g = %.2f m/s^2, slope %.1f deg (static wheel loads %.1f N front, %.1f N "
              "rear), motors %.0f N m stall, %.3f m/s no-load rim speed, ramped over %.1f s; %.1f s at %.0f Hz\n",
              m, cfg.gravity, cfg.slope, 0.5 * static_front, 0.5 * static_rear, cfg.stall_torque, cfg.rim_speed,
              cfg.ramp, cfg.duration, cfg.rate);
  describe_branch("front", wheel, terrain, wheels[0]->load, cfg.rim_speed, beta);
  describe_branch("rear", wheel, terrain, wheels[2]->load, cfg.rim_speed, beta);
  std::printf("%7s %8s %6s %8s %8s %8s %8s %8s %8s %s\n", "t [s]", "V [m/s]", "u", "i front", "i rear", "Td front",
              "Td rear", "T front", "T rear", "state (fl fr rl rr)");

  for (long n = 0; n < steps; ++n) {
    const double t = n * dt;
    const double u = cfg.ramp > 0.0 ? std::min(1.0, t / cfg.ramp) : 1.0;
    const auto step_start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();

    // loads from the acceleration of the previous step (rigid-body load transfer)
    const double front = front_axle(accel);
    std::array<double, wheel_count> torque{}, f{}, a{}, b{}, cc{};
    double drive = 0.0, d = 0.0;
    bool any_end = false;
    for (int k = 0; k < wheel_count; ++k) {
      Corner& c = *wheels[k];
      c.load = std::max(0.5 * (k < 2 ? front : normal - front), 0.01 * 0.25 * normal);  // no lift-off in these runs
      const double r_omega = R * c.omega;
      c.slip = driving_slip(V, r_omega, cfg.v_eps);
      c.rim = std::max(r_omega, cfg.v_eps);
      c.solve_step(n);
      any_end |= c.state == WheelState::BranchEnd;
      max_loading_speed = std::max(max_loading_speed, c.forces.max_loading_speed);

      // Td fades in as the wheel starts to turn, and out as the rover runs ahead of the wheel (header comment)
      const double roll = std::min(1.0, r_omega / cfg.v_eps) * std::clamp(1.0 - (V - r_omega) / cfg.v_eps, 0.0, 1.0);
      torque[k] = cfg.stall_torque * (u - c.omega / omega_0);
      f[k] = (torque[k] - c.forces.qd) / I;
      drive += roll * c.forces.td;
      // slip's partial derivatives (central differences of the regularised definition, kinks included)
      const double hw = 1e-6 * std::max(1.0, c.omega), hv = 1e-6 * std::max(1.0, V);
      const double s_w = (driving_slip(V, R * (c.omega + hw), cfg.v_eps) -
                          driving_slip(V, R * (c.omega - hw), cfg.v_eps)) / (2.0 * hw);
      const double s_v = (driving_slip(V + hv, r_omega, cfg.v_eps) -
                          driving_slip(V - hv, r_omega, cfg.v_eps)) / (2.0 * hv);
      const double rim_w = r_omega > cfg.v_eps ? R : 0.0;  // d(rim speed)/domega
      const double qi = std::max(c.dqd_di, 0.0), ti = std::max(c.dtd_di, 0.0);  // stabilising part only
      a[k] = -(motor_slope + qi * s_w + c.dqd_dv * rim_w) / I;
      b[k] = -qi * s_v / I;
      cc[k] = roll * (ti * s_w + c.dtd_dv * rim_w) / m;
      d += roll * ti * s_v / m;
    }
    branch_end_steps += any_end;
    const double g = (drive - downhill) / m;

    // (1 - dt J) dx = dt f with J = [[diag(a), b], [cc^T, d]]: eliminate the wheels, solve for dV, back-substitute.
    // omega >= 0 and V >= 0 are constraints: a wheel that would turn backwards is held at 0 and dV solved again
    // without it; a rover that would roll back is held at 0, and then every wheel is solved on its own.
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
    if (table && n % 100 == 0) {  // the table against the solver at the forces just applied (not timed)
      for (const auto& c : wheels) {
        if (!c->forces.converged()) continue;
        const Result r = c->solver.try_solve(c->forces.slip, c->forces.load, c->forces.peripheral_speed);
        if (!r.converged()) continue;
        ++table_checks;
        table_td_error = std::max(table_td_error, std::abs(r.td - c->forces.td) / c->forces.load);
        table_qd_error = std::max(table_qd_error, std::abs(r.qd - c->forces.qd) / (c->forces.load * R));
      }
    }

    // output: the state at t, the forces that act over the step and the acceleration they give
    std::fprintf(csv, "%.4f,%.9g,%.9g,%.6g", t, V_old, accel, u);
    for (int k = 0; k < wheel_count; ++k) {
      const Corner& c = *wheels[k];
      std::fprintf(csv, ",%.9g,%.9g,%.7g,%.7g,%.7g,%.7g,%.7g,%d", omega_old[k], c.slip, c.load, torque[k],
                   c.forces.td, c.forces.qd, c.forces.s, static_cast<int>(c.state));
      finite = finite && std::isfinite(c.omega) && std::isfinite(c.forces.td) && std::isfinite(c.forces.qd);
    }
    std::fprintf(csv, "\n");
    finite = finite && std::isfinite(V);
    if (!finite) break;
    if (n % std::max(1L, std::lround(cfg.rate)) == 0) {
      const Corner &fl = *wheels[0], &rl = *wheels[2];
      std::printf("%7.3f %8.5f %6.3f %8.4f %8.4f %8.2f %8.2f %8.3f %8.3f %d %d %d %d\n", t, V_old, u, fl.slip,
                  rl.slip, fl.forces.td, rl.forces.td, torque[0], torque[2], static_cast<int>(wheels[0]->state),
                  static_cast<int>(wheels[1]->state), static_cast<int>(wheels[2]->state),
                  static_cast<int>(wheels[3]->state));
    }
  }
  std::fclose(csv);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();

  long solves = 0, held = 0, reports = 0;
  std::printf("\nat t = %.3f s: V = %.5f m/s, distance %.4f m; wheels (forces of the last step):\n", steps * dt, V,
              distance);
  for (int k = 0; k < wheel_count; ++k) {
    const Corner& c = *wheels[k];
    solves += c.solves;
    held += c.held_steps;
    reports += c.no_equilibrium_reports;
    std::printf("  %s: rim speed %.5f m/s, slip %.5f, W %6.1f N, Td %7.2f N, Qd %6.3f N m, rut depth %5.2f mm, "
                "steps past the branch end %ld\n",
                wheel_names[k], R * c.omega, driving_slip(V, R * c.omega, cfg.v_eps), c.load, c.forces.td,
                c.forces.qd, 1e3 * c.forces.s, c.end_steps);
  }
  std::printf("steps with a wheel past the end of its equilibrium branch (no equilibrium at its slip): %ld of %zu\n",
              branch_end_steps, step_us.size());
  std::printf("solves that reported no equilibrium: %ld; wheel steps with forces held after a failure: %ld\n", reports,
              held);
  if (table)
    std::printf("table against the solver at %ld wheel steps: largest |dTd|/W %.2e, |dQd|/(W R) %.2e\n",
                table_checks, table_td_error, table_qd_error);
  else
    std::printf("largest loading speed Vp of the rate law: %.4f m/s\n", max_loading_speed);
  double sum = 0.0;
  for (double x : step_us) sum += x;
  std::printf("wall time per step (4 wheels%s): median %.1f us, mean %.1f us, max %.1f us; %.2f %s per step\n",
              table ? ", tabulated" : "",
              median(step_us), sum / static_cast<double>(step_us.size()),
              *std::max_element(step_us.begin(), step_us.end()),
              static_cast<double>(solves) / static_cast<double>(step_us.size()), table ? "evaluations" : "solves");
  std::printf("total: %.3f s wall for %zu steps (%.3f s wall and %.3f s CPU in the steps, the rest CSV output)\n",
              total, step_us.size(), 1e-6 * sum, cpu_seconds);
  std::printf("CSV: %s\n", cfg.csv.c_str());
  if (!finite) {
    std::fprintf(stderr, "rover_on_sand: the state became non-finite\n");
    return 1;
  }
  return 0;
}
