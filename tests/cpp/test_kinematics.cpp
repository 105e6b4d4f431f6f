// SPDX-License-Identifier: MIT
// Rim kinematics (eqs. 2-4, 11, 15, 16): the closed forms of kinematics.hpp against the paper's integrals,
// derivatives and geometry.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/kinematics.hpp>
#include <terrawheel/quadrature.hpp>

#include <array>
#include <cmath>
#include <vector>

using namespace terrawheel;

namespace {

constexpr double R = 0.16;       // paper's wheel radius [m]
constexpr double RW = 0.0707;    // paper's peripheral speed [m/s]
constexpr double OMEGA = RW / R; // angular velocity [1/s]

const std::vector<double> slips{0.0, 0.1, 0.5, 0.9};
const std::vector<double> alphas{-0.3, -0.15, 0.0, 0.15, 0.3};
const std::vector<double> entries{0.3, 0.6, 1.2};

/// Integrand of eq. 15 as printed: |v|/omega times the sine of (t + alpha + angle of the rim-point velocity
/// measured from the rim tangent). The printed atan((1-i) sin t / (1 - (1-i) cos t)) has a denominator >= 0 for
/// i in [0, 1), so the principal branch is the right one; atan2 gives the same value and is also defined at the
/// instantaneous centre (i = 0, t = 0), where |v| = 0.
double eq15_integrand(double t, double slip, double alpha) {
  const double c = 1.0 - slip;
  const double speed = std::sqrt(c * c - 2.0 * c * std::cos(t) + 1.0);
  const double eta = std::atan2(c * std::sin(t), 1.0 - c * std::cos(t));
  return R * speed * std::sin(t + alpha + eta);
}

/// Eq. 15 by Gauss-Legendre on [theta, theta_f] (the integrand is smooth: high order converges spectrally).
double eq15(double theta, double theta_f, double slip, double alpha, int n = 48) {
  return integrate(gauss_legendre(n), theta, theta_f, [&](double t) { return eq15_integrand(t, slip, alpha); });
}

/// Angles from behind the bottom-dead-centre up to (not including) the entry.
std::vector<double> angles(double theta_f) {
  return {-0.45, -0.2, -0.01, 0.0, 0.07, 0.5 * theta_f, theta_f - 0.02, theta_f - 1e-6};
}

}  // namespace

TEST_CASE("eq. 15 by quadrature, as printed, equals the closed-form locus to 1e-12") {
  double worst = 0.0;
  for (double slip : slips)
    for (double alpha : alphas)
      for (double tf : entries) {
        const Kinematics k(R, RW, slip, tf, alpha);
        for (double th : angles(tf)) {
          const double quad = eq15(th, tf, slip, alpha);
          const double err = std::abs(k.locus(th) - quad) / R;
          worst = std::max(worst, err);
          INFO("slip " << slip << " alpha " << alpha << " theta_f " << tf << " theta " << th);
          CHECK(err < 1e-12);
        }
      }
  MESSAGE("largest |closed form - quadrature of eq. 15| / R = " << worst);
}

TEST_CASE("the quadrature of eq. 15 is converged: doubling the nodes changes nothing") {
  // a guard on the reference itself: a wrong branch of atan would make the integrand jump and the rule converge
  // slowly, which this would show
  for (double slip : slips)
    for (double alpha : alphas) {
      const double a = eq15(-0.45, 1.2, slip, alpha, 24), b = eq15(-0.45, 1.2, slip, alpha, 48);
      CHECK(std::abs(a - b) / R < 1e-13);
    }
}

TEST_CASE("the principal atan of eq. 15 is the angle of the rim-point velocity") {
  // v / (R omega) = ((1 - i) - cos t, -sin t) relative to the ground; its component along the unit vector
  // u = (-sin alpha, -cos alpha) is sin(t + alpha) - (1 - i) sin alpha. Eq. 15's form must give the same.
  for (double slip : slips)
    for (double alpha : alphas)
      for (double t = -0.8; t <= 1.3; t += 0.0625) {
        const double c = 1.0 - slip;
        const double vx = c - std::cos(t), vy = -std::sin(t);
        const double along_u = -vx * std::sin(alpha) - vy * std::cos(alpha);
        CHECK(eq15_integrand(t, slip, alpha) / R == doctest::Approx(along_u).epsilon(1e-13).scale(1.0));
        // the printed form with the plain atan (defined away from the instantaneous centre)
        if (!(slip == 0.0 && t == 0.0)) {
          const double printed = std::sqrt(c * c - 2 * c * std::cos(t) + 1) *
                                 std::sin(t + alpha + std::atan(c * std::sin(t) / (1 - c * std::cos(t))));
          CHECK(printed == doctest::Approx(along_u).epsilon(1e-13).scale(1.0));
        }
      }
}

TEST_CASE("at i = 0, alpha = 0 the locus is the sinkage z = R(cos theta - cos theta_f) (eq. 11)") {
  for (double tf : entries) {
    const Kinematics k(R, RW, 0.0, tf, 0.0);
    for (double th : angles(tf)) CHECK(k.locus(th) == doctest::Approx(R * (std::cos(th) - std::cos(tf))).epsilon(1e-15).scale(R));
    CHECK(std::abs(k.locus(tf)) < 1e-17);
    // static sinkage s0 at M (eq. 12)
    CHECK(k.locus(0.0) == doctest::Approx(R * (1 - std::cos(tf))).epsilon(1e-15));
  }
}

TEST_CASE("the locus is the displacement of the rim point since entry, along the resultant force") {
  // Rim point at angle theta (time t = (theta_f - theta)/omega): axle at x = V t = R(1 - i)(theta_f - theta)
  // (eq. 25), point at (x + R sin theta, R - R cos theta) relative to the axle's start height. The soil is pushed
  // along u = (-sin alpha, -cos alpha).
  for (double slip : slips)
    for (double alpha : alphas)
      for (double tf : entries) {
        const Kinematics k(R, RW, slip, tf, alpha);
        auto pos = [&](double th) {
          const double x = R * (1 - slip) * (tf - th) + R * std::sin(th);
          const double y = -R * std::cos(th);
          return std::array<double, 2>{x, y};
        };
        const auto p0 = pos(tf);
        for (double th : angles(tf)) {
          const auto p = pos(th);
          const double along_u = -(p[0] - p0[0]) * std::sin(alpha) - (p[1] - p0[1]) * std::cos(alpha);
          CHECK(k.locus(th) == doctest::Approx(along_u).epsilon(1e-14).scale(R));
        }
      }
}

TEST_CASE("Vp = -omega dd/dtheta (eq. 16), by a fourth-order central difference") {
  const double h = 1e-3;
  for (double slip : slips)
    for (double alpha : alphas)
      for (double tf : entries) {
        const Kinematics k(R, RW, slip, tf, alpha);
        for (double th : angles(tf)) {
          const double dd = (-k.locus(th + 2 * h) + 8 * k.locus(th + h) - 8 * k.locus(th - h) + k.locus(th - 2 * h)) /
                            (12 * h);
          CHECK(k.loading_speed(th) == doctest::Approx(-OMEGA * dd).epsilon(1e-10).scale(RW));
        }
      }
}

TEST_CASE("Vp as the component of the rim-point velocity on the resultant force (eq. 16 as printed)") {
  for (double slip : slips)
    for (double alpha : alphas) {
      const Kinematics k(R, RW, slip, 0.6, alpha);
      for (double th : angles(0.6)) CHECK(k.loading_speed(th) == doctest::Approx(OMEGA * eq15_integrand(th, slip, alpha)).epsilon(1e-13).scale(RW));
    }
}

TEST_CASE("d is largest at theta_dmax, where Vp = 0") {
  for (double slip : slips)
    for (double alpha : alphas) {
      const Kinematics k(R, RW, slip, 1.2, alpha);
      const double tm = k.theta_dmax();
      CHECK(std::abs(k.loading_speed(tm)) < 1e-16);
      CHECK(tm == doctest::Approx(std::asin((1 - slip) * std::sin(alpha)) - alpha).epsilon(1e-15).scale(1.0));
      for (double h : {1e-3, 1e-2, 0.1, 0.3}) {
        CHECK(k.locus(tm + h) < k.locus(tm));
        CHECK(k.locus(tm - h) < k.locus(tm));
      }
      // Vp > 0 in front (soil being loaded), < 0 behind (unloading)
      CHECK(k.loading_speed(tm + 0.05) > 0.0);
      CHECK(k.loading_speed(tm - 0.05) < 0.0);
      // alpha = 0: the largest deformation is at M; alpha > 0 puts it behind M, alpha < 0 in front
      if (alpha == 0.0) CHECK(tm == 0.0);
      if (slip == 0.0) CHECK(std::abs(tm) < 1e-15);  // no slip: d is largest at M whatever alpha
      if (alpha > 0.0 && slip > 0.0) CHECK(tm < 0.0);
      if (alpha < 0.0 && slip > 0.0) CHECK(tm > 0.0);
    }
}

TEST_CASE("amount of slip j_d (eq. 4): zero at entry, growing towards the rear") {
  for (double slip : slips)
    for (double tf : entries) {
      const Kinematics k(R, RW, slip, tf, 0.1);
      CHECK(k.slip_amount(tf) == 0.0);
      double previous = 0.0;
      for (double th = tf - 0.01; th > -0.6; th -= 0.01) {
        const double j = k.slip_amount(th);
        CHECK(j > previous);  // strictly increasing for i in (0, 1); at i = 0 only stationary at M
        previous = j;
      }
    }
}

TEST_CASE("the slip velocity Vs = R omega (1 - (1 - i) cos theta) (eq. 3) integrates to j_d (eq. 4)") {
  const QuadratureRule rule = gauss_legendre(24);
  for (double slip : slips)
    for (double tf : entries) {
      const Kinematics k(R, RW, slip, tf, -0.2);
      auto vs = [&](double th) { return RW * (1.0 - (1.0 - slip) * std::cos(th)); };
      for (double th : angles(tf)) {
        // j_d = integral of Vs dt from entry, dt = -dtheta / omega
        const double j = integrate(rule, th, tf, vs) / OMEGA;
        CHECK(k.slip_amount(th) == doctest::Approx(j).epsilon(1e-14).scale(R));
      }
      // Vs is smallest at M, where it is R omega - V = R omega i (eq. 3 with eq. 2)
      CHECK(vs(0.0) == doctest::Approx(RW * slip).scale(RW).epsilon(1e-15));
      CHECK(vs(0.1) > vs(0.0));
      CHECK(vs(-0.1) > vs(0.0));
    }
}
