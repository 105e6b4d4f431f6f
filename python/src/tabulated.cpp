// SPDX-License-Identifier: MIT
// TableBox, TableResolution (from their field tables, table_box.hpp) and the core TabulatedWheel: built from a
// Solver's problem, evaluated on numpy arrays, saved and loaded (terrawheel.TabulatedWheel, tabulated.py, documents
// and wraps each method once).
#include <initializer_list>
#include <optional>
#include <type_traits>
#include <vector>

#include "prelude.hpp"

namespace terrawheel::python {

namespace {

using array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// The columns of n points as numpy arrays: status (int), slip, td, qd, s, wheel_sinkage (n), dtd, dqd, ds,
/// dwheel_sinkage (n x 3), last_solved_slip (n), filled by fill(columns) without the GIL. The float columns are
/// views of one block (numpy asks the kernel for huge pages for a large one: far fewer page faults than ten arrays).
template <class Fill>
py::dict tabulate(py::ssize_t n, Fill&& fill) {
  static_assert(std::is_same_v<std::underlying_type_t<Status>, int>, "the status column is an int array");
  py::array_t<int> status(n);
  const char* names[] = {"slip", "td", "qd", "s", "wheel_sinkage", "last_solved_slip", "dtd", "dqd", "ds",
                         "dwheel_sinkage"};
  array block(18 * n);
  double* base = block.mutable_data();
  py::dict out;
  out["status"] = status;
  double* column[10];
  for (int q = 0; q < 10; ++q) {
    const py::ssize_t width = q < 6 ? 1 : 3, offset = q < 6 ? q * n : (6 + 3 * (q - 6)) * n;
    column[q] = base + offset;
    const auto shape = q < 6 ? std::vector<py::ssize_t>{n} : std::vector<py::ssize_t>{n, width};
    out[names[q]] = py::array_t<double>(shape, column[q], block);
  }
  const TabulatedColumns columns{reinterpret_cast<Status*>(status.mutable_data()), column[0], column[1], column[2],
                                 column[3], column[4], column[6], column[7], column[8], column[9], column[5]};
  {
    // Safe: the table's queries are const and write only into the buffers of arrays kept alive here.
    py::gil_scoped_release release;
    fill(columns);
  }
  return out;
}

void require_one_length(std::initializer_list<const array*> arrays, const char* names) {
  for (const array* a : arrays)
    if (a->ndim() != 1 || a->size() != (*arrays.begin())->size())
      throw py::value_error(std::string(names) + " must be 1-D arrays of one length");
}

/// One point of the table as an instance of `cls` (tabulated.py's TabulatedValues, a frozen dataclass) whose
/// fields are Python numbers (the derivatives 3-tuples), made as object.__new__(cls) with its attributes set as
/// object.__setattr__ sets them: the scalar calls build no array and run no Python code.
py::object as_point(const TabulatedResult& r, const py::type& cls) {
  static const char* const names[] = {"status", "slip", "td", "qd", "s", "wheel_sinkage", "dtd", "dqd", "ds",
                                      "dwheel_sinkage", "last_solved_slip"};
  constexpr int count = sizeof names / sizeof names[0];
  // interned once and kept for the life of the process, as Python keeps its own interned names
  static PyObject* const* keys = [] {
    auto* k = new PyObject*[count];
    for (int i = 0; i < count; ++i) k[i] = PyUnicode_InternFromString(names[i]);
    return k;
  }();
  const auto three = [](const std::array<double, 3>& d) { return py::make_tuple(d[0], d[1], d[2]); };
  const py::object values[count] = {py::int_(static_cast<int>(r.status)), py::float_(r.slip), py::float_(r.td),
                                    py::float_(r.qd), py::float_(r.s), py::float_(r.wheel_sinkage), three(r.dtd),
                                    three(r.dqd), three(r.ds), three(r.dwheel_sinkage),
                                    py::float_(r.last_solved_slip)};
  const py::tuple no_args;
  auto* type = reinterpret_cast<PyTypeObject*>(cls.ptr());
  py::object out = py::reinterpret_steal<py::object>(PyBaseObject_Type.tp_new(type, no_args.ptr(), nullptr));
  if (!out) throw py::error_already_set();
  for (int i = 0; i < count; ++i)
    if (PyObject_GenericSetAttr(out.ptr(), keys[i], values[i].ptr()) != 0) throw py::error_already_set();
  return out;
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
          [](const TabulatedWheel& t, double slip, double load, double speed, const py::type& cls) {
            return as_point(t.evaluate(slip, load, speed), cls);
          },
          py::arg("slip"), py::arg("load"), py::arg("peripheral_speed"), py::arg("cls"))
      .def("towed", &towed, py::arg("travel_speeds"), py::arg("loads"), py::arg("threads") = py::none())
      .def(
          "towed_point",
          [](const TabulatedWheel& t, double speed, double load, const py::type& cls) {
            return as_point(t.towed(speed, load), cls);
          },
          py::arg("travel_speed"), py::arg("load"), py::arg("cls"))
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
