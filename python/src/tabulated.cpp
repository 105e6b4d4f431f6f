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

/// One point of the table as a TabulatedValues (tabulated.py, a frozen dataclass with slots) whose fields are
/// Python numbers (the derivatives 3-tuples): `layout` is (the class, the descriptors of its 11 slots in field
/// order), the point made as object.__new__(cls) and its slots set through their descriptors, as
/// object.__setattr__ sets them. The scalar calls build no array and run no Python code.
py::object as_point(const TabulatedResult& r, const py::tuple& layout) {
  constexpr py::ssize_t count = 11;
  if (layout.size() != count + 1 || !PyType_Check(layout[0].ptr()))
    throw py::type_error("layout must be (class, the descriptors of its 11 slots)");
  const auto three = [](const std::array<double, 3>& d) { return py::make_tuple(d[0], d[1], d[2]); };
  const py::object values[count] = {py::int_(static_cast<int>(r.status)), py::float_(r.slip), py::float_(r.td),
                                    py::float_(r.qd), py::float_(r.s), py::float_(r.wheel_sinkage), three(r.dtd),
                                    three(r.dqd), three(r.ds), three(r.dwheel_sinkage),
                                    py::float_(r.last_solved_slip)};
  const py::tuple no_args;
  auto* type = reinterpret_cast<PyTypeObject*>(layout[0].ptr());
  py::object out = py::reinterpret_steal<py::object>(PyBaseObject_Type.tp_new(type, no_args.ptr(), nullptr));
  if (!out) throw py::error_already_set();
  for (py::ssize_t i = 0; i < count; ++i) {
    PyObject* descriptor = PyTuple_GET_ITEM(layout.ptr(), i + 1);
    const descrsetfunc set = Py_TYPE(descriptor)->tp_descr_set;
    if (!set) throw py::type_error("layout must be (class, the descriptors of its 11 slots)");
    if (set(descriptor, out.ptr(), values[i].ptr()) != 0) throw py::error_already_set();
  }
  return out;
}

/// _evaluate_point(table, slip, load, peripheral_speed, layout) and _towed_point(table, travel_speed, load,
/// layout): the call a simulator makes per wheel and time step, bound by hand (METH_FASTCALL: the numbers read
/// straight from the arguments, no dispatcher) since the binding would cost more than the evaluation.
template <int Numbers>
PyObject* point_call(PyObject* const* args, Py_ssize_t nargs) noexcept {
  try {
    if (nargs != Numbers + 2) throw py::type_error("expected (table, " + std::to_string(Numbers) + " numbers, layout)");
    if (!py::isinstance<TabulatedWheel>(args[0])) throw py::type_error("table must be a _core.TabulatedWheel");
    const TabulatedWheel& t = py::handle(args[0]).cast<const TabulatedWheel&>();
    double x[Numbers];
    for (int k = 0; k < Numbers; ++k) {
      x[k] = PyFloat_AsDouble(args[k + 1]);
      if (x[k] == -1.0 && PyErr_Occurred()) throw py::error_already_set();
    }
    if (!PyTuple_Check(args[Numbers + 1])) throw py::type_error("layout must be a tuple");
    const py::tuple layout = py::reinterpret_borrow<py::tuple>(args[Numbers + 1]);
    if constexpr (Numbers == 3) return as_point(t.evaluate(x[0], x[1], x[2]), layout).release().ptr();
    else return as_point(t.towed(x[0], x[1]), layout).release().ptr();
  } catch (py::error_already_set& e) {
    e.restore();
  } catch (const py::builtin_exception& e) {
    e.set_error();
  } catch (const std::exception& e) {
    PyErr_SetString(PyExc_RuntimeError, e.what());
  }
  return nullptr;
}
PyObject* evaluate_point(PyObject*, PyObject* const* args, Py_ssize_t nargs) { return point_call<3>(args, nargs); }
PyObject* towed_point(PyObject*, PyObject* const* args, Py_ssize_t nargs) { return point_call<2>(args, nargs); }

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
  static PyMethodDef points[] = {
      {"_evaluate_point", reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(&evaluate_point)), METH_FASTCALL,
       "_evaluate_point(table, slip, load, peripheral_speed, layout)\n--\n\nOne point of a table (tabulated.py)."},
      {"_towed_point", reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(&towed_point)), METH_FASTCALL,
       "_towed_point(table, travel_speed, load, layout)\n--\n\nOne towed state of a table (tabulated.py)."}};
  const py::object module_name = m.attr("__name__");
  for (PyMethodDef& def : points)  // self the module (ignored): a plain function, not one of pybind11's
    m.add_object(def.ml_name, py::reinterpret_steal<py::object>(PyCFunction_NewEx(&def, m.ptr(), module_name.ptr())));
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
      .def("towed", &towed, py::arg("travel_speeds"), py::arg("loads"), py::arg("threads") = py::none())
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
