// SPDX-License-Identifier: MIT
// The readings of the paper's ambiguities (ModelOptions, docs/model.md A1-A8) and the numerical settings.
#include "prelude.hpp"

namespace terrawheel::python {

template <>
struct Record<ModelOptions> {
  static constexpr const char* name = "ModelOptions";
  static constexpr bool required = false;
  static constexpr auto fields = std::make_tuple(
      field("switch_point", &ModelOptions::switch_point, "A1: where eq. 17 switches from loading to unloading."),
      field("velocity_effect", &ModelOptions::velocity_effect, "A2: branches of eq. 17 with the velocity factor."),
      field("slip_sinkage", &ModelOptions::slip_sinkage, "A4: reading of the slip-sinkage sum of eq. 29."),
      field("slip_sinkage_steps", &ModelOptions::slip_sinkage_steps, "N of eq. 29 for SlipSinkage.LITERAL_SUM."),
      field("compaction_speed", &ModelOptions::compaction_speed, "A5: vertical speed in eq. 31."),
      field("compaction_factor", &ModelOptions::compaction_factor, "A5: how the velocity factor enters eq. 31."),
      field("rut_plate", &ModelOptions::rut_plate, "A5: plate length of k1 in eq. 31."),
      field("eccentricity_moment", &ModelOptions::eccentricity_moment, "A6: integrand of eq. 32."),
      field("resultant_angle", &ModelOptions::resultant_angle, "A7: angle theta_ed of eq. 35."),
      field("corrected_entry", &ModelOptions::corrected_entry, "A8: corrected entry angle of eq. 33."));
  static constexpr const char* doc = "One reading of every ambiguity of the paper (docs/model.md, A1-A8).";
};

template <>
struct Record<NumericalOptions> {
  static constexpr const char* name = "NumericalOptions";
  static constexpr bool required = false;
  static constexpr auto fields = std::make_tuple(
      field("quadrature_nodes", &NumericalOptions::quadrature_nodes,
            "Gauss-Legendre nodes per smooth piece of every integral."),
      field("tolerance", &NumericalOptions::tolerance, "Max-norm of the scaled residuals (each relative to W or R)."),
      field("max_iterations", &NumericalOptions::max_iterations, "Newton iterations per KINSOL call."));
  static constexpr const char* doc = "Numerical settings; the defaults give about 1e-12 relative accuracy.";
};

void register_options(py::module_& m) {
  py::native_enum<SwitchPoint>(m, "SwitchPoint", "enum.Enum", "A1: where eq. 17 switches from loading to unloading.")
      .value("MAX_DEFORMATION", SwitchPoint::MaxDeformation, "where the locus d is largest (Vp = 0)")
      .value("BOTTOM_DEAD_CENTRE", SwitchPoint::BottomDeadCentre, "at theta = 0")
      .value("MAX_STRESS", SwitchPoint::MaxStress, "where the loading stress q is largest (literal text)")
      .finalize();
  py::native_enum<VelocityEffect>(m, "VelocityEffect", "enum.Enum", "A2: branches of eq. 17 with the velocity factor.")
      .value("LOADING_ONLY", VelocityEffect::LoadingOnly, "k1 only, as printed")
      .value("LOADING_AND_UNLOADING", VelocityEffect::LoadingAndUnloading, "k2 too, at the unloading speed |Vp|")
      .finalize();
  py::native_enum<SlipSinkage>(m, "SlipSinkage", "enum.Enum", "A4: reading of the slip-sinkage sum of eq. 29.")
      .value("INTEGRAL", SlipSinkage::Integral, "N-independent limit")
      .value("LITERAL_SUM", SlipSinkage::LiteralSum, "the printed sum with slip_sinkage_steps terms")
      .finalize();
  py::native_enum<CompactionSpeed>(m, "CompactionSpeed", "enum.Enum", "A5: vertical speed in eq. 31.")
      .value("DEPTH_FROM_SURFACE", CompactionSpeed::DepthFromSurface, "rim speed at depth z below the surface")
      .value("LITERAL", CompactionSpeed::Literal, "R omega sin(acos(1 - z/R)) as printed")
      .value("NONE", CompactionSpeed::None, "no velocity factor")
      .finalize();
  py::native_enum<CompactionFactor>(m, "CompactionFactor", "enum.Enum", "A5: how the velocity factor enters eq. 31.")
      .value("DIRECT", CompactionFactor::Direct, "(1 + lambda Vz^kappa) / (1 + lambda V0^kappa), as in eq. 17")
      .value("INVERTED", CompactionFactor::Inverted, "(1 + lambda V0^kappa) / (1 + lambda Vz^kappa), as the OCR shows")
      .finalize();
  py::native_enum<RutPlate>(m, "RutPlate", "enum.Enum", "A5: plate length of k1 in eq. 31.")
      .value("CONTACT_LENGTH", RutPlate::ContactLength, "b = R(sin theta_f + sin theta_r), as in eq. 17")
      .value("WHEEL_ADVANCE", RutPlate::WheelAdvance, "2 pi R (1 - i_d)")
      .finalize();
  py::native_enum<EccentricityMoment>(m, "EccentricityMoment", "enum.Enum", "A6: integrand of eq. 32.")
      .value("VERTICAL_TRACTION", EccentricityMoment::VerticalTraction, "moment of eq. 21's traction")
      .value("LITERAL", EccentricityMoment::Literal, "with the printed extra factor cos(theta)")
      .finalize();
  py::native_enum<ResultantAngle>(m, "ResultantAngle", "enum.Enum", "A7: angle theta_ed of G in eq. 35.")
      .value("FROM_ECCENTRICITY", ResultantAngle::FromEccentricity, "asin(ed/R): G on the rim")
      .value("MOMENT_BALANCE", ResultantAngle::MomentBalance, "atan(ed/ld) = atan(Lcd/W): G where eqs. 36-37 put it")
      .value("ZERO", ResultantAngle::Zero, "0")
      .finalize();
  py::native_enum<CorrectedEntry>(m, "CorrectedEntry", "enum.Enum", "A8: corrected entry angle of eq. 33.")
      .value("WHEEL_DEPTH", CorrectedEntry::WheelDepth, "acos(1 - (s0 + s_s)/R)")
      .value("LITERAL", CorrectedEntry::Literal, "acos(1 - s/R)")
      .finalize();
  bind_record<ModelOptions>(m);
  bind_record<NumericalOptions>(m);
}

}  // namespace terrawheel::python
