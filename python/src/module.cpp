// SPDX-License-Identifier: MIT
// The compiled core of the terrawheel Python package.
#include "prelude.hpp"

namespace terrawheel::python {
void register_wong_reece(py::module_& m);  // wong_reece.cpp
}  // namespace terrawheel::python

PYBIND11_MODULE(_core, m) {
  m.doc() = "terrawheel's compiled core: the Muro (1993) driven rigid wheel on soft ground.";
  m.attr("__version__") = TERRAWHEEL_VERSION;
  using namespace terrawheel::python;
  register_errors(m);
  register_parameters(m);
  register_options(m);
  register_units(m);
  register_result(m);
  register_laws(m);
  register_presets(m);
  register_solver(m);
  register_tabulated(m);
  register_wong_reece(m);
}
