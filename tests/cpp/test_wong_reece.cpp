// SPDX-License-Identifier: MIT
// The Wong-Reece wheel (wong_reece.hpp): the vertical balance at the solution, the frictionless identity
// DP = -b k z0^(n+1)/(n+1), Reece's form at n = 1 against Bekker's, quadrature convergence, Wong's trends driven and
// braked, the exact sensitivities against central differences, and the failures.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/wong_reece.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

using namespace terrawheel;

namespace {

// a rover wheel on dry sand (Wong 2008, Table 2.3: n 1.1, kc 0.99 kN/m^(n+1), kphi 1528.43 kN/m^(n+2), c 1.04 kPa,
// phi 28 deg; K 1 cm assumed)
const Wheel wheel{80.0, 0.157, 0.165, 0.05};
const BekkerSoil sand{1.1, 990.0, 1528430.0, 1040.0, 28.0 * M_PI / 180.0, 0.01};

double output(const WongReeceResult& r, int o) {
  const double WongReeceResult::*members[wong_reece_output_count] = {
      &WongReeceResult::td,      &WongReeceResult::qd, &WongReeceResult::driving_force,
      &WongReeceResult::lcd,     &WongReeceResult::theta_f, &WongReeceResult::theta_m,
      &WongReeceResult::s,       &WongReeceResult::wheel_sinkage, &WongReeceResult::sigma_max};
  return r.*members[o];
}

}  // namespace

TEST_CASE("the solution carries the load") {
  const WongReeceBekker model(wheel, sand);
  for (double i : {-0.6, -0.2, -0.01, 0.0, 0.05, 0.3, 0.9}) {
    const WongReeceResult r = model.try_solve(i, 80.0);
    REQUIRE(r.converged());
    const auto f = detail::wong_reece_forces<double>(wheel, sand, r.theta_f, i, 0.43, 0.32, WongReeceOptions{});
    CHECK(std::fabs(f.w - 80.0) < 1e-10 * 80.0);
    CHECK(r.theta_m == doctest::Approx((0.43 + 0.32 * std::fabs(i)) * r.theta_f).epsilon(1e-14));
    CHECK(r.wheel_sinkage == doctest::Approx(wheel.radius * (1.0 - std::cos(r.theta_f))).epsilon(1e-14));
  }
}

TEST_CASE("frictionless soil, theta_m = 0: the drawbar pull is minus the compaction resistance") {
  // with tau = 0 and the whole contact in front of theta_m, DP = -r b int sigma sin = -b int_0^z0 k z^n dz
  BekkerSoil smooth = sand;
  smooth.cohesion = 0.0;
  smooth.friction_angle = 0.0;
  WongReeceOptions o;
  o.c1 = 0.0;
  o.c2 = 0.0;
  const WongReeceBekker model(wheel, smooth, o);
  for (double i : {0.0, 0.4, -0.3}) {
    const WongReeceResult r = model.solve(i, 80.0);
    CHECK(r.qd == 0.0);
    CHECK(-r.td == doctest::Approx(r.lcd).epsilon(1e-12));
    const double k = sand.kc / wheel.width + sand.kphi, z0 = r.wheel_sinkage;
    CHECK(r.lcd == doctest::Approx(wheel.width * k * std::pow(z0, 2.1) / 2.1).epsilon(1e-14));
  }
}

TEST_CASE("Reece's form with n = 1 is Bekker's with kc = k1, kphi = k2") {
  const BekkerSoil bekker{1.0, 5000.0, 8.0e5, 800.0, 0.55, 0.012};
  const ReeceSoil reece{1.0, 5000.0, 8.0e5, 800.0, 0.55, 0.012};
  const WongReeceBekker a(wheel, bekker);
  const WongReeceReece b(wheel, reece);
  for (double i : {-0.3, 0.0, 0.2, 0.6}) {
    const WongReeceResult x = a.solve(i, 120.0), y = b.solve(i, 120.0);
    CHECK(y.theta_f == doctest::Approx(x.theta_f).epsilon(1e-13));
    CHECK(y.td == doctest::Approx(x.td).epsilon(1e-11));
    CHECK(y.qd == doctest::Approx(x.qd).epsilon(1e-11));
  }
}

TEST_CASE("quadrature converges: 32 nodes agree with 128 to 1e-10, driven and braked") {
  WongReeceOptions fine;
  fine.quadrature_nodes = 128;
  const WongReeceBekker coarse_model(wheel, sand), fine_model(wheel, sand, fine);
  for (double i : {-0.5, -0.05, 0.1, 0.7}) {
    const WongReeceResult x = coarse_model.solve(i, 80.0), y = fine_model.solve(i, 80.0);
    CHECK(std::fabs(x.td - y.td) < 1e-10 * 80.0);
    CHECK(std::fabs(x.qd - y.qd) < 1e-10 * 80.0 * wheel.radius);
    CHECK(std::fabs(x.theta_f - y.theta_f) < 1e-10);
  }
}

TEST_CASE("Wong's trends: drawbar pull and sinkage rise with slip; braked, the braking force and sinkage rise "
          "with skid and the torque is negative") {
  const WongReeceBekker model(wheel, sand);
  double td = -1e300, z = 0.0;
  for (double i = 0.0; i <= 0.6; i += 0.05) {
    const WongReeceResult r = model.solve(i, 80.0);
    CHECK(r.td > td);
    CHECK(r.wheel_sinkage > z);
    CHECK(r.qd > 0.0);
    td = r.td;
    z = r.wheel_sinkage;
  }
  // the towed wheel (qd = 0) skids a little: past it the torque brakes
  double braking = -1e300;
  z = model.solve(0.0, 80.0).wheel_sinkage;
  CHECK(model.solve(-0.05, 80.0).qd > 0.0);
  for (double i = -0.05; i >= -0.9; i -= 0.05) {
    const WongReeceResult r = model.solve(i, 80.0);
    if (i < -0.1) CHECK(r.qd < 0.0);
    CHECK(-r.td > braking);
    CHECK(r.wheel_sinkage > z);
    braking = -r.td;
    z = r.wheel_sinkage;
  }
}

TEST_CASE("exact sensitivities against central differences") {
  WongReeceOptions o;
  o.rear_angle_ratio = 0.2;
  const std::vector<double> slips{-0.4, 0.15, 0.5};
  for (double i : slips) {
    const WongReeceBekker model(wheel, sand, o);
    const WongReeceResult r = model.solve(i, 80.0, Sensitivities::All);
    for (int p = 0; p < wong_reece_parameter_count; ++p) {
      // the perturbed problem: slip, load, a soil constant, c1 or c2
      const auto solved = [&](double h) {
        BekkerSoil s = sand;
        WongReeceOptions q = o;
        double slip = i, load = 80.0;
        if (p == 0) slip += h;
        else if (p == 1) load += h;
        else if (p < 2 + soil_constant_count) s.*bekker_constants<double>[p - 2] += h;
        else if (p == 2 + soil_constant_count) q.c1 += h;
        else q.c2 += h;
        return WongReeceBekker(wheel, s, q).solve(slip, load);
      };
      const double base = p == 0 ? 1.0 : p == 1 ? 80.0 : p < 2 + soil_constant_count
                                                              ? sand.*bekker_constants<double>[p - 2]
                                                              : 0.3;
      const double h = 1e-5 * base;
      const WongReeceResult up = solved(h), down = solved(-h);
      for (int k = 0; k < wong_reece_output_count; ++k) {
        const double fd = (output(up, k) - output(down, k)) / (2.0 * h);
        const double scale = std::fabs(output(r, k)) / base + 1e-12;
        INFO("slip " << i << " output " << wong_reece_output_names[k] << " parameter " << p);
        CHECK(std::fabs(r.sensitivity[k][p] - fd) < 1e-5 * (std::fabs(fd) + scale));
      }
    }
  }
}

TEST_CASE("failures: a status and a reason, and named errors") {
  const WongReeceBekker model(wheel, sand);
  CHECK(model.try_solve(1.0, 80.0).status == Status::InvalidInput);
  CHECK(model.try_solve(-1.0, 80.0).status == Status::InvalidInput);
  CHECK(model.try_solve(NAN, 80.0).status == Status::InvalidInput);
  CHECK(model.try_solve(0.1, -1.0).status == Status::InvalidInput);
  const WongReeceResult sunk = model.try_solve(0.1, 1e7);
  CHECK(sunk.status == Status::SinksPastRadius);
  CHECK(std::isnan(sunk.td));
  CHECK_THROWS_AS(model.solve(0.1, 1e7), NoEquilibriumError);
  CHECK_THROWS_AS(model.solve(1.5, 80.0), std::invalid_argument);
  BekkerSoil bad = sand;
  bad.friction_angle = 28.0;  // degrees by mistake
  CHECK_THROWS_WITH_AS(WongReeceBekker(wheel, bad), doctest::Contains("soil.friction_angle = 28"),
                       std::invalid_argument);
  WongReeceOptions o;
  o.c2 = 0.7;
  CHECK_THROWS_WITH_AS(WongReeceBekker(wheel, sand, o), doctest::Contains("options.c2"), std::invalid_argument);
  const std::vector<WongReeceResult> batch = solve_batch(model, {0.1, 2.0, 0.3}, {80.0, 80.0, 80.0}, 2);
  CHECK(batch[0].converged());
  CHECK(batch[1].status == Status::InvalidInput);
  CHECK(batch[2].converged());
  CHECK(batch[2].td == model.solve(0.3, 80.0).td);
}
