// SPDX-License-Identifier: MIT
#pragma once
/// \file errors.hpp
/// Error types. Bad input is std::invalid_argument; a solve that ends without an equilibrium is
/// NoEquilibriumError; a failure of the nonlinear solver itself is SolverError.

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace terrawheel {

/// Why no equilibrium exists at the requested slip.
enum class NoEquilibriumReason {
  Fold,             ///< the equilibrium branch ends: Td falls to -W (the wheel cannot move without being pushed)
  SinksPastRadius,  ///< the wheel would sink to its axle (entry angle reaching pi/2)
};

/// A solve found that no equilibrium exists.
class NoEquilibriumError : public std::runtime_error {
 public:
  NoEquilibriumError(NoEquilibriumReason reason, double slip, double last_solved_slip, const std::string& what)
      : std::runtime_error(what), reason_(reason), slip_(slip), last_solved_slip_(last_solved_slip) {}
  NoEquilibriumReason reason() const noexcept { return reason_; }
  double slip() const noexcept { return slip_; }
  /// Largest slip on the continuation path that still solved (NaN if none did).
  double last_solved_slip() const noexcept { return last_solved_slip_; }

 private:
  NoEquilibriumReason reason_;
  double slip_;
  double last_solved_slip_;
};

/// KINSOL failed for a reason other than a missing equilibrium.
class SolverError : public std::runtime_error {
 public:
  SolverError(int flag, const std::string& what) : std::runtime_error(what), flag_(flag) {}
  /// KINSOL's return flag (negative), see kinsol.h.
  int flag() const noexcept { return flag_; }

 private:
  int flag_;
};

namespace detail {

/// Throws std::invalid_argument naming the parameter, its value and the valid range.
[[noreturn]] [[gnu::cold]] [[gnu::noinline]] inline void throw_invalid(const char* name, double value,
                                                                      const char* range) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  throw std::invalid_argument(std::string(name) + " = " + buf + " is invalid: must be " + range);
}

inline void require(bool ok, const char* name, double value, const char* range) {
  if (!ok) throw_invalid(name, value, range);
}

inline void require_positive(const char* name, double value) {
  require(std::isfinite(value) && value > 0.0, name, value, "finite and > 0");
}

inline void require_non_negative(const char* name, double value) {
  require(std::isfinite(value) && value >= 0.0, name, value, "finite and >= 0");
}

inline void require_in(const char* name, double value, double lo, double hi, const char* range) {
  require(std::isfinite(value) && value > lo && value <= hi, name, value, range);
}

}  // namespace detail
}  // namespace terrawheel
