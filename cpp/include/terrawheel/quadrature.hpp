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
#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

namespace terrawheel {

/// Nodes x and weights w on [0, 1]: integral of f over [0, 1] ~ sum w_i f(x_i).
struct QuadratureRule {
  Eigen::ArrayXd x;
  Eigen::ArrayXd w;
  int size() const noexcept { return static_cast<int>(x.size()); }
};

/// Plain n-point Gauss-Legendre rule on [0, 1]: Golub-Welsch (eigenvalues of the Jacobi matrix), nodes then
/// polished by Newton steps on P_n and weights from 2 / ((1 - x^2) P_n'(x)^2).
inline QuadratureRule gauss_legendre(int n) {
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) {
    const double beta = k / std::sqrt(4.0 * k * k - 1.0);
    jacobi(k, k - 1) = beta;
    jacobi(k - 1, k) = beta;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(jacobi, Eigen::EigenvaluesOnly);
  QuadratureRule rule{Eigen::ArrayXd(n), Eigen::ArrayXd(n)};
  for (int i = 0; i < n; ++i) {
    double x = eig.eigenvalues()(i);
    double dp = 1.0;
    for (int it = 0; it < 3; ++it) {  // Newton on P_n with the three-term recurrence
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const double pn = n == 1 ? x : p1;
      const double pm = n == 1 ? 1.0 : p0;
      dp = n * (x * pn - pm) / (x * x - 1.0);
      x -= pn / dp;
    }
    rule.x(i) = 0.5 * (x + 1.0);
    rule.w(i) = 1.0 / ((1.0 - x * x) * dp * dp);  // 2 / (...) on [-1, 1], halved for [0, 1]
  }
  return rule;
}

/// The rule composed with the end-point-smoothing map phi.
inline QuadratureRule smoothed(const QuadratureRule& plain) {
  const Eigen::ArrayXd& t = plain.x;
  const Eigen::ArrayXd t3 = t.cube(), u3 = (1.0 - t).cube();
  QuadratureRule rule;
  rule.x = t3 * t * (35.0 + t * (-84.0 + t * (70.0 - 20.0 * t)));
  rule.w = plain.w * 140.0 * t3 * u3;
  return rule;
}

/// The smoothed n-point rule, computed once per n and shared by all threads.
inline const QuadratureRule& smoothed_gauss_legendre(int n) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<const QuadratureRule>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<const QuadratureRule>(smoothed(gauss_legendre(n)));
  return *slot;
}

/// Integral of f over [a, b] with the rule (a > b gives the negative). T is double or a dual number.
template <class T, class F>
T integrate(const QuadratureRule& rule, const T& a, const T& b, F&& f) {
  const T h = b - a;
  T sum(0.0);
  for (int i = 0; i < rule.size(); ++i) sum += rule.w(i) * f(a + h * rule.x(i));
  return h * sum;
}

}  // namespace terrawheel
