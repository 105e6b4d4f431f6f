// SPDX-License-Identifier: MIT
#pragma once
/// \file sweep.hpp
/// Sweeps over slip (and batches of slip/load pairs) on several threads, with results identical to a serial run,
/// and the optimum slip (argmax E4) and the largest Td.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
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

/// Points are solved in fixed blocks of this many; each block starts from the rest state (Solver::reset()) and
/// continues from point to point. Because a block's result does not depend on which thread runs it, any thread
/// count gives the serial result. Callers that split a long sweep into chunks keep this property by cutting at
/// multiples of sweep_block.
constexpr std::size_t sweep_block = 16;

namespace detail {

/// Maximum of f on [a, b] by Brent's method (parabolic steps, golden section where they do not help); returns its
/// abscissa to about tol |x|. A smooth maximum takes 6-10 evaluations where golden section takes 60.
template <class F>
double brent_max(F&& f, double a, double b, double tol, int max_iterations = 60) {
  constexpr double cgold = 0.3819660112501051;
  double x = a + cgold * (b - a), w = x, v = x;
  double fx = -f(x), fw = fx, fv = fx;  // minimises -f
  double d = 0.0, e = 0.0;
  for (int it = 0; it < max_iterations; ++it) {
    const double xm = 0.5 * (a + b), tol1 = tol * std::abs(x) + 1e-15, tol2 = 2.0 * tol1;
    if (std::abs(x - xm) <= tol2 - 0.5 * (b - a)) break;
    bool golden = true;
    if (std::abs(e) > tol1 && std::isfinite(fx) && std::isfinite(fw) && std::isfinite(fv)) {
      const double r = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      if (std::abs(p) < std::abs(0.5 * q * e) && p > q * (a - x) && p < q * (b - x)) {
        e = d;
        d = p / q;
        if (x + d - a < tol2 || b - (x + d) < tol2) d = std::copysign(tol1, xm - x);
        golden = false;
      }
    }
    if (golden) {
      e = x >= xm ? a - x : b - x;
      d = cgold * e;
    }
    const double u = std::abs(d) >= tol1 ? x + d : x + std::copysign(tol1, d);
    const double fu = -f(u);
    if (fu <= fx) {
      (u >= x ? a : b) = x;
      v = w, fv = fw, w = x, fw = fx, x = u, fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw, w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  return x;
}


inline std::vector<Result> solve_blocks(const Problem& pb, const std::vector<double>& slips,
                                        const std::vector<double>* loads, int threads) {
  validate(pb.wheel);  // fail here, not inside a worker
  validate(pb.terrain);
  validate(pb.options);
  validate(pb.numerics);
  const std::size_t n = slips.size(), blocks = (n + sweep_block - 1) / sweep_block;
  std::vector<Result> out(n);
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto work = [&]() noexcept {
    try {
      Solver solver(pb.wheel, pb.terrain, pb.options, pb.numerics);
      for (std::size_t b; (b = next.fetch_add(1)) < blocks;) {
        solver.reset();
        for (std::size_t k = b * sweep_block; k < std::min(n, (b + 1) * sweep_block); ++k)
          out[k] = solver.try_solve(slips[k], loads ? (*loads)[k] : pb.wheel.load);
      }
    } catch (...) {  // e.g. std::bad_alloc building a Solver: stop all workers, report the first error
      next = blocks;
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  };
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)),
                                                     std::max<std::size_t>(blocks, 1));
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  try {
    for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
  } catch (...) {  // could not start a thread: the threads already running and this one do the work
  }
  work();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace detail

/// Solves every slip at the wheel's load, in sweep blocks on `threads` workers (1 = serial). Failed points keep
/// their status and NaN values.
inline std::vector<Result> solve_points(const Problem& pb, const std::vector<double>& slips, int threads = 1) {
  return detail::solve_blocks(pb, slips, nullptr, threads);
}

/// Solves independent (slip, load) pairs, e.g. all wheels of a fleet; same blocking as solve_points().
inline std::vector<Result> solve_batch(const Problem& pb, const std::vector<double>& slips,
                                       const std::vector<double>& loads, int threads = 1) {
  if (slips.size() != loads.size()) throw std::invalid_argument("solve_batch: slips and loads differ in length");
  return detail::solve_blocks(pb, slips, &loads, threads);
}

/// Maximum of value(Result) over the converged points of a sweep (in any order): the best point, refined by
/// golden-section search over slip between its neighbours in slip when both converged.
template <class Value>
Optimum find_maximum(const Problem& pb, const std::vector<Result>& points, Value value) {
  Optimum best;
  const std::size_t none = points.size();
  std::size_t k = none;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].converged() && (k == none || value(points[i]) > value(points[k]))) k = i;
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
  Solver solver(pb.wheel, pb.terrain, pb.options, pb.numerics);
  auto f = [&](double s) {
    const Result r = solver.try_solve(s);
    return r.converged() ? value(r) : -INFINITY;
  };
  const double s = detail::brent_max(f, points[left].slip, points[right].slip, 1e-9);
  const Result r = solver.try_solve(s);
  if (r.converged() && value(r) >= value(points[k])) best = {true, s, r.td, r.e4};
  return best;
}

/// Solves every slip and finds the optimum slip (argmax E4) and Td_max.
inline SweepResult sweep(const Problem& pb, const std::vector<double>& slips, int threads = 1) {
  SweepResult out;
  out.points = solve_points(pb, slips, threads);
  out.optimum = find_maximum(pb, out.points, [](const Result& r) { return r.e4; });
  out.td_max = find_maximum(pb, out.points, [](const Result& r) { return r.td; });
  return out;
}

}  // namespace terrawheel
