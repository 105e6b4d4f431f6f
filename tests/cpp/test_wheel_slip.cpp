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

#include <terrawheel/wheel_slip.hpp>

using terrawheel::slip_ratio;

namespace {

std::vector<double> speeds() { return {1e-6, 0.005, 0.01, 0.02, 0.05, 0.1, 0.3, 1.0, 2.5, 7.0, 13.0, 30.0}; }

std::string thrown_by(double V, double r_omega) {
  try {
    slip_ratio(V, r_omega);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("driving: the slip ratio is eq. 2; braking: the skid R omega / V - 1") {
  for (double r : speeds())
    for (double V : speeds()) {
      CAPTURE(V);
      CAPTURE(r);
      if (V < r) CHECK(slip_ratio(V, r) == doctest::Approx(1.0 - V / r).epsilon(1e-15));
      if (V > r) CHECK(slip_ratio(V, r) == doctest::Approx(r / V - 1.0).epsilon(1e-15));
      if (V == r) CHECK(slip_ratio(V, r) == 0.0);
    }
  CHECK(slip_ratio(0.9, 1.0) == doctest::Approx(0.1).epsilon(1e-15));
  CHECK(slip_ratio(1.0, 0.9) == doctest::Approx(-0.1).epsilon(1e-14));
  CHECK(slip_ratio(2.0, 0.0) == -1.0);  // the locked wheel
  CHECK(slip_ratio(0.0, 2.0) == 1.0);   // a wheel spinning in place
  CHECK(slip_ratio(0.0, 0.0) == 0.0);   // rest: the static state, by definition
  CHECK(slip_ratio(-0.0, 0.0) == 0.0);
}

TEST_CASE("reversing gives the slip of the mirrored motion; opposite signs give |i| > 1, not clamped") {
  for (double r : speeds())
    for (double V : speeds()) {
      CHECK(slip_ratio(-V, -r) == slip_ratio(V, r));
      CHECK(std::abs(slip_ratio(V, -r)) > 1.0);  // the wheel turns against its travel
      CHECK(std::abs(slip_ratio(-V, r)) > 1.0);
      CHECK(std::abs(slip_ratio(V, -r)) == doctest::Approx((V + r) / std::max(V, r)).epsilon(1e-15));
    }
  CHECK(slip_ratio(1.0, -1.0) == -2.0);
  CHECK(slip_ratio(-1.0, 1.0) == 2.0);  // sgn(0) = +1
  CHECK(slip_ratio(-0.1, 1.0) == doctest::Approx(1.1).epsilon(1e-15));
}

TEST_CASE("the slip increases with the rim speed and decreases with the travel speed") {
  for (double V : speeds()) {
    double last = -1.0;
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

TEST_CASE("any finite input gives a slip in [-2, 2], never NaN, never overflow") {
  const double big = DBL_MAX, tiny = DBL_TRUE_MIN;
  const std::vector<double> special{0.0, -0.0, tiny, -tiny, DBL_MIN, 1e-300, 1e-9, 0.01, 1.0, 1e9, 1e300, big,
                                    -1e-300, -0.01, -1.0, -1e300, -big};
  std::vector<double> values = special;
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> exponent(-320.0, 308.0), sign(-1.0, 1.0);
  for (int k = 0; k < 20000; ++k) values.push_back(std::copysign(std::pow(10.0, exponent(rng)), sign(rng)));
  std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
  auto check = [](double V, double r) {
    const double s = slip_ratio(V, r);
    if (!(s >= -2.0 && s <= 2.0)) FAIL_CHECK("slip_ratio(" << V << ", " << r << ") = " << s);
    // same-signed speeds: inside [-1, 1], the states of the model
    const bool same_sign = (V >= 0.0 && r >= 0.0) || (V <= 0.0 && r <= 0.0);
    if (same_sign && !(s >= -1.0 && s <= 1.0)) FAIL_CHECK("slip_ratio(" << V << ", " << r << ") = " << s);
  };
  for (double V : special)
    for (double r : special) check(V, r);
  for (int k = 0; k < 200000; ++k) check(values[pick(rng)], values[pick(rng)]);
  CHECK(slip_ratio(big, -big) == -2.0);
}

TEST_CASE("NaN and infinite speeds throw std::invalid_argument naming the argument") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(slip_ratio(nan, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(1.0, nan), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(nan, nan), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(inf, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(slip_ratio(1.0, -inf), std::invalid_argument);
  CHECK(thrown_by(nan, 1.0).find("travel_speed") != std::string::npos);
  CHECK(thrown_by(1.0, nan).find("peripheral_speed") != std::string::npos);
  CHECK(thrown_by(nan, 1.0).find("finite") != std::string::npos);
}
