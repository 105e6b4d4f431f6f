// SPDX-License-Identifier: MIT
#pragma once
/// \file detail/search.hpp
/// Scalar root and extremum searches on doubles: the one place for them (the rest state, the switch of A1, the
/// breakpoints of the quadrature, the largest normal stress, the optima of a sweep).

#include <cmath>

namespace terrawheel {
namespace detail {

/// Root of f in [a, b] (f(a), f(b) of opposite signs) by the Illinois variant of regula falsi.
template <class F>
double illinois(F&& f, double a, double b, double fa, double fb, double xtol, int max_iterations = 100) {
  int side = 0;
  double c = a;
  for (int k = 0; k < max_iterations && std::abs(b - a) > xtol; ++k) {
    c = (a * fb - b * fa) / (fb - fa);
    const double fc = f(c);
    if (fc == 0.0) return c;
    if ((fc > 0.0) == (fb > 0.0)) {
      b = c; fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c; fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return c;
}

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

}  // namespace detail
}  // namespace terrawheel
