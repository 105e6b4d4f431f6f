// SPDX-License-Identifier: MIT
// Quadrature: the Gauss-Legendre rule, the end-point-smoothing map, the process-wide cache, and the convergence
// of every integral of the model (eqs. 21, 22, 29, 31, 32) at a converged state, for every reading that changes
// an integrand.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/forces.hpp>
#include <terrawheel/presets.hpp>
#include <terrawheel/quadrature.hpp>
#include <terrawheel/solver.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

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

TEST_CASE("Gauss-Legendre nodes: in (0, 1), increasing, symmetric, positive weights summing to 1") {
  for (int n : {2, 7, 24, 64, 128, 256}) {
    const QuadratureRule r = gauss_legendre(n);
    REQUIRE(r.size() == n);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      CHECK(r.x(i) > 0.0);
      CHECK(r.x(i) < 1.0);
      CHECK(r.w(i) > 0.0);
      if (i) CHECK(r.x(i) > r.x(i - 1));
      CHECK(r.x(i) + r.x(n - 1 - i) == doctest::Approx(1.0).epsilon(1e-15));
      CHECK(r.w(i) == doctest::Approx(r.w(n - 1 - i)).epsilon(1e-13));
      sum += r.w(i);
    }
    CHECK(sum == doctest::Approx(1.0).epsilon(1e-14));
  }
  // a known rule: 3 points on [-1, 1] at 0, +-sqrt(3/5) with weights 8/9, 5/9
  const QuadratureRule r3 = gauss_legendre(3);
  CHECK(r3.x(0) == doctest::Approx(0.5 * (1 - std::sqrt(0.6))).epsilon(1e-15));
  CHECK(r3.x(1) == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(r3.w(1) == doctest::Approx(4.0 / 9.0).epsilon(1e-15));
  CHECK(r3.w(0) == doctest::Approx(5.0 / 18.0).epsilon(1e-15));
}

TEST_CASE("smoothed rule: the map phi(t) = 35t^4 - 84t^5 + 70t^6 - 20t^7 composed with Gauss-Legendre") {
  for (int n : {4, 16, 32}) {
    const QuadratureRule plain = gauss_legendre(n), s = smoothed(plain);
    REQUIRE(s.size() == n);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double t = plain.x(i);
      // phi without cancellation: t^4 (35 - 84 t + 70 t^2 - 20 t^3), and 1 - phi(1 - t) past the middle
      auto phi = [](double u) { return std::pow(u, 4) * (35 - 84 * u + 70 * u * u - 20 * u * u * u); };
      const double x = t <= 0.5 ? phi(t) : 1.0 - phi(1.0 - t);
      CHECK(s.x(i) == doctest::Approx(x).epsilon(1e-14).scale(1e-30));
      CHECK(s.w(i) == doctest::Approx(plain.w(i) * 140 * std::pow(t * (1 - t), 3)).epsilon(1e-14).scale(1e-30));
      CHECK(s.x(i) + s.x(n - 1 - i) == doctest::Approx(1.0).epsilon(1e-14));  // phi(1 - t) = 1 - phi(t)
      if (i) CHECK(s.x(i) > s.x(i - 1));
      sum += s.w(i);
    }
    CHECK(sum == doctest::Approx(1.0).epsilon(1e-15));  // phi' has degree 6: exact from n = 4
    // x^k becomes a polynomial of degree 7k + 6 in t: exact while 7k + 6 <= 2n - 1
    for (int k = 0; 7 * k + 6 <= 2 * n - 1; ++k)
      CHECK(integrate(s, 0.0, 1.0, [k](double x) { return std::pow(x, k); }) ==
            doctest::Approx(1.0 / (k + 1)).epsilon(1e-14));
  }
}

TEST_CASE("the smoothing map matters: x^0.757 converges algebraically with plain Gauss-Legendre") {
  // (d_s - d)^n2 at the switch, d^n1 at the entry: plain Gauss-Legendre converges like n^-(2 + 2 beta); the map
  // turns x^beta into t^(4 beta + 3) and the error falls like n^-(8 beta + 8)
  const double beta = 0.757, exact = 1.0 / (1.0 + beta);
  auto f = [beta](double x) { return std::pow(x, beta); };
  std::string table = "\n   n   plain GL    smoothed GL\n";
  double plain_prev = 0.0;
  for (int n : {4, 8, 16, 32, 64}) {
    const double plain = std::abs(integrate(gauss_legendre(n), 0.0, 1.0, f) - exact) / exact;
    const double smooth = std::abs(integrate(smoothed_gauss_legendre(n), 0.0, 1.0, f) - exact) / exact;
    char line[80];
    std::snprintf(line, sizeof line, "%4d   %9.2e   %9.2e\n", n, plain, smooth);
    table += line;
    if (n >= 8) {
      // doubling n gains only a factor 2^3.5 ~ 11 with the plain rule
      CHECK(plain / plain_prev > 1.0 / 20.0);
      CHECK(plain / plain_prev < 1.0 / 6.0);
    }
    if (n >= 16) {
      CHECK(plain > 1e-8);
      CHECK(smooth < 1e-12);
      CHECK(plain > 1e4 * smooth);
    }
    plain_prev = plain;
  }
  MESSAGE("relative error of the integral of x^0.757 over [0, 1]:" << table);
  // the same at the other end of the interval
  auto g = [](double x) { return std::pow(1.0 - x, 0.809); };
  CHECK(integrate(smoothed_gauss_legendre(24), 0.0, 1.0, g) == doctest::Approx(1.0 / 1.809).epsilon(1e-13));
  CHECK(std::abs(integrate(gauss_legendre(24), 0.0, 1.0, g) - 1.0 / 1.809) > 1e-7);
}

TEST_CASE("integrate: linear in the interval, a > b gives the negative") {
  const QuadratureRule& r = smoothed_gauss_legendre(24);
  auto f = [](double x) { return std::cos(x); };
  const double ab = integrate(r, 0.2, 1.1, f);
  CHECK(ab == doctest::Approx(std::sin(1.1) - std::sin(0.2)).epsilon(1e-15));
  CHECK(integrate(r, 1.1, 0.2, f) == doctest::Approx(-ab).epsilon(1e-15));
  CHECK(integrate(r, 0.2, 0.2, f) == 0.0);
}

TEST_CASE("the smoothed rule is cached: one object per order, the same for every thread") {
  const QuadratureRule& a = smoothed_gauss_legendre(24);
  const QuadratureRule& b = smoothed_gauss_legendre(24);
  CHECK(&a == &b);
  const QuadratureRule fresh = smoothed(gauss_legendre(24));
  for (int i = 0; i < 24; ++i) {
    CHECK(a.x(i) == fresh.x(i));
    CHECK(a.w(i) == fresh.w(i));
  }
  // eight threads asking at once for an order nobody has built yet
  constexpr int threads = 8;
  std::array<const QuadratureRule*, threads> seen{};
  std::atomic<int> ready{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      ++ready;
      while (ready.load() < threads) std::this_thread::yield();
      seen[t] = &smoothed_gauss_legendre(97);
    });
  for (auto& th : pool) th.join();
  for (int t = 1; t < threads; ++t) CHECK(seen[t] == seen[0]);
  CHECK(seen[0]->size() == 97);
}

namespace {

struct Case {
  const char* name;
  ModelOptions options;
};

ModelOptions option(void (*set)(ModelOptions&)) {
  ModelOptions o;
  set(o);
  return o;
}

const std::vector<Case> cases{
    {"default", {}},
    {"MaxStress", option([](ModelOptions& o) { o.switch_point = SwitchPoint::MaxStress; })},
    {"BottomDeadCentre", option([](ModelOptions& o) { o.switch_point = SwitchPoint::BottomDeadCentre; })},
    {"LoadingAndUnloading", option([](ModelOptions& o) { o.velocity_effect = VelocityEffect::LoadingAndUnloading; })},
    {"MaxStress+LoadingAndUnloading", option([](ModelOptions& o) {
       o.switch_point = SwitchPoint::MaxStress;
       o.velocity_effect = VelocityEffect::LoadingAndUnloading;
     })},
    {"LiteralSum", option([](ModelOptions& o) { o.slip_sinkage = SlipSinkage::LiteralSum; })},
    {"CompactionSpeed::Literal", option([](ModelOptions& o) { o.compaction_speed = CompactionSpeed::Literal; })},
    {"RutPlate::ContactLength", option([](ModelOptions& o) { o.rut_plate = RutPlate::ContactLength; })},
    {"Eccentricity Literal", option([](ModelOptions& o) { o.eccentricity_moment = EccentricityMoment::Literal; })},
};

constexpr std::array<int, 7> orders{{4, 8, 12, 16, 24, 32, 48}};
constexpr int reference_order = 128;

/// The integrals compared: W (eq. 21), Qd (eq. 22), s_s (eq. 29), Lcd (eq. 31), ed0 (eq. 32), and Td (eq. 35)
/// which collects them all.
constexpr std::array<const char*, 6> names{{"load", "torque", "slip_sinkage", "compaction", "ed0", "td_model"}};
std::array<double, 6> integrals(const ContactForces& f) {
  return {f.load, f.torque, f.slip_sinkage, f.compaction, f.ed0, f.td_model};
}

}  // namespace

TEST_CASE("convergence of every integral of the model at a converged state (slip 0.1), per reading") {
  const Wheel w = presets::muro1993_wheel();
  const Terrain t = presets::muro1993_terrain();
  const double slip = 0.1;
  const int default_order = NumericalOptions{}.quadrature_nodes;
  for (const Case& c : cases) {
    NumericalOptions fine;
    fine.quadrature_nodes = 64;
    Solver solver(w, t, c.options, fine);
    const Result r = solver.try_solve(slip);
    REQUIRE_MESSAGE(r.converged(), std::string(c.name) << ": " << std::string(to_string(r.status)) << " "
                                                        << std::string(r.reason));
    auto forces = [&](int n) {
      return evaluate_forces(w, t, c.options, smoothed_gauss_legendre(n), slip, r.theta_f, r.theta_r, r.td);
    };
    const ContactForces ref = forces(reference_order);
    REQUIRE(ref.domain == Domain::Inside);
    const auto exact = integrals(ref);

    if (c.options.switch_point == SwitchPoint::MaxStress) {
      // the plateau q = q_s between theta_back and theta_s is a piece of its own
      const ContactStress cs(w, t, c.options, slip, r.theta_f, r.theta_r, r.td);
      CHECK(cs.theta_back() > -r.theta_r);
      CHECK(cs.theta_back() < cs.theta_dmax());
      CHECK(cs.theta_switch() > cs.theta_dmax());
    }

    char line[160];
    std::string table = std::string("\n") + c.name + ": relative error against " + std::to_string(reference_order) +
                        " nodes per piece\n  nodes";
    for (const char* n : names) table += std::string("  ") + n;
    table += "\n";
    std::array<double, 6> previous{};
    previous.fill(INFINITY);
    std::array<double, 6> at_default{}, at_4{};
    for (int n : orders) {
      const auto v = integrals(forces(n));
      std::snprintf(line, sizeof line, "  %5d", n);
      table += line;
      for (std::size_t k = 0; k < v.size(); ++k) {
        const double err = std::abs(v[k] - exact[k]) / std::abs(exact[k]);
        std::snprintf(line, sizeof line, "  %*.1e", static_cast<int>(std::string(names[k]).size()), err);
        table += line;
        INFO(std::string(c.name) << ": " << std::string(names[k]) << " with " << n << " nodes");
        // the error falls with the node count until it reaches round-off
        CHECK((err < previous[k] || err < 1e-13));
        previous[k] = err;
        if (n == 4) at_4[k] = err;
        if (n == 32) CHECK(err < 1e-10);
      }
      table += "\n";
    }
    for (std::size_t k = 0; k < exact.size(); ++k) {
      at_default[k] = std::abs(integrals(forces(default_order))[k] - exact[k]) / std::abs(exact[k]);
      INFO(std::string(c.name) << ": " << std::string(names[k]) << " with the default " << default_order << " nodes");
      CHECK(at_default[k] < 1e-10);
      // the printed sum of eq. 29 samples the stresses directly, and without a velocity factor eq. 31 has a closed
      // form in s = s0 - u0 + s_s: no quadrature
      const bool literal_sum = c.options.slip_sinkage == SlipSinkage::LiteralSum;
      const bool exact = literal_sum && (k == 2 || (k == 3 && c.options.compaction_speed == CompactionSpeed::None));
      if (exact)
        CHECK(at_4[k] == 0.0);
      else
        CHECK(at_4[k] > 1e-4);  // 4 nodes are visibly wrong: the study resolves something
    }
    MESSAGE(table << "  default order " << default_order << ": worst relative error "
                  << *std::max_element(at_default.begin(), at_default.end()));
  }
}

TEST_CASE("with adhesion the integrals keep converging spectrally") {
  // ca > 0 makes the vertical traction p_v negative near the exit (tau sin theta < 0 there), and eq. 29 clamps
  // p_v^c1 at 0: unless that point is a breakpoint, the slip sinkage (and through it Lcd and Td) converges only
  // algebraically
  const Wheel w = presets::muro1993_wheel();
  Terrain t = presets::muro1993_terrain();
  t.ca = 10000.0;  // 10 kPa: a clayey soil
  const ModelOptions o;
  NumericalOptions fine;
  fine.quadrature_nodes = 64;
  const Result r = Solver(w, t, o, fine).solve(0.1);
  const ContactStress c(w, t, o, 0.1, r.theta_f, r.theta_r, r.td);
  const StressPoint exit = c.at(-r.theta_r + 1e-6);
  REQUIRE(exit.sigma * exit.cos_t + exit.tau * exit.sin_t < 0.0);  // the case the test is about
  auto forces = [&](int n) {
    return evaluate_forces(w, t, o, smoothed_gauss_legendre(n), 0.1, r.theta_f, r.theta_r, r.td);
  };
  const auto exact = integrals(forces(reference_order));
  std::string table = "\nadhesion 10 kPa: relative error against 128 nodes per piece\n  nodes";
  for (const char* n : names) table += std::string("  ") + n;
  table += "\n";
  const int default_order = NumericalOptions{}.quadrature_nodes;
  for (int n : {16, default_order, 32, 48}) {
    const auto v = integrals(forces(n));
    char line[64];
    std::snprintf(line, sizeof line, "  %5d", n);
    table += line;
    for (std::size_t k = 0; k < v.size(); ++k) {
      const double err = std::abs(v[k] - exact[k]) / std::abs(exact[k]);
      std::snprintf(line, sizeof line, "  %*.1e", static_cast<int>(std::string(names[k]).size()), err);
      table += line;
      INFO(std::string(names[k]) << " with " << n << " nodes");
      if (n >= default_order) CHECK(err < 1e-10);
    }
    table += "\n";
  }
  MESSAGE(table);
}

TEST_CASE("the solution converges with the node count like its integrals") {
  const Wheel w = presets::muro1993_wheel();
  const Terrain t = presets::muro1993_terrain();
  NumericalOptions fine;
  fine.quadrature_nodes = 64;
  const Result ref = Solver(w, t, {}, fine).solve(0.1);
  std::string table = "\n  nodes  theta_f     theta_r     Td/W\n";
  double previous = INFINITY;
  for (int n : {8, 12, 16, 24, 32}) {
    NumericalOptions num;
    num.quadrature_nodes = n;
    const Result r = Solver(w, t, {}, num).solve(0.1);
    const double ef = std::abs(r.theta_f - ref.theta_f), er = std::abs(r.theta_r - ref.theta_r);
    const double et = std::abs(r.td - ref.td) / w.load;
    char line[96];
    std::snprintf(line, sizeof line, "  %5d  %9.2e   %9.2e   %9.2e\n", n, ef, er, et);
    table += line;
    const double worst = std::max({ef, er, et});
    CHECK((worst < previous || worst < 1e-12));
    previous = worst;
    if (n >= NumericalOptions{}.quadrature_nodes) CHECK(worst < 1e-10);
  }
  MESSAGE("solution at slip 0.1 against 64 nodes:" << table);
}
