// SPDX-License-Identifier: MIT
#pragma once
/// \file parameters.hpp
/// The wheel and the terrain, in SI units.

#include <cmath>

#include "terrawheel/errors.hpp"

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

/// Throws std::invalid_argument naming the first invalid field.
inline void validate(const Wheel& w) {
  detail::require_positive("wheel.load", w.load);
  detail::require_positive("wheel.radius", w.radius);
  detail::require_positive("wheel.width", w.width);
  detail::require_positive("wheel.peripheral_speed", w.peripheral_speed);
}

/// Throws std::invalid_argument naming the first invalid field.
inline void validate(const Terrain& t) {
  using namespace detail;
  require_non_negative("terrain.kc1", t.kc1);
  require_non_negative("terrain.kphi1", t.kphi1);
  require(t.kc1 + t.kphi1 > 0.0, "terrain.kc1 + terrain.kphi1", t.kc1 + t.kphi1, "> 0 (the soil must resist loading)");
  require_in("terrain.n1", t.n1, 0.0, 2.0, "in (0, 2]");
  require_non_negative("terrain.kc2", t.kc2);
  require_non_negative("terrain.kphi2", t.kphi2);
  require(t.kc2 + t.kphi2 > 0.0, "terrain.kc2 + terrain.kphi2", t.kc2 + t.kphi2, "> 0 (the soil must resist unloading)");
  require_in("terrain.n2", t.n2, 0.0, 2.0, "in (0, 2]");
  require_non_negative("terrain.lam", t.lam);
  require_in("terrain.kappa", t.kappa, 0.0, 3.0, "in (0, 3]");
  require_positive("terrain.v0", t.v0);
  require_non_negative("terrain.ca", t.ca);
  require_in("terrain.tan_phi", t.tan_phi, 0.0, 5.0, "in (0, 5] (friction angle below 79 degrees)");
  require_positive("terrain.a", t.a);
  require_non_negative("terrain.c0", t.c0);
  require_in("terrain.c1", t.c1, 0.0, 5.0, "in (0, 5]");
  require_in("terrain.c2", t.c2, 0.0, 5.0, "in (0, 5]");
  const bool no_range = std::isnan(t.rate_speed_min) && std::isnan(t.rate_speed_max);
  if (!no_range) {
    require(std::isfinite(t.rate_speed_min) && t.rate_speed_min >= 0.0, "terrain.rate_speed_min", t.rate_speed_min,
            "finite and >= 0, or NaN (unknown) together with rate_speed_max");
    require(std::isfinite(t.rate_speed_max) && t.rate_speed_max > t.rate_speed_min, "terrain.rate_speed_max",
            t.rate_speed_max, "finite and > rate_speed_min, or NaN (unknown) together with rate_speed_min");
  }
}

}  // namespace terrawheel
