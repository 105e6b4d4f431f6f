// SPDX-License-Identifier: MIT
#pragma once
/// \file parameters.hpp
/// The wheel and the terrain, in SI units.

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
struct Terrain {
  double kc1;      ///< loading cohesive modulus [N/m^(n1+1)]
  double kphi1;    ///< loading frictional modulus [N/m^(n1+2)]
  double n1;       ///< loading exponent [-]
  double kc2;      ///< unloading cohesive modulus [N/m^(n2+1)]
  double kphi2;    ///< unloading frictional modulus [N/m^(n2+2)]
  double n2;       ///< unloading exponent [-]
  double lam;      ///< velocity-effect coefficient lambda [(m/s)^-kappa]
  double kappa;    ///< velocity-effect exponent [-]
  double v0;       ///< quasi-static loading speed of the plate test [m/s]
  double ca;       ///< adhesion [Pa]
  double tan_phi;  ///< tangent of the soil-wheel friction angle [-]
  double a;        ///< shear-deformation coefficient of eq. 19 [1/m]
  double c0;       ///< slip-sinkage coefficient of eq. 23 [m Pa^-c1 m^-c2]
  double c1;       ///< slip-sinkage pressure exponent [-]
  double c2;       ///< slip-sinkage slip exponent [-]
};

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
}

}  // namespace terrawheel
