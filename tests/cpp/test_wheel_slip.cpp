// SPDX-License-Identifier: MIT
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>
#include <terrawheel/wheel_slip.hpp>

using terrawheel::default_slip_speed;
using terrawheel::max_slip_ratio;
using terrawheel::slip_ratio;

namespace {

/// Speeds from rest to highway speed, with the values where the definition switches branches.
std::vector<double> speeds() {
  std::vector<double> v{0.0, 1e-6, 0.005, 0.01, 0.0100001, 0.02, 0.05, 0.1, 0.3, 1.0, 2.5, 7.0, 13.0, 30.0};
  return v;
}

std::string thrown_by(double V, double r_omega, double v_eps = default_slip_speed) {
  try {
    slip_ratio(V, r_omega, v_eps);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("away from rest the slip ratio is exactly eq. 2") {
  for (double v_eps : {default_slip_speed, 1e-4, 0.05}) {
    for (double r_omega : speeds()) {
      if (r_omega < v_eps) continue;
      for (double V : speeds()) {
        if (!(V < r_omega) || V == 0.0) continue;  // V = 0 gives 1, capped below (next test case)
        CAPTURE(V);
        CAPTURE(r_omega);
        CHECK(slip_ratio(V, r_omega, v_eps) == 1.0 - V / r_omega);
      }
    }
  }
  CHECK(slip_ratio(0.9, 1.0) == doctest::Approx(0.1).epsilon(1e-15));
  CHECK(slip_ratio(2.0, 2.5) == doctest::Approx(0.2).epsilon(1e-15));
  // the default regularisation speed is the documented 0.01 m/s
  CHECK(default_slip_speed == 0.01);
  CHECK(slip_ratio(0.0095, 0.01) == 1.0 - 0.0095 / 0.01);
}

TEST_CASE("a wheel that does not turn faster than the ground moves under it has zero slip") {
  for (double V : speeds()) {
    CAPTURE(V);
    CHECK(slip_ratio(V, V) == 0.0);           // free rolling
    CHECK(slip_ratio(V, 0.5 * V) == 0.0);     // braking
    CHECK(slip_ratio(V, 0.0) == 0.0);         // locked wheel
    CHECK(slip_ratio(V, -1.0 - V) == 0.0);    // wheel turning backwards
  }
  CHECK(slip_ratio(-1.0, -1.0) == 0.0);
  CHECK(slip_ratio(-0.0, 0.0) == 0.0);
}

TEST_CASE("rest state and drive-off from rest") {
  CHECK(slip_ratio(0.0, 0.0) == 0.0);
  for (double v_eps : {1e-6, 0.01, 0.2}) CHECK(slip_ratio(0.0, 0.0, v_eps) == 0.0);
  // the wheel starts turning on a vehicle at rest: i_d grows linearly with R omega / v_eps, not a jump to 1
  CHECK(slip_ratio(0.0, 0.25 * default_slip_speed) == doctest::Approx(0.25).epsilon(1e-15));
  CHECK(slip_ratio(0.0, 0.5 * default_slip_speed) == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(slip_ratio(0.0, 1e-9) == doctest::Approx(1e-7).epsilon(1e-12));
  // ... and reaches full slip (capped) at R omega = v_eps; a spinning wheel on a vehicle at rest stays there
  CHECK(slip_ratio(0.0, default_slip_speed) == max_slip_ratio);
  CHECK(slip_ratio(0.0, 50.0) == max_slip_ratio);
  // both move: the slip velocity over v_eps
  CHECK(slip_ratio(0.002, 0.006) == doctest::Approx(0.4).epsilon(1e-14));
}

TEST_CASE("the slip ratio is continuous, also where its definition switches branches") {
  const double v_eps = default_slip_speed;
  // limits at the branch boundaries
  for (double V : {0.0, 0.003, 0.0099, 0.01, 0.5, 4.0}) {
    CAPTURE(V);
    for (double eps : {1e-6, 1e-9, 1e-12}) {
      // R omega -> V from above: i_d = eps / max(V + eps, v_eps) -> 0 (up to the rounding of 1 - V/(V + eps))
      CHECK(slip_ratio(V, V + eps) <= 2.0 * eps / std::max(V + eps, v_eps) + 1e-15);
      CHECK(slip_ratio(V, V - eps) == 0.0);
    }
    if (V < v_eps) {  // R omega -> v_eps from both sides
      const double below = slip_ratio(V, v_eps * (1.0 - 1e-12)), above = slip_ratio(V, v_eps * (1.0 + 1e-12));
      CHECK(std::abs(above - below) < 1e-9);
    }
  }
  // a fine grid around rest: neighbouring values differ by at most a Lipschitz bound times the spacing,
  // |di/dV| <= 1/v_eps and |di/d(R omega)| <= max(1, |V|/v_eps)/v_eps
  const double h = 2.5e-5, lo = -0.03, hi = 0.05, slack = 1.0 + 1e-9;
  const int n = static_cast<int>((hi - lo) / h);
  double worst = 0.0;
  for (int a = 0; a <= n; ++a) {
    const double V = lo + a * h;
    const double bound_r = std::max(1.0, std::abs(V) / v_eps) / v_eps * h * slack + 1e-15;
    const double bound_v = h / v_eps * slack + 1e-15;
    for (int b = 0; b < n; ++b) {
      const double r = lo + b * h;
      const double here = slip_ratio(V, r);
      const double d_r = std::abs(slip_ratio(V, r + h) - here), d_v = std::abs(slip_ratio(V + h, r) - here);
      worst = std::max({worst, d_r / bound_r, d_v / bound_v});
      if (d_r > bound_r) FAIL_CHECK("jump in R omega at V = " << V << ", R omega = " << r);
      if (d_v > bound_v) FAIL_CHECK("jump in V at V = " << V << ", R omega = " << r);
    }
  }
  CHECK(worst <= 1.0);
  CHECK(worst > 0.5);  // the bound is attained (the test has teeth)
}

TEST_CASE("the slip ratio increases with the wheel speed and decreases with the vehicle speed") {
  for (double V : speeds()) {
    double last = 0.0;
    for (double r = 0.0; r < 40.0; r = r * 1.07 + 1e-4) {
      const double s = slip_ratio(V, r);
      CHECK(s >= last);
      last = s;
    }
  }
  for (double r : speeds()) {
    double last = 1.0;
    for (double V = 0.0; V < 40.0; V = V * 1.07 + 1e-4) {
      const double s = slip_ratio(V, r);
      CHECK(s <= last);
      last = s;
    }
  }
}

TEST_CASE("any finite input gives a slip in [0, max_slip_ratio], never NaN") {
  const double big = DBL_MAX, tiny = DBL_TRUE_MIN;
  const std::vector<double> special{0.0, -0.0, tiny, -tiny, DBL_MIN, 1e-300, 1e-9, 0.01, 1.0, 1e9, 1e300, big,
                                    -1e-300, -0.01, -1.0, -1e300, -big};
  std::vector<double> values = special;
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> exponent(-320.0, 308.0), sign(-1.0, 1.0);
  for (int k = 0; k < 20000; ++k) values.push_back(std::copysign(std::pow(10.0, exponent(rng)), sign(rng)));
  std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
  auto check = [](double V, double r, double v_eps) {
    const double s = slip_ratio(V, r, v_eps);
    if (!(s >= 0.0 && s <= max_slip_ratio))
      FAIL_CHECK("slip_ratio(" << V << ", " << r << ", " << v_eps << ") = " << s);
  };
  for (double V : special)
    for (double r : special)
      for (double v_eps : {tiny, 1e-300, 0.01, 1e300, big}) check(V, r, v_eps);
  for (int k = 0; k < 200000; ++k) check(values[pick(rng)], values[pick(rng)], default_slip_speed);
  CHECK(max_slip_ratio < 1.0);
  CHECK(max_slip_ratio == 1.0 - 1e-9);
}

TEST_CASE("the largest slip is a valid solver input") {
  terrawheel::Solver solver(terrawheel::presets::muro1993_wheel(), terrawheel::presets::muro1993_terrain());
  // far past the end of the branch there is no equilibrium, but the input itself is accepted
  const terrawheel::Result r = solver.try_solve(slip_ratio(0.0, 3.0));
  CHECK(r.status != terrawheel::Status::InvalidInput);
  CHECK(solver.try_solve(slip_ratio(0.0, 0.0)).converged());
  CHECK(solver.try_solve(slip_ratio(1.8, 2.0)).converged());
}

TEST_CASE("NaN, infinite speeds and a bad v_eps throw std::invalid_argument naming the argument") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(slip_ratio(nan, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(1.0, nan), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(nan, nan), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(inf, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(1.0, -inf), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(1.0, 2.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(1.0, 2.0, -0.01), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(1.0, 2.0, nan), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(1.0, 2.0, inf), std::invalid_argument);
  CHECK(thrown_by(nan, 1.0).find("vehicle_speed") != std::string::npos);
  CHECK(thrown_by(1.0, nan).find("peripheral_speed") != std::string::npos);
  CHECK(thrown_by(1.0, 2.0, 0.0).find("v_eps") != std::string::npos);
  CHECK(thrown_by(nan, 1.0).find("finite") != std::string::npos);
}
