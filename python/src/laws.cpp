// SPDX-License-Identifier: MIT
// The plate-test laws of terrawheel::laws (laws.hpp), vectorised over numpy arrays: the one implementation the
// identification of terrain constants from plate tests evaluates.
#include <cmath>

#include "prelude.hpp"

namespace terrawheel::python {

namespace {

/// The value of a law argument, checked: finite, and > 0 where the law divides by it or takes it as a rate.
double finite(const char* name, double x) {
  detail::require(std::isfinite(x), name, x, "finite");
  return x;
}
double positive(const char* name, double x) {
  detail::require_positive(name, x);
  return x;
}

/// Numpydoc of a law: summary, parameters, what it returns.
std::string law_doc(const char* summary, const char* parameters, const char* returns) {
  return std::string(summary) + "\n\nEvery argument is a float or an array_like; arrays broadcast as in numpy.\n\n" +
         "Parameters\n----------\n" + parameters + "\nReturns\n-------\nfloat or numpy.ndarray\n    " + returns +
         "\n\nRaises\n------\nValueError\n    For a non-finite argument, or a non-positive b or v0, naming it.\n";
}

}  // namespace

void register_laws(py::module_& m) {
  py::module_ l = m.def_submodule(
      "laws", "The plate-test laws of Muro (1993), eqs. 17, 19 and 23, in SI units (terrawheel/laws.hpp).");

  l.def("size_effect", py::vectorize([](double kc, double kphi, double b) {
          return laws::size_effect(finite("kc", kc), finite("kphi", kphi), positive("b", b));
        }),
        py::arg("kc"), py::arg("kphi"), py::arg("b"),
        law_doc("Size effect (eq. 17): the plate modulus k = kc/b + kphi.",
                "kc : float or array_like\n    Cohesive modulus [N/m^(n+1)].\n"
                "kphi : float or array_like\n    Frictional modulus [N/m^(n+2)].\n"
                "b : float or array_like\n    Plate width (for the wheel: its contact length) [m], > 0.\n",
                "k [N/m^(n+2)].")
            .c_str());

  l.def("velocity_factor", py::vectorize([](double v, double lam, double kappa, double v0) {
          return laws::velocity_factor(finite("v", v), finite("lam", lam), finite("kappa", kappa),
                                       positive("v0", v0));
        }),
        py::arg("v"), py::arg("lam"), py::arg("kappa"), py::arg("v0"),
        law_doc("Velocity factor (eq. 17): F(V) = (1 + lam V^kappa) / (1 + lam V0^kappa), with V clamped at 0.",
                "v : float or array_like\n    Loading speed V [m/s].\n"
                "lam : float or array_like\n    Velocity-effect coefficient lambda [(m/s)^-kappa].\n"
                "kappa : float or array_like\n    Velocity-effect exponent [-].\n"
                "v0 : float or array_like\n    Quasi-static loading speed of the plate test [m/s], > 0.\n",
                "F [-]: 1 at V = V0.")
            .c_str());

  l.def("loading_pressure", py::vectorize([](double z, double k, double n, double factor) {
          return laws::loading_pressure(finite("z", z), finite("k", k), finite("n", n), finite("factor", factor));
        }),
        py::arg("z"), py::arg("k"), py::arg("n"), py::arg("factor") = 1.0,
        law_doc("Loading pressure of a plate (eq. 17): p = F k z^n, with z clamped at 0.",
                "z : float or array_like\n    Sinkage [m].\n"
                "k : float or array_like\n    Modulus kc/b + kphi (`size_effect`) [N/m^(n+2)].\n"
                "n : float or array_like\n    Exponent [-].\n"
                "factor : float or array_like, default 1\n    Velocity factor F (`velocity_factor`) [-].\n",
                "p [Pa].")
            .c_str());

  l.def("unloading_pressure", py::vectorize([](double z, double z_max, double p_max, double k2, double n2) {
          return laws::unloading_pressure(finite("z", z), finite("z_max", z_max), finite("p_max", p_max),
                                          finite("k2", k2), finite("n2", n2));
        }),
        py::arg("z"), py::arg("z_max"), py::arg("p_max"), py::arg("k2"), py::arg("n2"),
        law_doc("Unloading pressure of a plate (eq. 17): p = p_max - k2 (z_max - z)^n2, clamped at 0.",
                "z : float or array_like\n    Sinkage [m].\n"
                "z_max, p_max : float or array_like\n    The turning point where unloading began [m], [Pa].\n"
                "k2 : float or array_like\n    Unloading modulus kc2/b + kphi2 [N/m^(n2+2)].\n"
                "n2 : float or array_like\n    Unloading exponent [-].\n",
                "p [Pa].")
            .c_str());

  l.def("shear_fraction", py::vectorize([](double j, double a) {
          return laws::shear_fraction(finite("j", j), finite("a", a));
        }),
        py::arg("j"), py::arg("a"),
        law_doc("Fraction 1 - exp(-a j) of the shear strength mobilised at the displacement j (eq. 19).",
                "j : float or array_like\n    Shear displacement [m].\n"
                "a : float or array_like\n    Shear-deformation coefficient [1/m].\n",
                "The fraction [-].")
            .c_str());

  l.def("shear_stress", py::vectorize([](double j, double sigma, double ca, double tan_phi, double a) {
          return laws::shear_stress(finite("j", j), finite("sigma", sigma), finite("ca", ca),
                                    finite("tan_phi", tan_phi), finite("a", a));
        }),
        py::arg("j"), py::arg("sigma"), py::arg("ca"), py::arg("tan_phi"), py::arg("a"),
        law_doc("Janosi-Hanamoto shear stress (eq. 19): tau = (ca + sigma tan_phi)(1 - exp(-a j)).",
                "j : float or array_like\n    Shear displacement [m], >= 0.\n"
                "sigma : float or array_like\n    Normal stress [Pa].\n"
                "ca : float or array_like\n    Adhesion [Pa].\n"
                "tan_phi : float or array_like\n    Tangent of the friction angle [-].\n"
                "a : float or array_like\n    Shear-deformation coefficient [1/m].\n",
                "tau [Pa].")
            .c_str());

  l.def("slip_sinkage", py::vectorize([](double j, double p, double c0, double c1, double c2) {
          return laws::slip_sinkage(finite("j", j), finite("p", p), finite("c0", c0), finite("c1", c1),
                                    finite("c2", c2));
        }),
        py::arg("j"), py::arg("p"), py::arg("c0"), py::arg("c1"), py::arg("c2"),
        law_doc("Slip sinkage (eq. 23): s = c0 p^c1 j^c2, with p and j clamped at 0.",
                "j : float or array_like\n    Slip displacement [m].\n"
                "p : float or array_like\n    Normal pressure [Pa].\n"
                "c0 : float or array_like\n    Coefficient [m Pa^-c1 m^-c2] (`terrawheel.units.c0_from_paper`).\n"
                "c1, c2 : float or array_like\n    Pressure and slip exponents [-].\n",
                "s [m].")
            .c_str());
}

}  // namespace terrawheel::python
