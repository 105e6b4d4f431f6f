// SPDX-License-Identifier: MIT
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>
#include <terrawheel/wheel_slip.hpp>

using namespace terrawheel;

namespace {

Solver paper() { return Solver(presets::muro1993_wheel(), presets::muro1993_terrain()); }

double R() { return presets::muro1993_wheel().radius; }

/// True once the braked half of the branch is available (try_solve accepts slips below 0).
bool braked_half(Solver& s) { return s.try_solve(-0.02).status != Status::InvalidInput; }

}  // namespace

TEST_CASE("a driving call is try_solve at the signed slip and the rim speed") {
  Solver s = paper(), t = paper();
  const double W = s.wheel().load;
  for (double r_omega : {0.02, 0.05, 0.2}) {
    for (double slip : {0.0, 0.05, 0.2, 0.4}) {
      const double V = r_omega * (1.0 - slip), omega = r_omega / R();
      const Result m = s.try_solve_motion(V, omega, W);
      const Result r = t.try_solve(slip_ratio(V, r_omega), W, r_omega);
      REQUIRE(m.converged());
      CHECK(m.slip == slip_ratio(V, r_omega));
      CHECK(m.td == doctest::Approx(r.td).epsilon(1e-9));
      CHECK(m.qd == doctest::Approx(r.qd).epsilon(1e-9));
      CHECK(m.s == doctest::Approx(r.s).epsilon(1e-9));
      CHECK(m.speed == V);
      CHECK(m.peripheral_speed == r_omega);
      CHECK((m.warnings & Warning::LowSpeed) == 0u);
    }
  }
}

TEST_CASE("the static state: the vertical balance of the quasi-static loading curve, no force, no torque") {
  Solver s = paper();
  const Wheel w = s.wheel();
  for (double W : {200.0, 1000.0, 1560.0, 3000.0}) {
    CAPTURE(W);
    const Result r = s.static_state(W, Sensitivities::OperatingParameters);
    REQUIRE(r.converged());
    CHECK(r.theta_f == r.theta_r);
    CHECK(r.td == 0.0);
    CHECK(r.qd == 0.0);
    CHECK(std::abs(r.residual[0]) < 1e-12);
    CHECK(r.s == doctest::Approx(w.radius * (1.0 - std::cos(r.theta_f))).epsilon(1e-15));
    CHECK(r.s0 == r.s);
    // eq. 21 by the midpoint rule on 200000 panels of the closed-form integrand (independent of the rule)
    const Terrain t = s.terrain();
    const double th = r.theta_f, b = 2.0 * w.radius * std::sin(th), k1 = t.kc1 / b + t.kphi1;
    const double f0 = 1.0 / (1.0 + t.lam * std::pow(t.v0, t.kappa));
    const int n = 200000;
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
      const double a = -th + (k + 0.5) * 2.0 * th / n;
      sum += f0 * k1 * std::pow(w.radius * (std::cos(a) - std::cos(th)), t.n1) * 2.0 * th / n;
    }
    CHECK(w.radius * w.width * sum == doctest::Approx(W).epsilon(1e-7));
    // d theta / dW and ds/dW against central differences
    const double h = 1e-3 * W;
    const Result up = s.static_state(W + h), down = s.static_state(W - h);
    CHECK(r.derivative(Output::ThetaF, 1) == doctest::Approx((up.theta_f - down.theta_f) / (2 * h)).epsilon(1e-6));
    CHECK(r.derivative(Output::S, 1) == doctest::Approx((up.s - down.s) / (2 * h)).epsilon(1e-6));
    CHECK(r.derivative(Output::Td, 1) == 0.0);
  }
  // heavier sinks deeper; the static wheel sinks less deep than the rolling rest state's entry (no unloading
  // behind it, so the whole contact carries)
  CHECK(s.static_state(2000.0).s > s.static_state(1000.0).s);
  const Result rolling = s.solve(0.0);
  CHECK(s.static_state(s.wheel().load).theta_f < rolling.theta_f);
  CHECK(s.static_state(1e9).status == Status::SinksPastRadius);
  CHECK(s.static_state(-1.0).status == Status::InvalidInput);
}

TEST_CASE("try_solve_motion(0, 0) is the converged static state") {
  Solver s = paper();
  const Result r = s.try_solve_motion(0.0, 0.0);
  const Result st = s.static_state(s.wheel().load);
  REQUIRE(r.converged());
  CHECK((r.warnings & Warning::LowSpeed) != 0u);
  for (const ResultField& f : result_fields) {
    CAPTURE(f.name);
    CHECK(r.*f.member == st.*f.member);
  }
  const Result d = s.try_solve_motion(0.0, 0.0, 1200.0, Sensitivities::OperatingParameters);
  REQUIRE(d.converged());
  CHECK(d.load == 1200.0);
  CHECK(d.derivative(Output::S, 1) == doctest::Approx(s.static_state(1200.0, Sensitivities::OperatingParameters)
                                                         .derivative(Output::S, 1)));
  CHECK(std::isfinite(d.motion_sensitivity[0][1]));  // dTd/d omega towards driving
}

TEST_CASE("low speeds: the forces are continuous in time through rest, and at v_eps") {
  Solver s = paper();
  const double W = s.wheel().load, ve = default_low_speed;
  const Result rest = s.try_solve_motion(0.0, 0.0, W);
  // a wheel driving off from rest at 10 % slip: V = t a (1 - 0.1), R omega = t a; the forces fall linearly to rest
  for (double t : {1e-9, 1e-6, 1e-4, 0.1, 0.5, 0.99}) {
    const double r_omega = t * ve, V = 0.9 * r_omega;
    const Result r = s.try_solve_motion(V, r_omega / R(), W);
    REQUIRE(r.converged());
    const Result at = s.try_solve(0.1 * t, W, ve);  // the regularised slip (R omega - V)/v_eps
    CHECK(r.td == doctest::Approx(t * at.td).epsilon(1e-9));
    CHECK(r.qd == doctest::Approx(t * at.qd).epsilon(1e-9));
    CHECK(r.s == doctest::Approx(t * at.s + (1.0 - t) * rest.s).epsilon(1e-9));
  }
  // across u = v_eps: the blend meets the rolling state
  for (double slip : {0.0, 0.2}) {
    const double below = ve * (1.0 - 1e-10), above = ve * (1.0 + 1e-10);
    const Result a = s.try_solve_motion(below * (1.0 - slip), below / R(), W);
    const Result b = s.try_solve_motion(above * (1.0 - slip), above / R(), W);
    CHECK(a.td == doctest::Approx(b.td).epsilon(1e-8));
    CHECK(a.qd == doctest::Approx(b.qd).epsilon(1e-8));
    CHECK(a.s == doctest::Approx(b.s).epsilon(1e-8));
  }
  // a time series of a wheel starting from rest with V lagging R omega: every step changes Td by at most its
  // Lipschitz bound (no jump)
  double last = rest.td, worst = 0.0;
  const double dt = 1e-3, accel = 0.05;  // R omega = accel t, slip 0.3 exp(-t / 0.05)
  for (int k = 1; k <= 100; ++k) {
    const double t = k * dt, r_omega = accel * t, V = r_omega * (1.0 - 0.3 * std::exp(-t / 0.05));
    const Result r = s.try_solve_motion(V, r_omega / R(), W);
    REQUIRE(r.converged());
    worst = std::max(worst, std::abs(r.td - last));
    last = r.td;
  }
  CHECK(worst < 0.1 * W);
  CHECK(s.try_solve_motion(0.0, 0.0, W, Sensitivities::None, 0.0).status == Status::InvalidInput);
}

TEST_CASE("reversing is the mirrored motion: Td and Qd change sign, nothing else") {
  Solver s = paper(), m = paper();
  const double W = s.wheel().load;
  for (double r_omega : {0.0004, 0.05}) {
    for (double slip : {0.0, 0.1, 0.3}) {
      const double V = r_omega * (1.0 - slip), omega = r_omega / R();
      const Result f = s.try_solve_motion(V, omega, W, Sensitivities::OperatingParameters);
      const Result b = m.try_solve_motion(-V, -omega, W, Sensitivities::OperatingParameters);
      REQUIRE(f.converged());
      REQUIRE(b.converged());
      CHECK(b.td == -f.td);
      CHECK(b.qd == -f.qd);
      CHECK(b.driving_force == -f.driving_force);
      CHECK(b.alpha == -f.alpha);
      CHECK(b.s == f.s);
      CHECK(b.theta_f == f.theta_f);
      CHECK(b.e1 == f.e1);
      CHECK(b.slip == f.slip);
      CHECK(b.speed == -V);
      for (int j = 0; j < 2; ++j) {
        CHECK(b.motion_sensitivity[0][j] == f.motion_sensitivity[0][j]);     // Td odd in (V, omega): d/dV even
        CHECK(b.motion_sensitivity[6][j] == -f.motion_sensitivity[6][j]);    // s even: d/dV odd
      }
      CHECK(b.derivative(Output::Td, 1) == -f.derivative(Output::Td, 1));
    }
  }
}

TEST_CASE("the speed derivatives are exact: central differences of try_solve_motion agree") {
  Solver s = paper(), fd = paper();
  const double W = s.wheel().load;
  struct Case { double V, r_omega; };
  for (const Case c : {Case{0.045, 0.05}, Case{0.03, 0.05}, Case{-0.03, -0.05}, Case{0.0002, 0.0005},
                       Case{-0.0003, -0.0004}}) {
    CAPTURE(c.V);
    CAPTURE(c.r_omega);
    const double omega = c.r_omega / R();
    const Result r = s.try_solve_motion(c.V, omega, W, Sensitivities::OperatingParameters);
    REQUIRE(r.converged());
    const double hv = 1e-6 * std::abs(c.V), hw = 1e-6 * std::abs(omega), hl = 1e-5 * W;
    for (int i : {0, 1, 4, 6}) {  // Td, Qd, theta_f, s
      CAPTURE(output_name(static_cast<Output>(i)));
      double Result::*y = output_members[i].member;
      const double dv = (fd.try_solve_motion(c.V + hv, omega, W).*y - fd.try_solve_motion(c.V - hv, omega, W).*y) /
                        (2 * hv);
      const double dw = (fd.try_solve_motion(c.V, omega + hw, W).*y - fd.try_solve_motion(c.V, omega - hw, W).*y) /
                        (2 * hw);
      const double dl = (fd.try_solve_motion(c.V, omega, W + hl).*y - fd.try_solve_motion(c.V, omega, W - hl).*y) /
                        (2 * hl);
      const double scale_v = std::abs(dv) + 1e-3 * std::abs(r.*y) / std::abs(c.r_omega);
      const Output out = static_cast<Output>(i);
      CHECK(std::abs(r.derivative(out, Input::TravelSpeed) - dv) <= 1e-4 * scale_v + 1e-9);
      CHECK(std::abs(r.derivative(out, Input::AngularVelocity) - dw) <=
            1e-4 * (std::abs(dw) + 1e-3 * std::abs(r.*y) / omega) + 1e-9);
      CHECK(std::abs(r.derivative(out, Input::Load) - dl) <= 1e-4 * (std::abs(dl) + 1e-6) + 1e-9);
      CHECK(r.derivative(out, Input::TravelSpeed) == r.motion_sensitivity[i][0]);  // the named columns
      CHECK(r.derivative(out, Input::Load) == r.derivative(out, 1));
    }
  }
}

TEST_CASE("outside the model: named errors, never a silent clamp") {
  Solver s = paper();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  auto reason = [&](double V, double omega, double W) {
    const Result r = s.try_solve_motion(V, omega, W);
    CHECK(r.status == Status::InvalidInput);
    return std::string(r.reason);
  };
  CHECK(reason(nan, 0.1, 1000.0).find("travel_speed") != std::string::npos);
  CHECK(reason(0.1, inf, 1000.0).find("angular_velocity") != std::string::npos);
  CHECK(reason(0.1, 0.1, -5.0).find("load") != std::string::npos);
  CHECK(reason(0.05, -0.1, 1000.0).find("opposite signs") != std::string::npos);
  CHECK(reason(0.0, 0.2, 1000.0).find("spinning in place") != std::string::npos);
  CHECK(reason(0.0, -0.2, 1000.0).find("spinning in place") != std::string::npos);
  CHECK_THROWS_AS(s.solve_motion(0.05, -0.1, 1000.0), std::invalid_argument);
  // inside the low-speed band opposite signs are a state (the regularised slip is within [-1, 1))
  CHECK(s.try_solve_motion(-0.0001, 0.0003 / R(), 1000.0).converged());
  // past the end of the driving branch: the branch's end, with where it is
  const Result past = s.try_solve_motion(0.01, 0.05 / R(), s.wheel().load);
  CHECK(no_equilibrium(past.status));
  CHECK(past.last_solved_slip < 0.8);
}

TEST_CASE("braking: a call with V > R omega is try_solve at the skid and u = V (once the braked half exists)") {
  Solver s = paper(), t = paper();
  const double W = s.wheel().load;
  const Result m = s.try_solve_motion(0.05, 0.045 / R(), W);
  const Result r = t.try_solve(slip_ratio(0.05, 0.045), W, 0.05);
  CHECK(m.status == r.status);
  CHECK(m.slip == doctest::Approx(-0.1).epsilon(1e-14));
  if (braked_half(t)) {
    REQUIRE(m.converged());
    CHECK(m.td == doctest::Approx(r.td).epsilon(1e-9));
    CHECK(m.td < s.try_solve_motion(0.05, 0.05 / R(), W).td);  // braking pulls back
    const Result locked = s.try_solve_motion(0.05, 0.0, W);
    CHECK(locked.slip == -1.0);
    CHECK(locked.converged());
    // stopping a locked wheel: the forces fall continuously to the static state's
    const Result a = s.try_solve_motion(0.5 * default_low_speed, 0.0, W), z = s.try_solve_motion(0.0, 0.0, W);
    CHECK(std::abs(a.td) <= std::abs(s.try_solve(-0.5, W, default_low_speed).td));
    CHECK(z.td == 0.0);
  }
}

TEST_CASE("past a located end while the load and speed move: the end is tracked, clear calls answer at once") {
  const Wheel w = presets::muro1993_wheel();
  Solver s = paper();
  const double W0 = w.load, u0 = w.peripheral_speed;
  // slip 0.9 at rim speed u: V = 0.1 u
  auto past = [](Solver& solver, double W, double u) { return solver.try_solve_motion(0.1 * u, u / R(), W); };
  const Result first = past(s, W0, u0);
  REQUIRE(no_equilibrium(first.status));
  REQUIRE(std::isfinite(first.end_qd));
  {  // the end's forces: a solve just below the end agrees with end_state and end_qd
    Solver f = paper();
    const Result below = f.solve(first.last_solved_slip - 1e-7, W0, u0);
    CHECK(below.td == doctest::Approx(first.end_state[2]).epsilon(1e-4));
    CHECK(below.qd == doctest::Approx(first.end_qd).epsilon(1e-4));
    CHECK(below.s == doctest::Approx(first.end_s).epsilon(1e-4));
  }
  double worst = 0.0;
  for (double dl : {-0.05, -0.02, -0.005, 0.001, 0.01, 0.03, 0.05}) {
    for (double dv : {0.0, -0.03, 0.04}) {
      CAPTURE(dl);
      CAPTURE(dv);
      const double W = W0 * (1.0 + dl), u = u0 * (1.0 + dv);
      Solver fresh = paper();
      const Result exact = fresh.try_solve(0.9, W, u);
      REQUIRE(no_equilibrium(exact.status));
      s.reset();
      past(s, W0, u0);  // anchored at the first end
      const Result tracked = past(s, W, u);
      CHECK(tracked.status == exact.status);
      CHECK(tracked.evaluations == 0);  // no continuation, no residual
      const double band = 1e-3 + std::abs(tracked.last_solved_slip - first.last_solved_slip);
      const double error = std::abs(tracked.last_solved_slip - exact.last_solved_slip);
      worst = std::max(worst, error / band);
      CHECK(error < 0.5 * band);
      CHECK(tracked.end_state[2] == doctest::Approx(exact.end_state[2]).epsilon(0.01));
      CHECK(tracked.end_qd == doctest::Approx(exact.end_qd).epsilon(0.01));
      // try_solve answers with the located end, the same any way asked
      CHECK(s.try_solve(0.9, W, u).last_solved_slip == exact.last_solved_slip);
      // within the band: solved, the fresh Solver's answer
      Solver again = paper();
      past(again, W0, u0);
      const double near = exact.last_solved_slip - 0.5 * band;
      const Result a = again.try_solve_motion((1.0 - near) * u, u / R(), W);
      const Result b = paper().try_solve(near, W, u);
      CHECK(a.status == b.status);
      if (a.converged()) CHECK(a.td == doctest::Approx(b.td).epsilon(1e-8));
    }
  }
  MESSAGE("largest error of the tracked end's slip / band: " << worst);
  // beyond the reach (5 %) the call is solved and the end located again
  past(s, W0, u0);
  const Result far = past(s, 1.2 * W0, u0);
  CHECK(far.evaluations > 0);
  CHECK(far.last_solved_slip == paper().try_solve(0.9, 1.2 * W0, u0).last_solved_slip);
}

TEST_CASE("the towed wheel: Qd = 0 solved for directly (braked half: Qd > 0 at slip 0 on the paper's case)") {
  Solver s = paper();
  const double W = s.wheel().load, V = s.wheel().peripheral_speed;
  CHECK(s.try_solve(0.0).qd > 0.0);  // so the towed state lies in the braked half
  CHECK(s.try_solve_towed(-1.0, W).status == Status::InvalidInput);
  CHECK(s.try_solve_towed(V, std::numeric_limits<double>::quiet_NaN()).status == Status::InvalidInput);
  CHECK_THROWS_AS(s.solve_towed(0.0, W), std::invalid_argument);
  const Result towed = s.try_solve_towed(V, W);
  if (!braked_half(s)) {
    CHECK(towed.status == Status::InvalidInput);  // the first solve below slip 0
    return;
  }
  REQUIRE(towed.converged());
  CHECK(std::abs(towed.qd) <= 1e-10 * W * s.wheel().radius);
  CHECK(towed.slip < 0.0);
  CHECK(towed.td < 0.0);  // a rolling resistance -Td > 0
  // the same state by any way of asking: a fresh Solver at that slip and u = V
  Solver fresh = paper();
  CHECK(fresh.solve(towed.slip, W, V).qd == doctest::Approx(0.0).scale(W * s.wheel().radius).epsilon(1e-9));
  // heavier wheels sink deeper and roll harder
  const Result heavy = s.solve_towed(V, 1.5 * W);
  CHECK(-heavy.td > -towed.td);
  CHECK(heavy.s > towed.s);
  // and the motion API at the towed state's speeds gives Qd = 0 too
  const double omega = V * (1.0 + towed.slip) / s.wheel().radius;
  CHECK(std::abs(s.solve_motion(V, omega, W).qd) <= 1e-9 * W * s.wheel().radius);
}
