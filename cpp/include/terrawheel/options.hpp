// SPDX-License-Identifier: MIT
#pragma once
/// \file options.hpp
/// Readings of the paper's ambiguities (docs/model.md, A1-A8) and numerical settings.

#include <array>

#include "terrawheel/tables.hpp"

namespace terrawheel {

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
/// The field of a reading: an enum, described by its EnumTable.
template <class E>
constexpr Field<ModelOptions, E> reading(const char* name, E ModelOptions::*member) {
  return {name, member, "", "", any_enum_value, EnumTable<E>::doc};
}
}  // namespace detail

template <>
struct FieldTable<ModelOptions> {
  using O = ModelOptions;
  static constexpr const char* name = "ModelOptions";
  static constexpr const char* prefix = "options";
  static constexpr const char* doc =
      "One reading of every ambiguity of the paper (docs/model.md, A1-A8) and of its extension to braking (A9-A10).";
  static constexpr bool required = false;
  static constexpr auto fields = std::make_tuple(
      detail::reading("switch_point", &O::switch_point), detail::reading("velocity_effect", &O::velocity_effect),
      detail::reading("slip_sinkage", &O::slip_sinkage),
      // the literal sum costs one stress evaluation per term in every residual evaluation
      Field<O, int>{"slip_sinkage_steps", &O::slip_sinkage_steps, "", "", closed(1, 1000, "an integer in [1, 1000]"),
                    "N of eq. 29 for SlipSinkage.LITERAL_SUM"},
      detail::reading("compaction_speed", &O::compaction_speed), detail::reading("compaction_factor", &O::compaction_factor),
      detail::reading("rut_plate", &O::rut_plate), detail::reading("eccentricity_moment", &O::eccentricity_moment),
      detail::reading("resultant_angle", &O::resultant_angle), detail::reading("corrected_entry", &O::corrected_entry),
      detail::reading("skid_sinkage", &O::skid_sinkage), detail::reading("braking_efficiency", &O::braking_efficiency));
};

template <>
struct FieldTable<NumericalOptions> {
  using N = NumericalOptions;
  static constexpr const char* name = "NumericalOptions";
  static constexpr const char* prefix = "numerics";
  static constexpr const char* doc = "Numerical settings; the defaults give about 1e-12 relative accuracy.";
  static constexpr bool required = false;
  static constexpr auto fields = std::make_tuple(
      Field<N, int>{"quadrature_nodes", &N::quadrature_nodes, "", "", closed(2, 256, "an integer in [2, 256]"),
                    "Gauss-Legendre nodes per smooth piece of every integral"},
      Field<N, double>{"tolerance", &N::tolerance, "", "", closed(1e-15, 1e-3, "in [1e-15, 1e-3]"),
                       "max-norm of the scaled residuals (each relative to W or R)"},
      Field<N, int>{"max_iterations", &N::max_iterations, "", "", closed(1, 10000, "an integer in [1, 10000]"),
                    "Newton iterations per KINSOL call (continuation in slip takes over beyond)"},
      Field<N, int>{"max_evaluations", &N::max_evaluations, "", "", closed(10, 1000000, "an integer in [10, 1000000]"),
                    "dual-number residual passes per solve (one in doubles: a third): the work bound; past it the "
                    "status is WORK_LIMIT"});
};

/// Throws std::invalid_argument naming the first invalid field.
inline void validate(const ModelOptions& o) { detail::validate_fields(o); }

/// Throws std::invalid_argument naming the first invalid field.
inline void validate(const NumericalOptions& o) { detail::validate_fields(o); }

}  // namespace terrawheel
