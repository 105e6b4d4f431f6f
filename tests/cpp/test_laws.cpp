// SPDX-License-Identifier: MIT
// The plate-test laws (eqs. 17, 19, 23): limits, identities, clamps, and exact derivatives of a dual-number
// evaluation against the analytic ones, with respect to the state and to every constant.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/detail/dual.hpp>
#include <terrawheel/laws.hpp>
#include <terrawheel/presets.hpp>

#include <cmath>

using namespace terrawheel;
using detail::Dual;

namespace {
const Terrain T1 = presets::muro1993_terrain();  // Table 1 in SI: realistic magnitudes
}  // namespace

TEST_CASE("size effect (eq. 17): two plate widths separate kc and kphi; wide plates tend to kphi") {
  const double b1 = 0.05, b2 = 0.2;
  const double k1 = laws::size_effect(T1.kc1, T1.kphi1, b1), k2 = laws::size_effect(T1.kc1, T1.kphi1, b2);
  CHECK((k1 - k2) / (1.0 / b1 - 1.0 / b2) == doctest::Approx(T1.kc1).epsilon(1e-13));
  CHECK((b1 * k1 - b2 * k2) / (b1 - b2) == doctest::Approx(T1.kphi1).epsilon(1e-13));
  CHECK(laws::size_effect(T1.kc1, T1.kphi1, 1e12) == doctest::Approx(T1.kphi1).epsilon(1e-12));
}

TEST_CASE("velocity factor (eq. 17): 1 at V0, the quasi-static floor at rest and below, monotone in V") {
  const double lam = T1.lam, kappa = T1.kappa, v0 = T1.v0;
  CHECK(laws::velocity_factor(v0, lam, kappa, v0) == doctest::Approx(1.0).epsilon(1e-15));
  const double floor = 1.0 / (1.0 + lam * std::pow(v0, kappa));
  CHECK(laws::velocity_factor(0.0, lam, kappa, v0) == doctest::Approx(floor).epsilon(1e-15));
  CHECK(laws::velocity_factor(-0.1, lam, kappa, v0) == laws::velocity_factor(0.0, lam, kappa, v0));  // clamped
  CHECK(laws::velocity_factor(0.3, 0.0, kappa, v0) == 1.0);  // no velocity effect
  double previous = 0.0;
  for (double v : {1e-6, 1e-4, 1e-2, 1.0}) {
    const double f = laws::velocity_factor(v, lam, kappa, v0);
    CHECK(f > previous);
    previous = f;
  }
  // the ratio of two speeds does not depend on V0
  CHECK(laws::velocity_factor(0.2, lam, kappa, v0) / laws::velocity_factor(0.1, lam, kappa, v0) ==
        doctest::Approx(laws::velocity_factor(0.2, lam, kappa, 0.05) / laws::velocity_factor(0.1, lam, kappa, 0.05))
            .epsilon(1e-14));
}

TEST_CASE("loading pressure (eq. 17): 0 at the surface, homogeneous of degree n, clamped above the surface") {
  const double k = laws::size_effect(T1.kc1, T1.kphi1, 0.1), n = T1.n1, z = 0.013;
  CHECK(laws::loading_pressure(0.0, k, n) == 0.0);
  CHECK(laws::loading_pressure(-1e-3, k, n) == 0.0);
  CHECK(laws::loading_pressure(2.0 * z, k, n) ==
        doctest::Approx(std::pow(2.0, n) * laws::loading_pressure(z, k, n)).epsilon(1e-14));
  CHECK(laws::loading_pressure(1.0, k, n) == doctest::Approx(k).epsilon(1e-15));  // k is the pressure at 1 m
  CHECK(laws::loading_pressure(z, k, n, 1.7) == doctest::Approx(1.7 * laws::loading_pressure(z, k, n)).epsilon(1e-15));
}

TEST_CASE("unloading pressure (eq. 17): starts at the turning point, falls to 0 and stays there") {
  const double b = 0.1, zm = 0.03;
  const double k1 = laws::size_effect(T1.kc1, T1.kphi1, b), k2 = laws::size_effect(T1.kc2, T1.kphi2, b);
  const double pm = laws::loading_pressure(zm, k1, T1.n1);  // continuous with the loading branch
  CHECK(laws::unloading_pressure(zm, zm, pm, k2, T1.n2) == pm);
  const double rebound = zm - std::pow(pm / k2, 1.0 / T1.n2);  // where the plate leaves the soil
  CHECK(rebound > 0.0);
  CHECK(std::abs(laws::unloading_pressure(rebound, zm, pm, k2, T1.n2)) < 1e-12 * pm);
  CHECK(laws::unloading_pressure(0.5 * rebound, zm, pm, k2, T1.n2) == 0.0);  // no tension
  CHECK(laws::unloading_pressure(0.5 * (zm + rebound), zm, pm, k2, T1.n2) < pm);
  CHECK(laws::unloading_pressure(zm + 1e-3, zm, pm, k2, T1.n2) == pm);  // clamped power beyond the turning point
}

TEST_CASE("Janosi-Hanamoto shear (eq. 19): 0 at rest, the Coulomb strength at large displacement, 1 - 1/e at j = 1/a") {
  const double ca = 1500.0, tp = 0.6, a = 80.0, sigma = 20e3;
  CHECK(laws::shear_stress(0.0, sigma, ca, tp, a) == 0.0);
  CHECK(laws::shear_stress(10.0, sigma, ca, tp, a) == doctest::Approx(ca + sigma * tp).epsilon(1e-15));
  CHECK(laws::shear_stress(1.0 / a, sigma, ca, tp, a) ==
        doctest::Approx((ca + sigma * tp) * (1.0 - std::exp(-1.0))).epsilon(1e-15));
  CHECK(laws::shear_fraction(1.0 / a, a) == doctest::Approx(1.0 - std::exp(-1.0)).epsilon(1e-15));
  // initial slope a (ca + sigma tan phi)
  const double h = 1e-9;
  CHECK(laws::shear_stress(h, sigma, ca, tp, a) / h == doctest::Approx(a * (ca + sigma * tp)).epsilon(1e-6));
}

TEST_CASE("slip sinkage (eq. 23): 0 without slip or pressure; the paper's units give the SI value") {
  CHECK(laws::slip_sinkage(0.0, 3e4, T1.c0, T1.c1, T1.c2) == 0.0);
  CHECK(laws::slip_sinkage(0.05, 0.0, T1.c0, T1.c1, T1.c2) == 0.0);
  CHECK(laws::slip_sinkage(-0.05, 3e4, T1.c0, T1.c1, T1.c2) == 0.0);
  // s [cm] = c0 p[kPa]^c1 j[cm]^c2 with Table 1's c0 in the paper's units, against the SI evaluation
  const Terrain paper = presets::muro1993_terrain_paper_units();
  const double p = 30e3, j = 0.05;
  const double s_cm = laws::slip_sinkage(j / 0.01, p / 1000.0, paper.c0, paper.c1, paper.c2);
  CHECK(laws::slip_sinkage(j, p, T1.c0, T1.c1, T1.c2) == doctest::Approx(s_cm * 0.01).epsilon(1e-13));
}

TEST_CASE("dual-number evaluation gives the analytic derivatives with respect to the state and every constant") {
  using D = Dual<5>;
  auto var = [](double x, int i) { return D::variable(x, i); };
  const double eps = 1e-13;

  SUBCASE("size effect") {
    const double kc = 2.1e5, kphi = 3.3e6, b = 0.08;
    const auto k = laws::size_effect(var(kc, 0), var(kphi, 1), var(b, 2));
    CHECK(k.v == doctest::Approx(kc / b + kphi).epsilon(eps));
    CHECK(k.g[0] == doctest::Approx(1.0 / b).epsilon(eps));
    CHECK(k.g[1] == doctest::Approx(1.0).epsilon(eps));
    CHECK(k.g[2] == doctest::Approx(-kc / (b * b)).epsilon(eps));
  }
  SUBCASE("velocity factor") {
    const double v = 0.04, lam = 60.0, kappa = 1.2, v0 = 4e-4;
    const auto f = laws::velocity_factor(var(v, 0), var(lam, 1), var(kappa, 2), var(v0, 3));
    const double num = 1.0 + lam * std::pow(v, kappa), den = 1.0 + lam * std::pow(v0, kappa);
    CHECK(f.v == doctest::Approx(num / den).epsilon(eps));
    CHECK(f.g[0] == doctest::Approx(lam * kappa * std::pow(v, kappa - 1.0) / den).epsilon(eps));
    CHECK(f.g[1] == doctest::Approx((std::pow(v, kappa) * den - std::pow(v0, kappa) * num) / (den * den)).epsilon(eps));
    CHECK(f.g[2] == doctest::Approx(lam * (std::pow(v, kappa) * std::log(v) * den -
                                           std::pow(v0, kappa) * std::log(v0) * num) / (den * den)).epsilon(1e-12));
    CHECK(f.g[3] == doctest::Approx(-num * lam * kappa * std::pow(v0, kappa - 1.0) / (den * den)).epsilon(eps));
    // below 0 the speed is clamped: the factor does not change with it
    const auto rest = laws::velocity_factor(var(-0.01, 0), lam, kappa, v0);
    CHECK(rest.g[0] == 0.0);
  }
  SUBCASE("loading pressure") {
    const double z = 0.021, k = 4.4e6, n = 0.85, f = 1.3;
    const auto p = laws::loading_pressure(var(z, 0), var(k, 1), var(n, 2), var(f, 3));
    const double zn = std::pow(z, n);
    CHECK(p.v == doctest::Approx(f * k * zn).epsilon(eps));
    CHECK(p.g[0] == doctest::Approx(f * k * n * std::pow(z, n - 1.0)).epsilon(eps));
    CHECK(p.g[1] == doctest::Approx(f * zn).epsilon(eps));
    CHECK(p.g[2] == doctest::Approx(f * k * zn * std::log(z)).epsilon(eps));
    CHECK(p.g[3] == doctest::Approx(k * zn).epsilon(eps));
  }
  SUBCASE("unloading pressure") {
    const double z = 0.028, zm = 0.03, pm = 5.0e5, k2 = 3.0e7, n2 = 0.75;
    const auto p = laws::unloading_pressure(var(z, 0), var(zm, 1), var(pm, 2), var(k2, 3), var(n2, 4));
    const double w = zm - z, wn = std::pow(w, n2);
    REQUIRE(pm - k2 * wn > 0.0);
    CHECK(p.v == doctest::Approx(pm - k2 * wn).epsilon(eps));
    CHECK(p.g[0] == doctest::Approx(k2 * n2 * std::pow(w, n2 - 1.0)).epsilon(eps));
    CHECK(p.g[1] == doctest::Approx(-k2 * n2 * std::pow(w, n2 - 1.0)).epsilon(eps));
    CHECK(p.g[2] == doctest::Approx(1.0).epsilon(eps));
    CHECK(p.g[3] == doctest::Approx(-wn).epsilon(eps));
    CHECK(p.g[4] == doctest::Approx(-k2 * wn * std::log(w)).epsilon(eps));
    // where the clamp holds the pressure at 0 every derivative vanishes
    const auto off = laws::unloading_pressure(var(0.0, 0), var(zm, 1), var(pm, 2), var(k2, 3), var(n2, 4));
    CHECK(off.v == 0.0);
    for (double g : off.g) CHECK(g == 0.0);
  }
  SUBCASE("Janosi-Hanamoto shear") {
    const double j = 0.012, sigma = 2.5e4, ca = 800.0, tp = 0.55, a = 120.0;
    const auto t = laws::shear_stress(var(j, 0), var(sigma, 1), var(ca, 2), var(tp, 3), var(a, 4));
    const double e = std::exp(-a * j), strength = ca + sigma * tp;
    CHECK(t.v == doctest::Approx(strength * (1.0 - e)).epsilon(eps));
    CHECK(t.g[0] == doctest::Approx(strength * a * e).epsilon(eps));
    CHECK(t.g[1] == doctest::Approx(tp * (1.0 - e)).epsilon(eps));
    CHECK(t.g[2] == doctest::Approx(1.0 - e).epsilon(eps));
    CHECK(t.g[3] == doctest::Approx(sigma * (1.0 - e)).epsilon(eps));
    CHECK(t.g[4] == doctest::Approx(strength * j * e).epsilon(eps));
  }
  SUBCASE("slip sinkage") {
    const double j = 0.04, p = 3.2e4, c1 = 1.8, c2 = 1.1, c0 = 2e-10;
    const auto s = laws::slip_sinkage(var(j, 0), var(p, 1), var(c0, 2), var(c1, 3), var(c2, 4));
    const double v = c0 * std::pow(p, c1) * std::pow(j, c2);
    CHECK(s.v == doctest::Approx(v).epsilon(eps));
    CHECK(s.g[0] == doctest::Approx(v * c2 / j).epsilon(eps));
    CHECK(s.g[1] == doctest::Approx(v * c1 / p).epsilon(eps));
    CHECK(s.g[2] == doctest::Approx(v / c0).epsilon(eps));
    CHECK(s.g[3] == doctest::Approx(v * std::log(p)).epsilon(eps));
    CHECK(s.g[4] == doctest::Approx(v * std::log(j)).epsilon(eps));
  }
}

TEST_CASE("the clamped power: 0 with a zero gradient at and below 0, the power above") {
  using D = Dual<2>;
  CHECK(detail::cpow(-1e-17, 0.8) == 0.0);
  CHECK(detail::cpow(0.0, 0.8) == 0.0);
  CHECK(detail::cpow(0.25, 0.5) == doctest::Approx(0.5).epsilon(1e-15));
  const auto zero = detail::cpow(D::variable(-1e-17, 0), D::variable(0.8, 1));
  CHECK(zero.v == 0.0);
  CHECK(zero.g[0] == 0.0);
  CHECK(zero.g[1] == 0.0);
  const auto above = detail::cpow(0.25, D::variable(0.5, 1));  // variable exponent, constant base
  CHECK(above.v == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(above.g[1] == doctest::Approx(0.5 * std::log(0.25)).epsilon(1e-15));
}
