// SPDX-License-Identifier: MIT
// The readings of the paper's ambiguities (ModelOptions, docs/model.md A1-A10) and the numerical settings.
#include "prelude.hpp"

namespace terrawheel::python {

template <>
struct Record<ModelOptions> {
  static constexpr const char* name = "ModelOptions";
  static constexpr bool required = false;
  static constexpr auto fields = std::make_tuple(
      field("switch_point", &ModelOptions::switch_point, EnumTable<SwitchPoint>::doc),
      field("velocity_effect", &ModelOptions::velocity_effect, EnumTable<VelocityEffect>::doc),
      field("slip_sinkage", &ModelOptions::slip_sinkage, EnumTable<SlipSinkage>::doc),
      field("slip_sinkage_steps", &ModelOptions::slip_sinkage_steps, "N of eq. 29 for SlipSinkage.LITERAL_SUM."),
      field("compaction_speed", &ModelOptions::compaction_speed, EnumTable<CompactionSpeed>::doc),
      field("compaction_factor", &ModelOptions::compaction_factor, EnumTable<CompactionFactor>::doc),
      field("rut_plate", &ModelOptions::rut_plate, EnumTable<RutPlate>::doc),
      field("eccentricity_moment", &ModelOptions::eccentricity_moment, EnumTable<EccentricityMoment>::doc),
      field("resultant_angle", &ModelOptions::resultant_angle, EnumTable<ResultantAngle>::doc),
      field("corrected_entry", &ModelOptions::corrected_entry, EnumTable<CorrectedEntry>::doc),
      field("skid_sinkage", &ModelOptions::skid_sinkage, EnumTable<SkidSinkage>::doc),
      field("braking_efficiency", &ModelOptions::braking_efficiency, EnumTable<BrakingEfficiency>::doc));
  static constexpr const char* doc =
      "One reading of every ambiguity of the paper (docs/model.md, A1-A8) and of its extension to braking (A9-A10).";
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
  bind_enum<SwitchPoint>(m);
  bind_enum<VelocityEffect>(m);
  bind_enum<SlipSinkage>(m);
  bind_enum<CompactionSpeed>(m);
  bind_enum<CompactionFactor>(m);
  bind_enum<RutPlate>(m);
  bind_enum<EccentricityMoment>(m);
  bind_enum<ResultantAngle>(m);
  bind_enum<CorrectedEntry>(m);
  bind_enum<SkidSinkage>(m);
  bind_enum<BrakingEfficiency>(m);
  bind_record<ModelOptions>(m);
  bind_record<NumericalOptions>(m);
}

}  // namespace terrawheel::python
