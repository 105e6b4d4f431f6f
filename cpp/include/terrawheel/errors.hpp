// SPDX-License-Identifier: MIT
#pragma once
/// \file errors.hpp
/// Error types. Bad input is std::invalid_argument; a solve that ends without an equilibrium is
/// NoEquilibriumError; a failure of the nonlinear solver itself is SolverError.

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace terrawheel {

/// Outcome of a solve (results.hpp): how the equilibrium branch ends before the operating point, for
/// NoEquilibriumError.
enum class Status;

/// A solve found that no equilibrium exists.
class NoEquilibriumError : public std::runtime_error {
 public:
  NoEquilibriumError(Status reason, double slip, double last_solved_slip, const std::string& what)
      : std::runtime_error(what), reason_(reason), slip_(slip), last_solved_slip_(last_solved_slip) {}
  /// How the branch ends: Status::Fold, TractionLimit, ContactVanishes, SinksPastRadius or NoRestState.
  Status reason() const noexcept { return reason_; }
  double slip() const noexcept { return slip_; }
  /// Slip where the equilibrium branch ends (NaN if there is no branch).
  double last_solved_slip() const noexcept { return last_solved_slip_; }

 private:
  Status reason_;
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

/// A table file (TabulatedWheel::save/load) could not be written or read: missing, truncated, corrupt, of another
/// format version, or not a table file at all.
class TableFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

/// Throws std::invalid_argument naming the parameter, its value (in the fewest digits that read back exactly:
/// 8.09, not 8.0899999999999999) and the valid range.
[[noreturn]] [[gnu::cold]] [[gnu::noinline]] inline void throw_invalid(const char* name, double value,
                                                                      const char* range) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, value).ptr;
  throw std::invalid_argument(std::string(name) + " = " + std::string(buf, end) + " is invalid: must be " + range);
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
