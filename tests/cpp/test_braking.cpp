// SPDX-License-Identifier: MIT
// The model over the signed slip range (docs/model.md, "Braking"): the braked and locked wheel's kinematics against
// their integrals and Wong's skid form, the sign of the shear, continuity of the state across slip 0, the step of
// the slip derivatives at 0 (owed to the convention: u du/du at slip 0), energies and efficiency of a braked state,
// the options A9 and A10, and the bad slips.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/presets.hpp>
#include <terrawheel/quadrature.hpp>
#include <terrawheel/sweep.hpp>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>

#include "census.hpp"

using namespace terrawheel;

namespace {

const Problem paper{presets::muro1993_wheel(), presets::muro1993_terrain(), {}, {}};

/// Adaptive Simpson of f on [a, b].
template <class F>
double simpson(F&& f, double a, double b, int n = 2000) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int k = 1; k < n; ++k) s += f(a + h * k) * (k % 2 ? 4.0 : 2.0);
  return s * h / 3.0;
}

}  // namespace

TEST_CASE("speed ratios: w - v = i on both sides, w = R omega / u and v = V / u at most 1, -0.0 the braked side") {
  for (double i : {-1.0, -0.6, -0.05, -1e-12, 0.0, 1e-12, 0.3, 0.99}) {
    const SpeedRatios<double> r = speed_ratios(i);
    CHECK(r.rim - r.travel == doctest::Approx(i).epsilon(1e-15));
    CHECK(std::max(r.rim, r.travel) == 1.0);
    CHECK(std::min(r.rim, r.travel) >= 0.0);
  }
  CHECK(speed_ratios(-1.0).rim == 0.0);  // the locked wheel
  CHECK(braking(-0.0));
  CHECK_FALSE(braking(0.0));
  const SpeedRatios<double> minus = speed_ratios(-0.0), plus = speed_ratios(0.0);
  CHECK(minus.rim == plus.rim);
  CHECK(minus.travel == plus.travel);
}

TEST_CASE("braked kinematics: j is eq. 1 integrated over R dtheta / u, and d' = -(R/u) Vp (eq. 16)") {
  const double R = 0.16, u = 0.3, tf = 0.55;
  for (double i : {-0.02, -0.3, -0.8, -1.0}) {
    for (double alpha : {-0.4, -0.1, 0.05}) {
      const Kinematics k(R, u, i, tf, alpha);
      const SpeedRatios<double> s = speed_ratios(i);
      const double r_omega = u * s.rim, V = u * s.travel;
      for (double th : {-0.4, -0.1, 0.2, 0.5}) {
        INFO("i " << i << " alpha " << alpha << " theta " << th);
        // eq. 1: V_s = R omega - V cos theta, accumulated over dt = R dtheta / u
        const double j = simpson([&](double t) { return (r_omega - V * std::cos(t)) * R / u; }, th, tf);
        CHECK(k.slip_amount(th) == doctest::Approx(j).epsilon(1e-12));
        const double h = 1e-4;
        const double dd = (k.locus(th - 2 * h) - 8 * k.locus(th - h) + 8 * k.locus(th + h) - k.locus(th + 2 * h)) /
                          (12 * h);
        CHECK(-(u / R) * dd == doctest::Approx(k.loading_speed(th)).epsilon(1e-9).scale(u));
        // the vertical part of d is the rim's depth there (eq. 11), whatever the rotation
        const Kinematics upright(R, u, i, tf, 0.0);
        CHECK(upright.locus(th) == doctest::Approx(R * (std::cos(th) - std::cos(tf))).epsilon(1e-14));
      }
    }
  }
}

TEST_CASE("Wong's skid form: j = R[(1 - i_s)(theta_f - theta) - (sin theta_f - sin theta)], i_s = -i") {
  const double R = 0.3, tf = 0.5;
  for (double skid : {0.05, 0.4, 1.0}) {
    const Kinematics k(R, 0.2, -skid, tf, -0.2);
    for (double th : {-0.3, 0.0, 0.25}) {
      const double wong = R * ((1.0 - skid) * (tf - th) - (std::sin(tf) - std::sin(th)));
      CHECK(k.slip_amount(th) == doctest::Approx(wong).epsilon(1e-14));
    }
  }
  // the locked wheel: the soil under theta has slid by the chord R (sin theta_f - sin theta) past the rim
  const Kinematics locked(R, 0.2, -1.0, tf, -0.3);
  CHECK(locked.slip_amount(0.1) == doctest::Approx(-R * (std::sin(tf) - std::sin(0.1))).epsilon(1e-14));
}

TEST_CASE("theta_dmax exists wherever |Td| < W, is where Vp = 0 and d is largest; the driving form as printed") {
  const double R = 0.16, u = 0.1, tf = 0.6;
  for (double i : {-1.0, -0.7, -0.2, -1e-9, 0.0, 0.2}) {
    for (double alpha : {-0.78, -0.3, 0.0, 0.3, 0.78}) {
      INFO("i " << i << " alpha " << alpha);
      const Kinematics k(R, u, i, tf, alpha);
      const double t = k.theta_dmax();
      REQUIRE(std::isfinite(t));
      CHECK(std::abs(k.loading_speed(t)) <= 1e-15 * u * 10);
      CHECK(k.locus(t) >= k.locus(t + 1e-4));
      CHECK(k.locus(t) >= k.locus(t - 1e-4));
    }
  }
  // driving: asin((1 - i) sin alpha) - alpha exactly; braking at -0: the same angle to rounding
  const Kinematics drive(R, u, 0.0, tf, 0.2), brake(R, u, -0.0, tf, 0.2);
  CHECK(drive.theta_dmax() == std::asin(std::sin(0.2)) - 0.2);
  CHECK(brake.theta_dmax() == doctest::Approx(drive.theta_dmax()).epsilon(1e-15).scale(1.0));
}

TEST_CASE("Janosi-Hanamoto on |j| with its sign: the shear fraction is odd, continuous with its slope at 0") {
  const double a = 176.0;
  for (double j : {1e-5, 1e-3, 0.02}) CHECK(laws::shear_fraction(-j, a) == -laws::shear_fraction(j, a));
  CHECK(laws::shear_fraction(0.0, a) == 0.0);
  const double h = 1e-9;
  CHECK((laws::shear_fraction(h, a) - laws::shear_fraction(-h, a)) / (2 * h) == doctest::Approx(a).epsilon(1e-6));
}

TEST_CASE("braking on the paper's case: Td < 0, Qd < 0 past the towed state; j changes sign in the contact") {
  Solver s(paper);
  const Result drive = s.solve(0.0), mild = s.solve(-0.01), strong = s.solve(-0.3), locked = s.solve(-1.0);
  CHECK(mild.td < drive.td);
  CHECK(strong.td < 0.0);
  CHECK(strong.qd < 0.0);
  CHECK(locked.td < 0.0);
  CHECK(locked.qd < 0.0);
  CHECK(std::abs(locked.td) < paper.wheel.load);
  CHECK(locked.speed == paper.wheel.peripheral_speed);  // braking: the reference speed is V
  // j < 0 at the exit (the rim slides backwards there) at -30 %, nowhere at -1 %
  auto exit_slip = [&](const Result& r) { return s.distribution(r, 3).jd.front(); };
  CHECK(exit_slip(strong) < 0.0);
  CHECK(exit_slip(mild) > 0.0);
  // the shear follows the sign of j: the torque of the locked wheel is the friction of full sliding
  const Distribution d = s.distribution(locked, 51);
  for (std::size_t k = 0; k + 1 < d.theta.size(); ++k) {
    CHECK(d.jd[k] < 0.0);
    CHECK(d.tau[k] <= 0.0);
  }
}

TEST_CASE("continuity across slip 0: the one-sided limits of Td, Qd, theta_f, theta_r and s agree to 1e-9") {
  // on the paper's case and census cases with c2 > 1 (with c2 < 1 the slip sinkage |i|^c2 reaches 1e-9 of R only
  // at |i| ~ 1e-9^(1/c2): the limits still agree, the approach is slower)
  int cases = 0;
  double worst = 0.0;
  for (int c = -1; c < 30; ++c) {
    Problem p = c < 0 ? paper : census::make_case(1993, c);
    if (p.terrain.c2 <= 1.0) continue;
    p.numerics.tolerance = 1e-13;  // the gaps of the model, not of the solver's tolerance
    const double W = p.wheel.load, R = p.wheel.radius;
    Solver at0(p), right(p), left(p);
    const Result r0 = at0.try_solve(0.0);
    if (!r0.converged()) continue;
    // at +-eps the state moves by its one-sided slopes times eps (up to ~10 W per unit slip): eps = 1e-12
    for (double eps : {1e-12, 1e-13}) {
      INFO("case " << c << " eps " << eps);
      const Result a = right.try_solve(eps), b = left.try_solve(-eps);
      REQUIRE(a.converged());
      REQUIRE(b.converged());
      const double gaps[5] = {std::abs(a.td - b.td) / W, std::abs(a.qd - b.qd) / (W * R),
                              std::abs(a.theta_f - b.theta_f), std::abs(a.theta_r - b.theta_r),
                              std::abs(a.s - b.s) / R};
      for (double g : gaps) {
        worst = std::max(worst, g);
        CHECK(g <= 1e-9);
      }
      // and both approach the state at 0 itself
      CHECK(std::abs(b.td - r0.td) / W <= 1e-9);
    }
    ++cases;
  }
  MESSAGE("continuity at slip 0: " << cases << " cases, largest one-sided gap " << worst << " of its scale");
  CHECK(cases >= 10);
}

TEST_CASE("the slip derivatives step at 0: each side's exact derivative is its one-sided difference quotient") {
  // every output is Y(R omega, V, u): the convention holds u = R omega (driving) or V (braking) fixed along the slip,
  // and the histories run over R dtheta / u, the shorter contact time; both switch at slip 0, so dy/di steps there
  // while the state and the derivatives with respect to load and speed do not. Without slip sinkage (c0 = 0; its
  // |i|^c2 has a one-sided slope no difference quotient resolves) each side's derivative is checked by
  // Richardson-extrapolated one-sided differences.
  Problem p = paper;
  p.terrain.c0 = 0.0;
  p.numerics.tolerance = 1e-14;
  Solver plus(p), minus(p);
  const Result a = plus.solve(0.0, Sensitivities::OperatingParameters), b = minus.solve(-0.0, Sensitivities::OperatingParameters);
  const double W = p.wheel.load, R = p.wheel.radius, h = 1e-4;
  auto at = [&](double slip) { return Solver(p).solve(slip); };
  const Result r1 = at(h), r2 = at(0.5 * h), l1 = at(-h), l2 = at(-0.5 * h);
  struct Field {
    Output y;
    double Result::*m;
    double scale;
  };
  for (const Field& f : {Field{Output::Td, &Result::td, W}, Field{Output::Qd, &Result::qd, W * R},
                         Field{Output::ThetaF, &Result::theta_f, 1.0}, Field{Output::ThetaR, &Result::theta_r, 1.0},
                         Field{Output::S, &Result::s, R}}) {
    INFO("output " << output_name(f.y));
    const double right = 2.0 * (r2.*f.m - a.*f.m) / (0.5 * h) - (r1.*f.m - a.*f.m) / h;
    const double left = 2.0 * (a.*f.m - l2.*f.m) / (0.5 * h) - (a.*f.m - l1.*f.m) / h;
    CHECK(std::abs(a.derivative(f.y, 0) - right) <= 1e-5 * f.scale);
    CHECK(std::abs(b.derivative(f.y, 0) - left) <= 1e-5 * f.scale);
    CHECK(b.derivative(f.y, 1) == doctest::Approx(a.derivative(f.y, 1)).epsilon(1e-9));  // load: no step
    CHECK(b.derivative(f.y, 2) == doctest::Approx(a.derivative(f.y, 2)).epsilon(1e-9));  // speed: no step
  }
  MESSAGE("dTd/di at 0+: " << a.derivative(Output::Td, 0) << " N, at 0-: " << b.derivative(Output::Td, 0)
                           << " N; the convention's part u dTd/du = "
                           << p.wheel.peripheral_speed * a.derivative(Output::Td, 2) << " N");
  CHECK(std::abs(b.derivative(Output::Td, 0) - a.derivative(Output::Td, 0)) > 1e-3 * W);  // a real step
}

TEST_CASE("braked energies: eq. 38's balance, E3 = (Qd/R)(R omega - V) >= 0, Ed = E1/E4 in [0, 1] (A10)") {
  Solver s(paper);
  const double R = paper.wheel.radius, u = paper.wheel.peripheral_speed;
  for (double i : {-0.2, -0.6, -1.0}) {
    INFO("slip " << i);
    const Result r = s.solve(i);
    const double r_omega = u * (1.0 + i), V = u;
    CHECK(r.speed == V);
    CHECK(r.e1 == doctest::Approx(r.qd * r_omega / R).epsilon(1e-14));
    CHECK(r.e3 == doctest::Approx(r.qd / R * (r_omega - V)).epsilon(1e-12));
    CHECK(r.e3 >= 0.0);  // slip dissipates power either way
    CHECK(std::abs(r.energy_residual - V * (r.qd / R) * (1.0 - std::cos(r.theta_ed))) <= 1e-9 * std::abs(r.e4));
    CHECK((r.warnings & Warning::NoInputPower) == 0u);
    CHECK(r.efficiency == doctest::Approx(r.e1 / r.e4).epsilon(1e-12));
    CHECK(r.efficiency >= 0.0);
    CHECK(r.efficiency <= 1.0);
  }
  CHECK(s.solve(-1.0).efficiency == 0.0);  // the locked wheel: all of the vehicle's power goes into the soil
  Problem q = paper;
  q.options.braking_efficiency = BrakingEfficiency::NoInput;
  const Result none = Solver(q).solve(-0.3);
  CHECK(none.efficiency == 0.0);
  CHECK((none.warnings & Warning::NoInputPower) != 0u);
}

TEST_CASE("A9 skid_sinkage: MAGNITUDE sinks under skid as under slip (|j_s|), NONE gives no slip sinkage") {
  Solver magnitude(paper);
  Problem q = paper;
  q.options.skid_sinkage = SkidSinkage::None;
  Solver none(q);
  const Result a = magnitude.solve(-0.2), b = none.solve(-0.2);
  CHECK(a.ss > 0.0);
  CHECK(b.ss == 0.0);
  CHECK(a.s > b.s);
  // eq. 28 signed: j_s = b i / (V / u) = b i when braking
  const ContactForces f = magnitude.evaluate(-0.2, a.theta_f, a.theta_r, a.td);
  CHECK(f.ground_slip == doctest::Approx(-0.2 * a.contact_length).epsilon(1e-14));
  // driving is not affected
  CHECK(magnitude.solve(0.2).td == none.solve(0.2).td);
}

TEST_CASE("slips outside [-1, 1) and NaN: InvalidInput naming the range; -1 (locked) and 1 - ulp the edges") {
  Solver s(paper);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double slip : {std::nextafter(-1.0, -2.0), -1.5, 1.0, nan}) {
    INFO("slip " << slip);
    const Result r = s.try_solve(slip);
    CHECK(r.status == Status::InvalidInput);
    CHECK(std::string(r.reason) == "slip must be in [-1, 1)");
    try {
      s.solve(slip);
      FAIL_CHECK("no exception");
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find("in [-1, 1)") != std::string::npos);
    }
  }
  CHECK(s.try_solve(-1.0).converged());
}

TEST_CASE("one branch through slip 0: warm sweeps up, down and cold solves agree to 1e-9 over [-1, 0.3]") {
  std::vector<double> slips;
  for (int k = -50; k <= 15; ++k) slips.push_back(0.02 * k);
  Solver up(paper), down(paper);
  std::vector<Result> a, b(slips.size());
  for (double i : slips) a.push_back(up.try_solve(i));
  for (std::size_t k = slips.size(); k-- > 0;) b[k] = down.try_solve(slips[k]);
  const std::vector<Result> sweep = solve_points(paper, slips, 2);
  for (std::size_t k = 0; k < slips.size(); k += 5) {
    INFO("slip " << slips[k]);
    const Result cold = Solver(paper).try_solve(slips[k]);
    REQUIRE(cold.converged());
    for (const Result* r : std::initializer_list<const Result*>{&a[k], &b[k], &sweep[k]}) {
      REQUIRE(r->converged());
      CHECK(std::abs(r->td - cold.td) <= 1e-9 * paper.wheel.load);
      CHECK(std::abs(r->theta_f - cold.theta_f) <= 1e-9);
      CHECK(std::abs(r->theta_r - cold.theta_r) <= 1e-9);
    }
  }
}
