// SPDX-License-Identifier: MIT
#pragma once
/// \file options.hpp
/// Readings of the paper's ambiguities (docs/model.md, A1-A8) and numerical settings.

#include "terrawheel/errors.hpp"

namespace terrawheel {

/// A1: where eq. 17 switches from loading to unloading.
enum class SwitchPoint {
  MaxDeformation,    ///< where the locus d is largest (Vp = 0); default
  BottomDeadCentre,  ///< at theta = 0
  MaxStress,         ///< where the loading stress q is largest (literal text)
};

/// A2: which branches of eq. 17 carry the velocity factor.
enum class VelocityEffect {
  LoadingOnly,          ///< k1 only, as printed; default
  LoadingAndUnloading,  ///< k2 too, at the unloading speed |Vp|
};

/// A4: reading of the slip-sinkage sum of eq. 29.
enum class SlipSinkage {
  Integral,    ///< N-independent limit: accumulate c0 p^c1 d(j^c2); default
  LiteralSum,  ///< the printed sum with ModelOptions::slip_sinkage_steps terms
};

/// A5: vertical speed in the velocity factor of eq. 31.
enum class CompactionSpeed {
  DepthFromSurface,  ///< rim speed where the rim reaches depth z below the surface
  Literal,           ///< R omega sin(acos(1 - z/R)) as printed
  None,              ///< no velocity factor; default
};

/// A5: how the velocity factor enters eq. 31.
enum class CompactionFactor {
  Direct,    ///< (1 + lambda Vz^kappa) / (1 + lambda V0^kappa), as in eq. 17; default
  Inverted,  ///< (1 + lambda V0^kappa) / (1 + lambda Vz^kappa), the order the OCR shows
};

/// A5: plate length in the size effect of k1 in eq. 31.
enum class RutPlate {
  ContactLength,  ///< b = R(sin theta_f + sin theta_r), as in eq. 17
  WheelAdvance,   ///< 2 pi R (1 - i_d), the plate eq. 31 describes; default
};

/// A6: integrand of eq. 32.
enum class EccentricityMoment {
  VerticalTraction,  ///< p cos(theta - delta) sin(theta): the moment of eq. 21's traction; default
  Literal,           ///< with the printed extra factor cos(theta)
};

/// A7: angle theta_ed of G in eq. 35.
enum class ResultantAngle {
  FromEccentricity,  ///< asin(ed/R): G on the rim; default
  MomentBalance,     ///< atan(ed/ld) = atan(Lcd/W): G where eqs. 36-37 put it
  Zero,              ///< 0
};

/// A8: corrected entry angle theta_f' of eq. 33.
enum class CorrectedEntry {
  WheelDepth,  ///< acos(1 - (s0 + s_s)/R); default
  Literal,     ///< acos(1 - s/R)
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
};

/// Numerical settings. The defaults give about 1e-12 relative accuracy.
struct NumericalOptions {
  int quadrature_nodes = 24;   ///< Gauss-Legendre nodes per smooth piece of every integral
  double tolerance = 1e-11;    ///< max-norm of the scaled residuals (each relative to W or R)
  int max_iterations = 30;     ///< Newton iterations per KINSOL call (continuation in slip takes over beyond)
  int max_evaluations = 5000;  ///< residual evaluations per solve: the bound on the work of one call
};

inline void validate(const ModelOptions& o) {
  const auto in = [](auto e, int count) { return static_cast<int>(e) >= 0 && static_cast<int>(e) < count; };
  using detail::require;
  require(in(o.switch_point, 3), "options.switch_point", static_cast<int>(o.switch_point), "a SwitchPoint (0 to 2)");
  require(in(o.velocity_effect, 2), "options.velocity_effect", static_cast<int>(o.velocity_effect),
          "a VelocityEffect (0 or 1)");
  require(in(o.slip_sinkage, 2), "options.slip_sinkage", static_cast<int>(o.slip_sinkage), "a SlipSinkage (0 or 1)");
  require(in(o.compaction_speed, 3), "options.compaction_speed", static_cast<int>(o.compaction_speed),
          "a CompactionSpeed (0 to 2)");
  require(in(o.compaction_factor, 2), "options.compaction_factor", static_cast<int>(o.compaction_factor),
          "a CompactionFactor (0 or 1)");
  require(in(o.rut_plate, 2), "options.rut_plate", static_cast<int>(o.rut_plate), "a RutPlate (0 or 1)");
  require(in(o.eccentricity_moment, 2), "options.eccentricity_moment", static_cast<int>(o.eccentricity_moment),
          "an EccentricityMoment (0 or 1)");
  require(in(o.resultant_angle, 3), "options.resultant_angle", static_cast<int>(o.resultant_angle),
          "a ResultantAngle (0 to 2)");
  require(in(o.corrected_entry, 2), "options.corrected_entry", static_cast<int>(o.corrected_entry),
          "a CorrectedEntry (0 or 1)");
  // the literal sum costs one stress evaluation per term in every residual evaluation
  require(o.slip_sinkage_steps >= 1 && o.slip_sinkage_steps <= 1000, "options.slip_sinkage_steps",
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
