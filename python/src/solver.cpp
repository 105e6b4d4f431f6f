// SPDX-License-Identifier: MIT
// The core Solver, its sweeps and batches.
#include <optional>
#include <thread>

#include "prelude.hpp"

namespace terrawheel::python {

namespace {

/// A 1-D array of doubles, or TypeError / ValueError saying what is wrong with `name`. NaN and inf pass: the
/// solver marks such a point as invalid input and solves the others.
std::vector<double> double_vector(const py::handle& values, const char* name) {
  using array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  if (values.is_none()) throw py::type_error(std::string(name) + " must be an array of numbers, not None");
  const py::array raw = py::array::ensure(values);  // the values' own dtype, before the cast to double
  if (raw && std::string("cUSMmV").find(raw.dtype().kind()) != std::string::npos)
    throw py::type_error(std::string(name) + " must be an array of numbers, not of dtype " +
                         std::string(py::str(raw.dtype())));
  const array a = array::ensure(values);
  if (!a)
    throw py::type_error(std::string(name) + " must be an array of numbers, not " +
                         std::string(py::str(py::type::handle_of(values).attr("__name__"))));
  if (a.ndim() != 1) {
    std::string shape;
    for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
    throw py::value_error(std::string(name) + " must be a 1-D array, got shape (" + shape + ")");
  }
  return std::vector<double>(a.data(), a.data() + a.size());
}

/// The results of n points solved by solve_part(begin, end) in chunks of whole sweep blocks (so the result is that
/// of one call), reporting progress(done, total) between chunks and letting Ctrl-C through. solve_part must touch
/// no Python object: it runs without the GIL.
template <class SolvePart>
std::vector<Result> solve_chunked(std::size_t n, int threads, const py::object& progress, SolvePart&& solve_part) {
  const std::size_t chunk = sweep_block * 4 * static_cast<std::size_t>(threads);
  std::vector<Result> out;
  out.reserve(n);
  for (std::size_t begin = 0; begin < n; begin += chunk) {
    const std::size_t end = std::min(n, begin + chunk);
    std::vector<Result> part;
    {
      py::gil_scoped_release release;  // safe: solve_part reads C++ copies only; the workers build their own Solvers
      part = solve_part(begin, end);
    }
    out.insert(out.end(), part.begin(), part.end());
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress.is_none()) progress(end, n);
  }
  return out;
}

/// Column arrays of a list of Results: every field of result_fields, status, counters, residual (n x 3).
py::dict result_arrays(const std::vector<Result>& points, bool with_sensitivity) {
  const auto n = static_cast<py::ssize_t>(points.size());
  py::dict out;
  for (const auto& f : result_fields) {
    py::array_t<double> a(n);
    auto v = a.mutable_unchecked<1>();
    for (py::ssize_t k = 0; k < n; ++k) v(k) = points[k].*f.member;
    out[f.name] = a;
  }
  auto ints = [&](auto get) {
    py::array_t<int> a(n);
    auto v = a.mutable_unchecked<1>();
    for (py::ssize_t k = 0; k < n; ++k) v(k) = get(points[k]);
    return a;
  };
  out["status"] = ints([](const Result& r) { return static_cast<int>(r.status); });
  out["iterations"] = ints([](const Result& r) { return r.iterations; });
  out["evaluations"] = ints([](const Result& r) { return r.evaluations; });
  out["kinsol_flag"] = ints([](const Result& r) { return r.kinsol_flag; });
  out["warnings"] = ints([](const Result& r) { return static_cast<int>(r.warnings); });
  py::array_t<double> last(n), residual({n, py::ssize_t{3}});
  auto lv = last.mutable_unchecked<1>();
  auto rv = residual.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < n; ++k) {
    lv(k) = points[k].last_solved_slip;
    for (py::ssize_t j = 0; j < 3; ++j) rv(k, j) = points[k].residual[j];
  }
  out["last_solved_slip"] = last;
  out["residual"] = residual;
  if (with_sensitivity) {
    py::array_t<double> d({n, py::ssize_t{output_count}, py::ssize_t{parameter_count}});
    auto dv = d.mutable_unchecked<3>();
    for (py::ssize_t k = 0; k < n; ++k)
      for (int i = 0; i < output_count; ++i)
        for (int j = 0; j < parameter_count; ++j) dv(k, i, j) = points[k].sensitivity[i][j];
    out["sensitivity"] = d;
  }
  return out;
}

py::object optimum_tuple(const Optimum& o) {
  return o.found ? py::object(py::make_tuple(o.slip, o.td, o.e4)) : py::object(py::none());
}

/// The columns of a Distribution and of ContactForces, as returned to Python.
constexpr std::pair<const char*, std::vector<double> Distribution::*> distribution_columns[] = {
    {"theta", &Distribution::theta}, {"sigma", &Distribution::sigma}, {"tau", &Distribution::tau},
    {"p", &Distribution::p},         {"q", &Distribution::q},         {"delta", &Distribution::delta},
    {"d", &Distribution::d},         {"jd", &Distribution::jd},       {"vp", &Distribution::vp}};
constexpr std::pair<const char*, double ContactForces::*> force_columns[] = {
    {"load", &ContactForces::load},       {"torque", &ContactForces::torque},
    {"ground_slip", &ContactForces::ground_slip}, {"slip_sinkage", &ContactForces::slip_sinkage},
    {"s0", &ContactForces::s0},           {"u0", &ContactForces::u0},
    {"sinkage", &ContactForces::sinkage}, {"compaction", &ContactForces::compaction},
    {"ed0", &ContactForces::ed0},         {"ed", &ContactForces::ed},
    {"theta_ed", &ContactForces::theta_ed}, {"td_model", &ContactForces::td_model}};

py::dict distribution(const Solver& s, const Result& r, int points) {
  const Distribution d = s.distribution(r, points);
  py::dict out;
  for (const auto& [name, member] : distribution_columns)
    out[name] = py::array_t<double>(static_cast<py::ssize_t>((d.*member).size()), (d.*member).data());
  return out;
}

OperatingPoint operating_point(const Solver& s, double slip, std::optional<double> load,
                               std::optional<double> speed) {
  return {slip, load.value_or(s.wheel().load), speed.value_or(s.wheel().peripheral_speed)};
}

py::dict evaluate(const Solver& s, double slip, double theta_f, double theta_r, double td, std::optional<double> load,
                  std::optional<double> speed) {
  const ContactForces f = s.evaluate(operating_point(s, slip, load, speed), theta_f, theta_r, td);
  py::dict out;
  out["domain"] = f.domain;
  for (const auto& [name, member] : force_columns) out[name] = f.*member;
  out["residual"] = residual_tuple(f.residual);
  return out;
}

py::dict sweep(const Solver& s, const py::object& slips, std::optional<int> threads, Sensitivities want,
               const py::object& progress) {
  if (slips.is_none()) throw py::type_error("slips must be an array of numbers, not None");
  const std::vector<double> x = double_vector(slips, "slips");
  SweepResult r;
  {
    py::gil_scoped_release release;  // safe: the workers read only C++ copies and build their own Solvers
    r = terrawheel::sweep(s.problem(), x, thread_count(threads), want);
  }
  if (!progress.is_none()) progress(x.size(), x.size());
  py::dict out = result_arrays(r.points, want != Sensitivities::None);
  out["optimum"] = optimum_tuple(r.optimum);
  out["td_max"] = optimum_tuple(r.td_max);
  return out;
}

py::dict solve_batch(const Solver& s, const py::object& slips, const py::object& loads, const py::object& speeds,
                     std::optional<int> threads, Sensitivities want, const py::object& progress) {
  const std::vector<double> x = double_vector(slips, "slips"), w = double_vector(loads, "loads");
  std::vector<double> v = speeds.is_none() ? std::vector<double>(x.size(), s.wheel().peripheral_speed)
                                           : double_vector(speeds, "peripheral_speeds");
  if (x.size() != w.size() || x.size() != v.size())
    throw py::value_error("slips, loads and peripheral_speeds differ in length: " + std::to_string(x.size()) + ", " +
                          std::to_string(w.size()) + " and " + std::to_string(v.size()));
  std::vector<OperatingPoint> ops(x.size());
  for (std::size_t k = 0; k < ops.size(); ++k) ops[k] = {x[k], w[k], v[k]};
  const Problem& pb = s.problem();
  const int workers = thread_count(threads);
  const std::vector<Result> out = solve_chunked(ops.size(), workers, progress, [&](std::size_t begin, std::size_t end) {
    return terrawheel::solve_batch(pb, {ops.begin() + begin, ops.begin() + end}, workers, want);
  });
  return result_arrays(out, want != Sensitivities::None);
}

/// Names of the columns of a batch of cases: the operating point, the wheel's geometry, the terrain constants.
py::tuple case_columns() {
  py::list names;
  for (const char* name : case_column_names) names.append(name);
  return py::tuple(names);
}

/// Cases from columns (cases_from_columns), solved in chunks (solve_chunked).
py::dict solve_cases(const Wheel& wheel, const Terrain& terrain, const ModelOptions& options,
                     const NumericalOptions& numerics, const py::dict& columns, std::optional<int> threads,
                     Sensitivities want, const py::object& progress) {
  std::vector<std::pair<std::string, std::vector<double>>> named;
  for (auto item : columns) {
    const std::string name = py::str(item.first);
    named.emplace_back(name, double_vector(item.second, ("cases['" + name + "']").c_str()));
  }
  const CaseBatch batch = cases_from_columns({wheel, terrain, options, numerics}, named);
  const int workers = thread_count(threads);
  const std::vector<Result> out =
      solve_chunked(batch.cases.size(), workers, progress, [&](std::size_t begin, std::size_t end) {
        return terrawheel::solve_cases(batch.problems, {batch.cases.begin() + begin, batch.cases.begin() + end},
                                       workers, want);
      });
  return result_arrays(out, want != Sensitivities::None);
}

}  // namespace

void register_solver(py::module_& m) {
  m.attr("default_low_speed") = default_low_speed;
  m.def("slip_ratio", &slip_ratio, py::arg("travel_speed"), py::arg("peripheral_speed"),
        "Signed slip ratio sgn(V + R omega) (R omega - V) / max(|V|, |R omega|), never clamped.\n\n"
        "Parameters\n----------\ntravel_speed : float\n    V [m/s].\nperipheral_speed : float\n"
        "    R omega [m/s].\n\nReturns\n-------\nfloat\n    Driving: 1 - V/(R omega) (eq. 2) in (0, 1]; braking: "
        "the skid R omega/V - 1 in [-1, 0);\n    reversing: the mirrored motion's; 0 at rest (V = omega = 0, the "
        "static state); |i| > 1 for\n    speeds of opposite signs (outside the model).\n\n"
        "Raises\n------\nValueError\n    For a speed that is not finite (NaN or infinite).\n");
  bind_enum<Sensitivities>(m);
  m.attr("sweep_block") = sweep_block;
  m.attr("case_columns") = case_columns();
  m.def("solve_cases", &solve_cases, py::arg("wheel"), py::arg("terrain"), py::arg("options"), py::arg("numerics"),
        py::arg("columns"), py::arg("threads") = py::none(), py::arg("sensitivities") = Sensitivities::None,
        py::arg("progress") = py::none(),
        "Solve a batch of cases, each the base problem with its own columns (terrawheel.cases.solve_cases documents "
        "it).");

  // The core Solver: terrawheel.Solver (solver.py) documents and wraps each method once.
  py::class_<Solver>(m, "Solver")
      .def(py::init<const Wheel&, const Terrain&, const ModelOptions&, const NumericalOptions&>(), py::arg("wheel"),
           py::arg("terrain"), py::arg("options") = ModelOptions{}, py::arg("numerics") = NumericalOptions{})
      .def_property_readonly("wheel", [](const Solver& s) { return s.wheel(); })
      .def_property_readonly("terrain", [](const Solver& s) { return s.terrain(); })
      .def_property_readonly("options", [](const Solver& s) { return s.options(); })
      .def_property_readonly("numerics", [](const Solver& s) { return s.numerics(); })
      .def(
          "solve",
          [](Solver& s, double slip, std::optional<double> load, std::optional<double> speed, Sensitivities want) {
            const OperatingPoint op = operating_point(s, slip, load, speed);
            Result r;
            {
              py::gil_scoped_release release;  // safe: doubles in, a Result out; the Solver has its own mutex
              r = s.try_solve(op, want);
            }
            throw_if_failed(r);
            return r;
          },
          py::arg("slip"), py::arg("load") = py::none(), py::arg("peripheral_speed") = py::none(),
          py::arg("sensitivities") = Sensitivities::None)
      .def(
          "try_solve",
          [](Solver& s, double slip, std::optional<double> load, std::optional<double> speed, Sensitivities want) {
            const OperatingPoint op = operating_point(s, slip, load, speed);
            py::gil_scoped_release release;  // safe: doubles in, a Result out; the Solver has its own mutex
            return s.try_solve(op, want);
          },
          py::arg("slip"), py::arg("load") = py::none(), py::arg("peripheral_speed") = py::none(),
          py::arg("sensitivities") = Sensitivities::None)
      .def(
          "try_solve_motion",
          [](Solver& s, double v, double omega, std::optional<double> load, Sensitivities want, double low_speed) {
            const double w = load.value_or(s.wheel().load);
            py::gil_scoped_release release;  // safe: doubles in, a Result out; the Solver has its own mutex
            return s.try_solve_motion(v, omega, w, want, low_speed);
          },
          py::arg("travel_speed"), py::arg("angular_velocity"), py::arg("load") = py::none(),
          py::arg("sensitivities") = Sensitivities::None, py::arg("low_speed") = default_low_speed)
      .def(
          "solve_motion",
          [](Solver& s, double v, double omega, std::optional<double> load, Sensitivities want, double low_speed) {
            const double w = load.value_or(s.wheel().load);
            Result r;
            {
              py::gil_scoped_release release;  // safe: doubles in, a Result out; the Solver has its own mutex
              r = s.try_solve_motion(v, omega, w, want, low_speed);
            }
            if (r.status == Status::InvalidInput) throw py::value_error(r.reason);
            throw_if_failed(r);
            return r;
          },
          py::arg("travel_speed"), py::arg("angular_velocity"), py::arg("load") = py::none(),
          py::arg("sensitivities") = Sensitivities::None, py::arg("low_speed") = default_low_speed)
      .def(
          "try_solve_towed",
          [](Solver& s, std::optional<double> v, std::optional<double> load, Sensitivities want) {
            const double speed = v.value_or(s.wheel().peripheral_speed), w = load.value_or(s.wheel().load);
            py::gil_scoped_release release;  // safe: doubles in, a Result out; the Solver has its own mutex
            return s.try_solve_towed(speed, w, want);
          },
          py::arg("travel_speed") = py::none(), py::arg("load") = py::none(),
          py::arg("sensitivities") = Sensitivities::None)
      .def(
          "solve_towed",
          [](Solver& s, std::optional<double> v, std::optional<double> load, Sensitivities want) {
            const double speed = v.value_or(s.wheel().peripheral_speed), w = load.value_or(s.wheel().load);
            Result r;
            {
              py::gil_scoped_release release;  // safe: doubles in, a Result out; the Solver has its own mutex
              r = s.try_solve_towed(speed, w, want);
            }
            if (r.status == Status::InvalidInput && !(speed > 0.0 && w > 0.0)) throw py::value_error(r.reason);
            throw_if_failed(r);
            return r;
          },
          py::arg("travel_speed") = py::none(), py::arg("load") = py::none(),
          py::arg("sensitivities") = Sensitivities::None)
      .def(
          "static_state",
          [](const Solver& s, std::optional<double> load, Sensitivities want) {
            const Result r = s.static_state(load.value_or(s.wheel().load), want);
            if (r.status == Status::InvalidInput) throw py::value_error(r.reason);
            throw_if_failed(r);
            return r;
          },
          py::arg("load") = py::none(), py::arg("sensitivities") = Sensitivities::None)
      .def("reset", &Solver::reset)
      .def("distribution", &distribution, py::arg("result"), py::arg("points") = 101)
      .def("evaluate", &evaluate, py::arg("slip"), py::arg("theta_f"), py::arg("theta_r"), py::arg("td"),
           py::arg("load") = py::none(), py::arg("peripheral_speed") = py::none())
      .def("sweep", &sweep, py::arg("slips"), py::arg("threads") = py::none(),
           py::arg("sensitivities") = Sensitivities::None, py::arg("progress") = py::none())
      .def("solve_batch", &solve_batch, py::arg("slips"), py::arg("loads"), py::arg("peripheral_speeds") = py::none(),
           py::arg("threads") = py::none(), py::arg("sensitivities") = Sensitivities::None,
           py::arg("progress") = py::none());
}

}  // namespace terrawheel::python
