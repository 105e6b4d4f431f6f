// SPDX-License-Identifier: MIT
#pragma once
/// \file sweep.hpp
/// Sweeps over slip, batches of operating points and batches of cases (each with its own problem) on several
/// threads, with results identical to a serial run, and the optimum slip (argmax E4) and the largest Td.

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "terrawheel/solver.hpp"

namespace terrawheel {

/// A maximum along slip, refined between the grid points around the best one.
struct Optimum {
  bool found = false;
  double slip = NAN;  ///< i_d at the maximum [-]
  double td = NAN;    ///< Td there [N]
  double e4 = NAN;    ///< E4 there [W]
};

/// Results of a sweep, in the order of the slips given.
struct SweepResult {
  std::vector<Result> points;
  Optimum optimum;  ///< argmax of E4 (the paper's optimum slip; Td_opt = optimum.td)
  Optimum td_max;   ///< argmax of Td
};

/// Points are handed to the threads in fixed blocks of this many. Every point of a sweep over slip is solved from
/// the branch, followed once before the blocks are shared out; every block of a batch starts from a new Solver
/// state (Solver::reset()). Either way a block's results do not depend on which thread runs it, so any thread
/// count gives the serial result, bit for bit.
constexpr std::size_t sweep_block = 16;

/// Solves every slip at the wheel's load and peripheral speed on `threads` workers (1 = serial). The branch is
/// followed once up to the largest slip; then every point is solved from it. Failed points keep their status.
std::vector<Result> solve_points(const Problem& pb, const std::vector<double>& slips, int threads = 1,
                                        Sensitivities want = Sensitivities::None);

/// Solves independent operating points, e.g. all wheels of a fleet at their slips, loads and peripheral speeds;
/// each block of sweep_block points starts from a reset Solver and goes from point to point.
std::vector<Result> solve_batch(const Problem& pb, const std::vector<OperatingPoint>& ops, int threads = 1,
                                Sensitivities want = Sensitivities::None);

/// One case of a batch of cases: the index of its problem (wheel, terrain, options, numerics) in the batch's list
/// of problems, and its operating point. The problem's wheel load and peripheral speed are not used: the point's
/// are.
struct Case {
  std::size_t problem = 0;
  OperatingPoint point{};
};

/// Reason of a case whose problem is invalid (validate(Problem) names the field).
inline constexpr const char* invalid_problem_reason = "the wheel, terrain or options of the case are invalid";

/// Solves cases that each have their own problem and operating point, e.g. the draws of a Monte Carlo ensemble or
/// the points of a parameter study, on `threads` workers. Each case is the state of the equilibrium branch of its
/// problem followed in slip from rest (as a new Solver gives it); consecutive cases of one problem share a Solver
/// within a block of sweep_block cases, and every block starts from new Solvers, so the results do not depend on
/// the thread count, nor on how the cases are split into calls at multiples of sweep_block. A case whose problem
/// is invalid is Status::InvalidInput (invalid_problem_reason), as is an invalid operating point; the other cases
/// are solved. Throws std::out_of_range for a problem index past the list.
std::vector<Result> solve_cases(const std::vector<Problem>& problems, const std::vector<Case>& cases,
                                int threads = 1, Sensitivities want = Sensitivities::None);

/// The columns of a batch of cases given as a table, in this order: the operating point (slip, load,
/// peripheral_speed: operating_parameter_names), the wheel's geometry (radius, width), the terrain constants
/// (terrain_constant_names).
inline constexpr std::size_t case_column_count = operating_parameter_count + 2 + terrain_constant_count;
inline constexpr std::array<const char*, case_column_count> case_column_names = [] {
  std::array<const char*, case_column_count> names{};
  std::size_t k = 0;
  for (const char* name : operating_parameter_names) names[k++] = name;
  names[k++] = "radius";
  names[k++] = "width";
  for (const char* name : terrain_constant_names) names[k++] = name;
  return names;
}();

/// The problems and cases of a batch given as columns.
struct CaseBatch {
  std::vector<Problem> problems;
  std::vector<Case> cases;
};

/// Cases from named columns (names of case_column_names, in any order, each at most once): case k is `base` with
/// the given wheel and terrain columns set to their row k, at the row's slip and its load and peripheral speed
/// (the base wheel's where not given). Consecutive rows whose given wheel and terrain values are the same bit for
/// bit share one problem, so that solve_cases follows one branch for them. Throws std::invalid_argument for an
/// unknown or repeated column, no slip column, or columns of different lengths, naming the column.
CaseBatch cases_from_columns(const Problem& base,
                             const std::vector<std::pair<std::string, std::vector<double>>>& columns);

/// Solves independent (slip, load) pairs at the wheel's peripheral speed.
std::vector<Result> solve_batch(const Problem& pb, const std::vector<double>& slips,
                                const std::vector<double>& loads, int threads = 1);

/// Maximum of the output y over the converged points of a sweep (in any order): the best point, refined between
/// its neighbours in slip (when both converged) to the root of dy/d(slip), exact from the sensitivities, by the
/// Illinois method. `solver` is a Solver of the sweep's problem; one that has followed the branch over the sweep
/// starts every solve from it. The root of the slope is met to 1e-10 in slip: a search on the values alone ends
/// where their rounding (the solver tolerance) hides the maximum, near the square root of it.
Optimum find_maximum(Solver& solver, const std::vector<Result>& points, Output y);

/// Solves every slip and finds the optimum slip (argmax E4) and Td_max.
SweepResult sweep(const Problem& pb, const std::vector<double>& slips, int threads = 1,
                         Sensitivities want = Sensitivities::None);

namespace detail {

/// The library's thread pool (the sweeps, TabulatedWheel::build): runs work(context, k) for every k in [0, workers),
/// k = 0 on the calling thread and every other k on a thread of its own, or on the calling thread after its own
/// where a thread cannot be started. Every thread is joined before it returns; then the first exception a work
/// threw is rethrown.
void run_workers(int workers, void (*work)(void* context, int k), void* context);

/// run_workers with work(k) a callable.
template <class Work>
void run_workers(int workers, Work& work) {
  run_workers(workers, [](void* context, int k) { (*static_cast<Work*>(context))(k); }, &work);
}

}  // namespace detail

}  // namespace terrawheel
