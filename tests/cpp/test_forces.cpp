// SPDX-License-Identifier: MIT
// Forces of one trial state (eqs. 21-35): the integrals of evaluate_forces against direct quadratures of the
// stress field, the printed slip-sinkage sum, limits of eqs. 31-33, the domain, and the exact Jacobian the solver
// uses against finite differences.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/forces.hpp>
#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace terrawheel;

namespace {

const Wheel paper_wheel = presets::muro1993_wheel();
const Terrain paper_terrain = presets::muro1993_terrain();

ModelOptions with_switch(SwitchPoint sp, VelocityEffect ve = VelocityEffect::LoadingOnly) {
  ModelOptions o;
  o.switch_point = sp;
  o.velocity_effect = ve;
  return o;
}

struct Reading {
  const char* name;
  ModelOptions options;
  double ca;  // adhesion [Pa]
};

const std::vector<Reading> readings{
    {"default", {}, 0.0},
    {"adhesion 3 kPa", {}, 3000.0},
    {"BottomDeadCentre", with_switch(SwitchPoint::BottomDeadCentre), 0.0},
    {"MaxStress", with_switch(SwitchPoint::MaxStress), 0.0},
    {"MaxStress, LoadingAndUnloading", with_switch(SwitchPoint::MaxStress, VelocityEffect::LoadingAndUnloading), 0.0},
    {"LoadingAndUnloading, adhesion", with_switch(SwitchPoint::MaxDeformation, VelocityEffect::LoadingAndUnloading),
     3000.0},
    {"adhesion 10 kPa", {}, 10000.0},
};

/// Integral over [-theta_r, theta_f] of f(StressPoint), split at every point where the stress field is not
/// smooth, each piece by a 200-node rule with the end-point-smoothing map.
template <class F>
double contact_integral(const ContactStress& c, F&& f) {
  std::vector<double> pts{-c.theta_r(), c.theta_f()};
  for (double x : {c.theta_switch(), c.theta_dmax(), c.theta_back()})
    if (x > -c.theta_r() && x < c.theta_f()) pts.push_back(x);
  if (c.adhesion() > 0.0) {
    // with adhesion sigma is clamped at 0 and the vertical traction p_v can turn negative (eq. 29 clamps p_v^c1):
    // kinks of the integrands, found here by a scan and bisection, independently of the engine
    const auto sign_changes = [&](auto&& g) {
      const int n = 2000;
      const double a = -c.theta_r(), h = (c.theta_f() + c.theta_r()) / n;
      for (int k = 0; k < n; ++k) {
        double lo = a + k * h, hi = lo + h;
        if ((g(lo) > 0.0) == (g(hi) > 0.0)) continue;
        for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
          const double mid = 0.5 * (lo + hi);
          ((g(mid) > 0.0) == (g(lo) > 0.0) ? lo : hi) = mid;
        }
        pts.push_back(0.5 * (lo + hi));
      }
    };
    sign_changes([&](double th) { return c.sigma_numerator(th); });
    sign_changes([&](double th) {
      const StressPoint s = c.at(th);
      return s.p * std::cos(s.theta - s.delta);
    });
  }
  std::sort(pts.begin(), pts.end());
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k)
    sum += integrate(smoothed_gauss_legendre(200), pts[k], pts[k + 1], [&](double th) { return f(c.at(th)); });
  return sum;
}

Result solve(const Reading& r, double slip, Terrain& t) {
  t = paper_terrain;
  t.ca = r.ca;
  Solver solver(paper_wheel, t, r.options);
  const Result out = solver.try_solve(slip);
  REQUIRE(out.converged());
  return out;
}

}  // namespace

TEST_CASE("eqs. 21, 22, 29, 32: evaluate_forces equals direct quadratures of the stress field") {
  const double R = paper_wheel.radius, B = paper_wheel.width;
  for (const Reading& rd : readings)
    for (double slip : {0.0, 0.1, 0.25}) {
      Terrain t;
      const Result r = solve(rd, slip, t);
      INFO(std::string(rd.name) << ", slip " << slip);
      const ContactStress c(paper_wheel, t, rd.options, slip, r.theta_f, r.theta_r, r.td);
      const ContactForces f = evaluate_forces(paper_wheel, t, rd.options, smoothed_gauss_legendre(24), slip,
                                              r.theta_f, r.theta_r, r.td);
      auto pv = [](const StressPoint& s) { return s.p * std::cos(s.theta - s.delta); };  // vertical part of p
      // eq. 21: W = B R int (sigma cos + tau sin); p cos(theta - delta) is the same thing
      const double W = B * R * contact_integral(c, pv);
      const double W2 = B * R * contact_integral(c, [](const StressPoint& s) {
        return s.sigma * std::cos(s.theta) + s.tau * std::sin(s.theta);
      });
      CHECK(W == doctest::Approx(W2).epsilon(1e-13));
      CHECK(f.load == doctest::Approx(W).epsilon(1e-11));
      CHECK(W == doctest::Approx(paper_wheel.load).epsilon(1e-9));  // and it is the axle load (equilibrium)
      // eq. 22
      const double Qd = B * R * R * contact_integral(c, [](const StressPoint& s) { return s.tau; });
      CHECK(f.torque == doctest::Approx(Qd).epsilon(1e-11));
      // eq. 32, both readings of A6
      const double m = contact_integral(c, [&](const StressPoint& s) { return pv(s) * std::sin(s.theta); });
      CHECK(f.ed0 == doctest::Approx(B * R * R * m / paper_wheel.load).epsilon(1e-11).scale(1e-12));
      ModelOptions lit = rd.options;
      lit.eccentricity_moment = EccentricityMoment::Literal;
      const double ml = contact_integral(c, [&](const StressPoint& s) {
        return pv(s) * std::sin(s.theta) * std::cos(s.theta);
      });
      const ContactForces fl =
          evaluate_forces(paper_wheel, t, lit, smoothed_gauss_legendre(24), slip, r.theta_f, r.theta_r, r.td);
      CHECK(fl.ed0 == doctest::Approx(B * R * R * ml / paper_wheel.load).epsilon(1e-11).scale(1e-12));
      // eq. 29, A4 Integral: s_s = c0 j_s^c2 int_0^1 p_v(theta(t))^c1 c2 t^(c2 - 1) dt, theta(t) = tf - t span
      const double span = r.theta_f + r.theta_r, js = r.contact_length * slip / (1 - slip);
      const double ss = t.c0 * std::pow(js, t.c2) * t.c2 / span * contact_integral(c, [&](const StressPoint& s) {
        const double tt = (r.theta_f - s.theta) / span;
        return std::pow(std::max(pv(s), 0.0), t.c1) * (tt > 0 ? std::pow(tt, t.c2 - 1) : 0.0);
      });
      CHECK(f.slip_sinkage == doctest::Approx(ss).epsilon(1e-11).scale(1e-15));
      CHECK(f.ground_slip == doctest::Approx(js).epsilon(1e-15).scale(1e-15));  // eq. 28
    }
}

TEST_CASE("eq. 29 as printed (LiteralSum): the sum over N steps scales like N^(1 - c2)") {
  // with the same state, (j_s/N)^c2 summed over N samples of p_v^c1 is N^(1 - c2) times a Riemann sum
  const Result r = Solver(paper_wheel, paper_terrain).solve(0.1);
  auto literal = [&](int n) {
    ModelOptions o;
    o.slip_sinkage = SlipSinkage::LiteralSum;
    o.slip_sinkage_steps = n;
    return evaluate_forces(paper_wheel, paper_terrain, o, smoothed_gauss_legendre(24), 0.1, r.theta_f, r.theta_r,
                           r.td)
        .slip_sinkage;
  };
  const double c2 = paper_terrain.c2;
  const double s100 = literal(100), s1000 = literal(1000), s10000 = literal(10000);
  CHECK(s1000 / s100 == doctest::Approx(std::pow(10.0, 1 - c2)).epsilon(1e-2));
  CHECK(s10000 / s1000 == doctest::Approx(std::pow(10.0, 1 - c2)).epsilon(2e-3));
  // one step: c0 p_v(-theta_r)^c1 j_s^c2, the exit, where the soil is unloaded: nothing
  CHECK(literal(1) == doctest::Approx(0.0).scale(1e-12));
  // c2 = 1: the sum no longer depends on N and tends to the integral reading
  Terrain t = paper_terrain;
  t.c2 = 1.0;
  ModelOptions a, b;
  a.slip_sinkage = SlipSinkage::LiteralSum;
  a.slip_sinkage_steps = 20000;
  const double sum = evaluate_forces(paper_wheel, t, a, smoothed_gauss_legendre(24), 0.1, r.theta_f, r.theta_r,
                                     r.td).slip_sinkage;
  const double integral = evaluate_forces(paper_wheel, t, b, smoothed_gauss_legendre(24), 0.1, r.theta_f,
                                          r.theta_r, r.td).slip_sinkage;
  CHECK(sum == doctest::Approx(integral).epsilon(1e-3));
}

TEST_CASE("eq. 33: ed = ed0 without slip sinkage when theta_f' is the entry of the wheel at depth s0 + s_s") {
  for (auto entry : {CorrectedEntry::WheelDepth, CorrectedEntry::Literal}) {
    ModelOptions o;
    o.corrected_entry = entry;
    const Result r = Solver(paper_wheel, paper_terrain, o).solve(0.0);
    REQUIRE(r.ss == 0.0);
    if (entry == CorrectedEntry::WheelDepth)
      CHECK(r.ed == doctest::Approx(r.ed0).epsilon(1e-14));
    else
      CHECK(r.ed < r.ed0);  // the literal reading takes the rut depth s0 - u0: a shallower entry, a smaller ed
  }
}

TEST_CASE("eq. 31: no rut, no compaction resistance; Lcd grows with the rut depth") {
  // a trial state with more rebound than sinkage (theta_r > theta_f) and no slip: s = s0 - u0 < 0
  const ModelOptions o;
  const ContactForces f =
      evaluate_forces(paper_wheel, paper_terrain, o, smoothed_gauss_legendre(24), 0.0, 0.3, 0.35, 0.0);
  REQUIRE(f.domain == Domain::Inside);
  CHECK(f.sinkage < 0.0);
  CHECK(f.compaction == 0.0);
  CHECK(f.td_model == doctest::Approx(f.torque / paper_wheel.radius * std::cos(f.theta_ed)).epsilon(1e-15));
  double previous = 0.0;
  for (double tf : {0.4, 0.5, 0.6, 0.7}) {
    const ContactForces g =
        evaluate_forces(paper_wheel, paper_terrain, o, smoothed_gauss_legendre(24), 0.1, tf, 0.2, 0.0);
    REQUIRE(g.domain == Domain::Inside);
    CHECK(g.compaction > previous);
    previous = g.compaction;
  }
}

TEST_CASE("a rut reaching the axle is outside the domain (SinksPastRadius)") {
  const ModelOptions o;
  const QuadratureRule& rule = smoothed_gauss_legendre(24);
  // high slip: a large ground slip j_s and a slip sinkage that with s0 passes R
  const ContactForces f = evaluate_forces(paper_wheel, paper_terrain, o, rule, 0.9, 1.3, 0.5, 0.0);
  CHECK(f.s0 + f.slip_sinkage >= paper_wheel.radius);
  CHECK(f.domain == Domain::SinksPastRadius);
  CHECK(evaluate_forces(paper_wheel, paper_terrain, o, rule, 0.1, 0.5 * M_PI, 0.2, 0.0).domain ==
        Domain::SinksPastRadius);
  CHECK(evaluate_forces(paper_wheel, paper_terrain, o, rule, 0.1, 0.6, 0.2, 0.0).domain == Domain::Inside);
}

TEST_CASE("the exact Jacobian (dual numbers) equals central differences of the residuals") {
  using D = detail::Dual<3>;
  const QuadratureRule& rule = smoothed_gauss_legendre(NumericalOptions{}.quadrature_nodes);
  const double W = paper_wheel.load;
  for (const Reading& rd : readings) {
    Terrain t;
    const Result r = solve(rd, 0.1, t);
    struct Trial {
      const char* name;
      std::array<double, 3> x;  // theta_f, theta_r, Td/W
      double h, tolerance;
    };
    // At the equilibrium q reaches 0 exactly at the exit, and for a larger theta_r the rear of the contact is
    // clamped at q = 0: the residuals are C1 but not C2 there, the differences converge like h. In front of it
    // (a shorter rear contact, q > 0 at the exit) the residuals are smooth.
    const std::vector<Trial> trials{
        {"equilibrium", {r.theta_f, r.theta_r, r.td / W}, 1e-8, 2e-6},
        {"off equilibrium", {r.theta_f + 0.03, r.theta_r - 0.02, r.td / W + 0.05}, 1e-5, 1e-8},
        {"off equilibrium, lighter", {r.theta_f - 0.01, r.theta_r - 0.03, r.td / W - 0.1}, 1e-5, 1e-8}};
    for (const Trial& tr : trials) {
      const auto& x = tr.x;
      INFO(std::string(rd.name) << ", " << std::string(tr.name) << " (" << x[0] << ", " << x[1] << ", " << x[2] << ")");
      const auto exact = detail::evaluate_forces<D>(paper_wheel, t, rd.options, rule, 0.1, D::variable(x[0], 0),
                                                    D::variable(x[1], 1), D::variable(x[2], 2) * W);
      REQUIRE(exact.domain == Domain::Inside);
      const ContactForces plain = evaluate_forces(paper_wheel, t, rd.options, rule, 0.1, x[0], x[1], x[2] * W);
      for (int i = 0; i < 3; ++i) CHECK(std::abs(exact.residual[i].v - plain.residual[i]) < 1e-13);
      for (int j = 0; j < 3; ++j) {
        auto at = [&](double step) {
          std::array<double, 3> y = x;
          y[j] += step;
          const ContactForces f = evaluate_forces(paper_wheel, t, rd.options, rule, 0.1, y[0], y[1], y[2] * W);
          REQUIRE(f.domain == Domain::Inside);
          return f.residual;
        };
        const double h = tr.h;
        const auto up = at(h), down = at(-h), up2 = at(2 * h), down2 = at(-2 * h);
        for (int i = 0; i < 3; ++i) {
          const double fd = (8 * (up[i] - down[i]) - (up2[i] - down2[i])) / (12 * h);
          INFO("d residual " << i << " / d x" << j << ": exact " << exact.residual[i].g[j] << ", differences " << fd);
          CHECK(std::abs(exact.residual[i].g[j] - fd) <= tr.tolerance * (std::abs(fd) + 0.1));
        }
      }
    }
  }
}
