// SPDX-License-Identifier: MIT
#pragma once
/// \file operating_point.hpp
/// The valid range of an operating point (slip, load, reference speed), checked in one place for the calls that
/// report (Status::InvalidInput with a reason) and those that throw (std::invalid_argument naming the value).

#include <cmath>

#include "terrawheel/errors.hpp"
#include "terrawheel/solver.hpp"

namespace terrawheel {
namespace detail {

/// The reason the first invalid coordinate of op is invalid, or nullptr if op is valid. With `raise`, throws
/// std::invalid_argument naming the coordinate, its value and its range instead of returning a reason.
inline const char* invalid(const OperatingPoint& op, bool raise = false) {
  struct Coordinate {
    bool ok;
    const char* name;
    double value;
    const char* range;
    const char* reason;
  };
  const Coordinate coordinates[] = {
      {op.slip >= -1.0 && op.slip < 1.0, "slip", op.slip, "in [-1, 1)", "slip must be in [-1, 1)"},
      {std::isfinite(op.load) && op.load > 0.0, "load", op.load, "finite and > 0", "load must be finite and > 0"},
      {std::isfinite(op.speed) && op.speed > 0.0, "peripheral_speed", op.speed, "finite and > 0",
       "peripheral_speed must be finite and > 0"}};
  for (const Coordinate& c : coordinates) {
    if (c.ok) continue;
    if (raise) throw_invalid(c.name, c.value, c.range);
    return c.reason;
  }
  return nullptr;
}

}  // namespace detail
}  // namespace terrawheel
