// SPDX-License-Identifier: MIT
#pragma once
/// \file units.hpp
/// Conversions between SI and the paper's units (kN, cm, kPa, cm/s, N/cm^(n+1)).
/// The paper's slip-sinkage law (eq. 23) gives s_s in cm from p in kPa and j in cm.

#include <cmath>

#include "terrawheel/parameters.hpp"

namespace terrawheel {
namespace units {

constexpr double cm = 0.01;    ///< [m]
constexpr double kN = 1000.0;  ///< [N]
constexpr double kPa = 1000.0; ///< [Pa]

/// kc: N/cm^(n+1) -> N/m^(n+1).
inline double kc_from_paper(double kc, double n) { return kc * std::pow(100.0, n + 1.0); }
inline double kc_to_paper(double kc, double n) { return kc / std::pow(100.0, n + 1.0); }
/// kphi: N/cm^(n+2) -> N/m^(n+2).
inline double kphi_from_paper(double kphi, double n) { return kphi * std::pow(100.0, n + 2.0); }
inline double kphi_to_paper(double kphi, double n) { return kphi / std::pow(100.0, n + 2.0); }
/// lambda: (cm/s)^-kappa -> (m/s)^-kappa.
inline double lam_from_paper(double lam, double kappa) { return lam * std::pow(100.0, kappa); }
inline double lam_to_paper(double lam, double kappa) { return lam / std::pow(100.0, kappa); }
/// c0: cm kPa^-c1 cm^-c2 -> m Pa^-c1 m^-c2.
inline double c0_from_paper(double c0, double c1, double c2) {
  return c0 * cm * std::pow(kPa, -c1) * std::pow(100.0, c2);
}
inline double c0_to_paper(double c0, double c1, double c2) {
  return c0 / (cm * std::pow(kPa, -c1) * std::pow(100.0, c2));
}

/// A terrain given in the paper's units (Table 1), converted to SI.
inline Terrain terrain_from_paper(const Terrain& p) {
  Terrain t = p;
  t.kc1 = kc_from_paper(p.kc1, p.n1);
  t.kphi1 = kphi_from_paper(p.kphi1, p.n1);
  t.kc2 = kc_from_paper(p.kc2, p.n2);
  t.kphi2 = kphi_from_paper(p.kphi2, p.n2);
  t.lam = lam_from_paper(p.lam, p.kappa);
  t.v0 = p.v0 * cm;
  t.rate_speed_min = p.rate_speed_min * cm;
  t.rate_speed_max = p.rate_speed_max * cm;
  t.ca = p.ca * kPa;
  t.a = p.a / cm;
  t.c0 = c0_from_paper(p.c0, p.c1, p.c2);
  return t;
}

/// An SI terrain in the paper's units.
inline Terrain terrain_to_paper(const Terrain& s) {
  Terrain t = s;
  t.kc1 = kc_to_paper(s.kc1, s.n1);
  t.kphi1 = kphi_to_paper(s.kphi1, s.n1);
  t.kc2 = kc_to_paper(s.kc2, s.n2);
  t.kphi2 = kphi_to_paper(s.kphi2, s.n2);
  t.lam = lam_to_paper(s.lam, s.kappa);
  t.v0 = s.v0 / cm;
  t.rate_speed_min = s.rate_speed_min / cm;
  t.rate_speed_max = s.rate_speed_max / cm;
  t.ca = s.ca / kPa;
  t.a = s.a * cm;
  t.c0 = c0_to_paper(s.c0, s.c1, s.c2);
  return t;
}

/// A wheel given in kN, cm, cm, cm/s, converted to SI.
inline Wheel wheel_from_paper(const Wheel& p) {
  return {p.load * kN, p.radius * cm, p.width * cm, p.peripheral_speed * cm};
}

/// An SI wheel in kN, cm, cm, cm/s.
inline Wheel wheel_to_paper(const Wheel& s) {
  return {s.load / kN, s.radius / cm, s.width / cm, s.peripheral_speed / cm};
}

}  // namespace units
}  // namespace terrawheel
