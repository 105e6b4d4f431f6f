// SPDX-License-Identifier: MIT
// Result, Solver, sweeps and batches.
#include <optional>
#include <thread>

#include "prelude.hpp"

namespace terrawheel::python {

namespace {

/// A Solver with the problem it was built from: the wheel's load stays the default of every call.
struct BoundSolver {
  BoundSolver(const Wheel& w, const Terrain& t, const ModelOptions& o, const NumericalOptions& n)
      : problem{w, t, o, n}, solver(w, t, o, n) {}
  Problem problem;
  Solver solver;

  double load_or_default(std::optional<double> load) const { return load.value_or(problem.wheel.load); }
};

py::tuple residual_tuple(const std::array<double, 3>& r) { return py::make_tuple(r[0], r[1], r[2]); }

/// Pickle state of a Result: status, every scalar field, residual, counters.
py::tuple result_state(const Result& r) {
  py::tuple values(result_fields.size());
  for (std::size_t k = 0; k < result_fields.size(); ++k) values[k] = r.*result_fields[k].member;
  return py::make_tuple(static_cast<int>(r.status), values, residual_tuple(r.residual), r.iterations, r.evaluations,
                        r.kinsol_flag, r.last_solved_slip);
}

Result result_from_state(const py::tuple& state) {
  if (state.size() != 7) throw std::runtime_error("Result: invalid pickle state");
  Result r;
  r.status = static_cast<Status>(state[0].cast<int>());
  const auto values = state[1].cast<py::tuple>();
  for (std::size_t k = 0; k < result_fields.size(); ++k) r.*result_fields[k].member = values[k].cast<double>();
  r.residual = state[2].cast<std::array<double, 3>>();
  r.iterations = state[3].cast<int>();
  r.evaluations = state[4].cast<int>();
  r.kinsol_flag = state[5].cast<int>();
  r.last_solved_slip = state[6].cast<double>();
  return r;
}

py::dict result_dict(const Result& r) {
  py::dict out;
  out["status"] = r.status;
  for (const auto& f : result_fields) out[f.name] = r.*f.member;
  out["residual"] = residual_tuple(r.residual);
  out["iterations"] = r.iterations;
  out["evaluations"] = r.evaluations;
  out["kinsol_flag"] = r.kinsol_flag;
  out["last_solved_slip"] = r.last_solved_slip;
  return out;
}

std::string result_repr(const Result& r) {
  std::string out = "Result(status=" + std::string(py::str(py::cast(r.status).attr("name")));
  char buf[64];
  for (const auto& f : result_fields) {
    if (!r.converged() && f.member != &Result::slip && f.member != &Result::load) continue;
    std::snprintf(buf, sizeof buf, ", %s=%.6g", f.name, r.*f.member);
    out += buf;
  }
  if (r.status == Status::NoEquilibrium) {
    std::snprintf(buf, sizeof buf, ", last_solved_slip=%.6g", r.last_solved_slip);
    out += buf;
  }
  return out + ")";
}

/// A 1-D array of finite doubles, or TypeError / ValueError saying what is wrong with `name`.
std::vector<double> finite_vector(const py::handle& values, const char* name) {
  using array = py::array_t<double, py::array::c_style | py::array::forcecast>;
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
  std::vector<double> out(a.data(), a.data() + a.size());
  for (std::size_t k = 0; k < out.size(); ++k)
    if (!std::isfinite(out[k]))
      throw py::value_error(std::string(name) + "[" + std::to_string(k) + "] = " + std::to_string(out[k]) +
                            " is not finite");
  return out;
}

int thread_count(std::optional<int> threads) {
  if (!threads) return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (*threads < 1) throw py::value_error("threads = " + std::to_string(*threads) + " is invalid: must be >= 1");
  return *threads;
}

/// Solves every point in chunks of whole sweep blocks (so the result is that of one call), reporting
/// progress(done, total) between chunks and letting Ctrl-C through.
std::vector<Result> solve_points(const Problem& pb, const std::vector<double>& slips, const std::vector<double>* loads,
                                 int threads, const py::object& progress) {
  const std::size_t n = slips.size(), chunk = sweep_block * 4 * static_cast<std::size_t>(threads);
  std::vector<Result> out;
  out.reserve(n);
  for (std::size_t begin = 0; begin < n; begin += chunk) {
    const std::size_t end = std::min(n, begin + chunk);
    const std::vector<double> s(slips.begin() + begin, slips.begin() + end);
    std::vector<double> l;
    if (loads) l.assign(loads->begin() + begin, loads->begin() + end);
    std::vector<Result> part;
    {
      // Safe: the workers read only the C++ copies above and build their own Solvers; no Python object is touched.
      py::gil_scoped_release release;
      part = loads ? terrawheel::solve_batch(pb, s, l, threads) : terrawheel::solve_points(pb, s, threads);
    }
    out.insert(out.end(), part.begin(), part.end());
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress.is_none()) progress(end, n);
  }
  return out;
}

/// Column arrays of a list of Results: every field of result_fields, status, counters, residual (n x 3).
py::dict result_arrays(const std::vector<Result>& points) {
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
  py::array_t<double> last(n), residual({n, py::ssize_t{3}});
  auto lv = last.mutable_unchecked<1>();
  auto rv = residual.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < n; ++k) {
    lv(k) = points[k].last_solved_slip;
    for (py::ssize_t j = 0; j < 3; ++j) rv(k, j) = points[k].residual[j];
  }
  out["last_solved_slip"] = last;
  out["residual"] = residual;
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

py::dict distribution(const BoundSolver& s, const Result& r, int points) {
  const Distribution d = s.solver.distribution(r, points);
  py::dict out;
  for (const auto& [name, member] : distribution_columns)
    out[name] = py::array_t<double>(static_cast<py::ssize_t>((d.*member).size()), (d.*member).data());
  return out;
}

py::dict evaluate(const BoundSolver& s, double slip, double theta_f, double theta_r, double td,
                  std::optional<double> load) {
  const Problem& pb = s.problem;
  Wheel w = pb.wheel;
  w.load = s.load_or_default(load);
  const QuadratureRule& rule = smoothed_gauss_legendre(pb.numerics.quadrature_nodes);
  const ContactForces f = evaluate_forces(w, pb.terrain, pb.options, rule, slip, theta_f, theta_r, td);
  py::dict out;
  out["domain"] = f.domain;
  for (const auto& [name, member] : force_columns) out[name] = f.*member;
  out["residual"] = residual_tuple(f.residual);
  return out;
}

py::dict sweep(const BoundSolver& s, const py::object& slips, std::optional<int> threads, const py::object& progress) {
  const std::vector<double> x = finite_vector(slips, "slips");
  const std::vector<Result> points = solve_points(s.problem, x, nullptr, thread_count(threads), progress);
  Optimum optimum, td_max;
  {
    py::gil_scoped_release release;  // safe: find_maximum reads C++ copies only and builds its own Solver
    optimum = find_maximum(s.problem, points, [](const Result& r) { return r.e4; });
    td_max = find_maximum(s.problem, points, [](const Result& r) { return r.td; });
  }
  py::dict out = result_arrays(points);
  out["optimum"] = optimum_tuple(optimum);
  out["td_max"] = optimum_tuple(td_max);
  return out;
}

py::dict solve_batch(const BoundSolver& s, const py::object& slips, const py::object& loads,
                     std::optional<int> threads, const py::object& progress) {
  const std::vector<double> x = finite_vector(slips, "slips"), w = finite_vector(loads, "loads");
  if (x.size() != w.size())
    throw py::value_error("slips and loads differ in length: " + std::to_string(x.size()) + " and " +
                          std::to_string(w.size()));
  return result_arrays(solve_points(s.problem, x, &w, thread_count(threads), progress));
}

}  // namespace

void register_solver(py::module_& m) {
  m.attr("default_slip_speed") = default_slip_speed;
  m.def("slip_ratio", &slip_ratio, py::arg("vehicle_speed"), py::arg("peripheral_speed"),
        py::arg("v_eps") = default_slip_speed,
        "Slip ratio i_d = 1 - V/(R omega) (eq. 2), defined for a simulator everywhere.\n\n"
        "Parameters\n----------\nvehicle_speed : float\n    V [m/s].\nperipheral_speed : float\n"
        "    R omega [m/s].\nv_eps : float, default default_slip_speed\n"
        "    Regularisation speed [m/s]: i_d = (R omega - V) / max(R omega, v_eps), so the slip is continuous "
        "and finite at rest.\n\nReturns\n-------\nfloat\n    i_d in [0, 1): 0 when R omega <= V (braking or "
        "free rolling, outside the driven-wheel model), capped just below 1.\n\n"
        "Raises\n------\nValueError\n    For a non-finite speed or a v_eps that is not finite and > 0.\n");
  py::native_enum<Status>(m, "Status", "enum.IntEnum", "Outcome of a solve.")
      .value("CONVERGED", Status::Converged, "an equilibrium was found")
      .value("NO_EQUILIBRIUM", Status::NoEquilibrium, "past the end (fold) of the equilibrium branch")
      .value("SINKS_PAST_RADIUS", Status::SinksPastRadius, "the wheel would sink to its axle")
      .value("SOLVER_FAILURE", Status::SolverFailure, "KINSOL failed (see Result.kinsol_flag)")
      .value("INVALID_INPUT", Status::InvalidInput, "slip outside [0, 1) or load not finite and > 0")
      .finalize();
  py::native_enum<Domain>(m, "Domain", "enum.Enum", "Where a trial state lies relative to the physical domain.")
      .value("INSIDE", Domain::Inside)
      .value("SINKS_PAST_RADIUS", Domain::SinksPastRadius, "entry angle at or beyond pi/2, or sinkage to the axle")
      .value("OUTSIDE", Domain::Outside, "any other impossible state")
      .finalize();
  m.def("status_text", [](Status s) { return to_string(s); }, py::arg("status"),
        "A short description of a status.\n\nParameters\n----------\nstatus : Status\n\n"
        "Returns\n-------\nstr\n    For example 'converged' or 'no equilibrium'.\n");

  py::tuple fields(result_fields.size());
  for (std::size_t k = 0; k < result_fields.size(); ++k)
    fields[k] = py::make_tuple(result_fields[k].name, result_fields[k].unit);
  m.attr("result_fields") = fields;

  py::class_<Result> result(m, "Result",
                            "The driven wheel at one slip ratio, in SI units; NaN values where the solve failed.\n\n"
                            "One read-only attribute per entry of `result_fields` (name, SI unit), plus `status`,\n"
                            "`residual`, `iterations`, `evaluations`, `kinsol_flag`, `last_solved_slip` and "
                            "`converged`.");
  for (const auto& f : result_fields)
    result.def_property_readonly(f.name, [member = f.member](const Result& r) { return r.*member; },
                                 (std::string("[") + f.unit + "]").c_str());
  result.def_readonly("status", &Result::status, "Outcome of the solve.")
      .def_property_readonly("residual", [](const Result& r) { return residual_tuple(r.residual); },
                             "Vertical force /W, exit condition /R, Td consistency /W.")
      .def_readonly("iterations", &Result::iterations, "Newton iterations, summed over all attempts.")
      .def_readonly("evaluations", &Result::evaluations, "Residual evaluations, Jacobian differences included.")
      .def_readonly("kinsol_flag", &Result::kinsol_flag, "KINSOL's return flag of the last attempt.")
      .def_readonly("last_solved_slip", &Result::last_solved_slip,
                    "For NO_EQUILIBRIUM: the largest slip of the continuation that solved.")
      .def_property_readonly("converged", &Result::converged, "True if an equilibrium was found.")
      .def("to_dict", &result_dict,
           "The result as a dict.\n\nReturns\n-------\ndict\n    'status', every field of `result_fields`, 'residual', "
           "'iterations',\n    'evaluations', 'kinsol_flag' and 'last_solved_slip'.")
      .def("__repr__", &result_repr)
      .def(py::pickle(&result_state, &result_from_state));

  py::class_<BoundSolver>(m, "Solver", R"(Solves the driven-wheel equilibrium for one wheel on one terrain.

Each solve starts from the previous solution of this Solver (continuation in slip). One Solver must be used
by one thread at a time; sweeps build their own solvers.

Parameters
----------
wheel : Wheel
terrain : Terrain
options : ModelOptions, optional
    Readings of the paper's ambiguities; the defaults of docs/model.md.
numerics : NumericalOptions, optional
    Quadrature and solver settings.

Raises
------
ValueError
    If any parameter is invalid.
)")
      .def(py::init<const Wheel&, const Terrain&, const ModelOptions&, const NumericalOptions&>(), py::arg("wheel"),
           py::arg("terrain"), py::arg("options") = ModelOptions{}, py::arg("numerics") = NumericalOptions{})
      .def_property_readonly("wheel", [](const BoundSolver& s) { return s.problem.wheel; }, "The wheel (a copy).")
      .def_property_readonly("terrain", [](const BoundSolver& s) { return s.problem.terrain; }, "The terrain (a copy).")
      .def_property_readonly("options", [](const BoundSolver& s) { return s.problem.options; }, "The model options.")
      .def_property_readonly("numerics", [](const BoundSolver& s) { return s.problem.numerics; }, "The numerics.")
      .def(
          "solve",
          [](BoundSolver& s, double slip, std::optional<double> load) {
            return s.solver.solve(slip, s.load_or_default(load));
          },
          py::arg("slip"), py::arg("load") = py::none(), R"(Equilibrium at one slip.

Parameters
----------
slip : float
    Slip ratio i_d in [0, 1).
load : float, optional
    Axle load W [N]; the wheel's load if omitted.

Returns
-------
Result

Raises
------
ValueError
    For a slip outside [0, 1) or a load that is not finite and > 0.
NoEquilibriumError
    Past the end of the equilibrium branch, or when the wheel would sink to its axle.
SolverError
    When the nonlinear solver fails otherwise.
)")
      .def(
          "try_solve",
          [](BoundSolver& s, double slip, std::optional<double> load) {
            return s.solver.try_solve(slip, s.load_or_default(load));
          },
          py::arg("slip"), py::arg("load") = py::none(), R"(As `solve`, but never raises: failures are in the status.

Parameters
----------
slip : float
    Slip ratio i_d.
load : float, optional
    Axle load W [N]; the wheel's load if omitted.

Returns
-------
Result
    With ``status`` CONVERGED, or the reason of the failure and NaN values.
)")
      .def("reset", [](BoundSolver& s) { s.solver.reset(); },
           "Forget the previous solution: the next solve starts from the rest state.")
      .def("distribution", &distribution, py::arg("result"), py::arg("points") = 101,
           R"(Stresses of a converged result along the rim.

Parameters
----------
result : Result
    A converged result of this solver's wheel and terrain.
points : int, default 101
    Number of angles, evenly spaced from -theta_r to theta_f, in [2, 1000000].

Returns
-------
dict of numpy.ndarray
    theta [rad], sigma, tau, p, q [Pa], delta [rad], d [m], jd [m], vp [m/s].

Raises
------
ValueError
    If the result did not converge or `points` is out of range.
)")
      .def("evaluate", &evaluate, py::arg("slip"), py::arg("theta_f"), py::arg("theta_r"), py::arg("td"),
           py::arg("load") = py::none(), R"(Forces and residuals at a trial state, for tests and diagnostics.

Parameters
----------
slip : float
    Slip ratio i_d.
theta_f, theta_r : float
    Entry and exit angles [rad].
td : float
    Effective driving force Td [N].
load : float, optional
    Axle load W [N]; the wheel's load if omitted.

Returns
-------
dict
    'domain' (Domain), 'load' (W from the stresses), 'torque', 'ground_slip', 'slip_sinkage', 's0', 'u0',
    'sinkage', 'compaction', 'ed0', 'ed', 'theta_ed', 'td_model' (SI) and 'residual' (3 floats).
)")
      .def("sweep", &sweep, py::arg("slips"), py::arg("threads") = py::none(), py::arg("progress") = py::none(),
           R"(Solve every slip at the wheel's load; failed points keep their status and NaN values.

Any thread count gives the serial result. (`terrawheel.Solver.sweep` wraps the arrays in a SweepResult.)

Parameters
----------
slips : array_like
    1-D array of finite slip ratios; a point outside [0, 1) gets the status INVALID_INPUT.
threads : int, optional
    Worker threads (1 = serial); all hardware threads if omitted.
progress : callable, optional
    Called as ``progress(done, total)`` after each chunk of points.

Returns
-------
dict
    One numpy array per name of `result_fields`, 'status' (Status codes), 'iterations', 'evaluations',
    'kinsol_flag', 'last_solved_slip', 'residual' (shape (n, 3)), and 'optimum', 'td_max': (slip, td, e4) at
    the maximum of E4 and of Td, or None.

Raises
------
TypeError, ValueError
    If `slips` is not a 1-D array of finite numbers.
)")
      .def("solve_batch", &solve_batch, py::arg("slips"), py::arg("loads"), py::arg("threads") = py::none(),
           py::arg("progress") = py::none(), R"(Solve independent (slip, load) pairs, e.g. all wheels of a fleet.

Parameters
----------
slips, loads : array_like
    1-D arrays of equal length of finite slip ratios and axle loads [N]; a slip outside [0, 1) or a load
    <= 0 gets the status INVALID_INPUT.
threads : int, optional
    Worker threads (1 = serial); all hardware threads if omitted.
progress : callable, optional
    Called as ``progress(done, total)`` after each chunk of points.

Returns
-------
dict
    As `sweep`, without 'optimum' and 'td_max'.

Raises
------
TypeError, ValueError
    If an input is not a 1-D array of finite numbers or the lengths differ.
)")
      .def("__repr__", [](const BoundSolver& s) {
        return "Solver(wheel=" + std::string(py::repr(py::cast(s.problem.wheel))) +
               ", terrain=" + std::string(py::repr(py::cast(s.problem.terrain))) +
               ", options=" + std::string(py::repr(py::cast(s.problem.options))) +
               ", numerics=" + std::string(py::repr(py::cast(s.problem.numerics))) + ")";
      });
}

}  // namespace terrawheel::python
