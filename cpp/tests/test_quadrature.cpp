// SPDX-License-Identifier: MIT
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/quadrature.hpp>

using namespace terrawheel;

TEST_CASE("Gauss-Legendre integrates polynomials of degree 2n-1 exactly") {
  for (int n : {1, 2, 5, 16, 32}) {
    const QuadratureRule rule = gauss_legendre(n);
    for (int k = 0; k < 2 * n; ++k) {
      const double exact = 1.0 / (k + 1);
      CHECK(integrate(rule, 0.0, 1.0, [k](double x) { return std::pow(x, k); }) ==
            doctest::Approx(exact).epsilon(1e-14));
    }
  }
}
