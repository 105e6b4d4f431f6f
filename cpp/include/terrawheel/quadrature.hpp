// SPDX-License-Identifier: MIT
#pragma once
/// \file quadrature.hpp
/// Gauss-Legendre quadrature on [0, 1] with an end-point-smoothing map, nodes cached per order.
///
/// Every integrand of the model has algebraic end-point behaviour ((tf - t)^n1 at the entry, (t - ts)^(2 n2) and
/// Vp^kappa at the switch, j^(c2 - 1) in the slip sinkage), where plain Gauss-Legendre converges only
/// algebraically. The map x = phi(t) = 35t^4 - 84t^5 + 70t^6 - 20t^7, phi'(t) = 140 t^3 (1 - t)^3, turns
/// (x)^beta into t^(4 beta + 3): the error then falls roughly like n^(-8 beta - 8).

#include <Eigen/Core>

namespace terrawheel {

/// Nodes x and weights w on [0, 1]: integral of f over [0, 1] ~ sum w_i f(x_i).
struct QuadratureRule {
  Eigen::ArrayXd x;
  Eigen::ArrayXd w;
  int size() const noexcept { return static_cast<int>(x.size()); }
};

/// Plain n-point Gauss-Legendre rule on [0, 1]: Golub-Welsch (eigenvalues of the Jacobi matrix), nodes then
/// polished by Newton steps on P_n and weights from 2 / ((1 - x^2) P_n'(x)^2). Compiled in the library (cpp/src/
/// quadrature.cpp), so that an embedder's translation units do not instantiate Eigen's eigensolver.
QuadratureRule gauss_legendre(int n);

/// The rule composed with the end-point-smoothing map phi.
QuadratureRule smoothed(const QuadratureRule& plain);

/// The smoothed n-point rule, computed once per n and shared by all threads.
const QuadratureRule& smoothed_gauss_legendre(int n);

/// Integral of f over [a, b] with the rule (a > b gives the negative). T is double or a dual number.
template <class T, class F>
T integrate(const QuadratureRule& rule, const T& a, const T& b, F&& f) {
  const T h = b - a;
  T sum(0.0);
  for (int i = 0; i < rule.size(); ++i) sum += rule.w(i) * f(a + h * rule.x(i));
  return h * sum;
}

}  // namespace terrawheel
