// SPDX-License-Identifier: MIT
// The Gauss-Legendre rules of quadrature.hpp, compiled once: the eigensolver of Golub-Welsch stays out of the
// public headers.

#include "terrawheel/quadrature.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

namespace terrawheel {

QuadratureRule gauss_legendre(int n) {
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

QuadratureRule smoothed(const QuadratureRule& plain) {
  const Eigen::ArrayXd& t = plain.x;
  const Eigen::ArrayXd t3 = t.cube(), u3 = (1.0 - t).cube();
  QuadratureRule rule;
  rule.x = t3 * t * (35.0 + t * (-84.0 + t * (70.0 - 20.0 * t)));
  rule.w = plain.w * 140.0 * t3 * u3;
  return rule;
}

const QuadratureRule& smoothed_gauss_legendre(int n) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<const QuadratureRule>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<const QuadratureRule>(smoothed(gauss_legendre(n)));
  return *slot;
}

}  // namespace terrawheel
