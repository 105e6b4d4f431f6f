// SPDX-License-Identifier: MIT
#pragma once
/// \file wheel_model.hpp
/// One wheel as an FMI 2.0 model: its variables (one table per type, the single source of both the FMU's
/// getters and setters and its modelDescription.xml) and the terrawheel call of one communication point.

#include <terrawheel/terrawheel.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

namespace terrawheel {
namespace fmu {

/// The state of one FMU instance: the problem (parameters), the inputs and the outputs.
struct WheelModel {
  Problem problem{presets::muro1993_wheel(), presets::muro1993_terrain()};
  // inputs; the start values are the paper's wheel at 10 % slip
  double travel_speed = 0.9 * presets::muro1993_wheel().peripheral_speed;          ///< V [m/s]
  double angular_velocity = presets::muro1993_wheel().peripheral_speed / presets::muro1993_wheel().radius;
  double load = presets::muro1993_wheel().load;                                    ///< W [N]
  // outputs
  double fx = 0.0;             ///< longitudinal force on the axle, forward positive [N]
  double torque = 0.0;         ///< torque the soil exerts against the wheel's rotation [N m]
  double wheel_sinkage = 0.0;  ///< depth of the rim's lowest point below the soil surface [m]
  double rut_depth = 0.0;      ///< depth of the rut left behind [m]
  double slip = 0.0;           ///< slip ratio [-]
  int status = 0;              ///< terrawheel::Status of the last solve (0: converged)
  double low_speed = default_low_speed;  ///< v_eps of Solver::try_solve_motion [m/s]
};

enum class Causality { Parameter, Input, Output };

inline const char* to_string(Causality c) noexcept {
  switch (c) {
    case Causality::Parameter: return "parameter";
    case Causality::Input: return "input";
    case Causality::Output: return "output";
  }
  return "local";
}

/// A Real variable: its name, causality, unit ("" for none), description and where it lives in the model.
struct RealVariable {
  const char* name;
  Causality causality;
  const char* unit;
  const char* description;
  double& (*field)(WheelModel&);
};

/// An Integer variable (the readings of the paper and the integer numerical settings as parameters, the status
/// as an output); enumerations are passed as the index of their value (EnumTable order).
struct IntegerVariable {
  const char* name;
  Causality causality;
  const char* description;
  int (*get)(const WheelModel&);
  void (*set)(WheelModel&, int);
  const char* (*value_name)(int);  ///< the name of each value of an enumeration, nullptr for a plain integer
};

namespace detail {
template <int K>
double& terrain_constant(WheelModel& m) {
  return m.problem.terrain.*terrain_constants<double>[K];
}
/// Unit ("" where the SI unit depends on an exponent: then the description gives it) and meaning of each terrain
/// constant, in terrain_constants order (parameters.hpp).
inline constexpr std::array<std::array<const char*, 2>, terrain_constant_count> terrain_meanings{{
    {"", "loading cohesive modulus kc1 [N/m^(n1+1)] (Table 1)"},
    {"", "loading frictional modulus kphi1 [N/m^(n1+2)] (Table 1)"},
    {"", "loading exponent n1 [-] (Table 1)"},
    {"", "unloading cohesive modulus kc2 [N/m^(n2+1)] (Table 1)"},
    {"", "unloading frictional modulus kphi2 [N/m^(n2+2)] (Table 1)"},
    {"", "unloading exponent n2 [-] (Table 1)"},
    {"", "velocity-effect coefficient lambda [(m/s)^-kappa] (eq. 17)"},
    {"", "velocity-effect exponent kappa [-] (eq. 17)"},
    {"m/s", "quasi-static loading speed V0 of the plate test (eq. 17)"},
    {"Pa", "adhesion ca (eq. 18)"},
    {"", "tangent of the soil-wheel friction angle tan(phi) [-] (eq. 18)"},
    {"1/m", "shear-deformation coefficient a (eq. 19)"},
    {"", "slip-sinkage coefficient c0 [m Pa^-c1 m^-c2] (eq. 23)"},
    {"", "slip-sinkage pressure exponent c1 [-] (eq. 23)"},
    {"", "slip-sinkage slip exponent c2 [-] (eq. 23)"},
}};

template <int... K>
constexpr std::array<RealVariable, sizeof...(K)> terrain_variables(std::integer_sequence<int, K...>) {
  return {{{terrain_constant_names[K], Causality::Parameter, terrain_meanings[K][0], terrain_meanings[K][1],
            &terrain_constant<K>}...}};
}

template <class E, E ModelOptions::*Member>
constexpr IntegerVariable option(const char* name) {
  return {name, Causality::Parameter, EnumTable<E>::doc,
          [](const WheelModel& m) { return static_cast<int>(m.problem.options.*Member); },
          [](WheelModel& m, int v) { m.problem.options.*Member = static_cast<E>(v); },
          [](int v) { return enum_name(static_cast<E>(v)); }};
}

template <std::size_t A, std::size_t B, class T>
constexpr std::array<T, A + B> concat(const std::array<T, A>& a, const std::array<T, B>& b) {
  std::array<T, A + B> c{};
  for (std::size_t k = 0; k < A; ++k) c[k] = a[k];
  for (std::size_t k = 0; k < B; ++k) c[A + k] = b[k];
  return c;
}

inline constexpr std::array<RealVariable, 10> io_and_wheel{{
    {"travel_speed", Causality::Input, "m/s", "travel speed V of the axle, forward positive",
     [](WheelModel& m) -> double& { return m.travel_speed; }},
    {"angular_velocity", Causality::Input, "rad/s", "angular velocity omega of the wheel, driving forward positive",
     [](WheelModel& m) -> double& { return m.angular_velocity; }},
    {"load", Causality::Input, "N", "axle load W carried by the soil",
     [](WheelModel& m) -> double& { return m.load; }},
    {"fx", Causality::Output, "N", "longitudinal force of the soil on the axle, forward positive (Td)",
     [](WheelModel& m) -> double& { return m.fx; }},
    {"torque", Causality::Output, "N.m",
     "torque of the soil on the wheel against its rotation: the driving torque the axle must supply (Qd)",
     [](WheelModel& m) -> double& { return m.torque; }},
    {"wheel_sinkage", Causality::Output, "m",
     "depth of the rim's lowest point below the undisturbed surface (s0 + s_s), for a vertical contact model",
     [](WheelModel& m) -> double& { return m.wheel_sinkage; }},
    {"rut_depth", Causality::Output, "m", "depth of the rut left behind the wheel (s)",
     [](WheelModel& m) -> double& { return m.rut_depth; }},
    {"slip", Causality::Output, "", "slip ratio of the last solve",
     [](WheelModel& m) -> double& { return m.slip; }},
    {"radius", Causality::Parameter, "m", "wheel radius R",
     [](WheelModel& m) -> double& { return m.problem.wheel.radius; }},
    {"width", Causality::Parameter, "m", "wheel width B",
     [](WheelModel& m) -> double& { return m.problem.wheel.width; }},
}};

inline constexpr std::array<RealVariable, 2> numerical_reals{{
    {"low_speed", Causality::Parameter, "m/s",
     "below this reference speed the state is blended with the static state at rest (Solver::try_solve_motion)",
     [](WheelModel& m) -> double& { return m.low_speed; }},
    {"tolerance", Causality::Parameter, "", "solver tolerance: max-norm of the scaled residuals",
     [](WheelModel& m) -> double& { return m.problem.numerics.tolerance; }},
}};
}  // namespace detail

/// Every Real variable: inputs, outputs, the wheel, the 15 terrain constants, numerical settings. A Real's value
/// reference is its index here.
inline constexpr auto real_variables =
    detail::concat(detail::concat(detail::io_and_wheel,
                                  detail::terrain_variables(std::make_integer_sequence<int, terrain_constant_count>{})),
                   detail::numerical_reals);

/// Every Integer variable: the status, the readings A1-A8, the integer numerical settings. An Integer's value
/// reference is integer_reference_offset plus its index here.
inline constexpr int integer_reference_offset = 1000;
inline constexpr std::array<IntegerVariable, 14> integer_variables{{
    {"status", Causality::Output, "terrawheel::Status of the last solve: 0 converged, else why not (see its names)",
     [](const WheelModel& m) { return m.status; }, [](WheelModel& m, int v) { m.status = v; },
     [](int v) { return v >= 0 && v < status_count ? to_string(static_cast<Status>(v)) : "invalid"; }},
    detail::option<SwitchPoint, &ModelOptions::switch_point>("switch_point"),
    detail::option<VelocityEffect, &ModelOptions::velocity_effect>("velocity_effect"),
    detail::option<SlipSinkage, &ModelOptions::slip_sinkage>("slip_sinkage"),
    {"slip_sinkage_steps", Causality::Parameter, "N of eq. 29 for slip_sinkage = LITERAL_SUM",
     [](const WheelModel& m) { return m.problem.options.slip_sinkage_steps; },
     [](WheelModel& m, int v) { m.problem.options.slip_sinkage_steps = v; }, nullptr},
    detail::option<CompactionSpeed, &ModelOptions::compaction_speed>("compaction_speed"),
    detail::option<CompactionFactor, &ModelOptions::compaction_factor>("compaction_factor"),
    detail::option<RutPlate, &ModelOptions::rut_plate>("rut_plate"),
    detail::option<EccentricityMoment, &ModelOptions::eccentricity_moment>("eccentricity_moment"),
    detail::option<ResultantAngle, &ModelOptions::resultant_angle>("resultant_angle"),
    detail::option<CorrectedEntry, &ModelOptions::corrected_entry>("corrected_entry"),
    {"quadrature_nodes", Causality::Parameter, "Gauss-Legendre nodes per smooth piece of every integral",
     [](const WheelModel& m) { return m.problem.numerics.quadrature_nodes; },
     [](WheelModel& m, int v) { m.problem.numerics.quadrature_nodes = v; }, nullptr},
    {"max_iterations", Causality::Parameter, "Newton iterations per corrector",
     [](const WheelModel& m) { return m.problem.numerics.max_iterations; },
     [](WheelModel& m, int v) { m.problem.numerics.max_iterations = v; }, nullptr},
    {"max_evaluations", Causality::Parameter, "residual evaluations per solve: the work bound",
     [](const WheelModel& m) { return m.problem.numerics.max_evaluations; },
     [](WheelModel& m, int v) { m.problem.numerics.max_evaluations = v; }, nullptr},
}};

/// The model's GUID: a hash of the version and of every variable's name and causality, so an FMU binary refuses a
/// modelDescription.xml of another layout.
inline std::string guid() {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  const auto mix = [&h](const char* text) {
    for (; *text; ++text) h = (h ^ static_cast<unsigned char>(*text)) * 1099511628211ull;
    h = (h ^ 0xffu) * 1099511628211ull;
  };
  mix(TERRAWHEEL_VERSION);
  for (const auto& v : real_variables) mix(v.name), mix(to_string(v.causality));
  for (const auto& v : integer_variables) mix(v.name), mix(to_string(v.causality));
  char text[40];
  std::snprintf(text, sizeof text, "{terrawheel-wheel-%016llx}", static_cast<unsigned long long>(h));
  return text;
}

/// One communication point: the outputs at the inputs (the one terrawheel call of the FMU): driving, braking and
/// through rest. A failed solve keeps the previous outputs, sets status and returns the reason; "" when converged.
inline const char* evaluate(Solver& solver, WheelModel& m) noexcept {
  const Result res = solver.try_solve_motion(m.travel_speed, m.angular_velocity, m.load, Sensitivities::None,
                                             m.low_speed);
  m.status = static_cast<int>(res.status);
  if (!res.converged()) return res.reason;
  m.slip = res.slip;
  m.fx = res.td;
  m.torque = res.qd;
  m.wheel_sinkage = res.s0 + res.ss;
  m.rut_depth = res.s;
  return "";
}

}  // namespace fmu
}  // namespace terrawheel
