// SPDX-License-Identifier: MIT
// Result: one attribute per field of result_fields, the status and its reason, the warnings, the end of the
// branch, the sensitivities, to_dict and pickling.
#include <cmath>
#include <mutex>
#include <set>
#include <string>

#include "prelude.hpp"

namespace terrawheel::python {

namespace {

/// "Td [N]: effective driving force: ...": the docstring of a result field.
std::string field_doc(const ResultField& f) {
  return std::string(f.symbol) + " [" + f.unit + "]: " + f.description + ".";
}

/// A reason read back from a pickle, kept for the life of the process (Result::reason is a static string).
const char* interned(const std::string& text) {
  static std::mutex mutex;
  static std::set<std::string> strings;
  const std::lock_guard<std::mutex> lock(mutex);
  return strings.insert(text).first->c_str();
}

py::array_t<double> sensitivity_array(const Result& r) {
  py::array_t<double> a({py::ssize_t{output_count}, py::ssize_t{parameter_count}});
  auto v = a.mutable_unchecked<2>();
  for (int i = 0; i < output_count; ++i)
    for (int j = 0; j < parameter_count; ++j) v(i, j) = r.sensitivity[i][j];
  return a;
}

py::array_t<double> motion_sensitivity_array(const Result& r) {
  py::array_t<double> a({py::ssize_t{output_count}, py::ssize_t{motion_parameter_count}});
  auto v = a.mutable_unchecked<2>();
  for (int i = 0; i < output_count; ++i)
    for (int j = 0; j < motion_parameter_count; ++j) v(i, j) = r.motion_sensitivity[i][j];
  return a;
}

int index_of(const py::tuple& names, const std::string& name, const char* what) {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k].cast<std::string>() == name) return static_cast<int>(k);
  throw py::value_error(std::string(what) + " = '" + name + "' is invalid: must be one of " +
                        std::string(py::str(names)));
}

/// Pickle state: status, every scalar field, residual, counters, the end, the reason, warnings, sensitivities.
py::tuple result_state(const Result& r) {
  py::tuple values(result_fields.size());
  for (std::size_t k = 0; k < result_fields.size(); ++k) values[k] = r.*result_fields[k].member;
  return py::make_tuple(static_cast<int>(r.status), values, residual_tuple(r.residual), r.iterations, r.evaluations,
                        r.kinsol_flag, r.last_solved_slip, residual_tuple(r.end_state), std::string(r.reason),
                        r.warnings, sensitivity_array(r), motion_sensitivity_array(r), r.end_qd, r.end_s);
}

Result result_from_state(const py::tuple& state) {
  if (state.size() != 14) throw std::runtime_error("Result: invalid pickle state");
  Result r;
  r.status = static_cast<Status>(state[0].cast<int>());
  const auto values = state[1].cast<py::tuple>();
  for (std::size_t k = 0; k < result_fields.size(); ++k) r.*result_fields[k].member = values[k].cast<double>();
  r.residual = state[2].cast<std::array<double, 3>>();
  r.iterations = state[3].cast<int>();
  r.evaluations = state[4].cast<int>();
  r.kinsol_flag = state[5].cast<int>();
  r.last_solved_slip = state[6].cast<double>();
  r.end_state = state[7].cast<std::array<double, 3>>();
  r.reason = interned(state[8].cast<std::string>());
  r.warnings = state[9].cast<unsigned>();
  const auto d = state[10].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
  if (d.size() != output_count * parameter_count) throw std::runtime_error("Result: invalid pickle state");
  for (int i = 0; i < output_count; ++i)
    for (int j = 0; j < parameter_count; ++j) r.sensitivity[i][j] = d.data()[i * parameter_count + j];
  const auto dm = state[11].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
  if (dm.size() != output_count * motion_parameter_count) throw std::runtime_error("Result: invalid pickle state");
  for (int i = 0; i < output_count; ++i)
    for (int j = 0; j < motion_parameter_count; ++j)
      r.motion_sensitivity[i][j] = dm.data()[i * motion_parameter_count + j];
  r.end_qd = state[12].cast<double>();
  r.end_s = state[13].cast<double>();
  return r;
}

py::dict result_dict(const Result& r) {
  py::dict out;
  out["status"] = r.status;
  out["reason"] = r.reason;
  out["warnings"] = r.warnings;
  for (const auto& f : result_fields) out[f.name] = r.*f.member;
  out["residual"] = residual_tuple(r.residual);
  out["iterations"] = r.iterations;
  out["evaluations"] = r.evaluations;
  out["kinsol_flag"] = r.kinsol_flag;
  out["last_solved_slip"] = r.last_solved_slip;
  out["end_state"] = residual_tuple(r.end_state);
  out["end_qd"] = r.end_qd;
  out["end_s"] = r.end_s;
  return out;
}

std::string result_repr(const Result& r) {
  std::string out = "Result(status=" + std::string(py::str(py::cast(r.status).attr("name")));
  char buf[64];
  for (const auto& f : result_fields) {
    if (!r.converged() && f.member != &Result::slip && f.member != &Result::load &&
        f.member != &Result::peripheral_speed)
      continue;
    std::snprintf(buf, sizeof buf, ", %s=%.6g", f.name, r.*f.member);
    out += buf;
  }
  if (std::isfinite(r.last_solved_slip)) {
    std::snprintf(buf, sizeof buf, ", last_solved_slip=%.10g", r.last_solved_slip);
    out += buf;
  }
  return out + ")";
}

}  // namespace

void register_result(py::module_& m) {
  bind_enum<Status>(m, "enum.IntEnum");
  bind_enum<Domain>(m);
  bind_enum<Warning>(m, "enum.IntFlag");
  m.def("status_text", [](Status s) { return to_string(s); }, py::arg("status"),
        "A short description of a status.\n\nParameters\n----------\nstatus : Status\n\n"
        "Returns\n-------\nstr\n    For example 'converged' or 'traction limit'.\n");
  m.def("no_equilibrium", &no_equilibrium, py::arg("status"),
        "True for the statuses that say no equilibrium exists (an end of the branch, or no branch).");
  m.attr("min_entry_angle") = min_entry_angle;

  // result_fields as named tuples (name, unit, symbol, description); the same text documents each attribute
  const py::object field_type = py::module_::import("collections").attr("namedtuple")(
      "ResultField", py::make_tuple("name", "unit", "symbol", "description"));
  field_type.attr("__module__") = m.attr("__name__");
  m.attr("ResultField") = field_type;
  py::tuple fields(result_fields.size());
  std::string attributes;
  for (std::size_t k = 0; k < result_fields.size(); ++k) {
    const ResultField& f = result_fields[k];
    fields[k] = field_type(f.name, f.unit, f.symbol, f.description);
    attributes += std::string(f.name) + " : float\n    " + field_doc(f) + "\n";
  }
  m.attr("result_fields") = fields;
  const py::object diagnostic_type = py::module_::import("collections").attr("namedtuple")(
      "DiagnosticField", py::make_tuple("name", "unit", "description"));
  diagnostic_type.attr("__module__") = m.attr("__name__");
  m.attr("DiagnosticField") = diagnostic_type;
  py::tuple diagnostics(diagnostic_fields.size());
  for (std::size_t k = 0; k < diagnostic_fields.size(); ++k)
    diagnostics[k] = diagnostic_type(diagnostic_fields[k].name, diagnostic_fields[k].unit,
                                     diagnostic_fields[k].description);
  m.attr("diagnostic_fields") = diagnostics;
  py::tuple outputs(output_count), parameters(parameter_count);
  for (int i = 0; i < output_count; ++i) outputs[i] = output_name(static_cast<Output>(i));
  for (int j = 0; j < operating_parameter_count; ++j) parameters[j] = operating_parameter_names[j];
  for (int j = 0; j < terrain_constant_count; ++j)
    parameters[operating_parameter_count + j] = terrain_constant_names[j];
  m.attr("sensitivity_outputs") = outputs;
  m.attr("sensitivity_parameters") = parameters;
  py::tuple motion(motion_parameter_count);
  for (int j = 0; j < motion_parameter_count; ++j) motion[j] = motion_parameter_names[j];
  m.attr("motion_parameters") = motion;

  py::class_<Result> result(m, "Result",
                            ("The driven wheel at one operating point, in SI units; NaN values where the solve "
                             "failed.\n\nOne read-only float per entry of `result_fields`, plus `status`, `reason`,\n"
                             "`warnings`, `residual`, `iterations`, `evaluations`, `kinsol_flag`, `last_solved_slip`, "
                             "`end_state`,\n`sensitivity`, `derivative()` and `converged`.\n\nAttributes\n"
                             "----------\n" + attributes)
                                .c_str());
  for (const auto& f : result_fields)
    result.def_property_readonly(f.name, [member = f.member](const Result& r) { return r.*member; },
                                 field_doc(f).c_str());
  result.def_readonly("status", &Result::status, "Outcome of the solve.")
      .def_property_readonly("reason", [](const Result& r) { return std::string(r.reason); },
                             "Why the solve did not converge ('' when it did).")
      .def_property_readonly("warnings", [](const Result& r) { return py::cast(static_cast<Warning>(r.warnings)); },
                             "Warning flags of a converged result.")
      .def_property_readonly("residual", [](const Result& r) { return residual_tuple(r.residual); },
                             "Vertical force /W, exit condition /R, Td consistency /W.")
      .def_readonly("iterations", &Result::iterations, "Newton iterations, summed over all attempts.")
      .def_readonly("evaluations", &Result::evaluations, "Residual evaluations of this call.")
      .def_readonly("kinsol_flag", &Result::kinsol_flag, "KINSOL's return flag of the last attempt.")
      .def_readonly("last_solved_slip", &Result::last_solved_slip,
                    "Past the end of the branch: the slip where it ends (NaN if there is no branch).")
      .def_property_readonly("end_state", [](const Result& r) { return residual_tuple(r.end_state); },
                             "Past the end of the branch: (theta_f [rad], theta_r [rad], Td [N]) at the end.")
      .def_readonly("end_qd", &Result::end_qd,
                    "Past the end of the branch: Qd [N m] at the end (with end_state[2], the forces to saturate at).")
      .def_readonly("end_s", &Result::end_s, "Past the end of the branch: the sinkage s [m] at the end.")
      .def_property_readonly("sensitivity", &sensitivity_array,
                             "d(output)/d(parameter), shape (len(sensitivity_outputs), len(sensitivity_parameters)); "
                             "NaN unless requested.")
      .def_property_readonly("motion_sensitivity", &motion_sensitivity_array,
                             "d(output)/d(travel_speed, angular_velocity) of a solve_motion result, shape "
                             "(len(sensitivity_outputs), 2); NaN unless requested.")
      .def(
          "derivative",
          [](const Result& r, const std::string& output, const std::string& wrt) {
            const py::module_ core = py::module_::import("terrawheel._core");
            const int i = index_of(core.attr("sensitivity_outputs"), output, "output");
            double d = NAN;
            for (int j = 0; j < motion_parameter_count; ++j)
              if (wrt == motion_parameter_names[j]) d = r.motion_sensitivity[i][j];
            if (std::isnan(d) && wrt != motion_parameter_names[0] && wrt != motion_parameter_names[1])
              d = r.sensitivity[i][index_of(core.attr("sensitivity_parameters"), wrt, "wrt")];
            // a converged result has every derivative its call computed: a NaN one was not asked for
            if (r.converged() && std::isnan(d))
              throw py::value_error("d(" + output + ")/d(" + wrt + ") was not computed by this solve: request it "
                                    "with sensitivities=Sensitivities.OPERATING_POINT (slip, load, "
                                    "peripheral_speed) or Sensitivities.ALL (also the terrain constants); a "
                                    "solve_motion result has load, travel_speed and angular_velocity");
            return d;
          },
          py::arg("output"), py::arg("wrt"),
          "d(output)/d(wrt), e.g. derivative('td', 'slip') [N]; NaN where the solve did not converge.\n\n"
          "Parameters\n----------\noutput : str\n    One of `sensitivity_outputs`.\nwrt : str\n    One of "
          "`sensitivity_parameters` (slip, load, peripheral_speed, then the terrain constants), or of\n    "
          "`motion_parameters` (travel_speed, angular_velocity: a solve_motion result).\n\nReturns\n"
          "-------\nfloat\n    In SI units of the output per SI unit of the parameter.\n\nRaises\n------\n"
          "ValueError\n    For an unknown name, or a derivative the solve was not asked for (`sensitivities`).\n")
      .def_property_readonly("converged", &Result::converged, "True if an equilibrium was found.")
      .def("to_dict", &result_dict,
           "The result as a dict.\n\nReturns\n-------\ndict\n    'status', 'reason', 'warnings', every field of "
           "`result_fields`, 'residual',\n    'iterations', 'evaluations', 'kinsol_flag', 'last_solved_slip' and "
           "'end_state'.")
      .def("__repr__", &result_repr)
      .def(py::pickle(&result_state, &result_from_state));
}

}  // namespace terrawheel::python
