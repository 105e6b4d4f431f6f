// SPDX-License-Identifier: MIT
#pragma once
/// \file results.hpp
/// The state of a driven wheel at one slip ratio, and the stress distributions on request.

#include <array>
#include <cmath>
#include <vector>

namespace terrawheel {

/// Outcome of a solve.
enum class Status {
  Converged,        ///< an equilibrium was found
  NoEquilibrium,    ///< past the end (fold) of the equilibrium branch
  SinksPastRadius,  ///< the wheel would sink to its axle
  SolverFailure,    ///< KINSOL failed (see Result::kinsol_flag and Solver::last_message)
  InvalidInput,     ///< slip outside [0, 1) or load not finite and > 0
};

inline const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::Converged: return "converged";
    case Status::NoEquilibrium: return "no equilibrium";
    case Status::SinksPastRadius: return "sinks past radius";
    case Status::SolverFailure: return "solver failure";
    case Status::InvalidInput: return "invalid input";
  }
  return "unknown";
}

/// The driven wheel at one slip ratio. SI units; NaN where the solve failed.
struct Result {
  Status status = Status::SolverFailure;
  double slip = NAN;             ///< i_d [-]
  double load = NAN;             ///< W [N]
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
  double ed0 = NAN;              ///< eccentricity without slip sinkage (eq. 32) [m]
  double ed = NAN;               ///< eccentricity of the vertical reaction (eq. 33) [m]
  double ld = NAN;               ///< vertical distance of G below the axle (eq. 37) [m]
  double theta_ed = NAN;         ///< angle of G (eq. 35) [rad]
  double e1 = NAN;               ///< effective input energy per second (eq. 39) [W]
  double e2 = NAN;               ///< sinkage deformation energy per second (eq. 40) [W]
  double e3 = NAN;               ///< slip energy per second (eq. 41) [W]
  double e4 = NAN;               ///< effective drawbar pull energy per second (eq. 42) [W]
  double energy_residual = NAN;  ///< E1 - E2 - E3 - E4 = V (Qd/R)(1 - cos theta_ed) [W]
  double efficiency = NAN;       ///< tractive power efficiency Ed (eq. 43) [-]; +-inf if Qd = 0 (no input power)
  double speed = NAN;            ///< wheel speed V (eq. 2) [m/s]
  double contact_length = NAN;   ///< b = R(sin theta_f + sin theta_r) [m]
  std::array<double, 3> residual{{NAN, NAN, NAN}};  ///< vertical force /W, exit condition /R, Td consistency /W
  int iterations = 0;            ///< Newton iterations, summed over all attempts
  int evaluations = 0;           ///< residual evaluations, Jacobian differences included
  int kinsol_flag = 0;           ///< KINSOL's return flag of the last attempt
  double last_solved_slip = NAN; ///< for NoEquilibrium: largest slip of the continuation that solved

  bool converged() const noexcept { return status == Status::Converged; }
};

/// One scalar output of Result, for generic tables (bindings, command line, sweeps).
struct ResultField {
  const char* name;
  double Result::*member;
  const char* unit;
};

/// Every scalar output, in display order.
inline constexpr std::array<ResultField, 28> result_fields{{
    {"slip", &Result::slip, "-"},
    {"load", &Result::load, "N"},
    {"theta_f", &Result::theta_f, "rad"},
    {"theta_r", &Result::theta_r, "rad"},
    {"theta_switch", &Result::theta_switch, "rad"},
    {"theta_n", &Result::theta_n, "rad"},
    {"sigma_max", &Result::sigma_max, "Pa"},
    {"td", &Result::td, "N"},
    {"alpha", &Result::alpha, "rad"},
    {"qd", &Result::qd, "N m"},
    {"driving_force", &Result::driving_force, "N"},
    {"lcd", &Result::lcd, "N"},
    {"s0", &Result::s0, "m"},
    {"u0", &Result::u0, "m"},
    {"ss", &Result::ss, "m"},
    {"s", &Result::s, "m"},
    {"ed0", &Result::ed0, "m"},
    {"ed", &Result::ed, "m"},
    {"ld", &Result::ld, "m"},
    {"theta_ed", &Result::theta_ed, "rad"},
    {"e1", &Result::e1, "W"},
    {"e2", &Result::e2, "W"},
    {"e3", &Result::e3, "W"},
    {"e4", &Result::e4, "W"},
    {"energy_residual", &Result::energy_residual, "W"},
    {"efficiency", &Result::efficiency, "-"},
    {"speed", &Result::speed, "m/s"},
    {"contact_length", &Result::contact_length, "m"},
}};

/// Stress distributions on a grid of angles from -theta_r to theta_f (see StressPoint for the meanings).
struct Distribution {
  std::vector<double> theta, sigma, tau, p, q, delta, d, jd, vp;
};

}  // namespace terrawheel
