// SPDX-License-Identifier: MIT
// Conversions between SI and the paper's units (terrawheel::units).
#include "prelude.hpp"

namespace terrawheel::python {

namespace {
/// Numpydoc of a vectorised conversion of one constant.
std::string conversion_doc(const char* what, const char* from, const char* to, const char* exponents) {
  return std::string(what) + ": " + from + " -> " + to + ".\n\nParameters\n----------\nvalue : float or array_like\n" +
         "    The constant in " + from + ".\n" + exponents + "\nReturns\n-------\nfloat or numpy.ndarray\n" +
         "    The constant in " + to + ".\n";
}
}  // namespace

void register_units(py::module_& m) {
  py::module_ u = m.def_submodule("units", "Conversions between SI and the paper's units (kN, cm, kPa, cm/s).");
  u.attr("cm") = units::cm;
  u.attr("kN") = units::kN;
  u.attr("kPa") = units::kPa;

  const char* n = "n : float or array_like\n    The plate exponent (n1 or n2).\n";
  const char* kappa = "kappa : float or array_like\n    The velocity-effect exponent.\n";
  const char* c12 = "c1, c2 : float or array_like\n    The slip-sinkage exponents.\n";
  u.def("kc_from_paper", py::vectorize(units::kc_from_paper), py::arg("value"), py::arg("n"),
        conversion_doc("kc", "N/cm^(n+1)", "N/m^(n+1)", n).c_str());
  u.def("kc_to_paper", py::vectorize(units::kc_to_paper), py::arg("value"), py::arg("n"),
        conversion_doc("kc", "N/m^(n+1)", "N/cm^(n+1)", n).c_str());
  u.def("kphi_from_paper", py::vectorize(units::kphi_from_paper), py::arg("value"), py::arg("n"),
        conversion_doc("kphi", "N/cm^(n+2)", "N/m^(n+2)", n).c_str());
  u.def("kphi_to_paper", py::vectorize(units::kphi_to_paper), py::arg("value"), py::arg("n"),
        conversion_doc("kphi", "N/m^(n+2)", "N/cm^(n+2)", n).c_str());
  u.def("lam_from_paper", py::vectorize(units::lam_from_paper), py::arg("value"), py::arg("kappa"),
        conversion_doc("lambda", "(cm/s)^-kappa", "(m/s)^-kappa", kappa).c_str());
  u.def("lam_to_paper", py::vectorize(units::lam_to_paper), py::arg("value"), py::arg("kappa"),
        conversion_doc("lambda", "(m/s)^-kappa", "(cm/s)^-kappa", kappa).c_str());
  u.def("c0_from_paper", py::vectorize(units::c0_from_paper), py::arg("value"), py::arg("c1"), py::arg("c2"),
        conversion_doc("c0", "cm kPa^-c1 cm^-c2", "m Pa^-c1 m^-c2", c12).c_str());
  u.def("c0_to_paper", py::vectorize(units::c0_to_paper), py::arg("value"), py::arg("c1"), py::arg("c2"),
        conversion_doc("c0", "m Pa^-c1 m^-c2", "cm kPa^-c1 cm^-c2", c12).c_str());
  u.def("terrain_from_paper", &units::terrain_from_paper, py::arg("terrain"),
        "A terrain given in the paper's units (Table 1), converted to SI.\n\n"
        "Parameters\n----------\nterrain : Terrain\n    Constants in N/cm^(n+1), N/cm^(n+2), cm/s, kPa, 1/cm "
        "(c0 for s in cm, p in kPa, j in cm).\n\nReturns\n-------\nTerrain\n    The same terrain in SI.\n");
  u.def("terrain_to_paper", &units::terrain_to_paper, py::arg("terrain"),
        "An SI terrain in the paper's units (the inverse of `terrain_from_paper`).\n\n"
        "Parameters\n----------\nterrain : Terrain\n    Constants in SI.\n\n"
        "Returns\n-------\nTerrain\n    The same terrain in the paper's units.\n");
  u.def("wheel_from_paper", &units::wheel_from_paper, py::arg("wheel"),
        "A wheel given in kN, cm, cm, cm/s, converted to SI.\n\n"
        "Parameters\n----------\nwheel : Wheel\n    Load [kN], radius [cm], width [cm], peripheral speed [cm/s].\n\n"
        "Returns\n-------\nWheel\n    The same wheel in N, m, m, m/s.\n");
  u.def("wheel_to_paper", &units::wheel_to_paper, py::arg("wheel"),
        "An SI wheel in kN, cm, cm, cm/s (the inverse of `wheel_from_paper`).\n\n"
        "Parameters\n----------\nwheel : Wheel\n    Load [N], radius [m], width [m], peripheral speed [m/s].\n\n"
        "Returns\n-------\nWheel\n    The same wheel in kN, cm, cm, cm/s.\n");
}

}  // namespace terrawheel::python
