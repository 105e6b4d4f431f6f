// SPDX-License-Identifier: MIT
// Bekker-Wong soils (BekkerSoil, ReeceSoil), the Wong-Reece wheel on each form, its options and its Result.
#include <optional>
#include <thread>

#include <terrawheel/wong_reece.hpp>

#include "prelude.hpp"

namespace terrawheel::python {

template <>
struct Record<BekkerSoil> {
  static constexpr const char* name = "BekkerSoil";
  static constexpr bool required = true;
  static constexpr auto fields = std::make_tuple(
      quantity("n", &BekkerSoil::n, "-", "-", "Sinkage exponent n [-] (Chrono SCM: Bekker_n)."),
      quantity("kc", &BekkerSoil::kc, "N/m^(n+1)", "kN/m^(n+1)",
               "Cohesive modulus k_c [N/m^(n+1)] (Chrono SCM: Bekker_Kc)."),
      quantity("kphi", &BekkerSoil::kphi, "N/m^(n+2)", "kN/m^(n+2)",
               "Frictional modulus k_phi [N/m^(n+2)] (Chrono SCM: Bekker_Kphi)."),
      quantity("cohesion", &BekkerSoil::cohesion, "Pa", "kPa",
               "Mohr-Coulomb cohesion c [Pa] (Chrono SCM: Mohr_cohesion)."),
      quantity("friction_angle", &BekkerSoil::friction_angle, "rad", "deg",
               "Internal friction angle phi [rad] (Chrono SCM: Mohr_friction, in degrees there)."),
      quantity("shear_deformation_modulus", &BekkerSoil::shear_deformation_modulus, "m", "cm",
               "Janosi-Hanamoto shear deformation modulus K [m] (Chrono SCM: Janosi_shear)."));
  static constexpr const char* doc =
      "A Bekker-Wong soil: p = (kc/b + kphi) z^n, tau_max = c + sigma tan(phi), Janosi-Hanamoto K. SI units; "
      "every field is required and validated (docs/soils.md).";
};

template <>
struct Record<ReeceSoil> {
  static constexpr const char* name = "ReeceSoil";
  static constexpr bool required = true;
  static constexpr auto fields = std::make_tuple(
      quantity("n", &ReeceSoil::n, "-", "-", "Sinkage exponent n [-]."),
      quantity("k1", &ReeceSoil::k1, "Pa", "kPa", "Cohesive modulus k1 of p = (k1 + b k2)(z/b)^n [Pa]."),
      quantity("k2", &ReeceSoil::k2, "N/m^3", "kN/m^3", "Frictional modulus k2 [N/m^3]."),
      quantity("cohesion", &ReeceSoil::cohesion, "Pa", "kPa", "Mohr-Coulomb cohesion c [Pa]."),
      quantity("friction_angle", &ReeceSoil::friction_angle, "rad", "deg", "Internal friction angle phi [rad]."),
      quantity("shear_deformation_modulus", &ReeceSoil::shear_deformation_modulus, "m", "cm",
               "Janosi-Hanamoto shear deformation modulus K [m]."));
  static constexpr const char* doc =
      "A soil in Reece's form: p = (k1 + b k2)(z/b)^n, tau_max = c + sigma tan(phi), Janosi-Hanamoto K. SI units; "
      "every field is required and validated (docs/soils.md).";
};

template <>
struct Record<WongReeceOptions> {
  static constexpr const char* name = "WongReeceOptions";
  static constexpr bool required = false;
  static constexpr auto fields = std::make_tuple(
      field("c1", &WongReeceOptions::c1, "theta_m = (c1 + c2 i) theta_f: the constant part (Wong & Reece: 0.43)."),
      field("c2", &WongReeceOptions::c2, "The slip coefficient of theta_m (Wong & Reece: 0.32)."),
      field("rear_angle_ratio", &WongReeceOptions::rear_angle_ratio,
            "theta_r / theta_f: the rear contact behind the bottom-dead-centre (0: none)."),
      field("skid_transition", &WongReeceOptions::skid_transition, EnumTable<SkidTransition>::doc),
      field("quadrature_nodes", &WongReeceOptions::quadrature_nodes,
            "Gauss-Legendre nodes per smooth piece of every integral."));
  static constexpr const char* doc = "The choices of the Wong-Reece model (docs/wong_reece.md).";
};

namespace {

py::array_t<double> sensitivity_of(const WongReeceResult& r) {
  py::array_t<double> a({py::ssize_t{wong_reece_output_count}, py::ssize_t{wong_reece_parameter_count}});
  auto v = a.mutable_unchecked<2>();
  for (int i = 0; i < wong_reece_output_count; ++i)
    for (int j = 0; j < wong_reece_parameter_count; ++j) v(i, j) = r.sensitivity[i][j];
  return a;
}

/// Column arrays of a list of results: every field of wong_reece_fields, status, iterations, sensitivity.
py::dict arrays_of(const std::vector<WongReeceResult>& points, bool with_sensitivity) {
  const auto n = static_cast<py::ssize_t>(points.size());
  py::dict out;
  for (const auto& f : wong_reece_fields) {
    py::array_t<double> a(n);
    auto v = a.mutable_unchecked<1>();
    for (py::ssize_t k = 0; k < n; ++k) v(k) = points[k].*f.member;
    out[f.name] = a;
  }
  py::array_t<int> status(n), iterations(n);
  auto sv = status.mutable_unchecked<1>();
  auto iv = iterations.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < n; ++k) {
    sv(k) = static_cast<int>(points[k].status);
    iv(k) = points[k].iterations;
  }
  out["status"] = status;
  out["iterations"] = iterations;
  if (with_sensitivity) {
    py::array_t<double> d({n, py::ssize_t{wong_reece_output_count}, py::ssize_t{wong_reece_parameter_count}});
    auto dv = d.mutable_unchecked<3>();
    for (py::ssize_t k = 0; k < n; ++k)
      for (int i = 0; i < wong_reece_output_count; ++i)
        for (int j = 0; j < wong_reece_parameter_count; ++j) dv(k, i, j) = points[k].sensitivity[i][j];
    out["sensitivity"] = d;
  }
  return out;
}

template <class Model>
void bind_model(py::module_& m, const char* name, const char* const* constant_names) {
  py::tuple parameters(wong_reece_parameter_count);
  parameters[0] = "slip";
  parameters[1] = "load";
  for (int k = 0; k < soil_constant_count; ++k) parameters[2 + k] = constant_names[k];
  parameters[2 + soil_constant_count] = "c1";
  parameters[3 + soil_constant_count] = "c2";
  py::class_<Model> cls(m, name, "The Wong-Reece wheel on one soil form (use terrawheel.WongReece).");
  cls.def(py::init<const Wheel&, const typename Model::Soil&, const WongReeceOptions&>(), py::arg("wheel"),
          py::arg("soil"), py::arg("options") = WongReeceOptions{})
      .def_property_readonly("wheel", &Model::wheel)
      .def_property_readonly("soil", &Model::soil)
      .def_property_readonly("options", &Model::options)
      .def(
          "try_solve",
          [](const Model& model, double slip, std::optional<double> load, Sensitivities want) {
            return model.try_solve(slip, load.value_or(model.wheel().load), want);
          },
          py::arg("slip"), py::arg("load") = py::none(), py::arg("sensitivities") = Sensitivities::None)
      .def(
          "solve",
          [](const Model& model, double slip, std::optional<double> load, Sensitivities want) {
            return model.solve(slip, load.value_or(model.wheel().load), want);
          },
          py::arg("slip"), py::arg("load") = py::none(), py::arg("sensitivities") = Sensitivities::None)
      .def(
          "solve_batch",
          [](const Model& model, const std::vector<double>& slips, const std::vector<double>& loads, int threads,
             Sensitivities want) {
            if (slips.size() != loads.size())
              throw py::value_error("slips and loads must have the same length (" + std::to_string(slips.size()) +
                                    " and " + std::to_string(loads.size()) + ")");
            if (threads < 1)
              throw py::value_error("threads = " + std::to_string(threads) + " is invalid: must be >= 1");
            std::vector<WongReeceResult> points;
            {
              // Safe: the workers read only the C++ copies of the inputs and the const model.
              py::gil_scoped_release release;
              points = solve_batch(model, slips, loads, threads, want);
            }
            return arrays_of(points, want != Sensitivities::None);
          },
          py::arg("slips"), py::arg("loads"), py::arg("threads") = 1, py::arg("sensitivities") = Sensitivities::None);
  cls.attr("sensitivity_parameters") = parameters;
}

}  // namespace

void register_wong_reece(py::module_& m) {
  bind_record<BekkerSoil>(m);
  bind_record<ReeceSoil>(m);
  bind_enum<SkidTransition>(m);
  bind_record<WongReeceOptions>(m);

  py::tuple outputs(wong_reece_output_count), fields(wong_reece_fields.size());
  for (int i = 0; i < wong_reece_output_count; ++i) outputs[i] = wong_reece_output_names[i];
  m.attr("wong_reece_outputs") = outputs;
  const py::object field_type = m.attr("ResultField");
  std::string attributes;
  for (std::size_t k = 0; k < wong_reece_fields.size(); ++k) {
    const WongReeceField& f = wong_reece_fields[k];
    fields[k] = field_type(f.name, f.unit, f.name, f.description);
    attributes += std::string(f.name) + " : float\n    [" + f.unit + "] " + f.description + ".\n";
  }
  m.attr("wong_reece_fields") = fields;

  py::class_<WongReeceResult> result(
      m, "WongReeceResult",
      ("The Wong-Reece wheel at one slip and load, SI units; NaN values where the solve failed.\n\n"
       "Attributes\n----------\n" + attributes)
          .c_str());
  for (const auto& f : wong_reece_fields)
    result.def_property_readonly(f.name, [member = f.member](const WongReeceResult& r) { return r.*member; },
                                 (std::string("[") + f.unit + "] " + f.description + ".").c_str());
  result.def_readonly("status", &WongReeceResult::status, "Outcome of the solve.")
      .def_property_readonly("reason", [](const WongReeceResult& r) { return std::string(r.reason); },
                             "Why the solve did not converge ('' when it did).")
      .def_readonly("iterations", &WongReeceResult::iterations, "Evaluations of the vertical balance.")
      .def_property_readonly("converged", &WongReeceResult::converged, "True if the vertical balance was solved.")
      .def_property_readonly("sensitivity", &sensitivity_of,
                             "d(output)/d(parameter), shape (len(wong_reece_outputs), 10); NaN unless requested.")
      .def("__repr__", [](const WongReeceResult& r) {
        return "WongReeceResult(status=" + std::string(to_string(r.status)) + ", slip=" + std::to_string(r.slip) +
               ", td=" + std::to_string(r.td) + ", qd=" + std::to_string(r.qd) + ", theta_f=" +
               std::to_string(r.theta_f) + ", wheel_sinkage=" + std::to_string(r.wheel_sinkage) + ")";
      });

  bind_model<WongReeceBekker>(m, "WongReeceBekker", bekker_constant_names);
  bind_model<WongReeceReece>(m, "WongReeceReece", reece_constant_names);
}

}  // namespace terrawheel::python
