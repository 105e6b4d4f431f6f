// SPDX-License-Identifier: MIT
// Bekker-Wong soils (BekkerSoil, ReeceSoil), the Wong-Reece wheel on each form, its options and its Result.
#include <optional>
#include <thread>

#include <terrawheel/wong_reece.hpp>

#include "prelude.hpp"

namespace terrawheel::python {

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
