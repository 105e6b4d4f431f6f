// SPDX-License-Identifier: MIT
#pragma once
/// \file bekker.hpp
/// Bekker-Wong soils: the pressure-sinkage law in Bekker's or Reece's form with the Mohr-Coulomb strength and the
/// Janosi-Hanamoto shear deformation modulus, in SI units (docs/soils.md).

#include <cmath>

#include "terrawheel/errors.hpp"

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

namespace detail {

/// The checks every form shares: the exponent and the shear constants.
template <class S>
void validate_shear_and_exponent(const S& s, const char* n, const char* c, const char* phi, const char* k) {
  require_in(n, s.n, 0.0, 2.0, "in (0, 2]");
  require_non_negative(c, s.cohesion);
  require(std::isfinite(s.friction_angle) && s.friction_angle >= 0.0 && s.friction_angle <= 1.4, phi,
          s.friction_angle, "in [0, 1.4] rad (0 to 80 degrees; in radians, not degrees)");
  require(std::isfinite(s.shear_deformation_modulus) && s.shear_deformation_modulus > 0.0 &&
              s.shear_deformation_modulus <= 1.0,
          k, s.shear_deformation_modulus, "in (0, 1] m (Janosi-Hanamoto K, in metres: typically 1 mm to 5 cm)");
}

}  // namespace detail

/// Throws std::invalid_argument naming the first invalid field.
inline void validate(const BekkerSoil& s) {
  using namespace detail;
  require_non_negative("soil.kc", s.kc);
  require_non_negative("soil.kphi", s.kphi);
  require(s.kc + s.kphi > 0.0, "soil.kc + soil.kphi", s.kc + s.kphi, "> 0 (the soil must resist loading)");
  validate_shear_and_exponent(s, "soil.n", "soil.cohesion", "soil.friction_angle", "soil.shear_deformation_modulus");
}

/// Throws std::invalid_argument naming the first invalid field.
inline void validate(const ReeceSoil& s) {
  using namespace detail;
  require_non_negative("soil.k1", s.k1);
  require_non_negative("soil.k2", s.k2);
  require(s.k1 + s.k2 > 0.0, "soil.k1 + soil.k2", s.k1 + s.k2, "> 0 (the soil must resist loading)");
  validate_shear_and_exponent(s, "soil.n", "soil.cohesion", "soil.friction_angle", "soil.shear_deformation_modulus");
}

}  // namespace terrawheel
