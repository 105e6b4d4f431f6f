// SPDX-License-Identifier: MIT
// Evaluating a TabulatedWheel (tabulated_wheel.hpp): the place of (load, speed) in its Chebyshev panels, the slip
// interval, the contraction of the coefficients and the Hermite step in slip; one point and batches of points on
// the library's thread pool, compiled once into the library.
//
// The contraction is nearly all of the work (16 fields x 3 outputs from load_nodes x speed_nodes cells), written as
// loops over the fields that the compiler turns into vector instructions. On x86-64 the kernel is compiled twice,
// for the baseline (SSE2) and for AVX2, and the table picks the wider one once, where the processor has it. Both
// do the same operations in the same order on each field (no fused multiply-add: AVX2 alone is asked for), so
// their answers are the same bit for bit.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>

#include "terrawheel/sweep.hpp"
#include "terrawheel/tabulated_wheel.hpp"

#if defined(__GNUC__) || defined(__clang__)
#define TERRAWHEEL_TABLE_INLINE [[gnu::always_inline]] inline
#else
#define TERRAWHEEL_TABLE_INLINE inline
#endif
#ifndef TERRAWHEEL_TABLE_AVX2  // -DTERRAWHEEL_TABLE_AVX2=0: the baseline kernel alone
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define TERRAWHEEL_TABLE_AVX2 1
#else
#define TERRAWHEEL_TABLE_AVX2 0
#endif
#endif

namespace terrawheel {
namespace detail {

struct TableKernel {
  using T = TabulatedWheel;
  static constexpr int fields = T::fields, fields2 = T::fields2, max_nodes = T::max_nodes;

  /// Where (load, speed) is: its panel, dx/dW and dy/dV, T_a(x), T_a'(x), T_b(y), T_b'(y).
  struct Place {
    int panel;
    double dx, dy;
    double tx[max_nodes], dtx[max_nodes], ty[max_nodes], dty[max_nodes];
  };

  /// Four fields in a vector (GCC's and clang's vector extension: the baseline build does each in two halves).
  typedef double vec4 __attribute__((vector_size(32)));
  /// Four doubles from memory aligned to 8 bytes only (memcpy: an unaligned load; a cast to an over-aligned
  /// vector type would let the compiler emit an aligned one).
  TERRAWHEEL_TABLE_INLINE static void load4(vec4& v, const double* p) noexcept { std::memcpy(&v, p, sizeof v); }
  static constexpr int L = 2 * fields2 / 4;  // vectors of the two nodes' fields: node 0's in 0, 1, node 1's in 2, 3
  /// The 2 x 8 fields of both nodes; field i in [i / 4][i % 4].
  using Fields = vec4[L];

  /// T_a(x) and T_a'(x), a < n.
  TERRAWHEEL_TABLE_INLINE static void basis(double x, int n, double* t, double* dt) noexcept {
    t[0] = 1.0, dt[0] = 0.0;
    if (n > 1) t[1] = x, dt[1] = 1.0;
    for (int a = 2; a < n; ++a) {
      t[a] = 2.0 * x * t[a - 1] - t[a - 2];
      dt[a] = 2.0 * t[a - 1] + 2.0 * x * dt[a - 1] - dt[a - 2];
    }
  }

  /// The panel of v on an axis, the local coordinate in it and its derivative dx/dv.
  TERRAWHEEL_TABLE_INLINE static void locate(const T::Axis& axis, double v, int& p, double& x, double& dx) noexcept {
    if (axis.nodes == 1) {
      p = 0, x = 0.0, dx = 0.0;
      return;
    }
    const double X = (std::log(v) - axis.lo) / axis.range * axis.panels;
    p = std::clamp(static_cast<int>(X), 0, axis.panels - 1);
    x = std::clamp(2.0 * (X - p) - 1.0, -1.0, 1.0);
    dx = 2.0 * axis.panels / (axis.range * v);
  }

  TERRAWHEEL_TABLE_INLINE static void place(const T& t, double load, double speed, Place& pl) noexcept {
    int pw, pv;
    double x, y;
    locate(t.w_, load, pw, x, pl.dx);
    locate(t.v_, speed, pv, y, pl.dy);
    pl.panel = pw * t.v_.panels + pv;
    basis(x, t.w_.nodes, pl.tx, pl.dtx);
    basis(y, t.v_.nodes, pl.ty, pl.dty);
  }

  /// i_top of a half at a place, with its x and y derivatives: sum c_ab T_a(x) T_b(y), summed over b for four a at
  /// once (the coefficients laid out [b][a], set_top), then over a.
  TERRAWHEEL_TABLE_INLINE static void top_of(const T& t, const T::Half& h, const Place& pl, double (&top)[3]) noexcept {
    const int nw = t.w_.nodes, nv = t.v_.nodes, row_size = t.top_row(), chunks = row_size / 4;
    const double* c = h.top_coef.data() + static_cast<std::size_t>(pl.panel) * nv * row_size;
    vec4 row[max_nodes / 4], row_y[max_nodes / 4];
    for (int j = 0; j < chunks; ++j) row[j] = row_y[j] = vec4{0.0, 0.0, 0.0, 0.0};
    for (int b = 0; b < nv; ++b, c += row_size) {
      const vec4 ty = {pl.ty[b], pl.ty[b], pl.ty[b], pl.ty[b]};
      const vec4 dty = {pl.dty[b], pl.dty[b], pl.dty[b], pl.dty[b]};
      for (int j = 0; j < chunks; ++j) {
        vec4 cj;
        load4(cj, c + 4 * j);
        row[j] += ty * cj;
        row_y[j] += dty * cj;
      }
    }
    double r[max_nodes], r_y[max_nodes];
    std::memcpy(r, row, sizeof(double) * row_size), std::memcpy(r_y, row_y, sizeof(double) * row_size);
    double acc = 0.0, acc_x = 0.0, acc_y = 0.0;
    for (int a = 0; a < nw; ++a) {
      acc += pl.tx[a] * r[a];
      acc_x += pl.dtx[a] * r[a];
      acc_y += pl.tx[a] * r_y[a];
    }
    top[0] = acc, top[1] = acc_x, top[2] = acc_y;
  }

  /// The 2 x 8 stored fields of the nodes c0 and c1 of a slip interval at a place, in v (value), vx (d/dx) and vy
  /// (d/dy): [node][Td, Qd, s, s0 + s_s, and their z-derivatives]. Summed over b, then a, field by field, in
  /// vectors of 4 fields.
  TERRAWHEEL_TABLE_INLINE static void contract(const double* c0, const double* c1, int nw, int nv, const Place& pl,
                                               Fields& acc, Fields& acc_x, Fields& acc_y) noexcept {
    for (int i = 0; i < L; ++i) acc[i] = acc_x[i] = acc_y[i] = vec4{0.0, 0.0, 0.0, 0.0};
    for (int a = 0; a < nw; ++a) {
      vec4 row[L], row_y[L];
      for (int i = 0; i < L; ++i) row[i] = row_y[i] = vec4{0.0, 0.0, 0.0, 0.0};
      const double* p0 = c0 + static_cast<std::size_t>(a) * nv * fields2;
      const double* p1 = c1 + static_cast<std::size_t>(a) * nv * fields2;
      for (int b = 0; b < nv; ++b, p0 += fields2, p1 += fields2) {
        const vec4 ty = {pl.ty[b], pl.ty[b], pl.ty[b], pl.ty[b]};
        const vec4 dty = {pl.dty[b], pl.dty[b], pl.dty[b], pl.dty[b]};
        vec4 c[L];
        load4(c[0], p0), load4(c[1], p0 + 4), load4(c[2], p1), load4(c[3], p1 + 4);
        for (int i = 0; i < L; ++i) {
          row[i] += ty * c[i];
          row_y[i] += dty * c[i];
        }
      }
      const vec4 tx = {pl.tx[a], pl.tx[a], pl.tx[a], pl.tx[a]};
      const vec4 dtx = {pl.dtx[a], pl.dtx[a], pl.dtx[a], pl.dtx[a]};
      for (int i = 0; i < L; ++i) {
        acc[i] += tx * row[i];
        acc_x[i] += dtx * row[i];
        acc_y[i] += tx * row_y[i];
      }
    }
  }

  /// The interval k of z in the nodes, z[k] <= z < z[k+1], the last interval where z is at or past the last node:
  /// a binary search without branches.
  TERRAWHEEL_TABLE_INLINE static int interval(const double* nodes, int n, double z) noexcept {
    const double* base = nodes;
    for (int len = n; len > 1;) {
      const int half = len / 2;
      base += (base[half] <= z) ? half : 0;
      len -= half;
    }
    return std::min(static_cast<int>(base - nodes), n - 2);
  }

  /// evaluate(), the body every path shares.
  TERRAWHEEL_TABLE_INLINE static void evaluate(const T& t, double slip, double load, double speed,
                                               TabulatedResult& out) noexcept {
    out = TabulatedResult{};
    out.slip = slip;
    const T::Half* halves = t.halves_;
    const TableBox& box = t.box_;
    // outside the box: which bound (InvalidInput), checked in the order slip, load, speed
    const bool braked = slip < 0.0 || (slip == 0.0 && std::signbit(slip) && halves[1].tabulated());
    if (std::isnan(slip) || (braked && !halves[1].tabulated())) {
      out.reason = braked ? "slip below the table's slip_min" : "slip must be finite";
      return;
    }
    if (!(load >= box.load_min && load <= box.load_max)) {
      out.reason = load < box.load_min   ? "load below the table's load_min"
                   : load > box.load_max ? "load above the table's load_max"
                                         : "load must be finite";
      return;
    }
    if (!(speed >= box.speed_min && speed <= box.speed_max)) {
      out.reason = speed < box.speed_min   ? "peripheral speed below the table's speed_min"
                   : speed > box.speed_max ? "peripheral speed above the table's speed_max"
                                           : "peripheral speed must be finite";
      return;
    }
    const T::Half& h = halves[braked ? 1 : 0];
    const double m = std::abs(slip), sign = h.sign;  // slip = sign * m
    Place pl;
    place(t, load, speed, pl);
    double top[3];  // i_top of the half and its x, y derivatives
    top_of(t, h, pl, top);
    const bool past_end = h.end != Status::Converged && m > top[0];  // also beyond the box, where it ends inside
    if (!past_end && !(m <= h.limit)) {
      out.reason = braked ? "slip below the table's slip_min" : "slip above the table's slip_max";
      return;
    }
    if (past_end) {
      out.status = h.end;
      out.reason = "past the end of the equilibrium branch";
      out.last_solved_slip = sign * top[0];
      return;
    }
    const double u = std::min(m / top[0], 1.0);
    const double z = h.z_of_u(u);
    const double* zs = h.z.data();
    const int k = interval(zs, static_cast<int>(h.z.size()), z);
    // the stored fields at both nodes of [z_k, z_k+1]: value, d/dx, d/dy
    const std::size_t block = t.cells() * fields2;
    const double* node = h.coef.data() + (static_cast<std::size_t>(pl.panel) * h.z.size() + k) * block;
    Fields gv, gvx, gvy;  // [node][field], fields2 per node
    contract(node, node + block, t.w_.nodes, t.v_.nodes, pl, gv, gvx, gvy);
    double g[2 * fields2], gx[2 * fields2], gy[2 * fields2];
    std::memcpy(g, gv, sizeof g), std::memcpy(gx, gvx, sizeof gx), std::memcpy(gy, gvy, sizeof gy);
    const double* const ga[3] = {g, gx, gy};
    double f[fields][3], fs[fields];  // f[field][value, d/dx, d/dy] at fixed z; fs = d/dslip
    if (k == 0) {
      first_interval(t, h, u, top[0], ga, f, fs);
    } else {
      const double dz = zs[k + 1] - zs[k], r = (z - zs[k]) / dz;
      const double h00 = (1 + 2 * r) * (1 - r) * (1 - r), h10 = r * (1 - r) * (1 - r) * dz;
      const double h01 = r * r * (3 - 2 * r), h11 = r * r * (r - 1) * dz;
      const double d00 = 6 * r * (r - 1) / dz, d10 = (1 - r) * (1 - 3 * r), d01 = -d00, d11 = r * (3 * r - 2);
      const double dz_dslip = 1.0 / (sign * top[0] * h.du_dz(z));
      for (int q = 0; q < fields; ++q) {
        for (int a = 0; a < 3; ++a)  // a: value, d/dx, d/dy
          f[q][a] = h00 * ga[a][q] + h10 * ga[a][fields + q] + h01 * ga[a][fields2 + q] +
                    h11 * ga[a][fields2 + fields + q];
        fs[q] = dz_dslip * (d00 * g[q] + d10 * g[fields + q] + d01 * g[fields2 + q] + d11 * g[fields2 + fields + q]);
      }
    }
    // d/dW at fixed slip = (d/dx at fixed u - d/dslip * sign * u * di_top/dx) dx/dW, and alike for the speed
    double* values[fields] = {&out.td, &out.qd, &out.s, &out.wheel_sinkage};
    std::array<double, 3>* derivatives[fields] = {&out.dtd, &out.dqd, &out.ds, &out.dwheel_sinkage};
    for (int q = 0; q < fields; ++q) {
      *values[q] = f[q][0];
      (*derivatives[q])[0] = fs[q];
      (*derivatives[q])[1] = (f[q][1] - fs[q] * sign * u * top[1]) * pl.dx;
      (*derivatives[q])[2] = (f[q][2] - fs[q] * sign * u * top[2]) * pl.dy;
    }
    out.status = Status::Converged;
  }

  /// On [0, u_1]: f = A + B u + C u^c2 through f(0), f(u_1) and f'(u_1), which carries the slip sinkage's i_d^c2
  /// (eq. 29) at i_d = 0 (a quadratic where c2 = 1). In r = u/u_1 and D = u_1 f'(u_1):
  /// f = f0 (1 - r + phi) + f1 (r - phi) + D phi, phi = (r^e - r)/(e - 1). Values and their x, y derivatives alike;
  /// fs is d/dslip.
  static void first_interval(const T& t, const T::Half& h, double u, double top, const double* const (&g)[3],
                             double (&f)[fields][3], double (&fs)[fields]) noexcept {
    const double u1 = h.u_of_z(h.z[1]), r = u / u1, c2 = t.problem_.terrain.c2;
    const double e = std::abs(c2 - 1.0) > 1e-6 ? c2 : 2.0;
    const double phi = (std::pow(r, e) - r) / (e - 1.0), dphi = (e * std::pow(r, e - 1.0) - 1.0) / (e - 1.0);
    const double d_scale = u1 / h.du_dz(h.z[1]);  // D = u1 df/du = u1 (df/dz) / (du/dz) at u1
    for (int q = 0; q < fields; ++q) {
      for (int a = 0; a < 3; ++a) {
        const double f0 = g[a][q], f1 = g[a][fields2 + q], D = d_scale * g[a][fields2 + fields + q];
        f[q][a] = f0 * (1.0 - r + phi) + f1 * (r - phi) + D * phi;
        if (a == 0) fs[q] = ((f1 - f0) + dphi * (D - (f1 - f0))) / (h.sign * u1 * top);  // slip = sign u top
      }
    }
  }

  /// Writes point k of a result into columns.
  TERRAWHEEL_TABLE_INLINE static void store(const TabulatedResult& r, const TabulatedColumns& out,
                                            std::size_t k) noexcept {
    out.status[k] = r.status;
    out.slip[k] = r.slip, out.td[k] = r.td, out.qd[k] = r.qd, out.s[k] = r.s, out.wheel_sinkage[k] = r.wheel_sinkage;
    out.last_solved_slip[k] = r.last_solved_slip;
    for (int j = 0; j < 3; ++j) {
      out.dtd[3 * k + j] = r.dtd[j], out.dqd[3 * k + j] = r.dqd[j];
      out.ds[3 * k + j] = r.ds[j], out.dwheel_sinkage[3 * k + j] = r.dwheel_sinkage[j];
    }
  }

  /// Points [begin, end) of a batch evaluation.
  TERRAWHEEL_TABLE_INLINE static void evaluate_range(const T& t, std::size_t begin, std::size_t end, const double* slip,
                                                     const double* load, const double* speed,
                                                     const TabulatedColumns& out) noexcept {
    TabulatedResult r;
    for (std::size_t k = begin; k < end; ++k) {
      evaluate(t, slip[k], load[k], speed[k], r);
      store(r, out, k);
    }
  }

  static TabulatedResult point_baseline(const T& t, double slip, double load, double speed) noexcept {
    TabulatedResult r;
    evaluate(t, slip, load, speed, r);
    return r;
  }
  static void range_baseline(const T& t, std::size_t begin, std::size_t end, const double* slip, const double* load,
                             const double* speed, const TabulatedColumns& out) noexcept {
    evaluate_range(t, begin, end, slip, load, speed, out);
  }
#if TERRAWHEEL_TABLE_AVX2
  [[gnu::target("avx2")]] static TabulatedResult point_avx2(const T& t, double slip, double load,
                                                            double speed) noexcept {
    TabulatedResult r;
    evaluate(t, slip, load, speed, r);
    return r;
  }
  [[gnu::target("avx2")]] static void range_avx2(const T& t, std::size_t begin, std::size_t end, const double* slip,
                                                 const double* load, const double* speed,
                                                 const TabulatedColumns& out) noexcept {
    evaluate_range(t, begin, end, slip, load, speed, out);
  }
  /// Whether this processor runs AVX2 (asked once; a constant afterwards).
  static bool avx2() noexcept {
    static const bool has = __builtin_cpu_supports("avx2");
    return has;
  }
#endif

  static TabulatedResult point(const T& t, double slip, double load, double speed) noexcept {
#if TERRAWHEEL_TABLE_AVX2
    if (avx2()) return point_avx2(t, slip, load, speed);
#endif
    return point_baseline(t, slip, load, speed);
  }
  static void range(const T& t, std::size_t begin, std::size_t end, const double* slip, const double* load,
                    const double* speed, const TabulatedColumns& out) noexcept {
#if TERRAWHEEL_TABLE_AVX2
    if (avx2()) return range_avx2(t, begin, end, slip, load, speed, out);
#endif
    range_baseline(t, begin, end, slip, load, speed, out);
  }

  /// The half's slip farthest from 0 with a value at (load, speed), signed; NaN outside the box.
  static double limit_slip(const T& t, const T::Half& h, double load, double speed) noexcept {
    const TableBox& b = t.box_;
    if (!(load >= b.load_min && load <= b.load_max && speed >= b.speed_min && speed <= b.speed_max)) return NAN;
    Place pl;
    place(t, load, speed, pl);
    double top[3];
    top_of(t, h, pl, top);
    return h.sign * std::min(top[0], h.limit);
  }
};

/// Runs work(begin, end) over [0, n) in one contiguous part per worker, on as many of `threads` workers as get
/// batch_points each (the parts do not depend on which thread runs them).
template <class Work>
void for_parts(std::size_t n, int threads, Work&& work) {
  detail::require(threads >= 1, "threads", threads, "an integer >= 1");
  const std::size_t workers = std::clamp<std::size_t>(n / TabulatedWheel::batch_points, 1,
                                                      static_cast<std::size_t>(threads));
  auto run = [&](int w) {
    const std::size_t k = static_cast<std::size_t>(w);
    work(n * k / workers, n * (k + 1) / workers);
  };
  if (workers == 1) return work(std::size_t{0}, n);
  run_workers(static_cast<int>(workers), run);
}

}  // namespace detail

TabulatedResult TabulatedWheel::evaluate(double slip, double load, double speed) const noexcept {
  return detail::TableKernel::point(*this, slip, load, speed);
}

void TabulatedWheel::evaluate(std::size_t n, const double* slip, const double* load, const double* speed,
                              const TabulatedColumns& out, int threads) const {
  detail::for_parts(n, threads, [&](std::size_t begin, std::size_t end) {
    detail::TableKernel::range(*this, begin, end, slip, load, speed, out);
  });
}

double TabulatedWheel::top_slip(double load, double speed) const noexcept {
  return detail::TableKernel::limit_slip(*this, halves_[0], load, speed);
}

double TabulatedWheel::bottom_slip(double load, double speed) const noexcept {
  if (!halves_[1].tabulated())
    return load >= box_.load_min && load <= box_.load_max && speed >= box_.speed_min && speed <= box_.speed_max
               ? 0.0
               : NAN;
  return detail::TableKernel::limit_slip(*this, halves_[1], load, speed);
}

TabulatedResult TabulatedWheel::towed(double travel_speed, double load) const noexcept {
  TabulatedResult at_zero = evaluate(0.0, load, travel_speed);
  const double tolerance = towed_tolerance * load * problem_.wheel.radius;
  if (!at_zero.ok() || at_zero.qd <= tolerance) return at_zero;  // outside the box, or no shear at slip 0
  TabulatedResult out;
  const Half& h = halves_[1];
  if (!h.tabulated()) {
    out.reason = "the towed state is braked, and the table has no braked half (slip_min 0)";
    return out;
  }
  const double bottom = bottom_slip(load, travel_speed);
  TabulatedResult r = evaluate(bottom, load, travel_speed);
  if (!r.ok()) return r;
  if (r.qd > tolerance) {  // no root above the bottom
    const bool end = h.end != Status::Converged && bottom > box_.slip_min;
    out.status = end ? h.end : Status::InvalidInput;
    out.reason = end ? "the branch ends before Qd reaches 0" : "the towed state lies below the table's slip_min";
    out.last_solved_slip = end ? bottom : NAN;
    return out;
  }
  double lo = bottom, hi = -0.0, slip = -0.0;  // Qd(lo) <= 0 < Qd(hi)
  r = evaluate(slip, load, travel_speed);     // Newton starts at 0 with the braked half's slope
  for (int it = 0; it < 200; ++it) {
    if (std::abs(r.qd) <= tolerance || hi - lo <= 4e-16) return r;
    (r.qd > 0.0 ? hi : lo) = slip;
    const double newton = slip - r.qd / r.dqd[0];
    slip = newton > lo && newton < hi ? newton : 0.5 * (lo + hi);
    r = evaluate(slip, load, travel_speed);
  }
  r.status = Status::SolverFailure;
  r.reason = "the towed state was not located on the table in 200 steps";
  return r;
}

void TabulatedWheel::towed(std::size_t n, const double* travel_speed, const double* load,
                           const TabulatedColumns& out, int threads) const {
  detail::for_parts(n, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) detail::TableKernel::store(towed(travel_speed[k], load[k]), out, k);
  });
}

}  // namespace terrawheel
