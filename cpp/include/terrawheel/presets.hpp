// SPDX-License-Identifier: MIT
#pragma once
/// \file presets.hpp
/// The paper's example case (Muro 1993, Table 1), in SI.

#include "terrawheel/units.hpp"

namespace terrawheel {
namespace presets {

/// Which peripheral speed to take for the paper's wheel (docs/model.md, A3).
enum class PaperSpeed {
  Printed,           ///< 7.07 cm/s, as printed
  EnergyConsistent,  ///< 27.02 cm/s = E4max / (Td_opt (1 - 0.10)), the speed the reported energies imply
};

/// E4max / (Td_opt (1 - i_d,opt)) from the paper's text: 2.359 kN cm/s, 0.097 kN, 10 % [cm/s].
constexpr double energy_consistent_speed_cm_s = 2.359 / (0.097 * (1.0 - 0.10));

/// Table 1 in the paper's units (N/cm^(n+1), N/cm^(n+2), cm/s, kPa, 1/cm; c0 for s in cm, p in kPa, j in cm).
inline Terrain muro1993_terrain_paper_units() {
  return {14.46, 4.95, 0.809, 48.10, 36.47, 0.757, 0.18, 1.35, 0.035, 0.0, 0.423, 1.76, 9.738e-6, 2.065, 1.074};
}

/// The paper's wheel in kN, cm, cm, cm/s.
inline Wheel muro1993_wheel_paper_units(PaperSpeed speed = PaperSpeed::Printed) {
  return {1.52, 16.0, 9.5, speed == PaperSpeed::Printed ? 7.07 : energy_consistent_speed_cm_s};
}

/// Table 1 in SI.
inline Terrain muro1993_terrain() { return units::terrain_from_paper(muro1993_terrain_paper_units()); }

/// The paper's wheel (W = 1.52 kN, R = 16 cm, B = 9.5 cm) in SI.
inline Wheel muro1993_wheel(PaperSpeed speed = PaperSpeed::Printed) {
  return units::wheel_from_paper(muro1993_wheel_paper_units(speed));
}

}  // namespace presets
}  // namespace terrawheel
