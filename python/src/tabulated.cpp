// SPDX-License-Identifier: MIT
// TableBox, TableResolution and the core TabulatedWheel: built from a Solver's problem, evaluated on numpy arrays,
// saved and loaded (terrawheel.TabulatedWheel, tabulated.py, documents and wraps each method once).
#include <initializer_list>

#include "prelude.hpp"

// The field tables of TableBox and TableResolution (tabulated_wheel.hpp validates them; the tables go next to the
// structs when that header is split).
namespace terrawheel {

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

}  // namespace terrawheel

namespace terrawheel::python {

namespace {

using array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// at(k) for k < n as numpy arrays: status (int), slip, td, qd, s, wheel_sinkage (n), dtd, dqd, ds,
/// dwheel_sinkage (n x 3), last_solved_slip (n).
template <class At>
py::dict tabulate(py::ssize_t n, At&& at) {
  py::array_t<int> status(n);
  array slip(n), last(n);
  array value[4] = {array(n), array(n), array(n), array(n)};
  array slope[4] = {array({n, py::ssize_t{3}}), array({n, py::ssize_t{3}}), array({n, py::ssize_t{3}}),
                    array({n, py::ssize_t{3}})};
  int* st = status.mutable_data();
  double *o_slip = slip.mutable_data(), *o_last = last.mutable_data();
  double* o_value[4] = {value[0].mutable_data(), value[1].mutable_data(), value[2].mutable_data(),
                        value[3].mutable_data()};
  double* o_slope[4] = {slope[0].mutable_data(), slope[1].mutable_data(), slope[2].mutable_data(),
                        slope[3].mutable_data()};
  {
    // Safe: the loop reads and writes only the buffers of arrays kept alive here; the table's queries are const.
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) {
      const TabulatedResult r = at(k);
      st[k] = static_cast<int>(r.status);
      o_slip[k] = r.slip, o_last[k] = r.last_solved_slip;
      const double v[4] = {r.td, r.qd, r.s, r.wheel_sinkage};
      const std::array<double, 3>* d[4] = {&r.dtd, &r.dqd, &r.ds, &r.dwheel_sinkage};
      for (int q = 0; q < 4; ++q) {
        o_value[q][k] = v[q];
        for (int j = 0; j < 3; ++j) o_slope[q][3 * k + j] = (*d[q])[j];
      }
    }
  }
  py::dict out;
  out["status"] = status;
  out["slip"] = slip;
  const char* names[4] = {"td", "qd", "s", "wheel_sinkage"};
  const char* slopes[4] = {"dtd", "dqd", "ds", "dwheel_sinkage"};
  for (int q = 0; q < 4; ++q) out[names[q]] = value[q], out[slopes[q]] = slope[q];
  out["last_solved_slip"] = last;
  return out;
}

void require_one_length(std::initializer_list<const array*> arrays, const char* names) {
  for (const array* a : arrays)
    if (a->ndim() != 1 || a->size() != (*arrays.begin())->size())
      throw py::value_error(std::string(names) + " must be 1-D arrays of one length");
}

/// One point of the table as a tuple of Python numbers in the order of TabulatedValues' fields (the derivatives
/// 3-tuples): the scalar calls build no array.
py::tuple as_point(const TabulatedResult& r) {
  const auto three = [](const std::array<double, 3>& d) { return py::make_tuple(d[0], d[1], d[2]); };
  return py::make_tuple(static_cast<int>(r.status), r.slip, r.td, r.qd, r.s, r.wheel_sinkage, three(r.dtd),
                        three(r.dqd), three(r.ds), three(r.dwheel_sinkage), r.last_solved_slip);
}

/// The table at n points (evaluate) and the towed states at n travel speeds and loads (towed).
py::dict evaluate(const TabulatedWheel& t, const array& slips, const array& loads, const array& speeds) {
  require_one_length({&slips, &loads, &speeds}, "slips, loads and peripheral_speeds");
  const double *x = slips.data(), *w = loads.data(), *v = speeds.data();
  return tabulate(slips.size(), [&](py::ssize_t k) { return t.evaluate(x[k], w[k], v[k]); });
}
py::dict towed(const TabulatedWheel& t, const array& speeds, const array& loads) {
  require_one_length({&speeds, &loads}, "travel_speeds and loads");
  const double *v = speeds.data(), *w = loads.data();
  return tabulate(speeds.size(), [&](py::ssize_t k) { return t.towed(v[k], w[k]); });
}

}  // namespace

void register_tabulated(py::module_& m) {
  bind_record<TableBox>(m);
  bind_record<TableResolution>(m);
  // The core table: terrawheel.TabulatedWheel (tabulated.py) documents and wraps each method once.
  py::class_<TabulatedWheel>(m, "TabulatedWheel")
      .def_static(
          "build",
          [](const Solver& solver, const TableBox& box, const TableResolution& resolution, int threads) {
            const Problem problem = solver.problem();
            py::gil_scoped_release release;  // safe: the build reads only the C++ copies above
            return TabulatedWheel::build(problem, box, resolution, threads);
          },
          py::arg("solver"), py::arg("box"), py::arg("resolution") = TableResolution{}, py::arg("threads") = 1)
      .def_static(
          "load",
          [](const std::string& path) {
            py::gil_scoped_release release;  // safe: a file read into C++ objects
            return TabulatedWheel::load(path);
          },
          py::arg("path"))
      .def(
          "save",
          [](const TabulatedWheel& t, const std::string& path) {
            py::gil_scoped_release release;  // safe: a const table written to a file
            t.save(path);
          },
          py::arg("path"))
      .def("to_bytes", [](const TabulatedWheel& t) { return py::bytes(t.serialise()); })
      .def_static("from_bytes", [](const py::bytes& b) { return TabulatedWheel::deserialise(std::string(b)); },
                  py::arg("data"))
      .def("evaluate", &evaluate, py::arg("slips"), py::arg("loads"), py::arg("peripheral_speeds"))
      .def(
          "evaluate_point",
          [](const TabulatedWheel& t, double slip, double load, double speed) {
            return as_point(t.evaluate(slip, load, speed));
          },
          py::arg("slip"), py::arg("load"), py::arg("peripheral_speed"))
      .def("towed", &towed, py::arg("travel_speeds"), py::arg("loads"))
      .def(
          "towed_point", [](const TabulatedWheel& t, double speed, double load) { return as_point(t.towed(speed, load)); },
          py::arg("travel_speed"), py::arg("load"))
      .def("top_slip", &TabulatedWheel::top_slip, py::arg("load"), py::arg("peripheral_speed"))
      .def("bottom_slip", &TabulatedWheel::bottom_slip, py::arg("load"), py::arg("peripheral_speed"))
      .def_property_readonly("wheel", [](const TabulatedWheel& t) { return t.problem().wheel; })
      .def_property_readonly("terrain", [](const TabulatedWheel& t) { return t.problem().terrain; })
      .def_property_readonly("options", [](const TabulatedWheel& t) { return t.problem().options; })
      .def_property_readonly("numerics", [](const TabulatedWheel& t) { return t.problem().numerics; })
      .def_property_readonly("box", &TabulatedWheel::box)
      .def_property_readonly("resolution", &TabulatedWheel::resolution)
      .def_property_readonly("end", &TabulatedWheel::end)
      .def_property_readonly("braked_end", &TabulatedWheel::braked_end)
      .def_property_readonly("load_points", &TabulatedWheel::load_points)
      .def_property_readonly("speed_points", &TabulatedWheel::speed_points)
      .def_property_readonly("slip_nodes", &TabulatedWheel::slip_nodes);
}

}  // namespace terrawheel::python
