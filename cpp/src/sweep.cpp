// SPDX-License-Identifier: MIT
// Sweeps, batches and cases on several threads (sweep.hpp), compiled once into the library.

#include "terrawheel/sweep.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "engine.hpp"

namespace terrawheel {

namespace detail {
namespace {

/// Runs work(state, begin, end) for every block [begin, end) of n points on `threads` workers, each with the state
/// make_state() builds for it before its first block.
template <class MakeState, class Work>
void for_blocks_with(std::size_t n, int threads, MakeState&& make_state, Work&& work) {
  const std::size_t blocks = (n + sweep_block - 1) / sweep_block;
  std::atomic<std::size_t> next{0};
  auto run = [&](int) {
    try {
      std::size_t b = next.fetch_add(1);
      if (b >= blocks) return;
      auto state = make_state();
      for (; b < blocks; b = next.fetch_add(1)) work(state, b * sweep_block, std::min(n, (b + 1) * sweep_block));
    } catch (...) {  // e.g. std::bad_alloc building a Solver: the other workers stop at their next block
      next = blocks;
      throw;
    }
  };
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)),
                                                     std::max<std::size_t>(blocks, 1));
  run_workers(static_cast<int>(workers), run);
}

/// Runs work(solver, begin, end) for every block of n points on `threads` workers, each with its own Solver.
template <class Work>
void for_blocks(const Problem& pb, std::size_t n, int threads, Work&& work) {
  for_blocks_with(
      n, threads, [&] { return std::make_unique<Solver>(pb); },
      [&](std::unique_ptr<Solver>& solver, std::size_t begin, std::size_t end) { work(*solver, begin, end); });
}

/// solve_points on `lead`, a Solver of pb: it follows the branch once up to the largest slip and down to the
/// smallest (or to their ends), then every point is solved from that branch. Where that continuation fails
/// (SolverFailure, WorkLimit) every point is solved as a new Solver solves it: where a stalled continuation stops
/// depends on the slip it was asked for, so the followed part of the branch answers only for itself.
std::vector<Result> solve_points_with(Solver& lead, const std::vector<double>& slips, int threads,
                                             Sensitivities want) {
  const Problem& pb = lead.problem();
  std::vector<OperatingPoint> ops(slips.size());
  double top = NAN, bottom = NAN;  // the largest slip >= +0 and the smallest <= -0 (the two halves of the branch)
  for (std::size_t k = 0; k < slips.size(); ++k) {
    ops[k] = {slips[k], pb.wheel.load, pb.wheel.peripheral_speed};
    if (!(slips[k] >= -1.0 && slips[k] < 1.0)) continue;
    if (std::signbit(slips[k])) bottom = std::isnan(bottom) ? slips[k] : std::min(bottom, slips[k]);
    else top = std::isnan(top) ? slips[k] : std::max(top, slips[k]);
  }
  std::vector<Result> out(slips.size());
  if (std::isnan(top) && std::isnan(bottom)) {  // no valid slip: every point is invalid input
    for (std::size_t k = 0; k < ops.size(); ++k) out[k] = lead.try_solve(ops[k]);
    return out;
  }
  // follows the branch to the largest and the smallest slip, or to their ends
  bool followed = true;
  for (double extreme : {top, bottom}) {
    if (std::isnan(extreme)) continue;
    const Status reached = lead.try_solve(extreme).status;
    followed = followed && reached != Status::SolverFailure && reached != Status::WorkLimit;
  }
  const detail::Branches branch = engine_of(lead).branch();
  for_blocks(pb, ops.size(), threads, [&](Solver& solver, std::size_t begin, std::size_t end) {
    if (!followed) {
      for (std::size_t k = begin; k < end; ++k) {
        solver.reset();
        out[k] = solver.try_solve(ops[k], want);
      }
      return;
    }
    engine::Solver& e = engine_of(solver);
    e.seed(branch);
    const std::vector<Result> r = engine::detail_solve_on_branch(e, ops, begin, end, want);
    std::copy(r.begin(), r.end(), out.begin() + static_cast<std::ptrdiff_t>(begin));
  });
  return out;
}

}  // namespace

void run_workers(int workers, void (*work)(void* context, int k), void* context) {
  std::mutex error_mutex;
  std::exception_ptr error;
  auto run = [&](int k) noexcept {
    try {
      work(context, k);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  int started = 1;  // workers 1 .. started-1 run on threads of their own
  try {
    pool.reserve(static_cast<std::size_t>(std::max(workers - 1, 0)));
    for (; started < workers; ++started) pool.emplace_back(run, started);
  } catch (...) {  // a thread could not be started (or its slot allocated): this thread does the rest
  }
  run(0);
  for (int k = started; k < workers; ++k) run(k);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace detail

std::vector<Result> solve_points(const Problem& pb, const std::vector<double>& slips, int threads,
                                 Sensitivities want) {
  Solver lead(pb);  // validates pb: fails here, not inside a worker
  return detail::solve_points_with(lead, slips, threads, want);
}

std::vector<Result> solve_batch(const Problem& pb, const std::vector<OperatingPoint>& ops, int threads,
                                Sensitivities want) {
  validate(pb);
  std::vector<Result> out(ops.size());
  detail::for_blocks(pb, ops.size(), threads, [&](Solver& solver, std::size_t begin, std::size_t end) {
    solver.reset();
    for (std::size_t k = begin; k < end; ++k) out[k] = solver.try_solve(ops[k], want);
  });
  return out;
}

std::vector<Result> solve_cases(const std::vector<Problem>& problems, const std::vector<Case>& cases,
                                int threads, Sensitivities want) {
  std::vector<char> valid(problems.size());
  for (std::size_t p = 0; p < problems.size(); ++p) {
    try {
      validate(problems[p]);
      valid[p] = 1;
    } catch (const std::invalid_argument&) {
      valid[p] = 0;
    }
  }
  for (const Case& c : cases)
    if (c.problem >= problems.size())
      throw std::out_of_range("solve_cases: problem index " + std::to_string(c.problem) + " of a case is past the " +
                              std::to_string(problems.size()) + " problems");
  std::vector<Result> out(cases.size());
  struct State {
    std::unique_ptr<Solver> solver;
    std::size_t problem = 0;
  };
  detail::for_blocks_with(
      cases.size(), threads, [] { return State{}; },
      [&](State& state, std::size_t begin, std::size_t end) {
        state.solver.reset();  // every block starts from new Solvers
        for (std::size_t k = begin; k < end; ++k) {
          const Case& c = cases[k];
          if (!valid[c.problem]) {
            Result r;
            r.status = Status::InvalidInput;
            r.reason = invalid_problem_reason;
            r.slip = c.point.slip;
            r.load = c.point.load;
            r.peripheral_speed = c.point.speed;
            out[k] = r;
            continue;
          }
          if (!state.solver || state.problem != c.problem) {
            state.solver = std::make_unique<Solver>(problems[c.problem]);
            state.problem = c.problem;
          }
          out[k] = state.solver->try_solve(c.point, want);
        }
      });
  return out;
}

namespace {
/// The wheel fields a case may set, in the order of case_column_names (its load and peripheral speed are the
/// operating point's).
constexpr double Wheel::*case_wheel_members[] = {&Wheel::radius, &Wheel::width};
constexpr std::size_t wheel_column = operating_parameter_count,
                      terrain_column = wheel_column + std::size(case_wheel_members);
static_assert(terrain_column + terrain_constant_count == case_column_count);
}  // namespace

CaseBatch cases_from_columns(const Problem& base,
                             const std::vector<std::pair<std::string, std::vector<double>>>& columns) {
  std::array<const std::vector<double>*, case_column_count> column{};  // null: not given
  std::size_t n = 0;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const std::string& name = columns[c].first;  // not a structured binding: C++17 lambdas cannot capture one
    const std::vector<double>& values = columns[c].second;
    const auto found = std::find_if(case_column_names.begin(), case_column_names.end(),
                                    [&](const char* known) { return name == known; });
    if (found == case_column_names.end()) {
      std::string known;
      for (const char* k : case_column_names) known += (known.empty() ? "'" : ", '") + std::string(k) + "'";
      throw std::invalid_argument("cases: unknown column '" + name + "' (known: " + known + ")");
    }
    const auto j = static_cast<std::size_t>(found - case_column_names.begin());
    if (column[j]) throw std::invalid_argument("cases: the column '" + name + "' is given twice");
    if (c > 0 && values.size() != n)
      throw std::invalid_argument("cases: column '" + name + "' has " + std::to_string(values.size()) +
                                  " rows, the columns before it " + std::to_string(n));
    column[j] = &values;
    n = values.size();
  }
  if (!column[0]) throw std::invalid_argument("cases: the column 'slip' is required");
  auto value = [&](std::size_t j, std::size_t k) { return (*column[j])[k]; };
  CaseBatch batch;
  batch.cases.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    bool same = k > 0;
    for (std::size_t j = wheel_column; same && j < case_column_count; ++j)
      same = !column[j] || std::memcmp(&(*column[j])[k], &(*column[j])[k - 1], sizeof(double)) == 0;
    if (!same) {
      Problem pb = base;
      for (std::size_t j = 0; j < std::size(case_wheel_members); ++j)
        if (column[wheel_column + j]) pb.wheel.*case_wheel_members[j] = value(wheel_column + j, k);
      for (int j = 0; j < terrain_constant_count; ++j)
        if (column[terrain_column + j]) pb.terrain.*terrain_constants<double>[j] = value(terrain_column + j, k);
      batch.problems.push_back(pb);
    }
    batch.cases[k] = {batch.problems.size() - 1,
                      {value(0, k), column[1] ? value(1, k) : base.wheel.load,
                       column[2] ? value(2, k) : base.wheel.peripheral_speed}};
  }
  return batch;
}

std::vector<Result> solve_batch(const Problem& pb, const std::vector<double>& slips,
                                const std::vector<double>& loads, int threads) {
  if (slips.size() != loads.size()) throw std::invalid_argument("solve_batch: slips and loads differ in length");
  std::vector<OperatingPoint> ops(slips.size());
  for (std::size_t k = 0; k < ops.size(); ++k) ops[k] = {slips[k], loads[k], pb.wheel.peripheral_speed};
  return solve_batch(pb, ops, threads);
}

Optimum find_maximum(Solver& solver, const std::vector<Result>& points, Output y) {
  const auto member = output_members[static_cast<int>(y)].member;
  Optimum best;
  const std::size_t none = points.size();
  std::size_t k = none;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].converged() && (k == none || points[i].*member > points[k].*member)) k = i;
  if (k == none) return best;
  best = {true, points[k].slip, points[k].td, points[k].e4};
  std::size_t left = none, right = none;  // nearest slips below and above, whatever their status
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double s = points[i].slip;
    if (s < points[k].slip && (left == none || s > points[left].slip)) left = i;
    if (s > points[k].slip && (right == none || s < points[right].slip)) right = i;
  }
  if (left == none || right == none || !points[left].converged() || !points[right].converged())
    return best;  // a maximum at the end of the solved range stays a grid value
  Result at;
  bool solved = true;
  auto slope = [&](double s) {
    at = solver.try_solve(s, Sensitivities::OperatingParameters);
    solved = solved && at.converged();
    return at.converged() ? at.derivative(y, 0) : 0.0;
  };
  const double a = points[left].slip, b = points[right].slip, ga = slope(a), gb = slope(b);
  if (!solved || !(ga > 0.0) || !(gb < 0.0)) return best;  // no stationary point between: the grid value
  const double s = detail::illinois(slope, a, b, ga, gb, 1e-10);
  if (at.slip != s) slope(s);
  if (solved && at.*member >= points[k].*member) best = {true, s, at.td, at.e4};
  return best;
}

SweepResult sweep(const Problem& pb, const std::vector<double>& slips, int threads,
                         Sensitivities want) {
  SweepResult out;
  Solver lead(pb);
  out.points = detail::solve_points_with(lead, slips, threads, want);
  out.optimum = find_maximum(lead, out.points, Output::E4);
  out.td_max = find_maximum(lead, out.points, Output::Td);
  return out;
}

}  // namespace terrawheel
