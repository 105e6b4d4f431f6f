// SPDX-License-Identifier: MIT
/// \file fuzz_solve.cpp
/// libFuzzer target for the C++ solve entry point (Solver construction, try_solve, solve, throw_if_failed,
/// distribution).
///
/// Input format (read front to back; every byte past the end reads as 0, and 0 always means "the paper's value",
/// so the empty input is the paper's case at 10 % slip):
///
///   the fields of ModelOptions, NumericalOptions, Wheel and Terrain, each record in the order of its FieldTable
///             (options.hpp, parameters.hpp): an enum is one byte b, read as b % count, except b == 255: the first
///             value past the enum's range; an int is an "int field", a double a "double field" (below) whose
///             nominal is the paper's value or the default, and whose wide range is the field's valid range where
///             that is bounded, nominal * [1e-3, 1e3] where it is not
///   1 byte    number of solves: 1 + b % kMaxSolves
///   per solve: 1 control byte (kUseLoad, kReset, kSolve, kDistribution, kFreshSolver bits), slip, load
///
/// A "double field" starts with a mode byte m:
///   m <  96            the nominal value (no payload)
///   96 <= m < 144      near the nominal: nominal * 2^(near * (2u - 1)), u from a little-endian u16
///   144 <= m < 192     wide: a range of the field (log-uniform for scales, uniform for exponents), from a u16
///   192 <= m < 240     special value: kSpecial[byte % kSpecial.size()] (NaN, inf, 0, -1, 1e300, ...)
///   240 <= m           raw IEEE-754 binary64 from 8 little-endian bytes
/// An "int field" is one byte b: 0 = default, 1..239 = b, 240.. = kSpecialInt[b - 240].
///
/// fuzz/make_corpus.py writes the seed corpus in this format.

#include <chrono>
#include <cinttypes>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <terrawheel/terrawheel.hpp>

namespace {

using namespace terrawheel;

constexpr int kMaxSolves = 6;
constexpr unsigned kUseLoad = 1, kReset = 2, kSolve = 4, kDistribution = 8, kFreshSolver = 16;

/// Special doubles; index 0..5 are the non-finite and sign cases.
constexpr double kSpecial[] = {
    std::numeric_limits<double>::quiet_NaN(),
    std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity(),
    0.0,
    -0.0,
    -1.0,
    1e300,
    -1e300,
    1e-300,
    std::numeric_limits<double>::denorm_min(),
    std::numeric_limits<double>::max(),
    std::numeric_limits<double>::min(),
    1.0,
    2.0,
    0.5,
    3.0,
    5.0,
    2.0000000000000004,  // just above the largest exponent n1, n2
    5.000000000000001,   // just above the largest c1, c2, tan_phi
    0.9999999999999999,  // largest slip below 1
    0.999,
    1e-12,
    1e12,
    1e-6,
    1e7,
    0.3148,  // the fold of the paper's case
    0.32,
    -std::numeric_limits<double>::quiet_NaN(),
    -1.0000000000000002,  // just below the locked wheel's slip -1
    -0.9999999999999999,  // just above it
};
constexpr int kSpecialCount = sizeof kSpecial / sizeof kSpecial[0];
constexpr int kSpecialInt[] = {0, -1, INT_MIN, INT_MAX, 256, 257, 10000, 10001, 100000, 100001, 1000, 2, 3, 500, 4, 5};

class Reader {
 public:
  Reader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  double unit() {  // u in [0, 1]
    const unsigned lo = byte(), hi = byte();
    return (lo | hi << 8) / 65535.0;
  }
  double raw() {
    uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits |= uint64_t{byte()} << (8 * k);
    double x;
    std::memcpy(&x, &bits, sizeof x);
    return x;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

/// How a double field is perturbed around its nominal value.
struct Spec {
  double nominal;
  double near;  ///< log2 spread of "near" (for a zero nominal: fraction of hi)
  double lo, hi;
  bool log_scale;  ///< wide values log-uniform in [lo, hi], else uniform
};

double decode(Reader& in, const Spec& s) {
  const uint8_t m = in.byte();
  if (m < 96) return s.nominal;
  if (m < 144) {
    const double u = in.unit();
    return s.nominal == 0.0 ? s.hi * s.near * u : s.nominal * std::exp2(s.near * (2.0 * u - 1.0));
  }
  if (m < 192) {
    const double u = in.unit();
    if (s.log_scale) return std::exp(std::log(s.lo) + (std::log(s.hi) - std::log(s.lo)) * u);
    return u >= 1.0 ? s.hi : s.lo + (s.hi - s.lo) * u;  // both ends reachable exactly
  }
  if (m < 240) return kSpecial[in.byte() % kSpecialCount];
  return in.raw();
}

/// The spec of a double field from its table row: its valid range where that is bounded (log-uniform when it spans
/// decades), three decades either side of the nominal where it is not.
template <class F>
Spec spec_of(const F& field, double nominal) {
  const Range& r = field.range;
  if (std::isfinite(r.hi)) {
    const bool decades = r.lo > 0.0 && r.hi / r.lo > 1e3;
    return {nominal, decades ? 3.0 : 0.3, r.lo, r.hi, decades};
  }
  return {nominal, 1.0, nominal * 1e-3, nominal * 1e3, nominal > 0.0};
}

int decode_int(Reader& in, int fallback) {
  const uint8_t b = in.byte();
  if (b == 0) return fallback;
  if (b < 240) return b;
  return kSpecialInt[b - 240];
}

template <class E>
E decode_enum(Reader& in) {
  const uint8_t b = in.byte();
  return static_cast<E>(b == 255 ? enum_count<E> : b % enum_count<E>);
}

/// Every field of a record, in the order of its FieldTable, around the values of `nominal`.
template <class T>
T decode_record(Reader& in, const T& nominal) {
  T out = nominal;
  for_each_field(out, [&](const auto& field, auto& value) {
    using M = std::decay_t<decltype(value)>;
    if constexpr (std::is_enum_v<M>) value = decode_enum<M>(in);
    else if constexpr (std::is_integral_v<M>) value = decode_int(in, nominal.*field.member);
    else value = decode(in, spec_of(field, nominal.*field.member));
  });
  return out;
}

/// True if every enum field of the record holds a value of its table.
template <class T>
bool enums_in_range(const T& record) {
  bool in = true;
  for_each_field(record, [&](const auto&, const auto& value) {
    using M = std::decay_t<decltype(value)>;
    if constexpr (std::is_enum_v<M>) in = in && static_cast<int>(value) >= 0 && static_cast<int>(value) < enum_count<M>;
  });
  return in;
}

[[noreturn]] void fail(const char* what, const char* detail = "") {
  std::fprintf(stderr, "\nINVARIANT VIOLATED: %s %s\n", what, detail);
  std::fflush(stderr);
  std::abort();
}

#define FUZZ_CHECK(cond, ...)                                            \
  do {                                                                   \
    if (!(cond)) {                                                       \
      char fuzz_buf_[512];                                               \
      std::snprintf(fuzz_buf_, sizeof fuzz_buf_, __VA_ARGS__);           \
      fail(#cond, fuzz_buf_);                                            \
    }                                                                    \
  } while (0)

bool in_range(double x, double lo, double hi) { return std::isfinite(x) && x > lo && x <= hi; }
bool positive(double x) { return std::isfinite(x) && x > 0.0; }
bool non_negative(double x) { return std::isfinite(x) && x >= 0.0; }

/// Both unknown (NaN), or 0 <= min < max, finite.
bool valid_rate_speeds(double lo, double hi) {
  return (std::isnan(lo) && std::isnan(hi)) || (non_negative(lo) && std::isfinite(hi) && hi > lo);
}

/// The documented validity of the inputs (parameters.hpp, options.hpp), written independently of validate().
bool expected_valid(const Wheel& w, const Terrain& t, const ModelOptions& o, const NumericalOptions& n) {
  return positive(w.load) && positive(w.radius) && positive(w.width) && positive(w.peripheral_speed) &&
         non_negative(t.kc1) && non_negative(t.kphi1) && t.kc1 + t.kphi1 > 0.0 && in_range(t.n1, 0.0, 2.0) &&
         non_negative(t.kc2) && non_negative(t.kphi2) && t.kc2 + t.kphi2 > 0.0 && in_range(t.n2, 0.0, 2.0) &&
         non_negative(t.lam) && in_range(t.kappa, 0.0, 3.0) && positive(t.v0) && non_negative(t.ca) &&
         in_range(t.tan_phi, 0.0, 5.0) && positive(t.a) && non_negative(t.c0) && in_range(t.c1, 0.0, 5.0) &&
         in_range(t.c2, 0.0, 5.0) && o.slip_sinkage_steps >= 1 && o.slip_sinkage_steps <= 1000 &&
         n.quadrature_nodes >= 2 && n.quadrature_nodes <= 256 && n.tolerance >= 1e-15 && n.tolerance <= 1e-3 &&
         n.max_iterations >= 1 && n.max_iterations <= 10000 && n.max_evaluations >= 10 &&
         n.max_evaluations <= 1000000 && valid_rate_speeds(t.rate_speed_min, t.rate_speed_max);
}

bool valid_status(Status s) { return static_cast<int>(s) >= 0 && static_cast<int>(s) < status_count; }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Every field, status and counter equal, bit for bit.
bool identical(const Result& a, const Result& b) {
  for (const ResultField& f : result_fields)
    if (!same_bits(a.*f.member, b.*f.member)) return false;
  for (int k = 0; k < 3; ++k)
    if (!same_bits(a.residual[k], b.residual[k])) return false;
  return a.status == b.status && a.iterations == b.iterations && a.evaluations == b.evaluations &&
         a.kinsol_flag == b.kinsol_flag && same_bits(a.last_solved_slip, b.last_solved_slip);
}

/// The calls the engine accepts: the signed slip range, driving [0, 1) and braking [-1, 0) down to the locked wheel
/// (docs/model.md, "Braking"), and a positive finite load.
bool valid_call(double slip, double load) {
  return slip >= -1.0 && slip < 1.0 && std::isfinite(load) && load > 0.0;
}

void check_result(const Result& r, double slip, double load, const Wheel& wheel, const NumericalOptions& num) {
  FUZZ_CHECK(valid_status(r.status), "status %d", static_cast<int>(r.status));
  FUZZ_CHECK(same_bits(r.slip, slip) && same_bits(r.load, load), "slip %.17g/%.17g load %.17g/%.17g", r.slip, slip,
             r.load, load);
  const bool valid_input = valid_call(slip, load);
  FUZZ_CHECK((r.status == Status::InvalidInput) == !valid_input, "status %s for slip %.17g load %.17g",
             to_string(r.status), slip, load);
  FUZZ_CHECK(r.iterations >= 0 && r.evaluations >= 0, "iterations %d evaluations %d", r.iterations, r.evaluations);
  if (!r.converged()) {
    for (const ResultField& f : result_fields) {
      if (f.member == &Result::slip || f.member == &Result::load || f.member == &Result::peripheral_speed) continue;
      FUZZ_CHECK(std::isnan(r.*f.member), "%s = %.17g in a %s result", f.name, r.*f.member, to_string(r.status));
    }
    const double ls = r.last_solved_slip;
    // an end lies between slip 0 and the slip asked for, on the asked slip's half of the branch
    const bool on_its_half = std::signbit(slip) ? (ls <= 0.0 && ls > slip) : (ls >= 0.0 && ls < slip);
    FUZZ_CHECK(std::isnan(ls) || on_its_half, "last_solved_slip %.17g at slip %.17g", ls, slip);
    if (r.status == Status::Fold || r.status == Status::TractionLimit || r.status == Status::ContactVanishes)
      FUZZ_CHECK(std::isfinite(ls), "an end without last_solved_slip (slip %.17g)", slip);
    return;
  }
  for (const ResultField& f : result_fields) {
    const double v = r.*f.member;
    FUZZ_CHECK(std::isfinite(v), "converged %s = %.17g (slip %.17g load %.17g lcd %.17g)", f.name, v, slip, load,
               r.lcd);
  }
  for (int k = 0; k < 3; ++k)
    FUZZ_CHECK(std::abs(r.residual[k]) <= 10.0 * num.tolerance, "converged residual[%d] = %.17g (tolerance %.3g)",
               k, r.residual[k], num.tolerance);
  const double half_pi = 0.5 * M_PI;
  FUZZ_CHECK(r.theta_f > 0.0 && r.theta_f < half_pi, "theta_f %.17g", r.theta_f);
  FUZZ_CHECK(r.theta_r > -r.theta_f && r.theta_r < half_pi, "theta_r %.17g theta_f %.17g", r.theta_r, r.theta_f);
  FUZZ_CHECK(std::abs(r.td) < load, "td %.17g load %.17g", r.td, load);
  FUZZ_CHECK(std::abs(r.ed) < wheel.radius, "ed %.17g R %.17g", r.ed, wheel.radius);
  FUZZ_CHECK(r.s0 + r.ss < wheel.radius, "s0 %.17g + ss %.17g >= R", r.s0, r.ss);
  FUZZ_CHECK(r.sigma_max >= 0.0 && r.lcd >= 0.0, "sigma_max %.17g lcd %.17g", r.sigma_max, r.lcd);
  FUZZ_CHECK(r.theta_n >= -r.theta_r - 1e-12 && r.theta_n <= r.theta_f + 1e-12, "theta_n %.17g outside [%.17g, %.17g]",
             r.theta_n, -r.theta_r, r.theta_f);
}

/// throw_if_failed must throw exactly the error that matches the status.
void check_raise(const Solver&, const Result& r) {
  const char* thrown = "nothing";
  try {
    throw_if_failed(r);
  } catch (const NoEquilibriumError&) {
    thrown = "end";
  } catch (const SolverError&) {
    thrown = "solver";
  } catch (const std::invalid_argument& e) {
    thrown = "invalid";
    FUZZ_CHECK(std::strstr(e.what(), " is invalid: must be ") != nullptr, "message: %s", e.what());
  }
  const char* expected = "nothing";
  switch (r.status) {
    case Status::Converged: break;
    case Status::Fold:
    case Status::TractionLimit:
    case Status::ContactVanishes:
    case Status::SinksPastRadius:
    case Status::NoRestState: expected = "end"; break;
    case Status::WorkLimit:
    case Status::SolverFailure: expected = "solver"; break;
    case Status::InvalidInput: expected = "invalid"; break;
  }
  FUZZ_CHECK(std::strcmp(thrown, expected) == 0, "status %s threw %s", to_string(r.status), thrown);
}

bool verbose() {
  static const bool on = std::getenv("TERRAWHEEL_FUZZ_VERBOSE") != nullptr;
  return on;
}

double slow_limit() {
  static const double limit = [] {
    const char* env = std::getenv("TERRAWHEEL_FUZZ_SLOW_SECONDS");
    return env ? std::atof(env) : 1.0;
  }();
  return limit;
}

/// The input being run, for report_slow.
const uint8_t* current_data = nullptr;
size_t current_size = 0;
bool current_saved = false;

/// Writes the current input to $TERRAWHEEL_FUZZ_SLOW_DIR/slow-<hash>.bin (once per input), if that is set.
void save_slow_input() {
  const char* dir = std::getenv("TERRAWHEEL_FUZZ_SLOW_DIR");
  if (!dir || current_saved) return;
  current_saved = true;
  uint64_t hash = 1469598103934665603ull;  // FNV-1a
  for (size_t k = 0; k < current_size; ++k) hash = (hash ^ current_data[k]) * 1099511628211ull;
  char path[4096];
  std::snprintf(path, sizeof path, "%s/slow-%016" PRIx64 ".bin", dir, hash);
  if (FILE* f = std::fopen(path, "wb")) {
    if (current_size) std::fwrite(current_data, 1, current_size, f);
    std::fclose(f);
    std::fprintf(stderr, "SLOW input saved as %s\n", path);
  }
}

void report_slow(double seconds, const char* what, double slip, double load, const Wheel& w, const Terrain& t,
                 const ModelOptions& o, const NumericalOptions& n) {
  save_slow_input();
  std::fprintf(stderr,
               "SLOW %s: %.3f s at slip %.17g load %.17g | wheel %.17g %.17g %.17g %.17g | terrain %.17g %.17g "
               "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g | options %d %d %d "
               "%d %d %d %d %d steps %d | nodes %d tol %.3g iters %d\n",
               what, seconds, slip, load, w.load, w.radius, w.width, w.peripheral_speed, t.kc1, t.kphi1, t.n1, t.kc2,
               t.kphi2, t.n2, t.lam, t.kappa, t.v0, t.ca, t.tan_phi, t.a, t.c0, t.c1, t.c2,
               static_cast<int>(o.switch_point), static_cast<int>(o.velocity_effect), static_cast<int>(o.slip_sinkage),
               static_cast<int>(o.compaction_speed), static_cast<int>(o.rut_plate),
               static_cast<int>(o.eccentricity_moment), static_cast<int>(o.resultant_angle),
               static_cast<int>(o.corrected_entry), o.slip_sinkage_steps, n.quadrature_nodes, n.tolerance,
               n.max_iterations);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  current_data = data;
  current_size = size;
  current_saved = false;
  Reader in(data, size);
  const Wheel w0 = presets::muro1993_wheel();
  const Terrain t0 = presets::muro1993_terrain();

  NumericalOptions numerics0;
  numerics0.max_iterations = 100;
  const ModelOptions options = decode_record(in, ModelOptions{});
  const NumericalOptions numerics = decode_record(in, numerics0);
  const Wheel wheel = decode_record(in, w0);
  const Terrain terrain = decode_record(in, t0);

  const bool valid = expected_valid(wheel, terrain, options, numerics);
  // enum values past their ranges (b == 255 above) are refused with an "options." message
  const bool enums_valid = enums_in_range(options);
  std::unique_ptr<Solver> solver;
  try {
    solver = std::make_unique<Solver>(wheel, terrain, options, numerics);
  } catch (const std::invalid_argument& e) {
    if (verbose()) std::fprintf(stderr, "  Solver: %s\n", e.what());
    FUZZ_CHECK(!valid || (!enums_valid && std::strncmp(e.what(), "options.", 8) == 0),
               "valid input rejected: %s", e.what());
    FUZZ_CHECK(std::strstr(e.what(), " is invalid: must be ") != nullptr &&
                   (std::strncmp(e.what(), "wheel.", 6) == 0 || std::strncmp(e.what(), "terrain.", 8) == 0 ||
                    std::strncmp(e.what(), "options.", 8) == 0 || std::strncmp(e.what(), "numerics.", 9) == 0),
               "message does not name the field and its range: %s", e.what());
    return 0;
  }
  FUZZ_CHECK(valid && enums_valid, "invalid input accepted (load %.17g radius %.17g n1 %.17g tolerance %.17g)", wheel.load,
             wheel.radius, terrain.n1, numerics.tolerance);

  const int solves = 1 + in.byte() % kMaxSolves;
  for (int k = 0; k < solves; ++k) {
    const unsigned control = in.byte();
    const double slip = decode(in, {0.1, 1.0, -1.0, 1.0, false});
    const double load = decode(in, {wheel.load, 1.0, 1e-3, 1e3, true});
    if (control & kReset) solver->reset();
    const bool explicit_load = control & kUseLoad;
    const double used_load = explicit_load ? load : solver->wheel().load;
    const bool fresh = (control & kFreshSolver) && k == 0;  // the first solve of a fresh Solver is reproducible

    const auto start = std::chrono::steady_clock::now();
    const Result r = explicit_load ? solver->try_solve(slip, load) : solver->try_solve(slip);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (seconds > slow_limit())
      report_slow(seconds, "try_solve", slip, used_load, solver->wheel(), terrain, options, numerics);
    if (verbose())
      std::fprintf(stderr, "  try_solve(%.17g, %.17g): %s in %.3f ms, %d iterations, %d evaluations, flag %d, td %.17g\n",
                   slip, used_load, to_string(r.status), 1e3 * seconds, r.iterations, r.evaluations, r.kinsol_flag,
                   r.td);
    check_result(r, slip, used_load, solver->wheel(), numerics);
    check_raise(*solver, r);

    if (fresh) {
      Solver other(wheel, terrain, options, numerics);
      const Result again = explicit_load ? other.try_solve(slip, load) : other.try_solve(slip);
      FUZZ_CHECK(identical(r, again), "a fresh Solver gives a different result: %s vs %s, td %.17g vs %.17g",
                 to_string(r.status), to_string(again.status), r.td, again.td);
    }

    if ((control & kDistribution) && r.converged()) {
      const int points = 2 + static_cast<int>(control >> 5);
      const Distribution d = solver->distribution(r, points);
      FUZZ_CHECK(d.theta.size() == static_cast<size_t>(points) && d.sigma.size() == d.theta.size(),
                 "distribution size %zu", d.theta.size());
      FUZZ_CHECK(d.theta.front() == -r.theta_r && d.theta.back() == r.theta_f, "distribution ends %.17g %.17g",
                 d.theta.front(), d.theta.back());
      for (int i = 0; i < points; ++i)
        FUZZ_CHECK(std::isfinite(d.sigma[i]) && d.sigma[i] >= 0.0 && std::isfinite(d.tau[i]) && std::isfinite(d.q[i]),
                   "distribution point %d (theta %.17g): sigma %.17g tau %.17g q %.17g", i, d.theta[i], d.sigma[i],
                   d.tau[i], d.q[i]);
    }

    if (control & kSolve) {
      const bool valid = valid_call(slip, used_load);
      const char* thrown = "nothing";
      const auto start2 = std::chrono::steady_clock::now();
      try {
        const Result s = explicit_load ? solver->solve(slip, load) : solver->solve(slip);
        FUZZ_CHECK(s.converged(), "solve returned a %s result", to_string(s.status));
        check_result(s, slip, used_load, solver->wheel(), numerics);
      } catch (const NoEquilibriumError&) {
        thrown = "no equilibrium";
      } catch (const SolverError&) {
        thrown = "solver";
      } catch (const std::invalid_argument& e) {
        thrown = "invalid";
        FUZZ_CHECK(!valid, "solve rejected a valid call: %s", e.what());
        FUZZ_CHECK(std::strncmp(e.what(), "slip = ", 7) == 0 || std::strncmp(e.what(), "load = ", 7) == 0,
                   "message: %s", e.what());
      }
      const double seconds2 = std::chrono::duration<double>(std::chrono::steady_clock::now() - start2).count();
      if (seconds2 > slow_limit())
        report_slow(seconds2, "solve", slip, used_load, solver->wheel(), terrain, options, numerics);
      if (!valid) FUZZ_CHECK(std::strcmp(thrown, "invalid") == 0, "invalid call threw %s", thrown);
    }
  }
  return 0;
}
