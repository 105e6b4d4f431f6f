// SPDX-License-Identifier: MIT
// The batched transcendental functions of the quadrature nodes (detail/node_math.hpp): accuracy in units in the
// last place against long-double references, the C library's answers outside the kernels' ranges, independence
// of the batch length, and the stresses of a batch against those of stresses() one angle at a time.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/detail/dual.hpp>
#include <terrawheel/detail/node_math.hpp>
#include <terrawheel/forces.hpp>
#include <terrawheel/presets.hpp>
#include <terrawheel/quadrature.hpp>
#include <terrawheel/stress.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

using namespace terrawheel;
using detail::node_batch;

namespace {

/// |a - ref| in units in the last place of the double nearest ref.
double ulps(double a, long double ref) {
  const double r = static_cast<double>(ref);
  if (std::isnan(a) && std::isnan(r)) return 0.0;
  if (a == r) return 0.0;
  const double unit = std::nextafter(std::abs(r), INFINITY) - std::abs(r);
  return static_cast<double>(std::abs(static_cast<long double>(a) - ref) / unit);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class Draw, class Batch, class Ref>
double worst_ulps(std::uint64_t seed, Draw draw, Batch batch, Ref ref) {
  std::mt19937_64 g(seed);
  double x[node_batch], y[node_batch], worst = 0.0;
  for (int rep = 0; rep < 20000; ++rep) {
    const int n = 1 + rep % node_batch;
    for (int i = 0; i < n; ++i) x[i] = draw(g);
    batch(x, y, n);
    for (int i = 0; i < n; ++i) worst = std::max(worst, ulps(y[i], ref(x[i])));
  }
  return worst;
}

}  // namespace

TEST_CASE("sin and cos within 1 ulp of the correctly rounded value: the rim's angles and beyond") {
  for (double range : {1.6, 3.2, 100.0, 9e4}) {
    std::uniform_real_distribution<double> d(-range, range);
    double c[node_batch];
    const double s_err = worst_ulps(
        1, d, [&](const double* x, double* s, int n) { detail::node_sincos(x, s, c, n); },
        [](double x) { return std::sin(static_cast<long double>(x)); });
    const double c_err = worst_ulps(
        1, d, [&](const double* x, double* out, int n) { detail::node_sincos(x, c, out, n); },
        [](double x) { return std::cos(static_cast<long double>(x)); });
    INFO("range " << range);
    CHECK(s_err <= 1.5);  // against the exact value: 0.5 for the correctly rounded one, plus 1 ulp
    CHECK(c_err <= 1.5);
  }
}

TEST_CASE("exp within 1 ulp of the correctly rounded value over the normal range") {
  for (double range : {1.0, 40.0, 700.0}) {
    std::uniform_real_distribution<double> d(-range, range);
    INFO("range " << range);
    CHECK(worst_ulps(2, d, detail::node_exp, [](double x) { return std::exp(static_cast<long double>(x)); }) <=
          1.5);
  }
}

TEST_CASE("cpow within 3 ulp of the correctly rounded value for |e| <= 3, bases from 1e-30 to 1e30") {
  for (double e : {0.1, 0.73, 1.0, 1.3, 2.7, -0.5, 7.5}) {
    std::uniform_real_distribution<double> log_base(-69.0, 69.0);
    const double err = worst_ulps(
        3, [&](std::mt19937_64& g) { return std::exp(log_base(g)); },
        [&](const double* x, double* y, int n) { detail::node_cpow(x, e, y, n); },
        [&](double x) { return std::pow(static_cast<long double>(x), static_cast<long double>(e)); });
    INFO("exponent " << e);
    CHECK(err <= (std::abs(e) <= 3.0 ? 3.5 : 6.0));  // the error of e log m grows with |e|
  }
}

TEST_CASE("outside the kernels' ranges: the C library's answers, and cpow's clamp") {
  const double inf = INFINITY, nan = std::numeric_limits<double>::quiet_NaN();
  {
    const double x[] = {0.0, -0.0, -1.0, nan, inf, 1e-310, 5e-324, 1e300, -inf};
    double y[9];
    detail::node_cpow(x, 0.7, y, 9);
    for (int i = 0; i < 9; ++i) CHECK(same_bits(y[i], x[i] > 0.0 ? std::pow(x[i], 0.7) : 0.0));
    detail::node_cpow(x, 0.0, y, 9);  // x^0 = 1 for x > 0, also at infinity
    for (int i = 0; i < 9; ++i) CHECK(y[i] == (x[i] > 0.0 ? 1.0 : 0.0));
    const double big[] = {1e-300, 1e300};  // results past the normal range
    detail::node_cpow(big, 3.0, y, 2);
    CHECK(y[0] == 0.0);
    CHECK(y[1] == inf);
    const double near_one[] = {1.0001, 0.9999, 1.5, 0.7};  // huge exponents: the C library where e log m is large
    for (double e : {3000.0, -3000.0, 1e6}) {
      detail::node_cpow(near_one, e, y, 4);
      for (int i = 0; i < 4; ++i) {
        const long double ref = std::pow(static_cast<long double>(near_one[i]), static_cast<long double>(e));
        if (std::isfinite(static_cast<double>(ref)) && static_cast<double>(ref) > 0x1p-1022)
          CHECK(ulps(y[i], ref) <= 3.5);
        else
          CHECK(same_bits(y[i], std::pow(near_one[i], e)));
      }
    }
  }
  {
    const double x[] = {-800.0, -745.5, -710.0, 710.0, 1000.0, nan, -inf, inf};
    double y[8];
    detail::node_exp(x, y, 8);
    for (int i = 0; i < 8; ++i) CHECK(same_bits(y[i], std::exp(x[i])));
  }
  {
    const double x[] = {1e6, -3e7, nan, inf, -inf};
    double s[5], c[5];
    detail::node_sincos(x, s, c, 5);
    for (int i = 0; i < 5; ++i) {
      CHECK(same_bits(s[i], std::sin(x[i])));
      CHECK(same_bits(c[i], std::cos(x[i])));
    }
  }
}

TEST_CASE("a value does not depend on the batch it is computed in") {
  std::mt19937_64 g(4);
  std::uniform_real_distribution<double> d(0.01, 1.5);
  double x[node_batch], whole[3][node_batch], one[3];
  for (double& v : x) v = d(g);
  double c[node_batch];
  detail::node_sincos(x, whole[0], c, node_batch);
  detail::node_cpow(x, 1.3, whole[1], node_batch);
  detail::node_exp(x, whole[2], node_batch);
  for (int i = 0; i < node_batch; ++i) {
    double ci;
    detail::node_sincos(x + i, one, &ci, 1);
    detail::node_cpow(x + i, 1.3, one + 1, 1);
    detail::node_exp(x + i, one + 2, 1);
    for (int f = 0; f < 3; ++f) CHECK(same_bits(one[f], whole[f][i]));
  }
}

namespace {
/// stresses_batch() against stresses() at each angle: values to 1e-14, gradients to 1e-13 (relative).
template <class D, class C>
void check_batch(const Wheel& w, const BasicTerrain<C>& t, const ModelOptions& o, double slip) {
  const BasicContactStress<D, D, C> c(w, BasicOperatingPoint<D>{D::variable(slip, 3), D(w.load), D(w.peripheral_speed)},
                                      t, o, D::variable(0.42, 0), D::variable(0.05, 1), D::variable(0.2 * w.load, 2));
  REQUIRE(c.domain() == Domain::Inside);
  constexpr int n = node_batch + 5;  // two batches
  std::vector<D> theta(n);
  for (int i = 0; i < n; ++i) theta[i] = D::variable(-0.05 + 0.47 * (i + 0.5) / n, 0);
  int calls = 0;
  auto close = [](const D& a, const D& b) {
    bool ok = std::abs(a.v - b.v) <= 1e-14 * std::abs(b.v);
    for (double g : b.g) ok = ok && std::isfinite(g);
    for (std::size_t k = 0; k < b.g.size(); ++k)
      ok = ok && std::abs(a.g[k] - b.g[k]) <= 1e-13 * (std::abs(b.g[k]) + 1e-12);
    return ok;
  };
  c.stresses_batch(theta.data(), n, [&](int i, const BasicStressPoint<D>& s) {
    CHECK(i == calls++);
    const BasicStressPoint<D> r = c.stresses(theta[i]);
    CHECK(close(s.sigma, r.sigma));
    CHECK(close(s.tau, r.tau));
    CHECK(close(s.q, r.q));
  });
  CHECK(calls == n);
}
}  // namespace

TEST_CASE("stresses of a batch of angles agree with stresses() at each, in doubles and dual numbers") {
  const Wheel w = presets::muro1993_wheel();
  Terrain soils[2] = {presets::muro1993_terrain(), presets::muro1993_terrain()};
  soils[1].ca = 2.0e3;  // adhesion: sigma's clamp
  ModelOptions both;
  both.velocity_effect = VelocityEffect::LoadingAndUnloading;
  using D = detail::Dual<4 + terrain_constant_count>;
  for (const Terrain& t : soils)
    for (const ModelOptions& o : {ModelOptions{}, both})
      for (double slip : {0.1, -0.3}) {
        check_batch<detail::Dual<4>>(w, t, o, slip);
        BasicTerrain<D> dt;  // the terrain constants as unknowns 4.. (sensitivities)
        for (int k = 0; k < terrain_constant_count; ++k)
          dt.*terrain_constants<D>[k] = D::variable(t.*terrain_constants<double>[k], 4 + k);
        dt.rate_speed_min = t.rate_speed_min;
        dt.rate_speed_max = t.rate_speed_max;
        check_batch<D>(w, dt, o, slip);
      }
}

TEST_CASE("the residuals of the batched quadrature agree with a sum of stresses() to 1e-14") {
  const Wheel w = presets::muro1993_wheel();
  const Terrain t = presets::muro1993_terrain();
  const ModelOptions o;
  const QuadratureRule& rule = smoothed_gauss_legendre(24);
  const ContactStress c(w, t, o, 0.1, 0.42, 0.05, 0.2 * w.load);
  REQUIRE(c.domain() == Domain::Inside);
  double batched = 0.0, single = 0.0;
  detail::integrate_contact(c, rule, [&](const StressPoint& s, double wt) { batched += wt * s.sigma; });
  std::array<double, 12> pts;
  const int n = detail::breakpoints(c, pts);
  for (int k = 0; k + 1 < n; ++k)
    for (int i = 0; i < rule.size(); ++i) {
      const double h = pts[k + 1] - pts[k];
      single += h * rule.w(i) * c.stresses(pts[k] + h * rule.x(i)).sigma;
    }
  CHECK(batched == doctest::Approx(single).epsilon(1e-14));
  CHECK(batched > 0.0);
}
