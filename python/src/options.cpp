// SPDX-License-Identifier: MIT
// The readings of the paper's ambiguities (ModelOptions, docs/model.md A1-A10) and the numerical settings.
#include "prelude.hpp"

namespace terrawheel::python {

void register_options(py::module_& m) {
  // every reading's enum, from the table of ModelOptions
  for_each_field<ModelOptions>([&](const auto& fld) {
    using M = typename std::decay_t<decltype(fld)>::type;
    if constexpr (std::is_enum_v<M>) bind_enum<M>(m);
  });
  bind_record<ModelOptions>(m);
  bind_record<NumericalOptions>(m);
}

}  // namespace terrawheel::python
