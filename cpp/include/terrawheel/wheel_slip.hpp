// SPDX-License-Identifier: MIT
#pragma once
/// \file wheel_slip.hpp
/// The slip ratio of a driven wheel (eq. 2) from the vehicle speed and the wheel's peripheral speed, defined for
/// every state a vehicle simulator passes through: driving, free rolling, braking, and rest.

#include <algorithm>
#include <cmath>

#include "terrawheel/errors.hpp"

namespace terrawheel {

/// Default regularisation speed v_eps of slip_ratio() [m/s].
inline constexpr double default_slip_speed = 0.01;

/// Largest slip ratio slip_ratio() returns, 1 - 1e-9: inside the [0, 1) that Solver accepts.
inline constexpr double max_slip_ratio = 1.0 - 1e-9;

/// Slip ratio i_d of a driven wheel from the vehicle (axle) speed V [m/s] and the wheel's peripheral speed
/// R*omega [m/s], with the regularisation speed v_eps [m/s]:
///
///     i_d = 0                                        if R omega <= V,
///     i_d = min((R omega - V) / max(R omega, v_eps), max_slip_ratio)   otherwise.
///
/// - Driving (R omega > V, R omega >= v_eps): exactly eq. 2, i_d = 1 - V / (R omega).
/// - Free rolling and braking (R omega <= V): 0. Muro's model describes a driven wheel; a braked wheel (negative
///   slip) is outside it, and i_d = 0 is the nearest state it covers. The caller decides what forces to apply there.
/// - Near rest (R omega < v_eps): the denominator R omega of eq. 2 is replaced by v_eps, so i_d grows linearly with
///   the slip velocity R omega - V instead of jumping to 1 as soon as the wheel turns on a vehicle at rest. At rest
///   (V = 0, omega = 0) i_d = 0; a wheel turning on the spot (V = 0) reaches i_d = max_slip_ratio at R omega = v_eps.
///   Both branches agree at R omega = v_eps, so i_d is continuous in (V, R omega) everywhere.
/// - The result is in [0, max_slip_ratio] for all finite inputs, overflow included. It is capped at max_slip_ratio
///   (a wheel spinning on a vehicle at rest, or a vehicle sliding backwards under a forward-turning wheel).
///
/// The definition is for forward driving (V >= 0, R omega >= 0). Negative speeds are accepted and give a continuous
/// value by the same formula, but a reversing vehicle should pass the mirrored speeds slip_ratio(-V, -R omega).
///
/// Throws std::invalid_argument if V or R omega is not finite (NaN or infinite), or if v_eps is not finite and > 0.
inline double slip_ratio(double vehicle_speed, double peripheral_speed, double v_eps = default_slip_speed) {
  detail::require(std::isfinite(vehicle_speed), "slip_ratio: vehicle_speed", vehicle_speed, "finite");
  detail::require(std::isfinite(peripheral_speed), "slip_ratio: peripheral_speed", peripheral_speed, "finite");
  detail::require_positive("slip_ratio: v_eps", v_eps);
  if (!(peripheral_speed > vehicle_speed)) return 0.0;
  const double slip = peripheral_speed >= v_eps ? 1.0 - vehicle_speed / peripheral_speed  // eq. 2
                                                : (peripheral_speed - vehicle_speed) / v_eps;
  return std::min(slip, max_slip_ratio);
}

}  // namespace terrawheel
