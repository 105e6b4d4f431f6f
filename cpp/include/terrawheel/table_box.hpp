// SPDX-License-Identifier: MIT
#pragma once
/// \file table_box.hpp
/// What a TabulatedWheel covers and how finely: TableBox and TableResolution, with their field tables (tables.hpp),
/// which validate them, bind them to Python and write them to the table file (tabulated_wheel.hpp).

#include <cmath>
#include <tuple>

#include "terrawheel/errors.hpp"
#include "terrawheel/tables.hpp"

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

/// The fields in the order of the Python constructor and of the table file (slip_min first).
template <>
struct FieldTable<TableBox> {
  using F = Field<TableBox, double>;
  static constexpr const char* name = "TableBox";
  static constexpr const char* prefix = "box";
  static constexpr const char* doc = "The box of signed slip x load x reference speed a TabulatedWheel covers, in SI.";
  static constexpr bool required = true;
  static constexpr auto fields = std::make_tuple(
      F{"slip_min", &TableBox::slip_min, "-", "-", closed(-1.0, 0.0, "in [-1, 0]"),
        "smallest slip tabulated, in [-1, 0]: -1 the locked wheel, 0 no braked half; the braked end of the branch "
        "bounds it where that is larger",
        true},
      F{"slip_max", &TableBox::slip_max, "-", "-", {0.0, 1.0, true, true, "in (0, 1)"},
        "largest slip tabulated, in (0, 1); the branch's end bounds it where that is smaller", true},
      F{"load_min", &TableBox::load_min, "N", "kN", positive, "smallest axle load W"},
      F{"load_max", &TableBox::load_max, "N", "kN", positive, "largest axle load W (= load_min: one load)"},
      F{"speed_min", &TableBox::speed_min, "m/s", "cm/s", positive,
        "smallest reference speed u = max(V, R omega) (the Solver's peripheral_speed)"},
      F{"speed_max", &TableBox::speed_max, "m/s", "cm/s", positive,
        "largest reference speed u (= speed_min: one speed)"});
};

template <>
struct FieldTable<TableResolution> {
  using F = Field<TableResolution, int>;
  static constexpr const char* name = "TableResolution";
  static constexpr const char* prefix = "resolution";
  static constexpr const char* doc =
      "How finely a TabulatedWheel samples its box. The evaluation cost grows with load_nodes * speed_nodes.";
  static constexpr bool required = false;
  static constexpr auto fields = std::make_tuple(
      F{"slip_intervals", &TableResolution::slip_intervals, "", "", closed(8, 1000, "an integer in [8, 1000]"),
        "slip intervals above the graded nodes near slip 0, placed by the branch's curvature, in [8, 1000]"},
      F{"load_nodes", &TableResolution::load_nodes, "", "", closed(1, 16, "an integer in [1, 16]"),
        "Chebyshev points per load panel (log W), in [1, 16]"},
      F{"speed_nodes", &TableResolution::speed_nodes, "", "", closed(1, 16, "an integer in [1, 16]"),
        "Chebyshev points per speed panel (log R omega), in [1, 16]"},
      F{"load_panels", &TableResolution::load_panels, "", "", closed(1, 64, "an integer in [1, 64]"),
        "panels of equal width in log W, in [1, 64]"},
      F{"speed_panels", &TableResolution::speed_panels, "", "", closed(1, 64, "an integer in [1, 64]"),
        "panels of equal width in log R omega, in [1, 64]"});
};

/// Throws std::invalid_argument naming the first invalid field (in table order), its value and the valid range.
inline void validate(const TableBox& b) {
  detail::validate_fields(b);
  detail::require(b.load_max >= b.load_min, "box.load_max", b.load_max, "finite and >= box.load_min");
  detail::require(b.speed_max >= b.speed_min, "box.speed_max", b.speed_max, "finite and >= box.speed_min");
}

/// Throws std::invalid_argument naming the first invalid field, its value and the valid range.
inline void validate(const TableResolution& r) { detail::validate_fields(r); }

}  // namespace terrawheel
