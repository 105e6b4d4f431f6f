// SPDX-License-Identifier: MIT
#pragma once
/// \file end_conditions.hpp
/// The ends of the equilibrium branch other than a fold, as conditions g >= 0 inside the model's domain and g = 0
/// at the end (docs/model.md, "The equilibrium branch"): each one's value, slope along a direction and Jacobian
/// row, written once for the events, the location of an end and the end tracked in load and speed.

#include <array>

#include "branch.hpp"
#include "linearisation.hpp"
#include "terrawheel/results.hpp"
#include "tuning.hpp"

namespace terrawheel {
namespace detail {

/// One end condition: Td/W > -1 (Below) or < 1 (Above), theta_f > min_entry_angle, depth s0 + s_s < R.
enum class EndCondition { TractionBelow, TractionAbove, ContactVanishes, SinksPastRadius };
/// In the order events are considered (a tie goes to the first).
inline constexpr std::array<EndCondition, 4> end_conditions{
    {EndCondition::TractionBelow, EndCondition::TractionAbove, EndCondition::ContactVanishes,
     EndCondition::SinksPastRadius}};

/// The end a condition is.
constexpr Status status_of(EndCondition c) noexcept {
  return c == EndCondition::ContactVanishes   ? Status::ContactVanishes
         : c == EndCondition::SinksPastRadius ? Status::SinksPastRadius
                                              : Status::TractionLimit;
}
/// The condition of an end at or near state x (the traction bound of Td's sign).
inline EndCondition condition_of(Status end, const Vec3& x) noexcept {
  switch (end) {
    case Status::TractionLimit: return x[2] > 0.0 ? EndCondition::TractionAbove : EndCondition::TractionBelow;
    case Status::ContactVanishes: return EndCondition::ContactVanishes;
    default: return EndCondition::SinksPastRadius;
  }
}

/// g at state x with the depth s0 + s_s, for a wheel of radius R: >= 0 inside.
inline double end_value(EndCondition c, const Vec3& x, double depth, double radius) noexcept {
  using tuning::end_margin;
  switch (c) {
    case EndCondition::TractionBelow: return x[2] + 1.0 - end_margin;
    case EndCondition::TractionAbove: return 1.0 - end_margin - x[2];
    case EndCondition::ContactVanishes: return x[0] - min_entry_angle;
    default: return radius * (1.0 - end_margin) - depth;
  }
}
/// dg along a direction in which x moves by dx and the depth by ddepth.
inline double end_slope(EndCondition c, const Vec3& dx, double ddepth) noexcept {
  switch (c) {
    case EndCondition::TractionBelow: return dx[2];
    case EndCondition::TractionAbove: return -dx[2];
    case EndCondition::ContactVanishes: return dx[0];
    default: return -ddepth;
  }
}
/// The scale g is met to: R for the depth, 1 for the others.
inline double end_scale(EndCondition c, double radius) noexcept {
  return c == EndCondition::SinksPastRadius ? radius : 1.0;
}
/// dg/d(x, slip, load, speed) at a linearisation (signed slip); from Linearisation<4>, dg/d(x, slip) (the load's
/// and speed's entries 0).
template <int N>
std::array<double, 6> end_row(EndCondition c, const Linearisation<N>& lin) noexcept {
  static_assert(N == 4 || N == 6, "the end conditions' rows are in (x, slip[, load, speed])");
  std::array<double, 6> g{};
  switch (c) {
    case EndCondition::TractionBelow: g[2] = 1.0; break;
    case EndCondition::TractionAbove: g[2] = -1.0; break;
    case EndCondition::ContactVanishes: g[0] = 1.0; break;
    default: {
      const Dual<N> depth = depth_of(lin);
      for (int k = 0; k < N; ++k) g[k] = -depth.g[k];
    }
  }
  return g;
}
/// The first end condition predicted (linearly) to be crossed from the branch point p, at parameter `base`, along a
/// direction in which x moves by dx and the depth by ddepth per unit of the parameter: its end and the parameter
/// there (INFINITY: none ahead).
struct Event {
  Status kind = Status::Converged;
  double at = INFINITY;
};
inline Event next_event(const BranchPoint& p, double base, const Vec3& dx, double ddepth, double radius) noexcept {
  Event e;
  for (EndCondition c : end_conditions) {
    const double dg = end_slope(c, dx, ddepth);
    if (dg < 0.0) {
      const double at = base - end_value(c, p.x, p.depth, radius) / dg;
      if (at < e.at) e = {status_of(c), at};
    }
  }
  return e;
}

}  // namespace detail
}  // namespace terrawheel
