// SPDX-License-Identifier: MIT
#pragma once
/// \file detail/dual.hpp
/// Forward-mode dual numbers: a value and its gradient with respect to N unknowns. The equilibrium residuals are
/// evaluated once in Dual<3> to give both the residuals and their exact Jacobian (of the discretised integrals);
/// Dual<6> and Dual<21> add the operating point and the terrain constants (tangents and sensitivities).

#include <array>
#include <cmath>

namespace terrawheel {
namespace detail {

template <int N>
struct Dual {
  double v = 0.0;
  std::array<double, N> g{};

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: constants mix freely with duals
  /// The i-th unknown, with value x.
  static Dual variable(double x, int i) {
    Dual d(x);
    d.g[i] = 1.0;
    return d;
  }
  /// f(v) with f'(v) = dfdv, by the chain rule.
  Dual chain(double fv, double dfdv) const {
    Dual r(fv);
    for (int i = 0; i < N; ++i) r.g[i] = dfdv * g[i];
    return r;
  }
  Dual& operator+=(const Dual& b) { v += b.v; for (int i = 0; i < N; ++i) g[i] += b.g[i]; return *this; }
  Dual& operator-=(const Dual& b) { v -= b.v; for (int i = 0; i < N; ++i) g[i] -= b.g[i]; return *this; }
};

// Each operator writes its result once, element by element: building it from a copy of an operand and a compound
// assignment costs twice as much (partial stores and reloads of the gradient).
template <int N> Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v + b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] + b.g[i];
  return r;
}
template <int N> Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v - b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] - b.g[i];
  return r;
}
template <int N> Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v * b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] * b.v + a.v * b.g[i];
  return r;
}
template <int N> Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v / b.v);
  const double inv = 1.0 / b.v;
  for (int i = 0; i < N; ++i) r.g[i] = (a.g[i] - r.v * b.g[i]) * inv;
  return r;
}
template <int N> Dual<N> operator+(Dual<N> a, double b) { a.v += b; return a; }
template <int N> Dual<N> operator+(double a, Dual<N> b) { b.v += a; return b; }
template <int N> Dual<N> operator-(Dual<N> a, double b) { a.v -= b; return a; }
template <int N> Dual<N> operator-(double a, const Dual<N>& b) {
  Dual<N> r(a - b.v);
  for (int i = 0; i < N; ++i) r.g[i] = -b.g[i];
  return r;
}
template <int N> Dual<N> operator*(const Dual<N>& a, double b) {
  Dual<N> r(a.v * b);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] * b;
  return r;
}
template <int N> Dual<N> operator*(double a, const Dual<N>& b) { return b * a; }
template <int N> Dual<N> operator/(const Dual<N>& a, double b) {
  Dual<N> r(a.v / b);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] / b;
  return r;
}
template <int N> Dual<N> operator/(double a, const Dual<N>& b) {
  Dual<N> r(a / b.v);
  const double k = -r.v / b.v;
  for (int i = 0; i < N; ++i) r.g[i] = k * b.g[i];
  return r;
}
template <int N> Dual<N> operator-(const Dual<N>& a) {
  Dual<N> r(-a.v);
  for (int i = 0; i < N; ++i) r.g[i] = -a.g[i];
  return r;
}

// Comparisons look at values only: branches of the model are taken on values.
template <int N> bool operator<(const Dual<N>& a, const Dual<N>& b) { return a.v < b.v; }
template <int N> bool operator>(const Dual<N>& a, const Dual<N>& b) { return a.v > b.v; }
template <int N> bool operator<=(const Dual<N>& a, const Dual<N>& b) { return a.v <= b.v; }
template <int N> bool operator>=(const Dual<N>& a, const Dual<N>& b) { return a.v >= b.v; }
template <int N> bool operator<(const Dual<N>& a, double b) { return a.v < b; }
template <int N> bool operator>(const Dual<N>& a, double b) { return a.v > b; }
template <int N> bool operator<=(const Dual<N>& a, double b) { return a.v <= b; }
template <int N> bool operator>=(const Dual<N>& a, double b) { return a.v >= b; }
template <int N> bool operator<(double a, const Dual<N>& b) { return a < b.v; }
template <int N> bool operator>(double a, const Dual<N>& b) { return a > b.v; }

template <int N> Dual<N> sin(const Dual<N>& a) { return a.chain(std::sin(a.v), std::cos(a.v)); }
template <int N> Dual<N> cos(const Dual<N>& a) { return a.chain(std::cos(a.v), -std::sin(a.v)); }
template <int N> Dual<N> exp(const Dual<N>& a) { const double e = std::exp(a.v); return a.chain(e, e); }
template <int N> Dual<N> log(const Dual<N>& a) { return a.chain(std::log(a.v), 1.0 / a.v); }
template <int N> Dual<N> sqrt(const Dual<N>& a) { const double s = std::sqrt(a.v); return a.chain(s, 0.5 / s); }
/// a^e from p = a^e at the values, computed by the caller (pow() below, or a batch of nodes at once,
/// node_math.hpp): p for doubles, with d(a^e) = a^e (e da / a + log(a) de) for duals (no log for a constant
/// exponent).
inline double pow_given(double, double, double p) { return p; }
template <int N> Dual<N> pow_given(const Dual<N>& a, double e, double p) { return a.chain(p, e * p / a.v); }
template <int N> Dual<N> pow_given(const Dual<N>& a, const Dual<N>& e, double p) {
  Dual<N> r(p);
  bool constant = true;
  for (double x : e.g) constant = constant && x == 0.0;
  const double da = e.v * r.v / a.v, de = constant ? 0.0 : r.v * std::log(a.v);
  for (int i = 0; i < N; ++i) r.g[i] = da * a.g[i] + de * e.g[i];
  return r;
}
template <int N> Dual<N> pow(const Dual<N>& a, double e) { return pow_given(a, e, std::pow(a.v, e)); }
/// a^e with a variable exponent (a > 0).
template <int N> Dual<N> pow(const Dual<N>& a, const Dual<N>& e) { return pow_given(a, e, std::pow(a.v, e.v)); }
template <int N> Dual<N> pow(double a, const Dual<N>& e) {
  const double p = std::pow(a, e.v);
  return e.chain(p, p * std::log(a));
}
template <int N> Dual<N> atan(const Dual<N>& a) { return a.chain(std::atan(a.v), 1.0 / (1.0 + a.v * a.v)); }
template <int N> Dual<N> asin(const Dual<N>& a) { return a.chain(std::asin(a.v), 1.0 / std::sqrt(1.0 - a.v * a.v)); }
template <int N> Dual<N> acos(const Dual<N>& a) { return a.chain(std::acos(a.v), -1.0 / std::sqrt(1.0 - a.v * a.v)); }
template <int N> Dual<N> atan2(const Dual<N>& y, const Dual<N>& x) {
  Dual<N> r(std::atan2(y.v, x.v));
  const double inv = 1.0 / (x.v * x.v + y.v * y.v);
  for (int i = 0; i < N; ++i) r.g[i] = (x.v * y.g[i] - y.v * x.g[i]) * inv;
  return r;
}
template <int N> Dual<N> hypot(const Dual<N>& x, const Dual<N>& y) {
  Dual<N> r(std::hypot(x.v, y.v));
  for (int i = 0; i < N; ++i) r.g[i] = r.v > 0.0 ? (x.v * x.g[i] + y.v * y.g[i]) / r.v : 0.0;
  return r;
}
template <int N> Dual<N> abs(const Dual<N>& a) { return a.v < 0.0 ? -a : a; }
template <int N> bool isfinite(const Dual<N>& a) {
  bool ok = std::isfinite(a.v);
  for (double x : a.g) ok = ok && std::isfinite(x);
  return ok;
}

/// f(a) from its value fv and slope dfdv at the value of a, computed elsewhere (for a batch of nodes at once,
/// node_math.hpp): fv for a double, the chain rule for a dual.
inline double chain(double, double fv, double) { return fv; }
template <int N> Dual<N> chain(const Dual<N>& a, double fv, double dfdv) { return a.chain(fv, dfdv); }
/// The value of a double or a dual.
inline double value(double x) { return x; }
template <int N> double value(const Dual<N>& a) { return a.v; }

}  // namespace detail
}  // namespace terrawheel
