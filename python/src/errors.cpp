// SPDX-License-Identifier: MIT
// NoEquilibriumError and SolverError, raised with their attributes set; TableFileError (an OSError).
// std::invalid_argument becomes ValueError (pybind11's own translation).
#include <pybind11/gil_safe_call_once.h>

#include <algorithm>
#include <string>

#include "prelude.hpp"

namespace terrawheel::python {

namespace {
PYBIND11_CONSTINIT py::gil_safe_call_once_and_store<py::object> no_equilibrium_type;
PYBIND11_CONSTINIT py::gil_safe_call_once_and_store<py::object> solver_error_type;

/// Raises an instance of `type` with message `what` and the given attributes.
void raise(const py::object& type, const char* what, const py::dict& attributes) {
  py::object error = type(what);
  for (auto item : attributes) py::setattr(error, item.first, item.second);
  py::set_error(type, error);
}
}  // namespace

void register_errors(py::module_& m) {
  const py::object nan = py::float_(NAN);
  no_equilibrium_type.call_once_and_store_result([&] {
    py::object type = py::exception<NoEquilibriumError>(m, "NoEquilibriumError", PyExc_RuntimeError);
    type.attr("__doc__") = "No equilibrium exists at the requested slip.\n\n"
                           "Attributes\n----------\n"
                           "reason : str\n    How the equilibrium branch ends before the slip requested: 'fold' (a\n"
                           "    turning point), 'traction_limit' (Td reaches -W or +W), 'contact_vanishes' (the entry\n"
                           "    angle falls to zero), 'sinks_past_radius' (the wheel sinks to its axle), or\n"
                           "    'no_rest_state' (there is no branch).\n"
                           "slip : float\n    The slip requested.\n"
                           "last_solved_slip : float\n"
                           "    The slip where the equilibrium branch ends (NaN if there is no branch).\n";
    type.attr("reason") = py::none();
    type.attr("slip") = nan;
    type.attr("last_solved_slip") = nan;
    return type;
  });
  solver_error_type.call_once_and_store_result([&] {
    py::object type = py::exception<SolverError>(m, "SolverError", PyExc_RuntimeError);
    type.attr("__doc__") = "The nonlinear solver failed for a reason other than a missing equilibrium.\n\n"
                           "Attributes\n----------\n"
                           "flag : int\n    KINSOL's return flag (negative).\n"
                           "message : str\n    What failed, with KINSOL's message.\n";
    type.attr("flag") = 0;
    type.attr("message") = "";
    return type;
  });

  py::register_exception<TableFileError>(m, "TableFileError", PyExc_OSError)
      .attr("__doc__") = "A table file (TabulatedWheel.save/load) could not be written or read: missing, truncated, "
                         "corrupt, of another format version, or not a table file.";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const NoEquilibriumError& e) {
      std::string reason = to_string(e.reason());  // "traction limit" -> 'traction_limit'
      std::replace(reason.begin(), reason.end(), ' ', '_');
      raise(no_equilibrium_type.get_stored(), e.what(),
            py::dict(py::arg("reason") = reason, py::arg("slip") = e.slip(),
                     py::arg("last_solved_slip") = e.last_solved_slip()));
    } catch (const SolverError& e) {
      raise(solver_error_type.get_stored(), e.what(),
            py::dict(py::arg("flag") = e.flag(), py::arg("message") = e.what()));
    }
  });
}

}  // namespace terrawheel::python
