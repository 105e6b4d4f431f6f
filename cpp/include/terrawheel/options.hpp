// SPDX-License-Identifier: MIT
#pragma once
/// \file options.hpp
/// Readings of the paper's ambiguities (docs/model.md, A1-A8) and numerical settings.

#include <array>
#include <string>

#include "terrawheel/errors.hpp"

namespace terrawheel {

/// One value of an option's enum: the value, its name (the Python enum member) and its meaning.
template <class E>
struct EnumValue {
  E value;
  const char* name;
  const char* doc;
};

/// The one table of an enum, specialised below for every option: `name`, `doc` and `values` in value order
/// (0, 1, ...). It drives the names in C++ (enum_name) and Python (the bindings), the stubs and validate().
template <class E>
struct EnumTable;

/// A1: where eq. 17 switches from loading to unloading. Values and meanings: EnumTable<SwitchPoint>.
enum class SwitchPoint { MaxDeformation, BottomDeadCentre, MaxStress };

template <>
struct EnumTable<SwitchPoint> {
  static constexpr const char* name = "SwitchPoint";
  static constexpr const char* doc = "A1: where eq. 17 switches from loading to unloading.";
  static constexpr std::array<EnumValue<SwitchPoint>, 3> values{{
      {SwitchPoint::MaxDeformation, "MAX_DEFORMATION", "where the locus d is largest (Vp = 0)"},
      {SwitchPoint::BottomDeadCentre, "BOTTOM_DEAD_CENTRE", "at theta = 0"},
      {SwitchPoint::MaxStress, "MAX_STRESS", "where the loading stress q is largest (literal text)"},
  }};
};

/// A2: which branches of eq. 17 carry the velocity factor. Values and meanings: EnumTable<VelocityEffect>.
enum class VelocityEffect { LoadingOnly, LoadingAndUnloading };

template <>
struct EnumTable<VelocityEffect> {
  static constexpr const char* name = "VelocityEffect";
  static constexpr const char* doc = "A2: which branches of eq. 17 carry the velocity factor.";
  static constexpr std::array<EnumValue<VelocityEffect>, 2> values{{
      {VelocityEffect::LoadingOnly, "LOADING_ONLY", "k1 only, as printed"},
      {VelocityEffect::LoadingAndUnloading, "LOADING_AND_UNLOADING", "k2 too, at the unloading speed |Vp|"},
  }};
};

/// A4: reading of the slip-sinkage sum of eq. 29. Values and meanings: EnumTable<SlipSinkage>.
enum class SlipSinkage { Integral, LiteralSum };

template <>
struct EnumTable<SlipSinkage> {
  static constexpr const char* name = "SlipSinkage";
  static constexpr const char* doc = "A4: reading of the slip-sinkage sum of eq. 29.";
  static constexpr std::array<EnumValue<SlipSinkage>, 2> values{{
      {SlipSinkage::Integral, "INTEGRAL", "N-independent limit: accumulate c0 p^c1 d(j^c2)"},
      {SlipSinkage::LiteralSum, "LITERAL_SUM", "the printed sum with slip_sinkage_steps terms"},
  }};
};

/// A5: vertical speed in the velocity factor of eq. 31. Values and meanings: EnumTable<CompactionSpeed>.
enum class CompactionSpeed { DepthFromSurface, Literal, None };

template <>
struct EnumTable<CompactionSpeed> {
  static constexpr const char* name = "CompactionSpeed";
  static constexpr const char* doc = "A5: vertical speed in the velocity factor of eq. 31.";
  static constexpr std::array<EnumValue<CompactionSpeed>, 3> values{{
      {CompactionSpeed::DepthFromSurface, "DEPTH_FROM_SURFACE", "rim speed where the rim reaches depth z below the surface"},
      {CompactionSpeed::Literal, "LITERAL", "R omega sin(acos(1 - z/R)) as printed"},
      {CompactionSpeed::None, "NONE", "no velocity factor"},
  }};
};

/// A5: how the velocity factor enters eq. 31. Values and meanings: EnumTable<CompactionFactor>.
enum class CompactionFactor { Direct, Inverted };

template <>
struct EnumTable<CompactionFactor> {
  static constexpr const char* name = "CompactionFactor";
  static constexpr const char* doc = "A5: how the velocity factor enters eq. 31.";
  static constexpr std::array<EnumValue<CompactionFactor>, 2> values{{
      {CompactionFactor::Direct, "DIRECT", "(1 + lambda Vz^kappa) / (1 + lambda V0^kappa), as in eq. 17"},
      {CompactionFactor::Inverted, "INVERTED",
       "(1 + lambda V0^kappa) / (1 + lambda Vz^kappa), the order the OCR shows"},
  }};
};

/// A5: plate length in the size effect of k1 in eq. 31. Values and meanings: EnumTable<RutPlate>.
enum class RutPlate { ContactLength, WheelAdvance };

template <>
struct EnumTable<RutPlate> {
  static constexpr const char* name = "RutPlate";
  static constexpr const char* doc = "A5: plate length in the size effect of k1 in eq. 31.";
  static constexpr std::array<EnumValue<RutPlate>, 2> values{{
      {RutPlate::ContactLength, "CONTACT_LENGTH", "b = R(sin theta_f + sin theta_r), as in eq. 17"},
      {RutPlate::WheelAdvance, "WHEEL_ADVANCE", "2 pi R (1 - i_d), the plate eq. 31 describes"},
  }};
};

/// A6: integrand of eq. 32. Values and meanings: EnumTable<EccentricityMoment>.
enum class EccentricityMoment { VerticalTraction, Literal };

template <>
struct EnumTable<EccentricityMoment> {
  static constexpr const char* name = "EccentricityMoment";
  static constexpr const char* doc = "A6: integrand of eq. 32.";
  static constexpr std::array<EnumValue<EccentricityMoment>, 2> values{{
      {EccentricityMoment::VerticalTraction, "VERTICAL_TRACTION",
       "p cos(theta - delta) sin(theta): the moment of eq. 21's traction"},
      {EccentricityMoment::Literal, "LITERAL", "with the printed extra factor cos(theta)"},
  }};
};

/// A7: angle theta_ed of G in eq. 35. Values and meanings: EnumTable<ResultantAngle>.
enum class ResultantAngle { FromEccentricity, MomentBalance, Zero };

template <>
struct EnumTable<ResultantAngle> {
  static constexpr const char* name = "ResultantAngle";
  static constexpr const char* doc = "A7: angle theta_ed of G in eq. 35.";
  static constexpr std::array<EnumValue<ResultantAngle>, 3> values{{
      {ResultantAngle::FromEccentricity, "FROM_ECCENTRICITY", "asin(ed/R): G on the rim"},
      {ResultantAngle::MomentBalance, "MOMENT_BALANCE", "atan(ed/ld) = atan(Lcd/W): G where eqs. 36-37 put it"},
      {ResultantAngle::Zero, "ZERO", "0"},
  }};
};

/// A8: corrected entry angle theta_f' of eq. 33. Values and meanings: EnumTable<CorrectedEntry>.
enum class CorrectedEntry { WheelDepth, Literal };

template <>
struct EnumTable<CorrectedEntry> {
  static constexpr const char* name = "CorrectedEntry";
  static constexpr const char* doc = "A8: corrected entry angle theta_f' of eq. 33.";
  static constexpr std::array<EnumValue<CorrectedEntry>, 2> values{{
      {CorrectedEntry::WheelDepth, "WHEEL_DEPTH", "acos(1 - (s0 + s_s)/R)"},
      {CorrectedEntry::Literal, "LITERAL", "acos(1 - s/R)"},
  }};
};

/// A9: the slip sinkage (eqs. 23-29) of a braked wheel, whose ground slip j_s of eq. 28 is negative (the soil is
/// dragged forwards). Values and meanings: EnumTable<SkidSinkage>.
enum class SkidSinkage { Magnitude, None };

template <>
struct EnumTable<SkidSinkage> {
  static constexpr const char* name = "SkidSinkage";
  static constexpr const char* doc = "A9: the slip sinkage of a braked wheel (ground slip j_s < 0).";
  static constexpr std::array<EnumValue<SkidSinkage>, 2> values{{
      {SkidSinkage::Magnitude, "MAGNITUDE", "eq. 23 on |j_s|: the soil sinks under slip either way"},
      {SkidSinkage::None, "NONE", "no slip sinkage when braking"},
  }};
};

/// A10: the efficiency Ed (eq. 43) and the warning NoInputPower where the axle puts no power in (Qd <= 0, a
/// braked wheel). Values and meanings: EnumTable<BrakingEfficiency>.
enum class BrakingEfficiency { AxleOverDrawbar, NoInput };

template <>
struct EnumTable<BrakingEfficiency> {
  static constexpr const char* name = "BrakingEfficiency";
  static constexpr const char* doc =
      "A10: the efficiency Ed (eq. 43) of a braked wheel, whose input power comes from the vehicle (E4 = Td V < 0).";
  static constexpr std::array<EnumValue<BrakingEfficiency>, 2> values{{
      {BrakingEfficiency::AxleOverDrawbar, "AXLE_OVER_DRAWBAR",
       "E1/E4: the share of the power the vehicle puts in (-E4) that reaches the brake (-E1)"},
      {BrakingEfficiency::NoInput, "NO_INPUT", "0 with the warning NO_INPUT_POWER, as for Qd <= 0 when driving"},
  }};
};

/// Number of values of an option's enum.
template <class E>
inline constexpr int enum_count = static_cast<int>(EnumTable<E>::values.size());

namespace detail {
template <class E>
constexpr bool in_value_order() {
  for (int k = 0; k < enum_count<E>; ++k)
    if (static_cast<int>(EnumTable<E>::values[k].value) != k) return false;
  return true;
}
}  // namespace detail

/// The name of an option's value (e.g. "MAX_DEFORMATION"), or "invalid" for a value outside its table.
template <class E>
constexpr const char* enum_name(E e) noexcept {
  static_assert(detail::in_value_order<E>(), "EnumTable values must be listed in value order");
  const int k = static_cast<int>(e);
  return k >= 0 && k < enum_count<E> ? EnumTable<E>::values[k].name : "invalid";
}

/// One reading of every ambiguity of the paper. The defaults are argued in docs/model.md.
struct ModelOptions {
  SwitchPoint switch_point = SwitchPoint::MaxDeformation;
  VelocityEffect velocity_effect = VelocityEffect::LoadingOnly;
  SlipSinkage slip_sinkage = SlipSinkage::Integral;
  int slip_sinkage_steps = 100;  ///< N of eq. 29 for SlipSinkage::LiteralSum
  CompactionSpeed compaction_speed = CompactionSpeed::None;
  CompactionFactor compaction_factor = CompactionFactor::Direct;
  RutPlate rut_plate = RutPlate::WheelAdvance;
  EccentricityMoment eccentricity_moment = EccentricityMoment::VerticalTraction;
  ResultantAngle resultant_angle = ResultantAngle::FromEccentricity;
  CorrectedEntry corrected_entry = CorrectedEntry::WheelDepth;
  SkidSinkage skid_sinkage = SkidSinkage::Magnitude;
  BrakingEfficiency braking_efficiency = BrakingEfficiency::AxleOverDrawbar;
};

/// Numerical settings. The defaults give about 1e-12 relative accuracy.
struct NumericalOptions {
  int quadrature_nodes = 24;   ///< Gauss-Legendre nodes per smooth piece of every integral
  double tolerance = 1e-11;    ///< max-norm of the scaled residuals (each relative to W or R)
  int max_iterations = 30;     ///< Newton iterations per KINSOL call (continuation in slip takes over beyond)
  int max_evaluations = 5000;  ///< dual-number residual passes per solve (one in doubles: a third): the work bound
};

namespace detail {
/// Throws std::invalid_argument unless e is a value of its EnumTable.
template <class E>
void require_enum(E e, const char* option) {
  static_assert(in_value_order<E>(), "EnumTable values must be listed in value order");
  const int k = static_cast<int>(e);
  if (k >= 0 && k < enum_count<E>) return;
  const std::string range =
      std::string("a value of ") + EnumTable<E>::name + " (0 to " + std::to_string(enum_count<E> - 1) + ")";
  throw_invalid(option, k, range.c_str());
}
}  // namespace detail

inline void validate(const ModelOptions& o) {
  detail::require_enum(o.switch_point, "options.switch_point");
  detail::require_enum(o.velocity_effect, "options.velocity_effect");
  detail::require_enum(o.slip_sinkage, "options.slip_sinkage");
  detail::require_enum(o.compaction_speed, "options.compaction_speed");
  detail::require_enum(o.compaction_factor, "options.compaction_factor");
  detail::require_enum(o.rut_plate, "options.rut_plate");
  detail::require_enum(o.eccentricity_moment, "options.eccentricity_moment");
  detail::require_enum(o.resultant_angle, "options.resultant_angle");
  detail::require_enum(o.corrected_entry, "options.corrected_entry");
  detail::require_enum(o.skid_sinkage, "options.skid_sinkage");
  detail::require_enum(o.braking_efficiency, "options.braking_efficiency");
  // the literal sum costs one stress evaluation per term in every residual evaluation
  detail::require(o.slip_sinkage_steps >= 1 && o.slip_sinkage_steps <= 1000, "options.slip_sinkage_steps",
                  o.slip_sinkage_steps, "an integer in [1, 1000]");
}

inline void validate(const NumericalOptions& o) {
  detail::require(o.quadrature_nodes >= 2 && o.quadrature_nodes <= 256, "numerics.quadrature_nodes",
                  o.quadrature_nodes, "an integer in [2, 256]");
  detail::require(o.tolerance >= 1e-15 && o.tolerance <= 1e-3, "numerics.tolerance", o.tolerance,
                  "in [1e-15, 1e-3]");
  detail::require(o.max_iterations >= 1 && o.max_iterations <= 10000, "numerics.max_iterations", o.max_iterations,
                  "an integer in [1, 10000]");
  detail::require(o.max_evaluations >= 10 && o.max_evaluations <= 1000000, "numerics.max_evaluations",
                  o.max_evaluations, "an integer in [10, 1000000]");
}

}  // namespace terrawheel
