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

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "terrawheel/errors.hpp"
#include "terrawheel/results.hpp"
#include "terrawheel/solver.hpp"
#include "terrawheel/table_box.hpp"
#include "terrawheel/wheel_slip.hpp"

namespace terrawheel {

namespace detail {
struct TableKernel;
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

/// Where the batch evaluate() and towed() write n points: each pointer to n values (the derivatives to n x 3,
/// row-major: d/d(slip, load, peripheral speed) of point k at 3 k, 3 k + 1, 3 k + 2), the fields of TabulatedResult
/// but its reason.
struct TabulatedColumns {
  Status* status;
  double* slip;
  double* td;
  double* qd;
  double* s;
  double* wheel_sinkage;
  double* dtd;
  double* dqd;
  double* ds;
  double* dwheel_sinkage;
  double* last_solved_slip;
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
  TabulatedResult evaluate(double slip, double load, double speed) const noexcept;

  /// evaluate() at n points (slip[k], load[k], speed[k]) into columns, on `threads` workers of the library's pool
  /// where n is large enough to pay for them (batch_points per worker): the same answers, bit for bit, as n calls
  /// of evaluate(), whatever the thread count. Never allocates but for the threads; throws std::invalid_argument
  /// for threads < 1.
  void evaluate(std::size_t n, const double* slip, const double* load, const double* speed,
                const TabulatedColumns& out, int threads = 1) const;

  /// The towed (free-rolling) state Qd = 0 at travel speed V [m/s] and load W [N], located on the table (docs/model.md,
  /// "Tabulated wheel"): Qd >= 0 at slip 0 (eq. 22 with j >= 0 of eq. 4), so the state is braked, its reference
  /// speed is V, and it is the root of the interpolant's Qd(i, W, V) in [bottom_slip(W, V), -0], by Newton's method
  /// with the table's own slip derivative, bisecting where a step leaves the bracket, to |Qd| <= towed_tolerance
  /// W R. The result is evaluate() at the root (slip in TabulatedResult::slip). Never throws, never allocates: V or
  /// W outside the box is Status::InvalidInput; where Qd stays > 0 down to the braked end of the branch, that end's
  /// Status with it in last_solved_slip; down to slip_min, InvalidInput.
  TabulatedResult towed(double travel_speed, double load) const noexcept;

  /// towed() at n points (travel_speed[k], load[k]) into columns, threaded as the batch evaluate().
  void towed(std::size_t n, const double* travel_speed, const double* load, const TabulatedColumns& out,
             int threads = 1) const;

  /// Points per worker below which the batch calls run on fewer threads: starting a thread costs about as much as
  /// evaluating this many points.
  static constexpr std::size_t batch_points = 2048;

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
  double top_slip(double load, double speed) const noexcept;
  /// Smallest slip with a value at (load, speed): max(slip_min, the tabulated braked end); 0 without a braked
  /// half; NaN outside the box.
  double bottom_slip(double load, double speed) const noexcept;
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
  friend struct detail::TableKernel;  // the evaluation (cpp/src/tabulated_evaluate.cpp)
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
    std::vector<double> top_coef;  ///< its Chebyshev coefficients, [panel][b][a], a padded to top_row (set_top)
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

  /// Coefficients per speed index b of the i_top sum: the load nodes padded to a multiple of 4 (a vector).
  int top_row() const noexcept { return (w_.nodes + 3) / 4 * 4; }
  /// h.top_coef from h.top (build() and load()): the Chebyshev coefficients laid out for the evaluation.
  void set_top(Half& h) const;

  /// Chebyshev coefficients of every panel from values at the distinct points, `width` interleaved fields,
  /// `layers` layers (slip nodes): values [layer][column][field] in, [panel][layer][a][b][field] out.
  std::vector<double> panel_coefficients(const double* values, int layers, int width) const;

  Problem problem_{};
  TableBox box_{};
  TableResolution resolution_{};
  Axis w_, v_;        ///< log load, log speed
  Half halves_[2]{};  ///< driving (slip >= 0), braked (slip <= 0)
};

}  // namespace terrawheel
