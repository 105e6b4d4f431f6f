// SPDX-License-Identifier: MIT
#pragma once
/// \file tabulated_wheel.hpp
/// A table of the equilibrium branch over a box of signed slip x load x reference speed, for simulators that
/// evaluate many wheels per step: Td, Qd, the total sinkage s and the wheel's depth s0 + s_s with their derivatives
/// in a fraction of a microsecond, built once from a Solver, saved to and loaded from a file (docs/model.md,
/// "Tabulated wheel").
///
/// Two halves. The driving half (slip in [0, slip_max]) and the braked half (slip in [slip_min, 0]) are tabulated
/// separately, each in the magnitude |i| from a node at slip 0: the slip derivatives step at 0 (the signed-slip
/// convention holds R omega fixed on one side and V on the other, docs/model.md "Braking"), so no interpolant spans
/// 0. Slip -0.0 is the braked half's limit at 0, as for the Solver (the driving half's 0 where slip_min = 0).
///
/// Layout of a half. Load and speed enter through log W and the log of the reference speed max(V, R omega) (the
/// Solver's peripheral_speed), split into panels with Chebyshev points each (the sinkage is a power of W, the rate
/// factor 1 + lambda Vp^kappa nearly entire in log V). Slip enters through the fraction u = |i| / i_top(W, V) of
/// the half's range, i_top = the end of the half's branch i_end(W, V) when it ends within the box's slip_max (or
/// -slip_min; i_end is tabulated over (W, V) like every field), else slip_max (-slip_min): the end of the branch is
/// a boundary of the box. In u the fields are piecewise cubic Hermite, from the values and the
/// exact slip derivatives of Solver::try_solve with Sensitivities::OperatingParameters, on nodes graded towards u = 0 (the
/// slip sinkage grows as |i|^c2, eq. 29: on the first interval the interpolant is a + b u + c u^c2, which carries
/// that singularity) and placed by the branch's curvature above.
/// Near a fold the branch behaves as sqrt(i_end - |i|): there the Hermite variable is z = 1 - sqrt(1 - u), in which
/// the branch is smooth, and the last node sits at u = 1 - 1e-4 (z = 0.99; within that the solver's corrector is
/// nearly singular, and may not converge), the last interval reaching the fold.
///
/// Evaluation is allocation-free and const (any number of threads may share one table); it never extrapolates:
/// a slip past either end of the branch returns that end's Status, anything outside the box Status::InvalidInput.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "terrawheel/errors.hpp"
#include "terrawheel/results.hpp"
#include "terrawheel/solver.hpp"
#include "terrawheel/wheel_slip.hpp"

namespace terrawheel {

/// The box a TabulatedWheel covers. SI units. load_min = load_max (or speed_min = speed_max) tabulates one load
/// (one speed); with lambda = 0 the speed does not enter the model and one speed node is used. The speed is the
/// reference speed u = max(V, R omega) of the signed slip, the Solver's peripheral_speed (R omega when driving, V
/// when braking). slip_min comes last so that the positional initialisers of a driving box keep their meaning.
struct TableBox {
  double slip_max = 0.6;   ///< largest slip tabulated, in (0, 1); the branch's end bounds it where it is smaller
  double load_min = NAN;   ///< smallest axle load W [N]
  double load_max = NAN;   ///< largest axle load W [N]
  double speed_min = NAN;  ///< smallest reference speed u [m/s]
  double speed_max = NAN;  ///< largest reference speed u [m/s]
  double slip_min = -1.0;  ///< smallest slip, in [-1, 0]: -1 the locked wheel, 0 no braked half; the braked end
                           ///< bounds it where that is larger
};

/// How finely a TabulatedWheel samples its box. Load and speed are split into panels of equal width in log W and
/// log(R omega), each with its own Chebyshev points (shared with its neighbours); evaluation costs grow with
/// load_nodes * speed_nodes, not with the panels; building, with the number of distinct points. The defaults meet
/// 1e-6 of each field's scale on the paper's wheel over 0.9-1.1 W and 5-10 cm/s (tests/cpp/test_tabulated.cpp);
/// a wider box needs more panels (docs/model.md, "Tabulated wheel").
struct TableResolution {
  int slip_intervals = 48;  ///< intervals in slip above the graded nodes, placed by the branch's curvature; [8, 1000]
  int load_nodes = 7;       ///< Chebyshev points per load panel, in [1, 16]
  int speed_nodes = 7;      ///< Chebyshev points per speed panel, in [1, 16]
  int load_panels = 1;      ///< panels in log W, in [1, 64]
  int speed_panels = 1;     ///< panels in log(R omega), in [1, 64]
};

/// Throws std::invalid_argument naming the first invalid field, its value and the valid range.
inline void validate(const TableBox& b) {
  detail::require(b.slip_max > 0.0 && b.slip_max < 1.0, "box.slip_max", b.slip_max, "in (0, 1)");
  detail::require(b.slip_min >= -1.0 && b.slip_min <= 0.0, "box.slip_min", b.slip_min, "in [-1, 0]");
  detail::require_positive("box.load_min", b.load_min);
  detail::require(std::isfinite(b.load_max) && b.load_max >= b.load_min, "box.load_max", b.load_max,
                  "finite and >= box.load_min");
  detail::require_positive("box.speed_min", b.speed_min);
  detail::require(std::isfinite(b.speed_max) && b.speed_max >= b.speed_min, "box.speed_max", b.speed_max,
                  "finite and >= box.speed_min");
}

/// Throws std::invalid_argument naming the first invalid field, its value and the valid range.
inline void validate(const TableResolution& r) {
  detail::require(r.slip_intervals >= 8 && r.slip_intervals <= 1000, "resolution.slip_intervals", r.slip_intervals,
                  "an integer in [8, 1000]");
  detail::require(r.load_nodes >= 1 && r.load_nodes <= 16, "resolution.load_nodes", r.load_nodes,
                  "an integer in [1, 16]");
  detail::require(r.speed_nodes >= 1 && r.speed_nodes <= 16, "resolution.speed_nodes", r.speed_nodes,
                  "an integer in [1, 16]");
  detail::require(r.load_panels >= 1 && r.load_panels <= 64, "resolution.load_panels", r.load_panels,
                  "an integer in [1, 64]");
  detail::require(r.speed_panels >= 1 && r.speed_panels <= 64, "resolution.speed_panels", r.speed_panels,
                  "an integer in [1, 64]");
}

/// One evaluation of a TabulatedWheel: Td, Qd, s, s0 + s_s and their derivatives with respect to (slip, load,
/// peripheral speed), the columns of Result::sensitivity. NaN unless status is Status::Converged.
struct TabulatedResult {
  Status status = Status::InvalidInput;
  const char* reason = "";        ///< why there is no value ("" when there is one); a static string
  double slip = NAN;              ///< the signed slip of the state: evaluate()'s argument, towed()'s root
  double td = NAN;                ///< effective driving force Td (eq. 35) [N]
  double qd = NAN;                ///< driving torque Qd (eq. 22) [N m]
  double s = NAN;                 ///< total sinkage (eq. 30) [m]
  double wheel_sinkage = NAN;     ///< depth s0 + s_s of the rim's lowest point below the surface [m]
  std::array<double, 3> dtd{{NAN, NAN, NAN}};  ///< dTd/d(slip, load, peripheral speed) [N, -, N s/m]
  std::array<double, 3> dqd{{NAN, NAN, NAN}};  ///< dQd/d(slip, load, peripheral speed) [N m, m, N m s/m]
  std::array<double, 3> ds{{NAN, NAN, NAN}};   ///< ds/d(slip, load, peripheral speed) [m, m/N, s]
  std::array<double, 3> dwheel_sinkage{{NAN, NAN, NAN}};  ///< d(s0 + s_s)/d(slip, load, peripheral speed)
  double last_solved_slip = NAN;  ///< past an end of the branch: the tabulated end (negative on the braked half)
  bool ok() const noexcept { return status == Status::Converged; }
  /// d(y)/d(x) as Result::derivative gives it, for the tabulated outputs Td, Qd and S and the operating
  /// parameters; NaN for any other output or input.
  double derivative(Output y, Input x) const noexcept {
    const int j = static_cast<int>(x);
    if (j > static_cast<int>(Input::PeripheralSpeed)) return NAN;
    switch (y) {
      case Output::Td: return dtd[j];
      case Output::Qd: return dqd[j];
      case Output::S: return ds[j];
      default: return NAN;
    }
  }
};

/// Td, Qd, s and s0 + s_s of one Problem tabulated over a TableBox (file header comment). Build once with build()
/// or load(), then evaluate() and towed() from any thread.
class TabulatedWheel {
 public:
  /// Version of the file format written by save(): 2 adds the braked half, s0 + s_s and options A9-A10.
  static constexpr std::uint32_t file_version = 2;
  /// Graded slip nodes below the others: z = 2/slip_intervals * ratio^-k, k = 1.., down to first_node.
  static constexpr double grading_ratio = 1.25, first_node = 1e-5;
  /// The last node before the end of the branch, as a fraction of it: the end itself is where the solver stops (at
  /// a fold its corrector is singular); the last interval reaches the end.
  static constexpr double end_margin = 1e-9, fold_margin = 1e-4;
  static constexpr int max_nodes = 16;  ///< the largest TableResolution::load_nodes and speed_nodes
  /// towed() locates Qd = 0 of the interpolant to this fraction of W R.
  static constexpr double towed_tolerance = 1e-12;

  /// Tabulates `problem` over `box`: for each half of the signed slip range at each (load, speed) point the end of
  /// its branch from a Solver, then the branch at the slip nodes. Throws std::invalid_argument for a bad box or
  /// resolution (naming the parameter, its value and the valid range), or where a half's branch ends differently
  /// across the box (the end jumps there: the message says the end slip nearest 0, for a slip_max below it or a
  /// slip_min above it); NoEquilibriumError where a load and speed of the box have no branch, SolverError if a
  /// solve fails. `threads` workers (1 = serial).
  static TabulatedWheel build(const Problem& problem, const TableBox& box, const TableResolution& resolution = {},
                              int threads = 1);

  /// Td, Qd, s, s0 + s_s and their derivatives at (signed slip, load, reference speed): the driving half for
  /// slip >= +0, the braked half for slip <= -0.0 (-0.0 is the driving half's 0 where slip_min = 0). Never throws,
  /// never allocates.
  TabulatedResult evaluate(double slip, double load, double speed) const noexcept {
    TabulatedResult out;
    out.slip = slip;
    // outside the box: which bound (InvalidInput), checked in the order slip, load, speed
    const bool braked = slip < 0.0 || (slip == 0.0 && std::signbit(slip) && halves_[1].tabulated());
    if (std::isnan(slip) || (braked && !halves_[1].tabulated())) {
      out.reason = braked ? "slip below the table's slip_min" : "slip must be finite";
      return out;
    }
    if (!(load >= box_.load_min && load <= box_.load_max)) {
      out.reason = load < box_.load_min   ? "load below the table's load_min"
                   : load > box_.load_max ? "load above the table's load_max"
                                          : "load must be finite";
      return out;
    }
    if (!(speed >= box_.speed_min && speed <= box_.speed_max)) {
      out.reason = speed < box_.speed_min   ? "peripheral speed below the table's speed_min"
                   : speed > box_.speed_max ? "peripheral speed above the table's speed_max"
                                            : "peripheral speed must be finite";
      return out;
    }
    const Half& h = halves_[braked ? 1 : 0];
    const double m = std::abs(slip), sign = h.sign;  // slip = sign * m
    const Place pl = place(load, speed);
    double top[3];  // i_top of the half and its x, y derivatives
    top_of(h, pl, top);
    const bool past_end = h.end != Status::Converged && m > top[0];  // also beyond the box, where it ends inside
    if (!past_end && !(m <= h.limit)) {
      out.reason = braked ? "slip below the table's slip_min" : "slip above the table's slip_max";
      return out;
    }
    if (past_end) {
      out.status = h.end;
      out.reason = "past the end of the equilibrium branch";
      out.last_solved_slip = sign * top[0];
      return out;
    }
    const double u = std::min(m / top[0], 1.0);
    const double z = h.z_of_u(u);
    const int nz = static_cast<int>(h.z.size());
    const int k = std::clamp(static_cast<int>(std::upper_bound(h.z.begin(), h.z.end(), z) - h.z.begin()) - 1, 0,
                             nz - 2);
    // the stored fields at both nodes of [z_k, z_k+1]: value, d/dx, d/dy
    double g[2][3 * fields2];
    const std::size_t block = cells() * fields2;
    const double* panel = &h.coef[static_cast<std::size_t>(pl.panel) * nz * block];
    const double* const nodes[2] = {panel + k * block, panel + (k + 1) * block};
    contract<fields2, 2>(nodes, pl, g);
    double f[fields][3], fs[fields];  // f[field][value, d/dx, d/dy] at fixed z; fs = d/dslip
    if (k == 0) {
      first_interval(h, u, top[0], g, f, fs);
    } else {
      const double dz = h.z[k + 1] - h.z[k], r = (z - h.z[k]) / dz;
      const double h00 = (1 + 2 * r) * (1 - r) * (1 - r), h10 = r * (1 - r) * (1 - r) * dz;
      const double h01 = r * r * (3 - 2 * r), h11 = r * r * (r - 1) * dz;
      const double d00 = 6 * r * (r - 1) / dz, d10 = (1 - r) * (1 - 3 * r), d01 = -d00, d11 = r * (3 * r - 2);
      const double dz_dslip = 1.0 / (sign * top[0] * h.du_dz(z));
      for (int q = 0; q < fields; ++q) {
        for (int a = 0; a < 3; ++a)  // a: value, d/dx, d/dy
          f[q][a] = h00 * g[0][3 * q + a] + h10 * g[0][3 * (q + fields) + a] + h01 * g[1][3 * q + a] +
                    h11 * g[1][3 * (q + fields) + a];
        fs[q] = dz_dslip * (d00 * g[0][3 * q] + d10 * g[0][3 * (q + fields)] + d01 * g[1][3 * q] +
                            d11 * g[1][3 * (q + fields)]);
      }
    }
    // d/dW at fixed slip = (d/dx at fixed u - d/dslip * sign * u * di_top/dx) dx/dW, and alike for the speed
    double* values[fields] = {&out.td, &out.qd, &out.s, &out.wheel_sinkage};
    std::array<double, 3>* derivatives[fields] = {&out.dtd, &out.dqd, &out.ds, &out.dwheel_sinkage};
    for (int q = 0; q < fields; ++q) {
      *values[q] = f[q][0];
      (*derivatives[q])[0] = fs[q];
      (*derivatives[q])[1] = (f[q][1] - fs[q] * sign * u * top[1]) * pl.dx;
      (*derivatives[q])[2] = (f[q][2] - fs[q] * sign * u * top[2]) * pl.dy;
    }
    out.status = Status::Converged;
    return out;
  }

  /// The towed (free-rolling) state Qd = 0 at travel speed V [m/s] and load W [N], located on the table (docs/model.md,
  /// "Tabulated wheel"): Qd >= 0 at slip 0 (eq. 22 with j >= 0 of eq. 4), so the state is braked, its reference
  /// speed is V, and it is the root of the interpolant's Qd(i, W, V) in [bottom_slip(W, V), -0], by Newton's method
  /// with the table's own slip derivative, bisecting where a step leaves the bracket, to |Qd| <= towed_tolerance
  /// W R. The result is evaluate() at the root (slip in TabulatedResult::slip). Never throws, never allocates: V or
  /// W outside the box is Status::InvalidInput; where Qd stays > 0 down to the braked end of the branch, that end's
  /// Status with it in last_solved_slip; down to slip_min, InvalidInput.
  TabulatedResult towed(double travel_speed, double load) const noexcept {
    TabulatedResult at_zero = evaluate(0.0, load, travel_speed);
    const double tolerance = towed_tolerance * load * problem_.wheel.radius;
    if (!at_zero.ok() || at_zero.qd <= tolerance) return at_zero;  // outside the box, or no shear at slip 0
    TabulatedResult out;
    const Half& h = halves_[1];
    if (!h.tabulated()) {
      out.reason = "the towed state is braked, and the table has no braked half (slip_min 0)";
      return out;
    }
    const double bottom = bottom_slip(load, travel_speed);
    TabulatedResult r = evaluate(bottom, load, travel_speed);
    if (!r.ok()) return r;
    if (r.qd > tolerance) {  // no root above the bottom
      const bool end = h.end != Status::Converged && bottom > box_.slip_min;
      out.status = end ? h.end : Status::InvalidInput;
      out.reason = end ? "the branch ends before Qd reaches 0" : "the towed state lies below the table's slip_min";
      out.last_solved_slip = end ? bottom : NAN;
      return out;
    }
    double lo = bottom, hi = -0.0, slip = -0.0;  // Qd(lo) <= 0 < Qd(hi)
    r = evaluate(slip, load, travel_speed);     // Newton starts at 0 with the braked half's slope
    for (int it = 0; it < 200; ++it) {
      if (std::abs(r.qd) <= tolerance || hi - lo <= 4e-16) return r;
      (r.qd > 0.0 ? hi : lo) = slip;
      const double newton = slip - r.qd / r.dqd[0];
      slip = newton > lo && newton < hi ? newton : 0.5 * (lo + hi);
      r = evaluate(slip, load, travel_speed);
    }
    r.status = Status::SolverFailure;
    r.reason = "the towed state was not located on the table in 200 steps";
    return r;
  }

  /// The problem tabulated, the box and the resolution it was built with.
  const Problem& problem() const noexcept { return problem_; }
  const TableBox& box() const noexcept { return box_; }
  const TableResolution& resolution() const noexcept { return resolution_; }
  /// How the driving half's branch ends within the box: Status::Converged when it reaches slip_max everywhere.
  Status end() const noexcept { return halves_[0].end; }
  /// How the braked half's branch ends within the box: Status::Converged when it reaches slip_min everywhere (or
  /// slip_min is 0).
  Status braked_end() const noexcept { return halves_[1].end; }
  /// Largest slip with a value at (load, speed): min(slip_max, the tabulated end i_end(W, V)); NaN outside the box.
  double top_slip(double load, double speed) const noexcept { return limit_slip(halves_[0], load, speed); }
  /// Smallest slip with a value at (load, speed): max(slip_min, the tabulated braked end); 0 without a braked
  /// half; NaN outside the box.
  double bottom_slip(double load, double speed) const noexcept {
    if (!halves_[1].tabulated()) return in_box(load, speed) ? 0.0 : NAN;
    return limit_slip(halves_[1], load, speed);
  }
  /// Distinct (load, speed) points solved, and slip nodes per point (both halves; slip 0 is a node of each).
  int load_points() const noexcept { return w_.count(); }
  int speed_points() const noexcept { return v_.count(); }
  int slip_nodes() const noexcept { return static_cast<int>(halves_[0].z.size() + halves_[1].z.size()); }

  /// Writes the table (format in docs/model.md, "Tabulated wheel"). Throws TableFileError if it cannot.
  void save(const std::string& path) const;

  /// Reads a table written by save(). Throws TableFileError for a missing, truncated or corrupt file, another
  /// format version (version 1 files are not read: they lack the braked half and s0 + s_s; rebuild them), or a
  /// table whose problem or box is invalid.
  static TabulatedWheel load(const std::string& path);

  /// The file's bytes (save() writes them), and a table from them (load() reads them; `name` for the messages).
  std::string serialise() const;

  static TabulatedWheel deserialise(const std::string& bytes, const std::string& name = "<bytes>");

 private:
  static constexpr int fields = 4, fields2 = 8;  // Td, Qd, s, s0 + s_s; and their z-derivatives

  TabulatedWheel() = default;

  static void check(const TableBox& b, const TableResolution& r) {
    validate(b);
    validate(r);
  }

  /// One half of the signed slip range, tabulated in |slip| = sign * slip: driving (sign +1, up to slip_max) or
  /// braked (sign -1, down to slip_min; limit 0: not tabulated).
  struct Half {
    double sign = 1.0;
    double limit = 0.0;  ///< slip_max, or -slip_min
    Status end = Status::Converged;
    bool fold = false;
    std::vector<double> z;         ///< slip nodes in z
    std::vector<double> top;       ///< i_top (|slip|) at the distinct (load, speed) points, [load][speed]
    std::vector<double> top_coef;  ///< its Chebyshev coefficients, [panel][a][b]
    std::vector<double> coef;      ///< [panel][m][a][b][field]: Td, Qd, s, s0 + s_s and their z-derivatives
    bool tabulated() const noexcept { return limit > 0.0; }
    /// z(u): u, or 1 - sqrt(1 - u) before a fold; and its inverse and du/dz.
    double z_of_u(double u) const noexcept { return fold ? 1.0 - std::sqrt(1.0 - u) : u; }
    double u_of_z(double zz) const noexcept { return fold ? 1.0 - (1.0 - zz) * (1.0 - zz) : zz; }
    double du_dz(double zz) const noexcept { return fold ? 2.0 * (1.0 - zz) : 1.0; }
  };

  /// One of load and speed: log of the value mapped to panels of equal width, each with `nodes` Chebyshev points
  /// (the ends of a panel shared with its neighbours).
  struct Axis {
    double lo = 0.0, range = 0.0;  ///< log of the smallest value, log of the largest less it
    int nodes = 1, panels = 1;
    int count() const noexcept { return nodes == 1 ? 1 : panels * (nodes - 1) + 1; }
    /// Local Chebyshev point j of a panel in [-1, 1], increasing with j.
    double point(int j) const noexcept { return nodes == 1 ? 0.0 : -std::cos(M_PI * j / (nodes - 1)); }
    double value(int g) const noexcept {
      if (nodes == 1) return std::exp(lo);
      const int p = std::min(g / (nodes - 1), panels - 1), j = g - p * (nodes - 1);
      return std::exp(lo + range * (p + 0.5 * (1.0 + point(j))) / panels);
    }
    /// The panel of v, the local coordinate in it and its derivative dx/dv.
    void locate(double v, int& p, double& x, double& dx) const noexcept {
      if (nodes == 1) {
        p = 0, x = 0.0, dx = 0.0;
        return;
      }
      const double X = (std::log(v) - lo) / range * panels;
      p = std::clamp(static_cast<int>(X), 0, panels - 1);
      x = std::clamp(2.0 * (X - p) - 1.0, -1.0, 1.0);
      dx = 2.0 * panels / (range * v);
    }
  };

  void set_axes() {
    const bool one_load = box_.load_min == box_.load_max;
    const bool one_speed = box_.speed_min == box_.speed_max || problem_.terrain.lam == 0.0;
    w_ = {std::log(box_.load_min), std::log(box_.load_max) - std::log(box_.load_min),
          one_load ? 1 : resolution_.load_nodes, one_load ? 1 : resolution_.load_panels};
    v_ = {std::log(box_.speed_min), std::log(box_.speed_max) - std::log(box_.speed_min),
          one_speed ? 1 : resolution_.speed_nodes, one_speed ? 1 : resolution_.speed_panels};
    if (w_.nodes == 1) w_.panels = 1;
    if (v_.nodes == 1) v_.panels = 1;
    halves_[0].sign = 1.0, halves_[0].limit = box_.slip_max;
    halves_[1].sign = -1.0, halves_[1].limit = -box_.slip_min;
  }
  int panels() const noexcept { return w_.panels * v_.panels; }
  std::size_t cells() const noexcept { return static_cast<std::size_t>(w_.nodes) * v_.nodes; }

  /// Where (load, speed) is: its panel, dx/dW and dy/dV, T_a(x), T_a'(x), T_b(y), T_b'(y).
  struct Place {
    int panel = 0;
    double dx = 0.0, dy = 0.0;
    std::array<double, max_nodes> tx, dtx, ty, dty;
  };
  Place place(double load, double speed) const noexcept {
    Place pl;
    int pw, pv;
    double x, y;
    w_.locate(load, pw, x, pl.dx);
    v_.locate(speed, pv, y, pl.dy);
    pl.panel = pw * v_.panels + pv;
    basis(x, w_.nodes, pl.tx.data(), pl.dtx.data());
    basis(y, v_.nodes, pl.ty.data(), pl.dty.data());
    return pl;
  }

  bool in_box(double load, double speed) const noexcept {
    return load >= box_.load_min && load <= box_.load_max && speed >= box_.speed_min && speed <= box_.speed_max;
  }
  /// The half's slip farthest from 0 with a value at (load, speed), signed; NaN outside the box.
  double limit_slip(const Half& h, double load, double speed) const noexcept {
    if (!in_box(load, speed)) return NAN;
    double top[3];
    top_of(h, place(load, speed), top);
    return h.sign * std::min(top[0], h.limit);
  }

  /// i_top of a half at a place, with its x and y derivatives.
  void top_of(const Half& h, const Place& pl, double (&top)[3]) const noexcept {
    const double* const c[1] = {&h.top_coef[static_cast<std::size_t>(pl.panel) * cells()]};
    double out[1][3];
    contract<1>(c, pl, out);
    std::copy(out[0], out[0] + 3, top);
  }

  /// Tabulates one half (build()): the end of its branch at every (load, speed) point, its nodes, its samples.
  void build_half(Half& h, int threads);

  /// The slip past which a half has no branch: 1 (driving, up to max_slip_ratio), the locked wheel -1 (braked).
  static double far_slip(const Half& h) noexcept { return h.sign > 0.0 ? max_slip_ratio : -1.0; }

  /// The half's slip range |i| of the column (load, speed) on the branch `solver` follows next: its limit, or the
  /// end as this solver locates it (a fold is located to about 1e-7 relative; the nodes near it must lie on the
  /// same following).
  double branch_top(const Half& h, Solver& solver, double load, double speed) const;

  /// Td, Qd, s, s0 + s_s and their z-derivatives at node z of the half's column (load, speed) whose |slip| ends at
  /// top.
  void sample(const Half& h, Solver& solver, double load, double speed, double top, double z, double* v) const;

  /// Nodes in z: 0, the graded nodes up to z_g = 2/slip_intervals, then slip_intervals - 2 intervals up to the end
  /// (before a fold at u = 1 - fold_margin) placed where the branch bends: the cubic Hermite error of an interval
  /// h is h^4 |f4| / 384 (f4 the fourth derivative), so the nodes equidistribute |f4|^(1/4), the largest over the
  /// four fields (each over its scale) at the box's corners and centre, from a fine sample (4 points per interval;
  /// f4 from the jumps of the third derivatives of its Hermite cubics).
template <class LoadOf, class SpeedOf>
  void make_nodes(Half& hf, int threads, LoadOf load_of, SpeedOf speed_of);

  /// Chebyshev coefficients of every panel from values at the distinct points, `width` interleaved fields,
  /// `layers` layers (slip nodes): values [layer][column][field] in, [panel][layer][a][b][field] out.
  std::vector<double> panel_coefficients(const double* values, int layers, int width) const;

  /// T_a(x) and T_a'(x), a < n.
  static void basis(double x, int n, double* t, double* dt) noexcept {
    t[0] = 1.0, dt[0] = 0.0;
    if (n > 1) t[1] = x, dt[1] = 1.0;
    for (int a = 2; a < n; ++a) {
      t[a] = 2.0 * x * t[a - 1] - t[a - 2];
      dt[a] = 2.0 * t[a - 1] + 2.0 * x * dt[a - 1] - dt[a - 2];
    }
  }

  /// out[k][3 q + (0, 1, 2)] = sum c_ab T_a(x) T_b(y) and its x and y derivatives, for each of Width fields of
  /// Blocks coefficient blocks c[k] (the two nodes of a slip interval share one pass over the weights). Eigen's
  /// fixed-size arrays keep the Width fields in SIMD registers.
  template <int Width, int Blocks = 1>
  void contract(const double* const (&c)[Blocks], const Place& pl, double (&out)[Blocks][3 * Width]) const noexcept {
    using Fields = Eigen::Array<double, Width, 1>;
    Fields acc[Blocks], acc_x[Blocks], acc_y[Blocks];
    for (int k = 0; k < Blocks; ++k) acc[k].setZero(), acc_x[k].setZero(), acc_y[k].setZero();
    const int nw = w_.nodes, nv = v_.nodes;
    for (int a = 0; a < nw; ++a) {
      Fields row[Blocks], row_y[Blocks];
      for (int k = 0; k < Blocks; ++k) row[k].setZero(), row_y[k].setZero();
      const std::size_t offset = static_cast<std::size_t>(a) * nv * Width;
      for (int b = 0; b < nv; ++b) {
        const double ty = pl.ty[b], dty = pl.dty[b];
        for (int k = 0; k < Blocks; ++k) {
          const Eigen::Map<const Fields> cb(c[k] + offset + b * Width);
          row[k] += ty * cb;
          row_y[k] += dty * cb;
        }
      }
      const double tx = pl.tx[a], dtx = pl.dtx[a];
      for (int k = 0; k < Blocks; ++k) {
        acc[k] += tx * row[k];
        acc_x[k] += dtx * row[k];
        acc_y[k] += tx * row_y[k];
      }
    }
    for (int k = 0; k < Blocks; ++k)
      for (int q = 0; q < Width; ++q) {
        out[k][3 * q] = acc[k][q];
        out[k][3 * q + 1] = acc_x[k][q];
        out[k][3 * q + 2] = acc_y[k][q];
      }
  }

  /// On [0, u_1]: f = A + B u + C u^c2 through f(0), f(u_1) and f'(u_1), which carries the slip sinkage's i_d^c2
  /// (eq. 29) at i_d = 0 (a quadratic where c2 = 1). In r = u/u_1 and D = u_1 f'(u_1):
  /// f = f0 (1 - r + phi) + f1 (r - phi) + D phi, phi = (r^e - r)/(e - 1). Values and their x, y derivatives alike;
  /// fs is d/dslip.
  void first_interval(const Half& h, double u, double top, const double (&g)[2][3 * fields2],
                      double (&f)[fields][3], double (&fs)[fields]) const noexcept {
    const double u1 = h.u_of_z(h.z[1]), r = u / u1, c2 = problem_.terrain.c2;
    const double e = std::abs(c2 - 1.0) > 1e-6 ? c2 : 2.0;
    const double phi = (std::pow(r, e) - r) / (e - 1.0), dphi = (e * std::pow(r, e - 1.0) - 1.0) / (e - 1.0);
    const double d_scale = u1 / h.du_dz(h.z[1]);  // D = u1 df/du = u1 (df/dz) / (du/dz) at u1
    for (int q = 0; q < fields; ++q) {
      for (int a = 0; a < 3; ++a) {
        const double f0 = g[0][3 * q + a], f1 = g[1][3 * q + a], D = d_scale * g[1][3 * (q + fields) + a];
        f[q][a] = f0 * (1.0 - r + phi) + f1 * (r - phi) + D * phi;
        if (a == 0) fs[q] = ((f1 - f0) + dphi * (D - (f1 - f0))) / (h.sign * u1 * top);  // slip = sign u top
      }
    }
  }

  Problem problem_{};
  TableBox box_{};
  TableResolution resolution_{};
  Axis w_, v_;        ///< log load, log speed
  Half halves_[2]{};  ///< driving (slip >= 0), braked (slip <= 0)
};

}  // namespace terrawheel
