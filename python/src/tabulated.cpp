// SPDX-License-Identifier: MIT
// TableBox, TableResolution (from their field tables, table_box.hpp) and the core TabulatedWheel: built from a
// Solver's problem, evaluated on numpy arrays, saved and loaded (terrawheel.TabulatedWheel, tabulated.py, documents
// and wraps each method once).
#include <initializer_list>
#include <optional>
#include <type_traits>

#include "prelude.hpp"

namespace terrawheel::python {

namespace {

using array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// The columns of n points as numpy arrays: status (int), slip, td, qd, s, wheel_sinkage (n), dtd, dqd, ds,
/// dwheel_sinkage (n x 3), last_solved_slip (n), filled by fill(columns) without the GIL.
template <class Fill>
py::dict tabulate(py::ssize_t n, Fill&& fill) {
  static_assert(std::is_same_v<std::underlying_type_t<Status>, int>, "the status column is an int array");
  py::array_t<int> status(n);
  const char* names[] = {"slip", "td", "qd", "s", "wheel_sinkage", "last_solved_slip"};
  const char* slopes[] = {"dtd", "dqd", "ds", "dwheel_sinkage"};
  array value[6] = {array(n), array(n), array(n), array(n), array(n), array(n)};
  array slope[4] = {array({n, py::ssize_t{3}}), array({n, py::ssize_t{3}}), array({n, py::ssize_t{3}}),
                    array({n, py::ssize_t{3}})};
  const TabulatedColumns columns{reinterpret_cast<Status*>(status.mutable_data()),
                                 value[0].mutable_data(), value[1].mutable_data(), value[2].mutable_data(),
                                 value[3].mutable_data(), value[4].mutable_data(), slope[0].mutable_data(),
                                 slope[1].mutable_data(), slope[2].mutable_data(), slope[3].mutable_data(),
                                 value[5].mutable_data()};
  {
    // Safe: the table's queries are const and write only into the buffers of arrays kept alive here.
    py::gil_scoped_release release;
    fill(columns);
  }
  py::dict out;
  out["status"] = status;
  for (int q = 0; q < 6; ++q) out[names[q]] = value[q];
  for (int q = 0; q < 4; ++q) out[slopes[q]] = slope[q];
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

/// The table at n points (evaluate) and the towed states at n travel speeds and loads (towed), on `threads`
/// workers (all hardware threads where None; TabulatedWheel::batch_points per worker at least).
py::dict evaluate(const TabulatedWheel& t, const array& slips, const array& loads, const array& speeds,
                  std::optional<int> threads) {
  require_one_length({&slips, &loads, &speeds}, "slips, loads and peripheral_speeds");
  const int workers = thread_count(threads);
  const double *x = slips.data(), *w = loads.data(), *v = speeds.data();
  const auto n = static_cast<std::size_t>(slips.size());
  return tabulate(slips.size(), [&](const TabulatedColumns& out) { t.evaluate(n, x, w, v, out, workers); });
}
py::dict towed(const TabulatedWheel& t, const array& speeds, const array& loads, std::optional<int> threads) {
  require_one_length({&speeds, &loads}, "travel_speeds and loads");
  const int workers = thread_count(threads);
  const double *v = speeds.data(), *w = loads.data();
  const auto n = static_cast<std::size_t>(speeds.size());
  return tabulate(speeds.size(), [&](const TabulatedColumns& out) { t.towed(n, v, w, out, workers); });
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
      .def("evaluate", &evaluate, py::arg("slips"), py::arg("loads"), py::arg("peripheral_speeds"),
           py::arg("threads") = py::none())
      .def(
          "evaluate_point",
          [](const TabulatedWheel& t, double slip, double load, double speed) {
            return as_point(t.evaluate(slip, load, speed));
          },
          py::arg("slip"), py::arg("load"), py::arg("peripheral_speed"))
      .def("towed", &towed, py::arg("travel_speeds"), py::arg("loads"), py::arg("threads") = py::none())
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
