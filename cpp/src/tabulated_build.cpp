// SPDX-License-Identifier: MIT
// Building a TabulatedWheel (tabulated_wheel.hpp): the ends of the branch over the box, the slip nodes, the
// samples and their Chebyshev coefficients, on the library's thread pool; compiled once into the library.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "terrawheel/sweep.hpp"
#include "terrawheel/tabulated_wheel.hpp"

namespace terrawheel {

namespace {

/// Runs work(solver, column) for every column on `threads` workers of the library's pool, worker k with its own
/// Solver on columns k, k + workers, ... (the same columns on the same Solver whatever runs them); rethrows the
/// first error.
template <class Work>
void parallel(const Problem& pb, int columns, int threads, Work&& work) {
  const int workers = std::clamp(threads, 1, std::max(columns, 1));
  auto run = [&](int worker) {
    Solver solver(pb);
    for (int c = worker; c < columns; c += workers) work(solver, c);
  };
  detail::run_workers(workers, run);
}

}  // namespace

TabulatedWheel TabulatedWheel::build(const Problem& problem, const TableBox& box, const TableResolution& resolution,
                                     int threads) {
  validate(problem);
  check(box, resolution);
  detail::require(threads >= 1 && threads <= 1024, "threads", threads, "an integer in [1, 1024]");
  TabulatedWheel t;
  t.problem_ = problem;
  t.box_ = box;
  t.resolution_ = resolution;
  t.set_axes();
  for (Half& h : t.halves_)
    if (h.tabulated()) t.build_half(h, threads);
  return t;
}

void TabulatedWheel::build_half(Half& h, int threads) {
  const int columns = w_.count() * v_.count();
  auto load_of = [&](int c) { return w_.value(c / v_.count()); };
  auto speed_of = [&](int c) { return v_.value(c % v_.count()); };
  std::vector<double> ends(static_cast<std::size_t>(columns));  // |slip| of the end
  std::vector<Status> kinds(static_cast<std::size_t>(columns));
  parallel(problem_, columns, threads, [&](Solver& solver, int c) {
    const Result r = solver.try_solve(far_slip(h), load_of(c), speed_of(c));
    if (r.converged()) {
      kinds[c] = Status::Converged, ends[c] = INFINITY;
    } else {
      if (!no_equilibrium(r.status) || !std::isfinite(r.last_solved_slip)) throw_if_failed(r);
      kinds[c] = r.status, ends[c] = h.sign * r.last_solved_slip;
    }
  });
  const int low = static_cast<int>(std::min_element(ends.begin(), ends.end()) - ends.begin());
  h.end = Status::Converged;
  if (ends[low] <= h.limit) {  // the end bounds the slip somewhere: tabulate every point up to its end
    h.end = kinds[low];
    const bool driving = h.sign > 0.0;
    for (int c = 0; c < columns; ++c) {
      if (kinds[c] == h.end) continue;
      const char* other = kinds[c] != Status::Converged ? to_string(kinds[c])
                          : driving                    ? "no end before slip 1"
                                                       : "no end before the locked wheel";
      char buf[480];
      std::snprintf(buf, sizeof buf,
                    "TabulatedWheel: the equilibrium branch ends differently within the box (%s at slip %.6g, "
                    "load %g N, speed %g m/s; %s at load %g N, speed %g m/s), and its end jumps between them. "
                    "Take a smaller box, or box.%s %s %.6g, the end nearest slip 0",
                    to_string(h.end), h.sign * ends[low], load_of(low), speed_of(low), other, load_of(c),
                    speed_of(c), driving ? "slip_max" : "slip_min", driving ? "below" : "above",
                    h.sign * ends[low]);
      throw std::invalid_argument(buf);
    }
  }
  h.fold = h.end == Status::Fold;
  h.top.resize(static_cast<std::size_t>(columns));
  for (int c = 0; c < columns; ++c) h.top[c] = h.end == Status::Converged ? h.limit : ends[c];

  // slip nodes from the curvature of the branch at the box's corners and centre
  make_nodes(h, threads, load_of, speed_of);
  const int nz = static_cast<int>(h.z.size());
  std::vector<double> values(static_cast<std::size_t>(columns) * nz * fields2);  // [m][column][field]
  parallel(problem_, columns, threads, [&](Solver& solver, int c) {
    h.top[c] = branch_top(h, solver, load_of(c), speed_of(c));
    for (int m = 0; m < nz; ++m)
      sample(h, solver, load_of(c), speed_of(c), h.top[c], h.z[m],
             &values[(static_cast<std::size_t>(m) * columns + c) * fields2]);
  });
  set_top(h);
  h.coef = panel_coefficients(values.data(), nz, fields2);
}

double TabulatedWheel::branch_top(const Half& h, Solver& solver, double load, double speed) const {
  if (h.end == Status::Converged) return h.limit;
  const Result r = solver.try_solve(far_slip(h), load, speed);
  if (r.status != h.end || !std::isfinite(r.last_solved_slip)) throw_if_failed(r);
  return h.sign * r.last_solved_slip;
}

void TabulatedWheel::sample(const Half& h, Solver& solver, double load, double speed, double top, double z,
                            double* v) const {
  const double m = std::min(h.u_of_z(z) * top, 1.0);  // a fine sample's last z may round past the locked wheel
  const Result r = solver.try_solve(h.sign * m, load, speed, Sensitivities::OperatingParameters);
  throw_if_failed(r);
  const double dslip_dz = h.sign * top * h.du_dz(z);
  auto slope = [&](Output o) { return r.derivative(o, 0); };
  const double value[fields] = {r.td, r.qd, r.s, r.wheel_sinkage};
  const double d[fields] = {slope(Output::Td), slope(Output::Qd), slope(Output::S),
                            problem_.wheel.radius * std::sin(r.theta_f) * slope(Output::ThetaF) +
                                slope(Output::Ss)};  // s0 = R (1 - cos theta_f), eq. 12
  for (int q = 0; q < fields; ++q) {
    v[q] = value[q];
    v[q + fields] = z == 0.0 ? 0.0 : d[q] * dslip_dz;  // at z = 0 unused (the first interval is not Hermite),
  }                                                    // and infinite when c2 < 1
}

template <class LoadOf, class SpeedOf>
void TabulatedWheel::make_nodes(Half& hf, int threads, LoadOf load_of, SpeedOf speed_of) {
  const int n = resolution_.slip_intervals, fine = 4 * (n - 2);
  const double zg = 2.0 / n;
  const double last =
      hf.end == Status::Converged ? 1.0 : hf.z_of_u(1.0 - (hf.fold ? fold_margin : end_margin));
  std::vector<double>& nodes = hf.z;
  nodes.assign(1, 0.0);
  std::vector<double> graded;
  for (double g = zg / grading_ratio; g > first_node; g /= grading_ratio) graded.push_back(g);
  nodes.insert(nodes.end(), graded.rbegin(), graded.rend());
  // probe columns: the corners and the centre of the box
  const int gw = w_.count(), gv = v_.count();
  std::vector<int> probes;
  for (int j : {0, gw / 2, gw - 1})
    for (int k : {0, gv / 2, gv - 1}) {
      const bool corner_or_centre = (j == gw / 2) == (k == gv / 2);
      const int c = j * gv + k;
      if (corner_or_centre && std::find(probes.begin(), probes.end(), c) == probes.end()) probes.push_back(c);
    }
  const double h = (last - zg) / fine;
  std::vector<double> samples(probes.size() * (fine + 1) * fields2);
  parallel(problem_, static_cast<int>(probes.size()), threads, [&](Solver& solver, int p) {
    const int c = probes[p];
    const double top = branch_top(hf, solver, load_of(c), speed_of(c));
    for (int k = 0; k <= fine; ++k)
      sample(hf, solver, load_of(c), speed_of(c), top, zg + h * k, &samples[(p * (fine + 1) + k) * fields2]);
  });
  // third derivative of the Hermite cubic on each fine interval, per probe and field over its scale
  std::vector<double> density(static_cast<std::size_t>(fine), 0.0);
  for (std::size_t p = 0; p < probes.size(); ++p) {
    const double W = load_of(probes[p]), R = problem_.wheel.radius, scale[fields] = {W, W * R, R, R};
    for (int q = 0; q < fields; ++q) {
      std::vector<double> c3(static_cast<std::size_t>(fine));
      for (int k = 0; k < fine; ++k) {
        const double* a = &samples[(p * (fine + 1) + k) * fields2];
        const double* b = a + fields2;
        c3[k] = (6.0 * (a[q + fields] + b[q + fields]) / (h * h) - 12.0 * (b[q] - a[q]) / (h * h * h)) / scale[q];
      }
      for (int k = 0; k < fine; ++k) {
        const double f4 = std::abs(c3[std::min(k + 1, fine - 1)] - c3[std::max(k - 1, 0)]) /
                          (h * (std::min(k + 1, fine - 1) - std::max(k - 1, 0)));
        density[k] = std::max(density[k], std::pow(f4, 0.25));
      }
    }
  }
  // a floor keeps the intervals of flat parts from growing without bound
  double total = 0.0;
  for (double d : density) total += d;
  const double floor = 0.25 * total / fine;
  std::vector<double> cumulative(static_cast<std::size_t>(fine) + 1, 0.0);
  for (int k = 0; k < fine; ++k) cumulative[k + 1] = cumulative[k] + std::max(density[k], floor);
  const int intervals = n - 2;
  nodes.push_back(zg);
  for (int i = 1; i < intervals; ++i) {
    const double target = cumulative[fine] * i / intervals;
    const int k = static_cast<int>(std::upper_bound(cumulative.begin(), cumulative.end(), target) -
                                   cumulative.begin()) - 1;
    const double frac = (target - cumulative[k]) / (cumulative[k + 1] - cumulative[k]);
    nodes.push_back(zg + h * (k + frac));
  }
  nodes.push_back(last);
}

void TabulatedWheel::set_top(Half& h) const {
  const std::vector<double> c = panel_coefficients(h.top.data(), 1, 1);  // [panel][a][b]
  const int nw = w_.nodes, nv = v_.nodes, row = top_row();
  h.top_coef.assign(static_cast<std::size_t>(panels()) * nv * row, 0.0);
  for (int p = 0; p < panels(); ++p)
    for (int a = 0; a < nw; ++a)
      for (int b = 0; b < nv; ++b)
        h.top_coef[(static_cast<std::size_t>(p) * nv + b) * row + a] =
            c[(static_cast<std::size_t>(p) * nw + a) * nv + b];
}

std::vector<double> TabulatedWheel::panel_coefficients(const double* values, int layers, int width) const {
  auto transform = [](const Axis& axis) {  // M[a][j]: coefficient a from the panel's point j
    const int n = axis.nodes;
    std::vector<double> M(static_cast<std::size_t>(n) * n, 1.0);
    if (n == 1) return M;
    for (int a = 0; a < n; ++a)
      for (int j = 0; j < n; ++j) {
        const double w = (j == 0 || j == n - 1 ? 0.5 : 1.0) * (a == 0 || a == n - 1 ? 0.5 : 1.0);
        M[a * n + j] = 2.0 / (n - 1) * w * std::cos(a * std::acos(axis.point(j)));
      }
    return M;
  };
  const std::vector<double> A = transform(w_), B = transform(v_);
  const int nw = w_.nodes, nv = v_.nodes, gv = v_.count(), columns = w_.count() * gv;
  std::vector<double> out(static_cast<std::size_t>(panels()) * layers * cells() * width, 0.0);
  for (int pw = 0; pw < w_.panels; ++pw)
    for (int pv = 0; pv < v_.panels; ++pv)
      for (int m = 0; m < layers; ++m) {
        double* o = &out[((static_cast<std::size_t>(pw) * v_.panels + pv) * layers + m) * cells() * width];
        for (int a = 0; a < nw; ++a)
          for (int b = 0; b < nv; ++b)
            for (int j = 0; j < nw; ++j)
              for (int k = 0; k < nv; ++k) {
                const int column = (pw * (nw - 1) + j) * gv + pv * (nv - 1) + k;
                const double* in = &values[(static_cast<std::size_t>(m) * columns + column) * width];
                for (int q = 0; q < width; ++q) o[(a * nv + b) * width + q] += A[a * nw + j] * B[b * nv + k] * in[q];
              }
      }
  return out;
}

}  // namespace terrawheel
