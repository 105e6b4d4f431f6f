// SPDX-License-Identifier: MIT
// The paper's example case (terrawheel::presets): Table 1 and the choice of its peripheral speed.
#include "prelude.hpp"

namespace terrawheel::python {

void register_presets(py::module_& m) {
  py::native_enum<presets::PaperSpeed>(m, "PaperSpeed", "enum.Enum",
                                       "Which peripheral speed to take for the paper's wheel (docs/model.md, A3).")
      .value("PRINTED", presets::PaperSpeed::Printed, "7.07 cm/s, as printed")
      .value("ENERGY_CONSISTENT", presets::PaperSpeed::EnergyConsistent,
             "E4max / (Td_opt (1 - 0.10)), the speed the reported energies imply")
      .finalize();
  py::module_ p = m.def_submodule("presets", "The paper's example case (Muro 1993, Table 1).");
  p.attr("energy_consistent_speed_cm_s") = presets::energy_consistent_speed_cm_s;
  const char* speed_doc = "Parameters\n----------\nspeed : PaperSpeed, default PaperSpeed.PRINTED\n"
                          "    The printed 7.07 cm/s or the speed the paper's energies imply.\n\n";
  p.def("muro1993_wheel", &presets::muro1993_wheel, py::arg("speed") = presets::PaperSpeed::Printed,
        (std::string("The paper's wheel (W = 1.52 kN, R = 16 cm, B = 9.5 cm) in SI.\n\n") + speed_doc +
         "Returns\n-------\nWheel\n")
            .c_str());
  p.def("muro1993_wheel_paper_units", &presets::muro1993_wheel_paper_units,
        py::arg("speed") = presets::PaperSpeed::Printed,
        (std::string("The paper's wheel in kN, cm, cm, cm/s.\n\n") + speed_doc + "Returns\n-------\nWheel\n").c_str());
  p.def("muro1993_terrain", &presets::muro1993_terrain, "Table 1 in SI.\n\nReturns\n-------\nTerrain\n");
  p.def("muro1993_terrain_paper_units", &presets::muro1993_terrain_paper_units,
        "Table 1 in the paper's units (N/cm^(n+1), N/cm^(n+2), cm/s, kPa, 1/cm; c0 for s in cm, p in kPa, j in cm)."
        "\n\nReturns\n-------\nTerrain\n");
}

}  // namespace terrawheel::python
