// SPDX-License-Identifier: MIT
#pragma once
// Random plausible wheels and soils for the census of the equilibrium branch (test_branch.cpp, docs/robustness.md):
// R 0.1-0.6 m, B 0.05-0.5 m, W 0.2-10 kN, R omega 0.02-1 m/s, soil constants log-uniform within a factor 3 of
// Table 1, n1 and n2 0.5-1.3, tan phi 0.3-0.8, ca 0-5 kPa. Seeded: case k of seed s is the same on every machine.

#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>

#include <cmath>
#include <cstdint>

namespace census {

/// A small portable generator (splitmix64): the same numbers with every standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }

 private:
  double unit() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
  std::uint64_t state_;
};

/// Case `index` of the census drawn with `seed`.
inline terrawheel::Problem make_case(std::uint64_t seed, int index) {
  Random rng(seed * 1000003ull + static_cast<std::uint64_t>(index));
  terrawheel::Problem p{terrawheel::presets::muro1993_wheel(), terrawheel::presets::muro1993_terrain(), {}, {}};
  p.wheel.radius = rng.uniform(0.1, 0.6);
  p.wheel.width = rng.uniform(0.05, 0.5);
  p.wheel.load = rng.log_uniform(200.0, 10000.0);
  p.wheel.peripheral_speed = rng.log_uniform(0.02, 1.0);
  terrawheel::Terrain& t = p.terrain;
  for (double* c : {&t.kc1, &t.kphi1, &t.kc2, &t.kphi2, &t.lam, &t.v0, &t.a, &t.c0}) *c *= rng.log_uniform(1 / 3.0, 3.0);
  t.n1 = rng.uniform(0.5, 1.3);
  t.n2 = rng.uniform(0.5, 1.3);
  // the moduli are per unit of length^(n+1): re-express them at the new exponents so the soil's stiffness at a
  // sinkage of 3 cm stays that of the scaled Table 1
  const terrawheel::Terrain base = terrawheel::presets::muro1993_terrain();
  const double z = 0.03;
  t.kc1 *= std::pow(z, base.n1 - t.n1), t.kphi1 *= std::pow(z, base.n1 - t.n1);
  t.kc2 *= std::pow(z, base.n2 - t.n2), t.kphi2 *= std::pow(z, base.n2 - t.n2);
  t.kappa = rng.uniform(1.0, 1.7);
  t.tan_phi = rng.uniform(0.3, 0.8);
  t.ca = rng.uniform(0.0, 1.0) < 0.5 ? 0.0 : rng.uniform(0.0, 5000.0);
  t.c1 = rng.uniform(0.7, 1.3) * base.c1;
  t.c2 = rng.uniform(0.7, 1.3) * base.c2;
  // c0 in SI depends on c1 and c2: keep the slip sinkage of Table 1 at p = 50 kPa, j = 5 cm
  t.c0 = base.c0 * std::pow(5e4, base.c1 - t.c1) * std::pow(0.05, base.c2 - t.c2) * (t.c0 / base.c0);
  return p;
}

}  // namespace census
