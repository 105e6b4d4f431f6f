// SPDX-License-Identifier: MIT
#pragma once
/// \file bekker.hpp
/// Bekker-Wong soils: the pressure-sinkage law in Bekker's or Reece's form with the Mohr-Coulomb strength and the
/// Janosi-Hanamoto shear deformation modulus, in SI units (docs/soils.md).

#include <cmath>

#include "terrawheel/errors.hpp"
#include "terrawheel/tables.hpp"

namespace terrawheel {

/// Bekker's pressure-sinkage law p = (kc/b + kphi) z^n (b: the smaller side of the loaded area, for a wheel its
/// width), with the soil's shear strength c + sigma tan(phi) and Janosi-Hanamoto's K. SI units.
/// P is double, or a dual number when derivatives with respect to the constants are wanted.
template <class P>
struct BasicBekkerSoil {
  P n;                          ///< sinkage exponent [-]
  P kc;                         ///< cohesive modulus [N/m^(n+1)]
  P kphi;                       ///< frictional modulus [N/m^(n+2)]
  P cohesion;                   ///< Mohr-Coulomb cohesion c [Pa]
  P friction_angle;             ///< Mohr-Coulomb internal friction angle phi [rad]
  P shear_deformation_modulus;  ///< Janosi-Hanamoto K [m]: tau = tau_max (1 - exp(-j/K))
};
using BekkerSoil = BasicBekkerSoil<double>;

/// Reece's pressure-sinkage law p = (k1 + b k2)(z/b)^n (Reece 1965; Wong & Reece 1967 write k1 = c k'c and
/// k2 = gamma k'phi), with the same shear constants as BekkerSoil. SI units.
template <class P>
struct BasicReeceSoil {
  P n;                          ///< sinkage exponent [-]
  P k1;                         ///< cohesive modulus [Pa]
  P k2;                         ///< frictional modulus [N/m^3]
  P cohesion;                   ///< Mohr-Coulomb cohesion c [Pa]
  P friction_angle;             ///< Mohr-Coulomb internal friction angle phi [rad]
  P shear_deformation_modulus;  ///< Janosi-Hanamoto K [m]
};
using ReeceSoil = BasicReeceSoil<double>;

/// The constants of each form, in declaration order (the soil parameters of Wong-Reece sensitivities).
constexpr int soil_constant_count = 6;
template <class P>
P BasicBekkerSoil<P>::*const bekker_constants[soil_constant_count] = {
    &BasicBekkerSoil<P>::n,        &BasicBekkerSoil<P>::kc,
    &BasicBekkerSoil<P>::kphi,     &BasicBekkerSoil<P>::cohesion,
    &BasicBekkerSoil<P>::friction_angle, &BasicBekkerSoil<P>::shear_deformation_modulus};
template <class P>
P BasicReeceSoil<P>::*const reece_constants[soil_constant_count] = {
    &BasicReeceSoil<P>::n,        &BasicReeceSoil<P>::k1,
    &BasicReeceSoil<P>::k2,       &BasicReeceSoil<P>::cohesion,
    &BasicReeceSoil<P>::friction_angle, &BasicReeceSoil<P>::shear_deformation_modulus};
inline constexpr const char* bekker_constant_names[soil_constant_count] = {
    "n", "kc", "kphi", "cohesion", "friction_angle", "shear_deformation_modulus"};
inline constexpr const char* reece_constant_names[soil_constant_count] = {
    "n", "k1", "k2", "cohesion", "friction_angle", "shear_deformation_modulus"};

/// The coefficient k of p = k z^n under a loaded area of width b [m]: Bekker's kc/b + kphi.
template <class T>
T pressure_coefficient(const BasicBekkerSoil<T>& s, double b) {
  return s.kc / b + s.kphi;
}

/// Reece's (k1 + b k2) / b^n.
template <class T>
T pressure_coefficient(const BasicReeceSoil<T>& s, double b) {
  using std::pow;
  return (s.k1 + b * s.k2) / pow(T(b), s.n);
}

template <>
struct FieldTable<BekkerSoil> {
  using F = Field<BekkerSoil, double>;
  static constexpr const char* name = "BekkerSoil";
  static constexpr const char* prefix = "soil";
  static constexpr const char* doc =
      "A Bekker-Wong soil: p = (kc/b + kphi) z^n, tau_max = c + sigma tan(phi), Janosi-Hanamoto K. SI units; "
      "every field is required and validated (docs/soils.md).";
  static constexpr bool required = true;
  static constexpr auto fields = std::make_tuple(
      F{"n", &BekkerSoil::n, "-", "-", above_up_to(0.0, 2.0, "in (0, 2]"), "sinkage exponent n (Chrono SCM: Bekker_n)"},
      F{"kc", &BekkerSoil::kc, "N/m^(n+1)", "kN/m^(n+1)", non_negative,
        "cohesive modulus k_c (Chrono SCM: Bekker_Kc)"},
      F{"kphi", &BekkerSoil::kphi, "N/m^(n+2)", "kN/m^(n+2)", non_negative,
        "frictional modulus k_phi (Chrono SCM: Bekker_Kphi)"},
      F{"cohesion", &BekkerSoil::cohesion, "Pa", "kPa", non_negative,
        "Mohr-Coulomb cohesion c (Chrono SCM: Mohr_cohesion)"},
      F{"friction_angle", &BekkerSoil::friction_angle, "rad", "deg",
        closed(0.0, 1.4, "in [0, 1.4] rad (0 to 80 degrees; in radians, not degrees)"),
        "internal friction angle phi (Chrono SCM: Mohr_friction, in degrees there)"},
      F{"shear_deformation_modulus", &BekkerSoil::shear_deformation_modulus, "m", "cm",
        above_up_to(0.0, 1.0, "in (0, 1] m (Janosi-Hanamoto K, in metres: typically 1 mm to 5 cm)"),
        "Janosi-Hanamoto shear deformation modulus K (Chrono SCM: Janosi_shear)"});
};

template <>
struct FieldTable<ReeceSoil> {
  using F = Field<ReeceSoil, double>;
  static constexpr const char* name = "ReeceSoil";
  static constexpr const char* prefix = "soil";
  static constexpr const char* doc =
      "A soil in Reece's form: p = (k1 + b k2)(z/b)^n, tau_max = c + sigma tan(phi), Janosi-Hanamoto K. SI units; "
      "every field is required and validated (docs/soils.md).";
  static constexpr bool required = true;
  static constexpr auto fields = std::make_tuple(
      F{"n", &ReeceSoil::n, "-", "-", above_up_to(0.0, 2.0, "in (0, 2]"), "sinkage exponent n"},
      F{"k1", &ReeceSoil::k1, "Pa", "kPa", non_negative, "cohesive modulus k1 of p = (k1 + b k2)(z/b)^n"},
      F{"k2", &ReeceSoil::k2, "N/m^3", "kN/m^3", non_negative, "frictional modulus k2"},
      F{"cohesion", &ReeceSoil::cohesion, "Pa", "kPa", non_negative, "Mohr-Coulomb cohesion c"},
      F{"friction_angle", &ReeceSoil::friction_angle, "rad", "deg",
        closed(0.0, 1.4, "in [0, 1.4] rad (0 to 80 degrees; in radians, not degrees)"), "internal friction angle phi"},
      F{"shear_deformation_modulus", &ReeceSoil::shear_deformation_modulus, "m", "cm",
        above_up_to(0.0, 1.0, "in (0, 1] m (Janosi-Hanamoto K, in metres: typically 1 mm to 5 cm)"),
        "Janosi-Hanamoto shear deformation modulus K"});
};

/// Throws std::invalid_argument naming the first invalid field.
inline void validate(const BekkerSoil& s) {
  detail::validate_fields(s);
  detail::require(s.kc + s.kphi > 0.0, "soil.kc + soil.kphi", s.kc + s.kphi, "> 0 (the soil must resist loading)");
}

/// Throws std::invalid_argument naming the first invalid field.
inline void validate(const ReeceSoil& s) {
  detail::validate_fields(s);
  detail::require(s.k1 + s.k2 > 0.0, "soil.k1 + soil.k2", s.k1 + s.k2, "> 0 (the soil must resist loading)");
}

}  // namespace terrawheel
