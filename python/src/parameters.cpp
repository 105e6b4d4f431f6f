// SPDX-License-Identifier: MIT
// Wheel and Terrain.
#include "prelude.hpp"

namespace terrawheel::python {

void register_parameters(py::module_& m) {
  bind_record<Wheel>(m);
  bind_record<Terrain>(m);
}

}  // namespace terrawheel::python
