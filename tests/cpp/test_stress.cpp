// SPDX-License-Identifier: MIT
// Stress laws of one contact state (eqs. 17-20): identities of the closed-form normal stress, the loading and
// unloading branches, continuity at the switch, the exit condition and the clamps.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/forces.hpp>
#include <terrawheel/presets.hpp>
#include <terrawheel/stress.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

using namespace terrawheel;

namespace {

// A trial state near the paper's equilibrium at 10 % slip (any state inside the domain would do).
constexpr double SLIP = 0.1, TF = 0.605, TR = 0.186, TD = 116.0;

/// A trial state (theta_f, theta_r, Td) near the equilibrium at 10 % slip of each switch reading: MaxStress
/// switches well in front of M and needs a longer rear contact to unload.
struct State {
  double tf, tr, td;
};
State state_for(const ModelOptions& o) {
  return o.switch_point == SwitchPoint::MaxStress ? State{0.552, 0.307, 332.0} : State{TF, TR, TD};
}

std::vector<double> grid(double lo, double hi, int n) {
  std::vector<double> out;
  for (int k = 0; k <= n; ++k) out.push_back(lo + (hi - lo) * k / n);
  return out;
}

ModelOptions with(SwitchPoint sp, VelocityEffect ve = VelocityEffect::LoadingOnly) {
  ModelOptions o;
  o.switch_point = sp;
  o.velocity_effect = ve;
  return o;
}

const std::vector<ModelOptions> all_switches{
    with(SwitchPoint::MaxDeformation), with(SwitchPoint::BottomDeadCentre), with(SwitchPoint::MaxStress),
    with(SwitchPoint::MaxDeformation, VelocityEffect::LoadingAndUnloading),
    with(SwitchPoint::BottomDeadCentre, VelocityEffect::LoadingAndUnloading),
    with(SwitchPoint::MaxStress, VelocityEffect::LoadingAndUnloading)};

/// Exit angle theta_r where exit_residual = 0, by bisection (the residual falls as theta_r grows).
double exit_root(const Wheel& w, const Terrain& t, const ModelOptions& o, double slip, double tf, double td) {
  double lo = 0.05, hi = 0.5;
  REQUIRE(ContactStress(w, t, o, slip, tf, lo, td).exit_residual() > 0.0);
  REQUIRE(ContactStress(w, t, o, slip, tf, hi, td).exit_residual() < 0.0);
  for (int k = 0; k < 100 && hi - lo > 1e-16; ++k) {
    const double mid = 0.5 * (lo + hi);
    (ContactStress(w, t, o, slip, tf, mid, td).exit_residual() > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST_CASE("closed-form sigma satisfies eq. 17's projection and the shear law (eq. 19), ca = 0 and ca > 0") {
  const Wheel w = presets::muro1993_wheel();
  for (double ca : {0.0, 3000.0}) {
    Terrain t = presets::muro1993_terrain();
    t.ca = ca;
    for (const ModelOptions& o : all_switches) {
      const State x = state_for(o);
      const ContactStress c(w, t, o, SLIP, x.tf, x.tr, x.td);
      REQUIRE(c.domain() == Domain::Inside);
      const double a = c.alpha();
      CHECK(a == doctest::Approx(std::atan(x.td / w.load)).epsilon(1e-15));
      for (double th : grid(-x.tr, x.tf, 97)) {
        const StressPoint s = c.at(th);
        INFO("ca " << ca << " switch " << static_cast<int>(o.switch_point) << " theta " << th);
        const double g = 1.0 - std::exp(-t.a * s.jd);
        const double scale = c.at(c.theta_switch()).q;  // the stress scale of this contact
        REQUIRE(std::isfinite(s.sigma));
        CHECK(s.sigma >= 0.0);
        // eq. 19
        CHECK(s.tau == doctest::Approx((ca + s.sigma * t.tan_phi) * g).epsilon(1e-14).scale(scale));
        if (s.sigma > 0.0) {
          // q is the component along the resultant force of sigma (radial) and tau (tangential)
          const double q = s.sigma * std::cos(a + th) + s.tau * std::sin(a + th);
          CHECK(q == doctest::Approx(s.q).epsilon(1e-13).scale(scale));
          // the same through p and delta: q = p cos(alpha + theta - delta) (eq. 17), sigma = p cos delta (eq. 18)
          CHECK(s.p * std::cos(a + th - s.delta) == doctest::Approx(s.q).epsilon(1e-13).scale(scale));
          CHECK(s.p * std::cos(s.delta) == doctest::Approx(s.sigma).epsilon(1e-14).scale(scale));
          CHECK(s.p * std::sin(s.delta) == doctest::Approx(s.tau).epsilon(1e-14).scale(scale));
          CHECK(std::tan(s.delta) == doctest::Approx(s.tau / s.sigma).epsilon(1e-12));  // eq. 20
          // with ca = 0, delta is explicit: tan delta = tan phi (1 - exp(-a j))
          if (ca == 0.0) CHECK(std::tan(s.delta) == doctest::Approx(t.tan_phi * g).epsilon(1e-13).scale(1e-12));
        } else {
          // sigma clamped at 0 only where the adhesion alone already carries q (the soil takes no tension);
          // without adhesion only where q itself is 0 (behind the exit of an unbalanced trial state)
          CHECK(s.q <= ca * g * std::sin(a + th) + 1e-12 * scale);
          if (ca == 0.0) CHECK(s.q == 0.0);
        }
      }
    }
  }
}

TEST_CASE("loading branch: q = F(Vp) k1 d^n1 with k1 = kc1/b + kphi1 and F(V0) = 1 (eq. 17)") {
  const Wheel w = presets::muro1993_wheel();
  const Terrain t = presets::muro1993_terrain();
  for (const ModelOptions& o : all_switches) {
    const State x = state_for(o);
    const ContactStress c(w, t, o, SLIP, x.tf, x.tr, x.td);
    const double b = w.radius * (std::sin(x.tf) + std::sin(x.tr));
    CHECK(c.contact_length() == doctest::Approx(b).epsilon(1e-15));
    CHECK(c.k1() == doctest::Approx(t.kc1 / b + t.kphi1).epsilon(1e-15));
    const Kinematics& k = c.kinematics();
    auto F = [&](double v) {
      return (1.0 + t.lam * std::pow(std::max(v, 0.0), t.kappa)) / (1.0 + t.lam * std::pow(t.v0, t.kappa));
    };
    for (double th : grid(c.theta_switch(), x.tf, 40)) {
      const double expected = F(k.loading_speed(th)) * c.k1() * std::pow(std::max(k.locus(th), 0.0), t.n1);
      CHECK(c.loading_stress(th) == doctest::Approx(expected).epsilon(1e-14));
      CHECK(c.at(th).q == doctest::Approx(expected).epsilon(1e-14));
    }
  }
  const ModelOptions o;
  const ContactStress c(w, t, o, SLIP, TF, TR, TD);
  CHECK(c.velocity_factor(t.v0) == doctest::Approx(1.0).epsilon(1e-15));  // quasi-static speed of the plate test
  CHECK(c.velocity_factor(0.0) == doctest::Approx(1.0 / (1.0 + t.lam * std::pow(t.v0, t.kappa))).epsilon(1e-15));
  CHECK(c.velocity_factor(-0.01) == c.velocity_factor(0.0));  // V = max(Vp, 0)
  // a hand value: lambda = 0.18 (cm/s)^-1.35, V = 5 cm/s, V0 = 0.035 cm/s
  CHECK(c.velocity_factor(0.05) ==
        doctest::Approx((1.0 + 0.18 * std::pow(5.0, 1.35)) / (1.0 + 0.18 * std::pow(0.035, 1.35))).epsilon(1e-14));
  CHECK(c.velocity_factor(0.02) < c.velocity_factor(0.05));
}

TEST_CASE("unloading branch: q = q_s - [F(|Vp|)] k2 (d_s - d)^n2 behind the switch (eq. 17, A2)") {
  const Wheel w = presets::muro1993_wheel();
  const Terrain t = presets::muro1993_terrain();
  for (const ModelOptions& o : all_switches) {
    const State x = state_for(o);
    const ContactStress c(w, t, o, SLIP, x.tf, x.tr, x.td);
    const double b = c.contact_length(), k2 = t.kc2 / b + t.kphi2;
    const Kinematics& k = c.kinematics();
    const double ts = c.theta_switch(), qs = c.loading_stress(ts), ds = k.locus(ts);
    const bool both = o.velocity_effect == VelocityEffect::LoadingAndUnloading;
    for (double th : grid(-x.tr, ts, 40)) {
      if (th >= ts) continue;
      const double f = both ? c.velocity_factor(std::abs(k.loading_speed(th))) : 1.0;
      const double expected = std::max(qs - f * k2 * std::pow(std::max(ds - k.locus(th), 0.0), t.n2), 0.0);
      CHECK(c.at(th).q == doctest::Approx(expected).epsilon(1e-13).scale(qs));
    }
  }
}

TEST_CASE("q is continuous at the switch (and at the end of the MaxStress plateau)") {
  const Wheel w = presets::muro1993_wheel();
  const Terrain t = presets::muro1993_terrain();
  for (const ModelOptions& o : all_switches) {
    const State x = state_for(o);
    const ContactStress c(w, t, o, SLIP, x.tf, x.tr, x.td);
    const double ts = c.theta_switch(), qs = c.at(ts).q;
    REQUIRE(qs > 0.0);
    double previous = INFINITY;
    for (double h : {1e-3, 1e-5, 1e-7, 1e-9}) {
      const double jump = std::abs(c.at(ts + h).q - c.at(ts - h).q) / qs;
      CHECK(jump <= previous);  // the gap closes as h -> 0
      previous = jump;
    }
    CHECK(previous < 1e-7);
    if (o.switch_point != SwitchPoint::MaxDeformation) {
      // MaxStress (and BottomDeadCentre with alpha > 0): d still grows behind the switch until theta_dmax, so
      // d_s - d < 0 is clamped and q stays at q_s until d falls back to d_s at theta_back
      const double tb = c.theta_back();
      CHECK(tb > -x.tr);
      CHECK(tb < c.theta_dmax());
      CHECK(c.kinematics().locus(tb) == doctest::Approx(c.kinematics().locus(ts)).epsilon(1e-12));
      for (double th : grid(tb + 1e-9, ts - 1e-9, 10)) CHECK(c.at(th).q == doctest::Approx(qs).epsilon(1e-12));
      CHECK(c.at(tb - 1e-3).q < qs);
    }
  }
}

TEST_CASE("MaxStress: the switch is the argmax of the loading stress and does not depend on theta_r") {
  const Wheel w = presets::muro1993_wheel();
  const Terrain t = presets::muro1993_terrain();
  const ModelOptions o = with(SwitchPoint::MaxStress);
  for (double td : {-200.0, 0.0, 116.0, 332.0}) {
    const ContactStress c(w, t, o, SLIP, TF, TR, td);
    REQUIRE(c.domain() == Domain::Inside);
    const double ts = c.theta_switch();
    CHECK(ts > c.theta_dmax());
    CHECK(ts < TF);
    for (double th : grid(c.theta_dmax(), TF, 200)) CHECK(c.loading_stress(th) <= c.loading_stress(ts) * (1 + 1e-13));
    // The switch is a property of the loading curve F(Vp) k1 d^n1 along theta, and k1 is a constant factor:
    // the exit angle (which only changes k1 through b) must not move it. The solver's rest state and its
    // finite-difference Jacobian rely on this.
    for (double tr : {0.05, 0.1, 0.3}) {
      const ContactStress other(w, t, o, SLIP, TF, tr, td);
      INFO("theta_r " << tr << ": switch " << other.theta_switch() << " vs " << ts);
      CHECK(std::abs(other.theta_switch() - ts) < 1e-12);
    }
  }
}

TEST_CASE("exit residual zero means q(-theta_r) = 0; its sign is that of the unclamped q at the exit") {
  const Wheel w = presets::muro1993_wheel();
  for (double ca : {0.0, 3000.0}) {
    Terrain t = presets::muro1993_terrain();
    t.ca = ca;
    for (const ModelOptions& o : all_switches) {
      const State x = state_for(o);
      INFO("ca " << ca << " switch " << static_cast<int>(o.switch_point) << " velocity "
                 << static_cast<int>(o.velocity_effect));
      const double tr = exit_root(w, t, o, SLIP, x.tf, x.td);
      const ContactStress c(w, t, o, SLIP, x.tf, tr, x.td);
      const double qs = c.at(c.theta_switch()).q;
      CHECK(std::abs(c.exit_residual()) < 1e-14);
      CHECK(c.at(-tr).q < 1e-9 * qs);
      // q vanishes linearly at the exit: q(-theta_r + h) / h tends to a finite, positive slope
      const double s1 = c.at(-tr + 1e-4).q / 1e-4, s2 = c.at(-tr + 1e-5).q / 1e-5;
      CHECK(s1 > 0.0);
      CHECK(s2 == doctest::Approx(s1).epsilon(2e-2));
      // an exit further forward leaves the soil loaded (residual > 0, q > 0); further back it has already
      // unloaded completely before the exit (residual < 0, q clamped to 0)
      const ContactStress early(w, t, o, SLIP, x.tf, tr - 0.01, x.td), late(w, t, o, SLIP, x.tf, tr + 0.01, x.td);
      CHECK(early.exit_residual() > 0.0);
      CHECK(early.at(-(tr - 0.01)).q > 0.0);
      CHECK(late.exit_residual() < 0.0);
      CHECK(late.at(-(tr + 0.01)).q == 0.0);
    }
  }
}

TEST_CASE("clamps: no NaN at d = 0 (entry), d_s - d = 0 (switch), Vp < 0 or j = 0") {
  const Wheel w = presets::muro1993_wheel();
  for (double ca : {0.0, 3000.0}) {
    Terrain t = presets::muro1993_terrain();
    t.ca = ca;
    for (const ModelOptions& o : all_switches)
      for (double slip : {0.0, 0.1, 0.3})
        for (double td : {-300.0, 0.0, 116.0}) {
          const ContactStress c(w, t, o, slip, TF, TR, td);  // (for MaxStress the rear stays on the plateau)
          REQUIRE(c.domain() == Domain::Inside);
          for (double th : {TF, std::nextafter(TF, 0.0), TF - 1e-14, c.theta_switch(), c.theta_dmax(), -TR,
                            std::nextafter(TF, 2.0)}) {
            const StressPoint s = c.at(th);
            INFO("ca " << ca << " slip " << slip << " td " << td << " theta " << th);
            CHECK(std::isfinite(s.q));
            CHECK(std::isfinite(s.sigma));
            CHECK(std::isfinite(s.tau));
            CHECK(std::isfinite(s.delta));
            CHECK(s.q >= 0.0);
          }
          const StressPoint entry = c.at(TF);
          CHECK(entry.jd == 0.0);
          CHECK(entry.q == 0.0);
          CHECK(entry.sigma == 0.0);
          CHECK(entry.tau == 0.0);
          CHECK(std::isfinite(c.exit_residual()));
          CHECK(std::isfinite(c.velocity_factor(-1.0)));
        }
  }
}

TEST_CASE("domain of a trial state") {
  const Wheel w = presets::muro1993_wheel();
  const Terrain t = presets::muro1993_terrain();
  const ModelOptions o;
  auto domain = [&](double tf, double tr, double td) { return ContactStress(w, t, o, SLIP, tf, tr, td).domain(); };
  CHECK(domain(TF, TR, TD) == Domain::Inside);
  CHECK(domain(0.5 * M_PI, TR, TD) == Domain::SinksPastRadius);
  CHECK(domain(2.0, TR, TD) == Domain::SinksPastRadius);
  CHECK(domain(0.0, TR, TD) == Domain::Outside);
  CHECK(domain(-0.1, TR, TD) == Domain::Outside);
  CHECK(domain(NAN, TR, TD) == Domain::Outside);
  CHECK(domain(TF, 0.5 * M_PI, TD) == Domain::Outside);
  CHECK(domain(TF, -TF, TD) == Domain::Outside);
  CHECK(domain(TF, NAN, TD) == Domain::Outside);
  CHECK(domain(TF, TR, w.load) == Domain::Outside);   // |Td| >= W
  CHECK(domain(TF, TR, -w.load) == Domain::Outside);
  CHECK(domain(TF, TR, NAN) == Domain::Outside);
  // the exit must lie behind the switch
  const double ts = ContactStress(w, t, o, SLIP, TF, TR, TD).theta_switch();
  CHECK(domain(TF, -ts - 1e-6, TD) == Domain::Outside);
  CHECK(domain(TF, -ts + 1e-3, TD) == Domain::Inside);
}

TEST_CASE("no stress state: a non-positive denominator of sigma puts the state outside the domain") {
  // cos(alpha + theta) + g tan phi sin(alpha + theta) <= 0 needs alpha + theta beyond 90 degrees; at the entry g = 0,
  // so theta_f + alpha >= pi/2 leaves a band behind theta_f without a stress state, however narrow
  const Wheel w = presets::muro1993_wheel();
  const Terrain t = presets::muro1993_terrain();
  const ModelOptions o;
  const double alpha = 0.7, td = std::tan(alpha) * w.load;
  CHECK(ContactStress(w, t, o, 0.3, 1.5, 0.4, td).domain() == Domain::Outside);
  const double edge = 0.5 * M_PI - alpha;
  CHECK(ContactStress(w, t, o, 0.3, edge + 1e-9, 0.4, td).domain() == Domain::Outside);
  // just inside: the stresses are finite over the whole contact, however fine the sampling
  const ContactStress c(w, t, o, 0.3, edge - 1e-9, 0.4, td);
  REQUIRE(c.domain() == Domain::Inside);
  for (double th : grid(-0.4, edge - 1e-9, 4000)) CHECK(std::isfinite(c.at(th).sigma));
  // whatever the rule: a coarse one whose nodes miss the band agrees with a fine one that would sample it
  for (int nodes : {4, 24, 96})
    CHECK(evaluate_forces(w, t, o, smoothed_gauss_legendre(nodes), 0.3, 1.5, 0.4, td).domain != Domain::Inside);
}

TEST_CASE("the stress at the switch takes Vp = 0 there: the residuals are smooth where Vp^kappa is steep at 0") {
  // a soil drawn by the property tests (kappa = 0.1, tan phi = 3.4) on which the rounding residue of Vp at theta_dmax
  // moved q_s by up to 0.4 % between states 1e-9 apart: the residuals jumped by up to 1.5e-3 along this segment
  Wheel w;
  w.load = 1093.4717471175932, w.radius = 0.056895086116414695, w.width = 0.4465829058209868;
  w.peripheral_speed = 0.6237600649397433;
  Terrain t;
  t.kc1 = 10698695.093171338, t.kphi1 = 109277454.11367476, t.n1 = 1.7567619862836994;
  t.kc2 = 1990858.7872731965, t.kphi2 = 5426385.860052619, t.n2 = 0.9051220071274413;
  t.lam = 0.2132971293341283, t.kappa = 0.1, t.v0 = 0.00012735513105524159, t.ca = 0.0;
  t.tan_phi = 3.447218952145749, t.a = 82.15162676332952, t.c0 = 59093.13836835479;
  t.c1 = 0.1, t.c2 = 4.576533523421121;
  const QuadratureRule& rule = smoothed_gauss_legendre(24);
  const double a[3] = {0.69622733, 0.21339323, 0.66778343}, b[3] = {0.69634296, 0.21290885, 0.66732824};
  std::vector<std::array<double, 3>> f;
  for (int k = 0; k <= 20; ++k) {
    double x[3];
    for (int i = 0; i < 3; ++i) x[i] = a[i] + k / 20.0 * (b[i] - a[i]);
    const ContactForces r = evaluate_forces(w, t, ModelOptions{}, rule, 0.02, x[0], x[1], x[2] * w.load);
    REQUIRE(r.domain == Domain::Inside);
    f.push_back(r.residual);
  }
  // the residuals vary by ~1.5e-3 along the segment, nearly linearly: second differences far below the old jumps
  // (what is left, ~2e-7, is the slip-sinkage integral of p_v^0.1, whose zero near the exit is not a breakpoint)
  double worst = 0.0;
  for (int k = 1; k < 20; ++k)
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(f[k + 1][i] - 2.0 * f[k][i] + f[k - 1][i]));
  CHECK(std::abs(f[0][0] - f[20][0]) > 1e-3);
  CHECK(worst < 1e-6);
}
