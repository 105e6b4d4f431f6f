// SPDX-License-Identifier: MIT
#pragma once
/// \file sweep.hpp
/// Sweeps over slip (and batches of slip/load pairs) on several threads, with results identical to a serial run,
/// and the optimum slip (argmax E4) and the largest Td.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <thread>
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

/// What a sweep needs to build one Solver per thread.
struct Problem {
  Wheel wheel;
  Terrain terrain;
  ModelOptions options{};
  NumericalOptions numerics{};
};

namespace detail {

/// Points are solved in fixed blocks; each block starts from the rest state and continues from point to point.
/// Because a block's result does not depend on which thread runs it, any thread count gives the serial result.
constexpr std::size_t sweep_block = 16;

inline std::vector<Result> solve_blocks(const Problem& pb, const std::vector<double>& slips,
                                        const std::vector<double>* loads, int threads) {
  validate(pb.wheel);  // fail here, not inside a worker
  validate(pb.terrain);
  validate(pb.options);
  validate(pb.numerics);
  const std::size_t n = slips.size(), blocks = (n + sweep_block - 1) / sweep_block;
  std::vector<Result> out(n);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    Solver solver(pb.wheel, pb.terrain, pb.options, pb.numerics);
    for (std::size_t b; (b = next.fetch_add(1)) < blocks;) {
      solver.reset();
      for (std::size_t k = b * sweep_block; k < std::min(n, (b + 1) * sweep_block); ++k)
        out[k] = solver.try_solve(slips[k], loads ? (*loads)[k] : pb.wheel.load);
    }
  };
  const int workers = static_cast<int>(std::min<std::size_t>(std::max(threads, 1), std::max<std::size_t>(blocks, 1)));
  std::vector<std::thread> pool;
  std::exception_ptr error;
  for (int t = 1; t < workers; ++t) pool.emplace_back([&] {
    try { work(); } catch (...) { error = std::current_exception(); }
  });
  work();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return out;
}

/// Golden-section refinement of the maximum of `value` over slip near grid index k.
template <class Value>
Optimum refine(const Problem& pb, const std::vector<double>& slips, const std::vector<Result>& pts, Value value) {
  Optimum best;
  std::size_t k = pts.size();
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (pts[i].converged() && (k == pts.size() || value(pts[i]) > value(pts[k]))) k = i;
  if (k == pts.size()) return best;
  best = {true, pts[k].slip, pts[k].td, pts[k].e4};
  const bool left = k > 0 && pts[k - 1].converged(), right = k + 1 < pts.size() && pts[k + 1].converged();
  if (!left || !right) return best;  // a maximum at the end of the solved range stays a grid value
  Solver solver(pb.wheel, pb.terrain, pb.options, pb.numerics);
  auto f = [&](double s) {
    const Result r = solver.try_solve(s);
    return r.converged() ? value(r) : -INFINITY;
  };
  const double s = golden_max(f, slips[k - 1], slips[k + 1], 60);
  const Result r = solver.try_solve(s);
  if (r.converged() && value(r) >= value(pts[k])) best = {true, s, r.td, r.e4};
  return best;
}

}  // namespace detail

/// Solves every slip; failed points keep their status and NaN values. `threads` workers (1 = serial).
inline SweepResult sweep(const Problem& pb, const std::vector<double>& slips, int threads = 1) {
  SweepResult out;
  out.points = detail::solve_blocks(pb, slips, nullptr, threads);
  out.optimum = detail::refine(pb, slips, out.points, [](const Result& r) { return r.e4; });
  out.td_max = detail::refine(pb, slips, out.points, [](const Result& r) { return r.td; });
  return out;
}

/// Solves independent (slip, load) pairs, e.g. all wheels of a fleet; same blocking as sweep().
inline std::vector<Result> solve_batch(const Problem& pb, const std::vector<double>& slips,
                                       const std::vector<double>& loads, int threads = 1) {
  if (slips.size() != loads.size()) throw std::invalid_argument("solve_batch: slips and loads differ in length");
  return detail::solve_blocks(pb, slips, &loads, threads);
}

}  // namespace terrawheel
