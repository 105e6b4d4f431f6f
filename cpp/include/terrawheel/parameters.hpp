// SPDX-License-Identifier: MIT
#pragma once
/// \file parameters.hpp
/// The wheel and the terrain, in SI units.

#include <cmath>

#include "terrawheel/errors.hpp"
#include "terrawheel/tables.hpp"

namespace terrawheel {

/// A rigid wheel. SI units.
struct Wheel {
  double load;              ///< axle load W [N]
  double radius;            ///< R [m]
  double width;             ///< B [m]
  double peripheral_speed;  ///< R*omega [m/s]
};

/// Terrain constants from plate loading/unloading, plate traction and slip-sinkage tests. SI units.
/// P is double, or a dual number when derivatives with respect to the constants are wanted.
template <class P>
struct BasicTerrain {
  P kc1;      ///< loading cohesive modulus [N/m^(n1+1)]
  P kphi1;    ///< loading frictional modulus [N/m^(n1+2)]
  P n1;       ///< loading exponent [-]
  P kc2;      ///< unloading cohesive modulus [N/m^(n2+1)]
  P kphi2;    ///< unloading frictional modulus [N/m^(n2+2)]
  P n2;       ///< unloading exponent [-]
  P lam;      ///< velocity-effect coefficient lambda [(m/s)^-kappa]
  P kappa;    ///< velocity-effect exponent [-]
  P v0;       ///< quasi-static loading speed of the plate test [m/s]
  P ca;       ///< adhesion [Pa]
  P tan_phi;  ///< tangent of the soil-wheel friction angle [-]
  P a;        ///< shear-deformation coefficient of eq. 19 [1/m]
  P c0;       ///< slip-sinkage coefficient of eq. 23 [m Pa^-c1 m^-c2]
  P c1;       ///< slip-sinkage pressure exponent [-]
  P c2;       ///< slip-sinkage slip exponent [-]
  /// Range of loading speeds of the dynamic plate tests the rate law (lambda, kappa) was fitted on [m/s]; NaN when
  /// unknown. Results whose loading speed leaves it carry Warning::RateLawExtrapolated.
  double rate_speed_min = NAN;
  double rate_speed_max = NAN;
};
using Terrain = BasicTerrain<double>;

/// The 15 constants of a terrain in declaration order (the parameters of terrain sensitivities).
constexpr int terrain_constant_count = 15;
template <class P>
P BasicTerrain<P>::*const terrain_constants[terrain_constant_count] = {
    &BasicTerrain<P>::kc1, &BasicTerrain<P>::kphi1, &BasicTerrain<P>::n1,  &BasicTerrain<P>::kc2,
    &BasicTerrain<P>::kphi2, &BasicTerrain<P>::n2, &BasicTerrain<P>::lam, &BasicTerrain<P>::kappa,
    &BasicTerrain<P>::v0,  &BasicTerrain<P>::ca,  &BasicTerrain<P>::tan_phi, &BasicTerrain<P>::a,
    &BasicTerrain<P>::c0,  &BasicTerrain<P>::c1,  &BasicTerrain<P>::c2};
inline constexpr const char* terrain_constant_names[terrain_constant_count] = {
    "kc1", "kphi1", "n1", "kc2", "kphi2", "n2", "lam", "kappa", "v0", "ca", "tan_phi", "a", "c0", "c1", "c2"};

/// Where the wheel runs at one instant: slip i_d, axle load W [N] and peripheral speed R omega [m/s].
/// P is double, or a dual number when derivatives with respect to the operating point are wanted.
template <class P>
struct BasicOperatingPoint {
  P slip;
  P load;
  P speed;
};
using OperatingPoint = BasicOperatingPoint<double>;

template <>
struct FieldTable<Wheel> {
  static constexpr const char* name = "Wheel";
  static constexpr const char* prefix = "wheel";
  static constexpr const char* doc = "A rigid wheel, in SI units. Every field is required and validated.";
  static constexpr bool required = true;
  static constexpr auto fields = std::make_tuple(
      Field<Wheel, double>{"load", &Wheel::load, "N", "kN", positive, "axle load W"},
      Field<Wheel, double>{"radius", &Wheel::radius, "m", "cm", positive, "wheel radius R"},
      Field<Wheel, double>{"width", &Wheel::width, "m", "cm", positive, "wheel width B"},
      Field<Wheel, double>{"peripheral_speed", &Wheel::peripheral_speed, "m/s", "cm/s", positive,
                           "peripheral speed R omega"});
};

template <>
struct FieldTable<Terrain> {
  using F = Field<Terrain, double>;
  static constexpr const char* name = "Terrain";
  static constexpr const char* prefix = "terrain";
  static constexpr const char* doc =
      "Terrain constants from plate loading/unloading, plate traction and slip-sinkage tests, in SI units.\n"
      "Every field but the rate-law speed range is required; all are validated.";
  static constexpr bool required = true;
  static constexpr auto fields = std::make_tuple(
      F{"kc1", &Terrain::kc1, "N/m^(n1+1)", "N/cm^(n1+1)", non_negative, "loading cohesive modulus"},
      F{"kphi1", &Terrain::kphi1, "N/m^(n1+2)", "N/cm^(n1+2)", non_negative, "loading frictional modulus"},
      F{"n1", &Terrain::n1, "-", "-", above_up_to(0.0, 2.0, "in (0, 2]"), "loading exponent"},
      F{"kc2", &Terrain::kc2, "N/m^(n2+1)", "N/cm^(n2+1)", non_negative, "unloading cohesive modulus"},
      F{"kphi2", &Terrain::kphi2, "N/m^(n2+2)", "N/cm^(n2+2)", non_negative, "unloading frictional modulus"},
      F{"n2", &Terrain::n2, "-", "-", above_up_to(0.0, 2.0, "in (0, 2]"), "unloading exponent"},
      F{"lam", &Terrain::lam, "(m/s)^-kappa", "(cm/s)^-kappa", non_negative, "velocity-effect coefficient lambda"},
      F{"kappa", &Terrain::kappa, "-", "-", above_up_to(0.0, 3.0, "in (0, 3]"), "velocity-effect exponent"},
      F{"v0", &Terrain::v0, "m/s", "cm/s", positive, "quasi-static loading speed of the plate test"},
      F{"ca", &Terrain::ca, "Pa", "kPa", non_negative, "adhesion"},
      F{"tan_phi", &Terrain::tan_phi, "-", "-", above_up_to(0.0, 5.0, "in (0, 5] (friction angle below 79 degrees)"),
        "tangent of the soil-wheel friction angle"},
      F{"a", &Terrain::a, "1/m", "1/cm", positive, "shear-deformation coefficient of eq. 19"},
      F{"c0", &Terrain::c0, "m Pa^-c1 m^-c2", "cm kPa^-c1 cm^-c2", non_negative,
        "slip-sinkage coefficient of eq. 23"},
      F{"c1", &Terrain::c1, "-", "-", above_up_to(0.0, 5.0, "in (0, 5]"), "slip-sinkage pressure exponent"},
      F{"c2", &Terrain::c2, "-", "-", above_up_to(0.0, 5.0, "in (0, 5]"), "slip-sinkage slip exponent"},
      F{"rate_speed_min", &Terrain::rate_speed_min, "m/s", "cm/s",
        {0.0, INFINITY, false, true, "finite and >= 0, or NaN (unknown) together with rate_speed_max"},
        "slowest loading speed of the dynamic plate tests behind lam and kappa; NaN: unknown", true},
      F{"rate_speed_max", &Terrain::rate_speed_max, "m/s", "cm/s",
        {0.0, INFINITY, true, true, "finite and > rate_speed_min, or NaN (unknown) together with rate_speed_min"},
        "fastest loading speed of those tests; NaN: unknown. Results whose loading speed exceeds it carry the "
        "warning RATE_LAW_EXTRAPOLATED",
        true});
};

namespace detail {
constexpr bool terrain_constants_lead_the_table() {
  bool same = true;
  int k = 0;
  for_each_field<Terrain>([&](const auto& f) {
    if (k < terrain_constant_count) same = same && same_text(f.name, terrain_constant_names[k]);
    ++k;
  });
  return same;
}
static_assert(terrain_constants_lead_the_table(), "terrain_constant_names: the first fields of FieldTable<Terrain>");
}  // namespace detail

/// Throws std::invalid_argument naming the first invalid field.
inline void validate(const Wheel& w) { detail::validate_fields(w); }

/// Throws std::invalid_argument naming the first invalid field.
inline void validate(const Terrain& t) {
  using namespace detail;
  validate_fields(t);
  require(t.kc1 + t.kphi1 > 0.0, "terrain.kc1 + terrain.kphi1", t.kc1 + t.kphi1, "> 0 (the soil must resist loading)");
  require(t.kc2 + t.kphi2 > 0.0, "terrain.kc2 + terrain.kphi2", t.kc2 + t.kphi2, "> 0 (the soil must resist unloading)");
  const bool no_range = std::isnan(t.rate_speed_min) && std::isnan(t.rate_speed_max);
  if (!no_range) {
    require(std::isfinite(t.rate_speed_min) && t.rate_speed_min >= 0.0, "terrain.rate_speed_min", t.rate_speed_min,
            "finite and >= 0, or NaN (unknown) together with rate_speed_max");
    require(std::isfinite(t.rate_speed_max) && t.rate_speed_max > t.rate_speed_min, "terrain.rate_speed_max",
            t.rate_speed_max, "finite and > rate_speed_min, or NaN (unknown) together with rate_speed_min");
  }
}

}  // namespace terrawheel
