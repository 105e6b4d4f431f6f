// SPDX-License-Identifier: MIT
#pragma once
/// \file results.hpp
/// The state of a wheel at one signed slip (driving or braking), and the stress distributions on request.

#include <array>
#include <cmath>
#include <vector>

#include "terrawheel/parameters.hpp"

namespace terrawheel {

/// Outcome of a solve. Past the end of the equilibrium branch (docs/model.md, "The equilibrium branch") the status
/// names how the branch ends; Result::last_solved_slip and Result::end_state give where.
enum class Status {
  Converged,        ///< the equilibrium on the branch
  Fold,             ///< past a turning point: the branch folds back in slip
  TractionLimit,    ///< past where Td reaches -W or +W, the bound |Td| < W of the model
  ContactVanishes,  ///< past where the entry angle falls to min_entry_angle: the contact vanishes
  SinksPastRadius,  ///< the wheel sinks to its axle (at rest, or past where s0 + s_s reaches R along the branch)
  NoRestState,      ///< no rest state (slip 0, alpha 0), or no slip-0 equilibrium connected to it: no branch
  WorkLimit,        ///< the solve reached NumericalOptions::max_evaluations
  SolverFailure,    ///< KINSOL failed for another reason (see Result::kinsol_flag and Result::reason)
  InvalidInput,     ///< slip, load or peripheral speed out of range (see Result::reason)
};

/// One row of EnumTable<Status>: besides the name and meaning, a short text (to_string) and whether the status
/// says that no equilibrium exists at the requested operating point.
struct StatusValue {
  Status value;
  const char* name;
  const char* doc;
  const char* text;
  bool no_equilibrium;
};

template <>
struct EnumTable<Status> {
  static constexpr const char* name = "Status";
  static constexpr const char* doc = "Outcome of a solve.";
  static constexpr std::array<StatusValue, 9> values{{
      {Status::Converged, "CONVERGED", "the equilibrium on the branch", "converged", false},
      {Status::Fold, "FOLD", "past a turning point: the branch folds back in slip", "fold", true},
      {Status::TractionLimit, "TRACTION_LIMIT", "past where Td reaches -W or +W (the bound |Td| < W)",
       "traction limit", true},
      {Status::ContactVanishes, "CONTACT_VANISHES", "past where the entry angle falls to min_entry_angle",
       "contact vanishes", true},
      {Status::SinksPastRadius, "SINKS_PAST_RADIUS", "the wheel sinks to its axle", "sinks past radius", true},
      {Status::NoRestState, "NO_REST_STATE", "no rest state, or no slip-0 equilibrium connected to it: no branch",
       "no rest state", true},
      {Status::WorkLimit, "WORK_LIMIT", "the solve reached NumericalOptions.max_evaluations", "work limit", false},
      {Status::SolverFailure, "SOLVER_FAILURE", "KINSOL failed otherwise (see Result.reason)", "solver failure",
       false},
      {Status::InvalidInput, "INVALID_INPUT", "slip, load or peripheral speed out of range", "invalid input", false},
  }};
};

/// Number of Status values.
constexpr int status_count = enum_count<Status>;

/// Entry angles below this [rad] count as a vanished contact (the end Status::ContactVanishes): the contact
/// length is then below 0.1 % of the radius, where the plate's size effect kc/b dominates every stress.
constexpr double min_entry_angle = 1e-3;

/// A short description of a status, e.g. "traction limit".
constexpr const char* to_string(Status s) noexcept {
  const int k = static_cast<int>(s);
  return k >= 0 && k < status_count ? EnumTable<Status>::values[k].text : "unknown";
}

/// True for the statuses that say no equilibrium exists at the requested operating point.
constexpr bool no_equilibrium(Status s) noexcept {
  const int k = static_cast<int>(s);
  return k >= 0 && k < status_count && EnumTable<Status>::values[k].no_equilibrium;
}

/// Warnings of a converged Result (bits of Result::warnings).
enum Warning : unsigned {
  RateLawExtrapolated = 1u,  ///< the largest loading speed Vp(theta_f) exceeds Terrain::rate_speed_max
  NoInputPower = 2u,         ///< Qd <= 0 and no braking input (BrakingEfficiency, A10): efficiency reported as 0
  NoCompaction = 4u,         ///< Lcd = 0 (no rut): l_d of eq. 37 is undefined, reported as 0
  LowSpeed = 8u,             ///< try_solve_motion below v_eps: the static state blended with the rolling one
  ReboundExceedsSinkage = 16u,  ///< u0 > s0 (theta_r > theta_f): the soil springs back more than the wheel sank
  SinkageFallsWithSlip = 32u,   ///< ds/d|i| < 0 away from slip 0: the rut gets shallower as the wheel slips more
};

template <>
struct EnumTable<Warning> {
  static constexpr const char* name = "Warning";
  static constexpr const char* doc = "Warnings of a converged Result (bits of Result.warnings).";
  static constexpr bool flags = true;
  static constexpr std::array<EnumValue<Warning>, 6> values{{
      {RateLawExtrapolated, "RATE_LAW_EXTRAPOLATED", "the largest loading speed exceeds Terrain.rate_speed_max"},
      {NoInputPower, "NO_INPUT_POWER", "Qd <= 0: efficiency reported as 0"},
      {NoCompaction, "NO_COMPACTION", "Lcd = 0: ld (eq. 37) undefined, reported as 0"},
      {LowSpeed, "LOW_SPEED", "solve_motion below v_eps: the static state blended with the rolling state at v_eps"},
      {ReboundExceedsSinkage, "REBOUND_EXCEEDS_SINKAGE",
       "u0 > s0 (theta_r > theta_f): the soil behind the wheel springs back more than the wheel sank at its entry "
       "(docs/model.md, \"States the paper does not show\")"},
      {SinkageFallsWithSlip, "SINKAGE_FALLS_WITH_SLIP",
       "the total sinkage s falls as |slip| grows (ds/d|i| < 0, not flagged at slip 0): the rut gets shallower as "
       "the wheel slips or skids more"},
  }};
};

/// Outputs with sensitivities (rows of Result::sensitivity), and the parameters they are taken with respect to
/// (columns): the operating point, then the 15 terrain constants in the order of terrain_constants.
enum class Output { Td, Qd, DrivingForce, Lcd, ThetaF, ThetaR, S, Ss, E4, Efficiency };
constexpr int output_count = 10;  ///< the rows of output_members (checked there)
constexpr int operating_parameter_count = 3;  ///< slip, load, peripheral speed
constexpr int parameter_count = operating_parameter_count + terrain_constant_count;
inline constexpr const char* operating_parameter_names[operating_parameter_count] = {"slip", "load",
                                                                                     "peripheral_speed"};
/// The speeds of Solver::try_solve_motion (columns of Result::motion_sensitivity); its load column is the load
/// column of Result::sensitivity.
constexpr int motion_parameter_count = 2;
inline constexpr const char* motion_parameter_names[motion_parameter_count] = {"travel_speed", "angular_velocity"};

/// What a solve computes besides the equilibrium.
enum class Sensitivities {
  None,            ///< nothing
  OperatingParameters,  ///< derivatives with respect to the operating parameters: slip, load, peripheral speed
  All,             ///< and with respect to the 15 terrain constants
};

template <>
struct EnumTable<Sensitivities> {
  static constexpr const char* name = "Sensitivities";
  static constexpr const char* doc = "What a solve computes besides the equilibrium.";
  static constexpr std::array<EnumValue<Sensitivities>, 3> values{{
      {Sensitivities::None, "NONE", "nothing"},
      {Sensitivities::OperatingParameters, "OPERATING_POINT",
       "derivatives with respect to slip, load and peripheral speed"},
      {Sensitivities::All, "ALL", "and with respect to the 15 terrain constants"},
  }};
};

/// The inputs of a call that derivative(Output, Input) is taken with respect to, for solved and tabulated results
/// alike: the operating parameters (columns of Result::sensitivity, the Python names of operating_parameter_names)
/// and the speeds of Solver::try_solve_motion (columns of Result::motion_sensitivity; its load column is Load).
enum class Input { Slip, Load, PeripheralSpeed, TravelSpeed, AngularVelocity };

/// The wheel at one operating point. SI units; NaN where the solve failed.
struct Result {
  Status status = Status::SolverFailure;
  const char* reason = "";       ///< why the solve did not converge ("" when it did); a static string
  unsigned warnings = 0;         ///< bits of Warning
  double slip = NAN;             ///< signed slip i = (R omega - V) / max(V, R omega) [-]
  double load = NAN;             ///< W [N]
  double peripheral_speed = NAN; ///< reference speed u = max(V, R omega): R omega driving, V braking [m/s]
  double theta_f = NAN;          ///< entry angle [rad]
  double theta_r = NAN;          ///< exit angle [rad]
  double theta_switch = NAN;     ///< loading/unloading switch angle of eq. 17 [rad]
  double theta_n = NAN;          ///< angle of the largest normal stress [rad]
  double sigma_max = NAN;        ///< largest normal stress [Pa]
  double td = NAN;               ///< effective driving force Td (eq. 35) [N]
  double alpha = NAN;            ///< atan(Td/W) [rad]
  double qd = NAN;               ///< driving torque Qd (eq. 22) [N m]
  double driving_force = NAN;    ///< Qd/R [N]
  double lcd = NAN;              ///< compaction resistance Lcd (eq. 31) [N]
  double s0 = NAN;               ///< static sinkage (eq. 12) [m]
  double u0 = NAN;               ///< rebound (eq. 13) [m]
  double ss = NAN;               ///< slip sinkage (eq. 29) [m]
  double s = NAN;                ///< total sinkage (eq. 30) [m]
  double wheel_sinkage = NAN;    ///< depth s0 + s_s of the rim's lowest point below the original surface [m]
  double ed0 = NAN;              ///< eccentricity without slip sinkage (eq. 32) [m]
  double ed = NAN;               ///< eccentricity of the vertical reaction (eq. 33) [m]
  double ld = NAN;               ///< vertical distance of G below the axle (eq. 37) [m]
  double theta_ed = NAN;         ///< angle of G (eq. 35) [rad]
  double e1 = NAN;               ///< effective input energy per second (eq. 39) [W]
  double e2 = NAN;               ///< sinkage deformation energy per second (eq. 40) [W]
  double e3 = NAN;               ///< slip energy per second (eq. 41), (Qd/R)(R omega - V) [W]
  double e4 = NAN;               ///< effective drawbar pull energy per second (eq. 42) [W]
  double energy_residual = NAN;  ///< E1 - E2 - E3 - E4 = V (Qd/R)(1 - cos theta_ed) [W]
  double efficiency = NAN;       ///< Ed = E4/E1 (eq. 43) [-]; braking E1/E4 (A10); 0 with Warning::NoInputPower
  double speed = NAN;            ///< wheel speed V (eq. 2; u when braking) [m/s]
  double contact_length = NAN;   ///< b = R(sin theta_f + sin theta_r) [m]
  std::array<double, 3> residual{{NAN, NAN, NAN}};  ///< vertical force /W, exit condition /R, Td consistency /W
  int iterations = 0;            ///< Newton iterations of this call, summed over all attempts
  int evaluations = 0;           ///< residual evaluations of this call (0: the previous call's Result again)
  double max_loading_speed = NAN; ///< Vp at the entry, the largest loading speed of the contact (eq. 16) [m/s]
  int kinsol_flag = 0;           ///< KINSOL's return flag of the last attempt
  double last_solved_slip = NAN; ///< past the end of the branch: the slip where it ends (NaN if no branch)
  std::array<double, 3> end_state{{NAN, NAN, NAN}};  ///< theta_f [rad], theta_r [rad], Td [N] at that end
  double end_qd = NAN;           ///< Qd [N m] at that end: with end_state[2], the forces to saturate at
  double end_s = NAN;            ///< s [m] at that end
  /// d(output)/d(parameter) at this equilibrium (NaN unless requested): rows Output, columns slip, load, peripheral
  /// speed, then the terrain constants (terrain_constants order).
  std::array<std::array<double, parameter_count>, output_count> sensitivity;
  /// d(output)/d(travel speed V) [per m/s] and d(output)/d(angular velocity omega) [per rad/s] of a
  /// Solver::try_solve_motion result with sensitivities (NaN otherwise): rows Output, columns motion_parameter_names.
  std::array<std::array<double, motion_parameter_count>, output_count> motion_sensitivity;

  Result() noexcept {
    for (auto& row : sensitivity) row.fill(NAN);
    for (auto& row : motion_sensitivity) row.fill(NAN);
  }
  bool converged() const noexcept { return status == Status::Converged; }
  /// converged(), by the name TabulatedResult shares.
  bool ok() const noexcept { return converged(); }
  /// d(y)/d(parameter), a column of sensitivity: 0-2 the operating parameters, then the terrain constants.
  double derivative(Output y, int parameter) const noexcept { return sensitivity[static_cast<int>(y)][parameter]; }
  /// d(y)/d(x); NaN unless the call computed it (Sensitivities; the speeds only from try_solve_motion).
  double derivative(Output y, Input x) const noexcept {
    const int i = static_cast<int>(y);
    switch (x) {
      case Input::TravelSpeed: return motion_sensitivity[i][0];
      case Input::AngularVelocity: return motion_sensitivity[i][1];
      default: return sensitivity[i][static_cast<int>(x)];  // Slip, Load, PeripheralSpeed: columns 0-2
    }
  }
};

/// The Result member of each Output, one row per Output in its order: the table of the outputs with sensitivities
/// (a member's name, unit and meaning are its row of result_fields).
struct OutputMember {
  Output output;
  double Result::*member;
};
inline constexpr std::array<OutputMember, output_count> output_members{{
    {Output::Td, &Result::td},
    {Output::Qd, &Result::qd},
    {Output::DrivingForce, &Result::driving_force},
    {Output::Lcd, &Result::lcd},
    {Output::ThetaF, &Result::theta_f},
    {Output::ThetaR, &Result::theta_r},
    {Output::S, &Result::s},
    {Output::Ss, &Result::ss},
    {Output::E4, &Result::e4},
    {Output::Efficiency, &Result::efficiency},
}};

namespace detail {
constexpr bool outputs_in_order() {
  for (int k = 0; k < output_count; ++k)
    if (static_cast<int>(output_members[k].output) != k) return false;
  return true;
}
static_assert(outputs_in_order(), "output_members must list every Output once, in value order");
}  // namespace detail

/// One scalar output of Result, for generic tables (bindings, command line, sweeps, glossary): its name, member,
/// SI unit, the paper's symbol and what it means.
struct ResultField {
  const char* name;
  double Result::*member;
  const char* unit;
  const char* symbol;
  const char* description;
};

/// Every scalar output, in display order.
inline constexpr std::array<ResultField, 31> result_fields{{
    {"slip", &Result::slip, "-", "i",
     "signed slip (R omega - V) / max(V, R omega): 1 - V/(R omega) driving (eq. 2), R omega/V - 1 braking"},
    {"load", &Result::load, "N", "W", "axle load"},
    {"peripheral_speed", &Result::peripheral_speed, "m/s", "u",
     "reference speed max(V, R omega), held along the slip axis: R omega driving (eq. 2), V braking"},
    {"theta_f", &Result::theta_f, "rad", "theta_f",
     "entry angle: where the rim meets the soil surface, in front of the bottom-dead-centre"},
    {"theta_r", &Result::theta_r, "rad", "theta_r",
     "exit angle: where the rim leaves the soil, behind the bottom-dead-centre"},
    {"theta_switch", &Result::theta_switch, "rad", "theta_max",
     "angle where eq. 17 switches from loading to unloading (switch_point, A1)"},
    {"theta_n", &Result::theta_n, "rad", "theta_N", "angle of the largest normal stress sigma_max (eq. 5)"},
    {"sigma_max", &Result::sigma_max, "Pa", "sigma_max", "largest normal stress on the rim"},
    {"td", &Result::td, "N", "Td", "effective driving force: the drawbar pull the wheel delivers (eq. 35)"},
    {"alpha", &Result::alpha, "rad", "alpha", "direction of the resultant force, atan(Td/W) (Fig. 6)"},
    {"qd", &Result::qd, "N m", "Qd", "driving torque (eq. 22)"},
    {"driving_force", &Result::driving_force, "N", "Qd/R", "driving force: the driving torque over the radius"},
    {"lcd", &Result::lcd, "N", "Lcd",
     "compaction resistance: the work of making the rut per distance travelled (eq. 31)"},
    {"s0", &Result::s0, "m", "s0", "static sinkage R(1 - cos theta_f) (eq. 12)"},
    {"u0", &Result::u0, "m", "u0", "rebound R(1 - cos theta_r) (eq. 13)"},
    {"ss", &Result::ss, "m", "s_s", "slip sinkage (eq. 29)"},
    {"s", &Result::s, "m", "s", "total sinkage, the rut depth s0 - u0 + s_s (eq. 30)"},
    {"wheel_sinkage", &Result::wheel_sinkage, "m", "s0 + s_s",
     "the wheel's own depth: its lowest point below the original surface (what test rigs measure)"},
    {"ed0", &Result::ed0, "m", "ed0", "eccentricity without slip sinkage (eq. 32): a length, not an efficiency"},
    {"ed", &Result::ed, "m", "ed",
     "eccentricity: distance ahead of the axle of the vertical reaction W (eq. 33); a length, not the paper's "
     "efficiency Ed (that is `efficiency`)"},
    {"ld", &Result::ld, "m", "ld",
     "vertical distance below the axle of G, the point of the resultant force (eq. 37); 0 if Lcd = 0 (warning "
     "NO_COMPACTION)"},
    {"theta_ed", &Result::theta_ed, "rad", "theta_ed",
     "angle of G, the point of the resultant force (eq. 35; resultant_angle, A7)"},
    {"e1", &Result::e1, "W", "E1", "effective input energy per second, Qd omega (eq. 39)"},
    {"e2", &Result::e2, "W", "E2", "sinkage deformation energy per second, Lcd V (eq. 40)"},
    {"e3", &Result::e3, "W", "E3", "slip energy per second, (Qd/R)(R omega - V) = Qd omega i_d (eq. 41)"},
    {"e4", &Result::e4, "W", "E4", "effective drawbar pull energy per second, Td V (eq. 42)"},
    {"energy_residual", &Result::energy_residual, "W", "E1-E2-E3-E4",
     "energy balance residual, V (Qd/R)(1 - cos theta_ed) (eq. 38)"},
    {"efficiency", &Result::efficiency, "-", "Ed",
     "tractive power efficiency E4/E1 (eq. 43): the paper's Ed, not the eccentricity `ed`; braking E1/E4, the share "
     "of the vehicle's power that reaches the brake (braking_efficiency, A10); 0 with the warning NO_INPUT_POWER"},
    {"speed", &Result::speed, "m/s", "V", "wheel (travel) speed: R omega (1 - i) driving (eq. 2), u braking"},
    {"contact_length", &Result::contact_length, "m", "b", "contact length R(sin theta_f + sin theta_r)"},
    {"max_loading_speed", &Result::max_loading_speed, "m/s", "Vp(theta_f)",
     "largest loading speed of the contact, at the entry (eq. 16): compare with the terrain's rate_speed_max"},
}};

/// One diagnostic of a solve: a member of Result that says how the solve went rather than what it found (for the
/// glossary and the columns of sweeps, CSV and JSON that carry it).
struct DiagnosticField {
  const char* name;
  const char* unit;
  const char* description;
};

/// Every diagnostic, in the order of the columns of a sweep.
inline constexpr std::array<DiagnosticField, 10> diagnostic_fields{{
    {"status", "-",
     "how the solve ended: CONVERGED, an end of the branch (TRACTION_LIMIT, BRAKING_LIMIT, FOLD, MIN_ENTRY_ANGLE, "
     "SINKS_PAST_RADIUS), no branch (NO_REST_STATE), or a failure (INVALID_INPUT, SOLVER_FAILURE, WORK_LIMIT); "
     "`status_text` gives a short text"},
    {"reason", "-", "why the solve did not converge, in words (empty when it did)"},
    {"warnings", "-",
     "bits of Warning on a converged point (RATE_LAW_EXTRAPOLATED, NO_INPUT_POWER, NO_COMPACTION, LOW_SPEED, "
     "REBOUND_EXCEEDS_SINKAGE, SINKAGE_FALLS_WITH_SLIP); in CSV and JSON their names"},
    {"iterations", "-", "Newton iterations of the solve, summed over all attempts"},
    {"evaluations", "-", "residual evaluations of the solve (one in dual numbers counts for its Jacobian too)"},
    {"kinsol_flag", "-", "KINSOL's return flag of the last attempt (negative: it failed; the values are KINSOL's own)"},
    {"last_solved_slip", "-", "past an end of the branch, the slip where the branch ends (NaN if no branch)"},
    {"residual_vertical", "-", "vertical force balance at the solution: W(eq. 21)/W - 1"},
    {"residual_exit", "-", "exit condition at the solution (eqs. 13, 17: the stress back to 0 at the exit), over R"},
    {"residual_td", "-", "consistency of Td with eq. 35 at the solution, (Td - Td(eq. 35))/W"},
}};

/// The name of an output with sensitivities: the name of its member's row of result_fields (e.g. "td").
constexpr const char* output_name(Output y) noexcept {
  const int i = static_cast<int>(y);
  if (i >= 0 && i < output_count)
    for (const ResultField& f : result_fields)
      if (f.member == output_members[i].member) return f.name;
  return "invalid";
}

/// Stress distributions on a grid of angles from -theta_r to theta_f (see StressPoint for the meanings).
struct Distribution {
  std::vector<double> theta, sigma, tau, p, q, delta, d, jd, vp;
};

}  // namespace terrawheel
