// SPDX-License-Identifier: MIT
// TableBox, TableResolution and the core TabulatedWheel: built from a Solver's problem, evaluated on numpy arrays,
// saved and loaded (terrawheel.TabulatedWheel, tabulated.py, documents and wraps each method once).
#include "prelude.hpp"

namespace terrawheel::python {

template <>
struct Record<TableBox> {
  static constexpr const char* name = "TableBox";
  static constexpr bool required = true;
  static constexpr auto fields = std::make_tuple(
      optional_quantity("slip_max", &TableBox::slip_max, "-", "-",
                        "Largest slip tabulated, in (0, 1); the branch's end bounds it where that is smaller."),
      quantity("load_min", &TableBox::load_min, "N", "kN", "Smallest axle load W [N]."),
      quantity("load_max", &TableBox::load_max, "N", "kN", "Largest axle load W [N] (= load_min: one load)."),
      quantity("speed_min", &TableBox::speed_min, "m/s", "cm/s", "Smallest peripheral speed R omega [m/s]."),
      quantity("speed_max", &TableBox::speed_max, "m/s", "cm/s",
               "Largest peripheral speed R omega [m/s] (= speed_min: one speed)."));
  static constexpr const char* doc = "The box of slip x load x peripheral speed a TabulatedWheel covers, in SI.";
};

template <>
struct Record<TableResolution> {
  static constexpr const char* name = "TableResolution";
  static constexpr bool required = false;
  static constexpr auto fields = std::make_tuple(
      field("slip_intervals", &TableResolution::slip_intervals,
            "Slip intervals above the graded nodes near slip 0, placed by the branch's curvature, in [8, 1000]."),
      field("load_nodes", &TableResolution::load_nodes, "Chebyshev points per load panel (log W), in [1, 16]."),
      field("speed_nodes", &TableResolution::speed_nodes,
            "Chebyshev points per speed panel (log R omega), in [1, 16]."),
      field("load_panels", &TableResolution::load_panels, "Panels of equal width in log W, in [1, 64]."),
      field("speed_panels", &TableResolution::speed_panels, "Panels of equal width in log R omega, in [1, 64]."));
  static constexpr const char* doc =
      "How finely a TabulatedWheel samples its box. The evaluation cost grows with load_nodes * speed_nodes.";
};

namespace {

using array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// The table at n points: status (int), td, qd, s (n), dtd, dqd, ds (n x 3), last_solved_slip (n).
py::dict evaluate(const TabulatedWheel& t, const array& slips, const array& loads, const array& speeds) {
  if (slips.ndim() != 1 || loads.ndim() != 1 || speeds.ndim() != 1 || slips.size() != loads.size() ||
      slips.size() != speeds.size())
    throw py::value_error("slips, loads and peripheral_speeds must be 1-D arrays of one length");
  const py::ssize_t n = slips.size();
  py::array_t<int> status(n);
  array td(n), qd(n), s(n), last(n), dtd({n, py::ssize_t{3}}), dqd({n, py::ssize_t{3}}), ds({n, py::ssize_t{3}});
  const double *x = slips.data(), *w = loads.data(), *v = speeds.data();
  int* st = status.mutable_data();
  double *o_td = td.mutable_data(), *o_qd = qd.mutable_data(), *o_s = s.mutable_data(), *o_last = last.mutable_data();
  double *o_dtd = dtd.mutable_data(), *o_dqd = dqd.mutable_data(), *o_ds = ds.mutable_data();
  {
    // Safe: the loop reads and writes only the buffers above, owned by arrays kept alive here; evaluate() is const.
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) {
      const TabulatedResult r = t.evaluate(x[k], w[k], v[k]);
      st[k] = static_cast<int>(r.status);
      o_td[k] = r.td, o_qd[k] = r.qd, o_s[k] = r.s, o_last[k] = r.last_solved_slip;
      for (int j = 0; j < 3; ++j) o_dtd[3 * k + j] = r.dtd[j], o_dqd[3 * k + j] = r.dqd[j], o_ds[3 * k + j] = r.ds[j];
    }
  }
  py::dict out;
  out["status"] = status;
  out["td"] = td, out["qd"] = qd, out["s"] = s;
  out["dtd"] = dtd, out["dqd"] = dqd, out["ds"] = ds;
  out["last_solved_slip"] = last;
  return out;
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
      .def("top_slip", &TabulatedWheel::top_slip, py::arg("load"), py::arg("peripheral_speed"))
      .def_property_readonly("wheel", [](const TabulatedWheel& t) { return t.problem().wheel; })
      .def_property_readonly("terrain", [](const TabulatedWheel& t) { return t.problem().terrain; })
      .def_property_readonly("options", [](const TabulatedWheel& t) { return t.problem().options; })
      .def_property_readonly("numerics", [](const TabulatedWheel& t) { return t.problem().numerics; })
      .def_property_readonly("box", &TabulatedWheel::box)
      .def_property_readonly("resolution", &TabulatedWheel::resolution)
      .def_property_readonly("end", &TabulatedWheel::end)
      .def_property_readonly("load_points", &TabulatedWheel::load_points)
      .def_property_readonly("speed_points", &TabulatedWheel::speed_points)
      .def_property_readonly("slip_nodes", &TabulatedWheel::slip_nodes);
}

}  // namespace terrawheel::python
