// SPDX-License-Identifier: MIT
#pragma once
/// \file wheel_slip.hpp
/// The signed slip ratio of a wheel from its travel speed and its rim speed (eq. 2 and its braking counterpart),
/// for every state a vehicle simulator passes through (docs/model.md, "The wheel in motion").

#include <algorithm>
#include <cmath>

#include "terrawheel/errors.hpp"

namespace terrawheel {

/// The largest slip below 1 that Solver accepts, 1 - 1e-9: a probe for where the driving half of the branch ends.
inline constexpr double max_slip_ratio = 1.0 - 1e-9;

/// Signed slip ratio of a wheel travelling at V [m/s] whose rim turns at R omega [m/s]:
///
///     i = sgn(V + R omega) (R omega - V) / max(|V|, |R omega|)    (sgn(0) = +1),
///
/// - driving (R omega > V >= 0): i = 1 - V / (R omega) in (0, 1], exactly eq. 2 (1: a wheel spinning in place);
/// - braking (V > R omega >= 0): the skid i = R omega / V - 1 in [-1, 0) (-1: the locked wheel);
/// - free rolling (V = R omega): 0; reversing (V + R omega < 0): the slip of the mirrored motion (-V, -R omega)
///   (the sign factor), so slip_ratio(-V, -R omega) = slip_ratio(V, R omega);
/// - V and R omega of opposite signs (a wheel turning against its travel): |i| > 1, outside every state of the model
///   (Solver::try_solve_motion names it); the value is returned as it is, never clamped;
/// - rest (V = R omega = 0): 0 by definition; the state there is the static state, not the slip-0 rolling state
///   (Solver::try_solve_motion(0, 0)).
///
/// The result lies in [-2, 2] for all finite inputs (the quotients are formed before the difference, so nothing
/// overflows). The slip is scale-free and has no limit at rest; what a simulator needs near rest is the low-speed
/// treatment of Solver::try_solve_motion (NumericalOptions::low_speed).
///
/// Throws std::invalid_argument if V or R omega is not finite (NaN or infinite).
inline double slip_ratio(double travel_speed, double peripheral_speed) {
  detail::require(std::isfinite(travel_speed), "slip_ratio: travel_speed", travel_speed, "finite");
  detail::require(std::isfinite(peripheral_speed), "slip_ratio: peripheral_speed", peripheral_speed, "finite");
  const double u = std::max(std::abs(travel_speed), std::abs(peripheral_speed));
  if (u == 0.0) return 0.0;
  const double i = peripheral_speed / u - travel_speed / u;  // eq. 2 (driving), R omega / V - 1 (braking)
  return travel_speed + peripheral_speed < 0.0 ? -i : i;   // reversing: the mirrored motion's
}

}  // namespace terrawheel
