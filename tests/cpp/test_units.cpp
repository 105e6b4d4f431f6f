// SPDX-License-Identifier: MIT
// Conversions between the paper's units (kN, cm, kPa, cm/s, N/cm^(n+1)) and SI: hand-computed values, round
// trips, and every law giving the same physical output in both unit systems.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/presets.hpp>
#include <terrawheel/units.hpp>

#include <cmath>

using namespace terrawheel;

namespace {

// Table 1 of the paper, in its units.
constexpr double kc1 = 14.46, kphi1 = 4.95, n1 = 0.809;   // N/cm^(n1+1), N/cm^(n1+2)
constexpr double kc2 = 48.10, kphi2 = 36.47, n2 = 0.757;  // N/cm^(n2+1), N/cm^(n2+2)
constexpr double lam = 0.18, kappa = 1.35, v0 = 0.035;    // (cm/s)^-kappa, -, cm/s
constexpr double tan_phi = 0.423, a = 1.76;               // -, 1/cm
constexpr double c0 = 9.738e-6, c1 = 2.065, c2 = 1.074;   // s [cm] from p [kPa], j [cm]

// SI values computed by hand (30-digit arithmetic) from the paper's values:
constexpr double kc1_si = 60002.354564928882;      // 14.46 * 100^1.809 N/m^1.809
constexpr double kphi1_si = 2054022.5110400966;    // 4.95 * 100^2.809 N/m^2.809
constexpr double kc2_si = 157088.74727489353;      // 48.10 * 100^1.757 N/m^1.757
constexpr double kphi2_si = 11910658.239325087;    // 36.47 * 100^2.757 N/m^2.757
constexpr double lam_si = 90.213702052909011;      // 0.18 * 100^1.35 (m/s)^-1.35
constexpr double c0_si = 8.7391616008482885e-12;   // 9.738e-6 * 0.01 * 1000^-2.065 * 100^1.074

bool same(double x, double y, double rel = 1e-15) { return std::abs(x - y) <= rel * std::abs(y); }

}  // namespace

TEST_CASE("plate moduli kc, kphi: N/cm^(n+1), N/cm^(n+2) -> N/m^(n+1), N/m^(n+2), hand values") {
  CHECK(same(units::kc_from_paper(kc1, n1), kc1_si, 1e-14));
  CHECK(same(units::kphi_from_paper(kphi1, n1), kphi1_si, 1e-14));
  CHECK(same(units::kc_from_paper(kc2, n2), kc2_si, 1e-14));
  CHECK(same(units::kphi_from_paper(kphi2, n2), kphi2_si, 1e-14));
  // exponent n = 0: kc is a force per length, kphi a pressure per length
  CHECK(same(units::kc_from_paper(2.0, 0.0), 200.0));        // 2 N/cm = 200 N/m
  CHECK(same(units::kphi_from_paper(2.0, 0.0), 20000.0));    // 2 N/cm^2 = 2e4 Pa
  CHECK(same(units::kphi_from_paper(3.0, 1.0), 3.0e6));      // 3 N/cm^3 = 3e6 N/m^3
  // back
  CHECK(same(units::kc_to_paper(kc1_si, n1), kc1, 1e-14));
  CHECK(same(units::kphi_to_paper(kphi1_si, n1), kphi1, 1e-14));
  CHECK(same(units::kc_to_paper(kc2_si, n2), kc2, 1e-14));
  CHECK(same(units::kphi_to_paper(kphi2_si, n2), kphi2, 1e-14));
}

TEST_CASE("velocity effect lambda, V0, wheel speed: cm/s -> m/s, hand values") {
  CHECK(same(units::lam_from_paper(lam, kappa), lam_si, 1e-14));
  CHECK(same(units::lam_to_paper(lam_si, kappa), lam, 1e-14));
  CHECK(same(units::lam_from_paper(0.5, 1.0), 50.0));  // 0.5 per cm/s = 50 per m/s
  const Terrain si = presets::muro1993_terrain();
  CHECK(same(si.v0, 3.5e-4));
  CHECK(same(si.lam, lam_si, 1e-14));
}

TEST_CASE("shear constants ca, a: kPa -> Pa, 1/cm -> 1/m; slip-sinkage c0, hand values") {
  Terrain p = presets::muro1993_terrain_paper_units();
  p.ca = 2.5;  // kPa (the paper's soil has none; a non-zero value tests the conversion)
  const Terrain si = units::terrain_from_paper(p);
  CHECK(same(si.ca, 2500.0));
  CHECK(same(si.a, 176.0));
  CHECK(same(units::c0_from_paper(c0, c1, c2), c0_si, 1e-14));
  CHECK(same(units::c0_to_paper(c0_si, c1, c2), c0, 1e-14));
  CHECK(same(si.c0, c0_si, 1e-14));
  // dimensionless constants pass unchanged
  CHECK(si.n1 == n1);
  CHECK(si.n2 == n2);
  CHECK(si.kappa == kappa);
  CHECK(si.tan_phi == tan_phi);
  CHECK(si.c1 == c1);
  CHECK(si.c2 == c2);
}

TEST_CASE("preset terrain: Table 1 in SI, field by field") {
  const Terrain si = presets::muro1993_terrain();
  CHECK(same(si.kc1, kc1_si, 1e-14));
  CHECK(same(si.kphi1, kphi1_si, 1e-14));
  CHECK(same(si.kc2, kc2_si, 1e-14));
  CHECK(same(si.kphi2, kphi2_si, 1e-14));
  CHECK(same(si.lam, lam_si, 1e-14));
  CHECK(same(si.v0, 3.5e-4));
  CHECK(si.ca == 0.0);
  CHECK(same(si.a, 176.0));
  CHECK(same(si.c0, c0_si, 1e-14));
  const Terrain p = presets::muro1993_terrain_paper_units();
  CHECK(p.kc1 == kc1);
  CHECK(p.kphi1 == kphi1);
  CHECK(p.n1 == n1);
  CHECK(p.kc2 == kc2);
  CHECK(p.kphi2 == kphi2);
  CHECK(p.n2 == n2);
  CHECK(p.lam == lam);
  CHECK(p.kappa == kappa);
  CHECK(p.v0 == v0);
  CHECK(p.tan_phi == tan_phi);
  CHECK(p.a == a);
  CHECK(p.c0 == c0);
  CHECK(p.c1 == c1);
  CHECK(p.c2 == c2);
}

TEST_CASE("wheel: kN, cm, cm, cm/s -> N, m, m, m/s") {
  const Wheel w = presets::muro1993_wheel();
  CHECK(same(w.load, 1520.0));
  CHECK(same(w.radius, 0.16));
  CHECK(same(w.width, 0.095));
  CHECK(same(w.peripheral_speed, 0.0707));
  // the speed the paper's energies imply: E4max / (Td_opt (1 - 0.10)) = 2.359 kN cm/s / (0.097 kN * 0.9)
  const Wheel e = presets::muro1993_wheel(presets::PaperSpeed::EnergyConsistent);
  CHECK(same(e.peripheral_speed, 0.2702176403207331, 1e-14));
  CHECK(e.load == w.load);
  const Wheel back = units::wheel_to_paper(w);
  CHECK(same(back.load, 1.52));
  CHECK(same(back.radius, 16.0));
  CHECK(same(back.width, 9.5));
  CHECK(same(back.peripheral_speed, 7.07));
}

TEST_CASE("round trips paper -> SI -> paper and SI -> paper -> SI, every field") {
  Terrain p = presets::muro1993_terrain_paper_units();
  p.ca = 1.3;
  const Terrain q = units::terrain_to_paper(units::terrain_from_paper(p));
  const double Terrain::*fields[] = {&Terrain::kc1, &Terrain::kphi1, &Terrain::n1, &Terrain::kc2,
                                     &Terrain::kphi2, &Terrain::n2, &Terrain::lam, &Terrain::kappa,
                                     &Terrain::v0, &Terrain::ca, &Terrain::tan_phi, &Terrain::a,
                                     &Terrain::c0, &Terrain::c1, &Terrain::c2};
  for (auto f : fields) CHECK(same(q.*f, p.*f, 4e-16));
  const Terrain s = units::terrain_from_paper(p);
  const Terrain s2 = units::terrain_from_paper(units::terrain_to_paper(s));
  for (auto f : fields) CHECK(same(s2.*f, s.*f, 4e-16));
  const Wheel w{1.52, 16.0, 9.5, 7.07};
  const Wheel w2 = units::wheel_to_paper(units::wheel_from_paper(w));
  CHECK(same(w2.load, w.load));
  CHECK(same(w2.radius, w.radius));
  CHECK(same(w2.width, w.width));
  CHECK(same(w2.peripheral_speed, w.peripheral_speed));
}

TEST_CASE("each law gives the same output in both unit systems") {
  const Terrain p = presets::muro1993_terrain_paper_units();
  const Terrain s = presets::muro1993_terrain();

  // slip sinkage (eq. 23): s_s = c0 p^c1 j^c2 with p = 50 kPa, j = 2 cm -> the same depth in cm and in m
  const double ss_cm = p.c0 * std::pow(50.0, p.c1) * std::pow(2.0, p.c2);
  const double ss_m = s.c0 * std::pow(50.0e3, s.c1) * std::pow(0.02, s.c2);
  CHECK(same(ss_cm, 0.066092022875775633, 1e-14));  // hand value [cm]
  CHECK(same(ss_m, ss_cm * 0.01, 1e-14));

  // plate loading and unloading (eq. 17): p = (kc/b + kphi) z^n, b = 10 cm, z = 3 cm; N/cm^2 -> Pa is 1e4
  const double pl_paper = (p.kc1 / 10.0 + p.kphi1) * std::pow(3.0, p.n1);
  const double pl_si = (s.kc1 / 0.10 + s.kphi1) * std::pow(0.03, s.n1);
  CHECK(same(pl_si, 1e4 * pl_paper, 1e-14));
  const double pu_paper = (p.kc2 / 10.0 + p.kphi2) * std::pow(3.0, p.n2);
  const double pu_si = (s.kc2 / 0.10 + s.kphi2) * std::pow(0.03, s.n2);
  CHECK(same(pu_si, 1e4 * pu_paper, 1e-14));

  // velocity factor: (1 + lambda V^kappa)/(1 + lambda V0^kappa) with V = 5 cm/s
  const double f_paper = (1 + p.lam * std::pow(5.0, p.kappa)) / (1 + p.lam * std::pow(p.v0, p.kappa));
  const double f_si = (1 + s.lam * std::pow(0.05, s.kappa)) / (1 + s.lam * std::pow(s.v0, s.kappa));
  CHECK(same(f_paper, 2.5757988212965914, 1e-14));  // hand value
  CHECK(same(f_si, f_paper, 1e-14));

  // shear (eq. 19): tau = (ca + sigma tan phi)(1 - exp(-a j)), sigma = 30 kPa, j = 0.8 cm, ca = 2 kPa
  const double tau_kpa = (2.0 + 30.0 * p.tan_phi) * (1 - std::exp(-p.a * 0.8));
  const double tau_pa = (2000.0 + 30.0e3 * s.tan_phi) * (1 - std::exp(-s.a * 0.008));
  CHECK(same(tau_pa, 1e3 * tau_kpa, 1e-14));
}
