// SPDX-License-Identifier: MIT
// TabulatedWheel against the Solver it is built from, on seeded random points off the build grid over the whole
// box, both halves of the signed slip range: values to 1e-6 of each field's scale (W for Td, W R for Qd, R for s and
// s0 + s_s), derivatives against the solver's sensitivities and against differences of the table itself, the ends
// of the branch as the box's boundaries, continuity at slip 0, the towed state against Solver::try_solve_towed, the
// file round trip and the errors.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/presets.hpp>
#include <terrawheel/tabulated_wheel.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "census.hpp"

using namespace terrawheel;

namespace {

Problem paper() { return {presets::muro1993_wheel(), presets::muro1993_terrain(), {}, {}}; }

/// The box the defaults are made for: the wheel's load and speed within 10 % and a factor sqrt 2.
TableBox box_around(const Wheel& w, double slip_max = 0.6) {
  const double v = w.peripheral_speed;
  return {slip_max, 0.9 * w.load, 1.1 * w.load, v / std::sqrt(2.0), v * std::sqrt(2.0)};
}

struct Errors {
  double value[4] = {0, 0, 0, 0};  ///< largest |table - solver| / scale: Td, Qd, s, s0 + s_s
  double derivative[3][3] = {};    ///< largest |d table - d solver| * parameter / scale: Td, Qd, s
  int points = 0;
  double worst_slip = NAN;  ///< where the largest value error over the fields is
};

enum class Half { Driving, Braked };

/// Compares the table with a fresh Solver at `n` seeded random points of the box on one half of the signed slip
/// range: |slip| uniform up to the half's end and log-uniform near 0 (one point in five), loads and speeds
/// log-uniform.
Errors compare(const TabulatedWheel& t, int n, std::uint64_t seed, Half half = Half::Driving) {
  const Problem& p = t.problem();
  const TableBox& b = t.box();
  Solver solver(p);
  census::Random rng(seed);
  Errors e;
  const Output outputs[3] = {Output::Td, Output::Qd, Output::S};
  for (int k = 0; k < n; ++k) {
    const double W = rng.log_uniform(b.load_min, b.load_max), V = rng.log_uniform(b.speed_min, b.speed_max);
    const double top = half == Half::Driving ? t.top_slip(W, V) : t.bottom_slip(W, V);  // signed
    const double slip = k % 5 == 0 ? top * rng.log_uniform(1e-7, 1e-2) : top * rng.uniform(0.0, 1.0);
    const TabulatedResult a = t.evaluate(slip, W, V);
    const Result r = solver.try_solve(slip, W, V, Sensitivities::OperatingParameters);
    REQUIRE(a.ok());
    REQUIRE(r.converged());
    const double R = p.wheel.radius, scale[4] = {W, W * R, R, R}, parameter[3] = {1.0, W, V};
    const double got[4] = {a.td, a.qd, a.s, a.wheel_sinkage}, want[4] = {r.td, r.qd, r.s, r.wheel_sinkage};
    for (int q = 0; q < 4; ++q) {
      const double err = std::abs(got[q] - want[q]) / scale[q];
      if (err > *std::max_element(e.value, e.value + 4)) e.worst_slip = slip;
      e.value[q] = std::max(e.value[q], err);
    }
    for (int q = 0; q < 3; ++q)
      for (int j = 0; j < 3; ++j) {  // one shape: derivative(Output, Input) of the tabulated and the solved result
        const Input in = static_cast<Input>(j);
        e.derivative[q][j] = std::max(e.derivative[q][j], std::abs(a.derivative(outputs[q], in) -
                                                                   r.derivative(outputs[q], in)) *
                                                              parameter[j] / scale[q]);
      }
    CHECK(std::isnan(a.derivative(Output::ThetaF, Input::Slip)));  // not tabulated
    CHECK(std::isnan(a.derivative(Output::Td, Input::TravelSpeed)));
    ++e.points;
  }
  return e;
}

void report(const char* name, const TabulatedWheel& t, const Errors& e) {
  std::printf("%s: %d x %d x %d nodes, ends %s / %s (braked); max error / scale over %d points: Td %.2e, Qd %.2e, "
              "s %.2e, s0 + s_s %.2e (largest at slip %.4f); derivatives (slip, load, speed) Td %.1e %.1e %.1e\n",
              name, t.load_points(), t.speed_points(), t.slip_nodes(), to_string(t.end()), to_string(t.braked_end()),
              e.points, e.value[0], e.value[1], e.value[2], e.value[3], e.worst_slip, e.derivative[0][0],
              e.derivative[0][1],
              e.derivative[0][2]);
}

/// The paper's table, built once for all subcases.
const TabulatedWheel& paper_table() {
  static const TabulatedWheel table = TabulatedWheel::build(paper(), box_around(paper().wheel));
  return table;
}

std::string temp_path(const char* name) { return std::string("tabulated_") + name + ".twt"; }

}  // namespace

TEST_CASE("the paper's wheel: every field within 1e-6 of its scale off the grid, the end a boundary") {
  const Problem p = paper();
  const TabulatedWheel& t = paper_table();

  SUBCASE("values and derivatives against the solver") {
    CHECK(t.end() == Status::TractionLimit);
    const Errors e = compare(t, 400, 11);
    report("paper, driving half", t, e);
    for (double v : e.value) CHECK(v <= 1e-6);
    // the derivatives: in slip from the Hermite pieces, in load and speed from the Chebyshev sums
    for (int q = 0; q < 3; ++q) {
      CHECK(e.derivative[q][0] <= 2e-3);
      CHECK(e.derivative[q][1] <= 5e-4);
      CHECK(e.derivative[q][2] <= 5e-4);
    }
  }

  SUBCASE("past the end: the branch's status and where it ends") {
    Solver solver(p);
    const double W = 1.05 * p.wheel.load, V = 0.9 * p.wheel.peripheral_speed;
    const Result past = solver.try_solve(0.59, W, V);
    REQUIRE(past.status == Status::TractionLimit);
    CHECK(t.top_slip(W, V) == doctest::Approx(past.last_solved_slip).epsilon(1e-6));
    const TabulatedResult a = t.evaluate(past.last_solved_slip + 1e-4, W, V);
    CHECK(a.status == Status::TractionLimit);
    CHECK(std::isnan(a.td));
    CHECK(a.last_solved_slip == doctest::Approx(past.last_solved_slip).epsilon(1e-6));
    CHECK(t.evaluate(past.last_solved_slip - 1e-4, W, V).ok());
  }

  SUBCASE("the derivatives are those of the interpolant (central differences of the table), on both halves") {
    census::Random rng(5);
    for (int k = 0; k < 100; ++k) {
      const double W = rng.uniform(0.92, 1.08) * p.wheel.load, V = rng.uniform(0.75, 1.3) * p.wheel.peripheral_speed;
      const double slip = rng.uniform(0.01, 0.95) * (k % 2 == 0 ? t.top_slip(W, V) : t.bottom_slip(W, V));
      const TabulatedResult a = t.evaluate(slip, W, V);
      const double h[3] = {1e-6, 1e-5 * W, 1e-5 * V};
      for (int j = 0; j < 3; ++j) {
        double x[3] = {slip, W, V}, y[3] = {slip, W, V};
        x[j] += h[j], y[j] -= h[j];
        const TabulatedResult ap = t.evaluate(x[0], x[1], x[2]), am = t.evaluate(y[0], y[1], y[2]);
        const double scale_j = j == 0 ? 1.0 : x[j];
        const Input in = static_cast<Input>(j);  // the named inputs of Result::derivative, in its column order
        CHECK(std::abs((ap.td - am.td) / (2 * h[j]) - a.derivative(Output::Td, in)) * scale_j / W < 1e-6);
        CHECK(std::abs((ap.qd - am.qd) / (2 * h[j]) - a.derivative(Output::Qd, in)) * scale_j /
                  (W * p.wheel.radius) <
              1e-6);
        CHECK(std::abs((ap.s - am.s) / (2 * h[j]) - a.derivative(Output::S, in)) * scale_j / p.wheel.radius < 1e-6);
        CHECK(a.derivative(Output::Td, in) == a.dtd[j]);
        CHECK(std::abs((ap.wheel_sinkage - am.wheel_sinkage) / (2 * h[j]) - a.dwheel_sinkage[j]) * scale_j /
                  p.wheel.radius <
              1e-6);
      }
    }
  }

  SUBCASE("outside the box: invalid input, never an extrapolation") {
    const double W = p.wheel.load, V = p.wheel.peripheral_speed;
    for (const TabulatedResult& a : {t.evaluate(0.1, 0.8 * W, V), t.evaluate(0.1, W, 0.5 * V), t.evaluate(-1.1, W, V),
                                     t.evaluate(NAN, W, V), t.evaluate(0.1, NAN, V), t.evaluate(0.1, W, INFINITY)}) {
      CHECK(a.status == Status::InvalidInput);
      CHECK(std::string(a.reason).size() > 0);
      CHECK(std::isnan(a.td));
    }
    // the reason names the bound
    CHECK(std::string(t.evaluate(0.1, 0.8 * W, V).reason) == "load below the table's load_min");
    CHECK(std::string(t.evaluate(0.1, 2.0 * W, V).reason) == "load above the table's load_max");
    CHECK(std::string(t.evaluate(0.1, W, 0.5 * V).reason) == "peripheral speed below the table's speed_min");
    CHECK(std::string(t.evaluate(0.1, W, 9.0 * V).reason) == "peripheral speed above the table's speed_max");
    CHECK(std::string(t.evaluate(-1.1, W, V).reason) == "slip below the table's slip_min");
    CHECK(std::string(t.evaluate(NAN, W, V).reason) == "slip must be finite");
    CHECK(std::string(t.evaluate(0.1, NAN, V).reason) == "load must be finite");
  }

  SUBCASE("above slip_max where the branch ends inside the box: the end, not an invalid input") {
    const double W = p.wheel.load, V = p.wheel.peripheral_speed;
    const double top = t.top_slip(W, V);
    if (t.end() != Status::Converged && top < t.box().slip_max) {
      const TabulatedResult a = t.evaluate(0.5 * (1.0 + t.box().slip_max), W, V);
      CHECK(a.status == t.end());
      CHECK(a.last_solved_slip == doctest::Approx(top).epsilon(1e-12));
    } else {
      CHECK(t.evaluate(0.5 * (1.0 + t.box().slip_max), W, V).status == Status::InvalidInput);
    }
  }

  SUBCASE("saved and loaded: the same bytes, the same answers, the problem reported") {
    const std::string path = temp_path("paper");
    t.save(path);
    const TabulatedWheel back = TabulatedWheel::load(path);
    CHECK(back.serialise() == t.serialise());
    CHECK(back.problem().terrain.c2 == p.terrain.c2);
    CHECK(back.problem().wheel.radius == p.wheel.radius);
    CHECK(back.box().load_max == t.box().load_max);
    census::Random rng(9);
    for (int k = 0; k < 20; ++k) {
      const double W = rng.uniform(0.9, 1.1) * p.wheel.load, V = p.wheel.peripheral_speed, s = rng.uniform(0, 0.5);
      const TabulatedResult a = t.evaluate(s, W, V), b = back.evaluate(s, W, V);
      CHECK(std::memcmp(&a.td, &b.td, sizeof a.td) == 0);
      CHECK(std::memcmp(a.dqd.data(), b.dqd.data(), sizeof a.dqd) == 0);
      CHECK(a.status == b.status);
    }
    std::remove(path.c_str());
  }

  SUBCASE("a corrupt, truncated, foreign or newer file is a TableFileError saying which") {
    std::string bytes = t.serialise();
    auto message = [](const std::string& b) {
      try {
        TabulatedWheel::deserialise(b, "f");
      } catch (const TableFileError& e) {
        return std::string(e.what());
      }
      return std::string("no error");
    };
    std::string flipped = bytes;
    flipped[flipped.size() / 2] ^= 0x10;
    CHECK(message(flipped).find("corrupt") != std::string::npos);
    CHECK(message(bytes.substr(0, bytes.size() / 3)).find("corrupt") != std::string::npos);
    CHECK(message("not a table at all").find("not a terrawheel table") != std::string::npos);
    std::string newer = bytes, older = bytes;
    newer[8] = 3;
    CHECK(message(newer).find("version 3") != std::string::npos);
    older[8] = 1;  // version 1: the driving half only, without s0 + s_s and A9-A10
    CHECK(message(older).find("format version 1; this terrawheel reads version 2 (rebuild the table") !=
          std::string::npos);
    CHECK_THROWS_AS(TabulatedWheel::load("no/such/table.twt"), TableFileError);
  }
}

TEST_CASE("the braked half of the paper's wheel: within 1e-6 of scale, continuous at 0, the towed state") {
  const Problem p = paper();
  const TabulatedWheel& t = paper_table();
  const double R = p.wheel.radius;

  SUBCASE("values and derivatives against the solver, off the grid down to the locked wheel") {
    CHECK(t.box().slip_min == -1.0);
    CHECK(t.braked_end() == Status::Converged);  // the paper's braked branch reaches the locked wheel
    const Errors e = compare(t, 400, 13, Half::Braked);
    report("paper, braked half", t, e);
    for (double v : e.value) CHECK(v <= 1e-6);
    for (int q = 0; q < 3; ++q) {
      CHECK(e.derivative[q][0] <= 2e-3);
      CHECK(e.derivative[q][1] <= 5e-4);
      CHECK(e.derivative[q][2] <= 5e-4);
    }
  }

  SUBCASE("continuous at 0, with each side's slip derivative") {
    Solver solver(p);
    census::Random rng(21);
    double gap = 0.0;
    for (int k = 0; k < 30; ++k) {
      const double W = rng.uniform(0.9, 1.1) * p.wheel.load, V = rng.uniform(0.75, 1.4) * p.wheel.peripheral_speed;
      const TabulatedResult plus = t.evaluate(0.0, W, V), minus = t.evaluate(-0.0, W, V);
      REQUIRE(plus.ok());
      REQUIRE(minus.ok());
      const double scale[4] = {W, W * R, R, R};
      const double a[4] = {plus.td, plus.qd, plus.s, plus.wheel_sinkage};
      const double b[4] = {minus.td, minus.qd, minus.s, minus.wheel_sinkage};
      for (int q = 0; q < 4; ++q) gap = std::max(gap, std::abs(a[q] - b[q]) / scale[q]);
      const TabulatedResult up = t.evaluate(1e-12, W, V), down = t.evaluate(-1e-12, W, V);
      CHECK(std::abs(up.td - down.td) <= 1e-9 * W);
      CHECK(std::abs(up.qd - down.qd) <= 1e-9 * W * R);
      CHECK(std::abs(up.s - down.s) <= 1e-9 * R);
      // the load derivative is the same from both sides, the slip derivative is each side's (the convention)
      CHECK(std::abs(plus.dtd[1] - minus.dtd[1]) * W <= 1e-9 * W);
      const double h = 1e-4;
      const Result rp = solver.try_solve(h, W, V), rm = solver.try_solve(-h, W, V), r0 = solver.try_solve(0.0, W, V);
      const TabulatedResult tp = t.evaluate(h, W, V), tm = t.evaluate(-h, W, V);
      CHECK(std::abs((tp.td - plus.td) - (rp.td - r0.td)) <= 2e-6 * W);
      CHECK(std::abs((plus.td - tm.td) - (r0.td - rm.td)) <= 2e-6 * W);
    }
    CHECK(gap <= 1e-12);  // both halves interpolate the one slip-0 state
  }

  SUBCASE("the towed state against Solver::try_solve_towed, within the table's error") {
    Solver solver(p);
    census::Random rng(23);
    double slip_error = 0.0, td_error = 0.0;
    for (int k = 0; k < 25; ++k) {
      const double W = rng.uniform(0.9, 1.1) * p.wheel.load, V = rng.uniform(0.75, 1.4) * p.wheel.peripheral_speed;
      const TabulatedResult a = t.towed(V, W);
      const Result r = solver.try_solve_towed(V, W, Sensitivities::OperatingParameters);
      REQUIRE(a.ok());
      REQUIRE(r.converged());
      CHECK(a.slip < 0.0);
      CHECK(std::abs(a.qd) <= TabulatedWheel::towed_tolerance * W * R);
      // the table's Qd is within 1e-6 W R of the solver's: the towed slip within that over dQd/dslip
      const double dqd = r.derivative(Output::Qd, 0), dtd = r.derivative(Output::Td, 0);
      const double di = std::abs(a.slip - r.slip);
      CHECK(di <= 1e-6 * W * R / std::abs(dqd));
      CHECK(std::abs(a.td - r.td) <= 1e-6 * W + std::abs(dtd) * di);
      CHECK(std::abs(a.wheel_sinkage - r.wheel_sinkage) <= 1e-6 * R + std::abs(r.derivative(Output::S, 0)) * di +
                                                               std::abs(r.derivative(Output::Ss, 0)) * di);
      slip_error = std::max(slip_error, di), td_error = std::max(td_error, std::abs(a.td - r.td) / W);
    }
    std::printf("paper, towed state: largest |slip - solver's| %.2e, |Td - solver's| / W %.2e\n", slip_error,
                td_error);
    // outside the box: the bound named
    CHECK(std::string(t.towed(9.0 * p.wheel.peripheral_speed, p.wheel.load).reason) ==
          "peripheral speed above the table's speed_max");
    CHECK(t.towed(p.wheel.peripheral_speed, NAN).status == Status::InvalidInput);
  }

  SUBCASE("below slip_min: invalid input naming the bound") {
    const double W = p.wheel.load, V = p.wheel.peripheral_speed;
    CHECK(t.bottom_slip(W, V) == -1.0);
    CHECK(t.evaluate(-1.0, W, V).ok());  // the locked wheel
    for (double slip : {-1.0 - 1e-9, -2.0, -double(INFINITY)}) {
      const TabulatedResult a = t.evaluate(slip, W, V);
      CHECK(a.status == Status::InvalidInput);
      CHECK(std::string(a.reason) == "slip below the table's slip_min");
      CHECK(std::isnan(a.td));
    }
  }
}

TEST_CASE("slip_min above -1, slip_min 0 and the braking options: bounds, the towed state, the file") {
  const Problem p = paper();
  const double W = p.wheel.load, V = p.wheel.peripheral_speed;
  TableBox b = box_around(p.wheel, 0.3);
  b.load_min = b.load_max = W, b.speed_min = b.speed_max = V;  // one column: cheap

  SUBCASE("slip_min -0.3: the bound below, the towed state inside it") {
    b.slip_min = -0.3;
    const TabulatedWheel t = TabulatedWheel::build(p, b);
    CHECK(t.bottom_slip(W, V) == -0.3);
    CHECK(t.evaluate(-0.3, W, V).ok());
    CHECK(std::string(t.evaluate(-0.3001, W, V).reason) == "slip below the table's slip_min");
    Solver solver(p);
    const TabulatedResult a = t.towed(V, W);
    const Result r = solver.try_solve_towed(V, W, Sensitivities::OperatingParameters);
    REQUIRE(a.ok());
    CHECK(std::abs(a.slip - r.slip) <= 1e-6 * W * p.wheel.radius / std::abs(r.derivative(Output::Qd, 0)));
    // the towed state below a slip_min: refused, the bound named
    b.slip_min = -0.05;
    const TabulatedResult below = TabulatedWheel::build(p, b).towed(V, W);
    CHECK(below.status == Status::InvalidInput);
    CHECK(std::string(below.reason) == "the towed state lies below the table's slip_min");
  }

  SUBCASE("slip_min 0: the driving half only; -0.0 is its slip 0") {
    b.slip_min = 0.0;
    const TabulatedWheel t = TabulatedWheel::build(p, b);
    CHECK(t.bottom_slip(W, V) == 0.0);
    CHECK(std::string(t.evaluate(-0.1, W, V).reason) == "slip below the table's slip_min");
    const TabulatedResult zero = t.evaluate(0.0, W, V), minus = t.evaluate(-0.0, W, V);
    CHECK(minus.ok());
    CHECK(std::memcmp(&zero.td, &minus.td, sizeof zero.td) == 0);
    CHECK(std::memcmp(zero.dtd.data(), minus.dtd.data(), sizeof zero.dtd) == 0);
    CHECK(t.towed(V, W).status == Status::InvalidInput);
    const TabulatedWheel back = TabulatedWheel::deserialise(t.serialise());
    CHECK(back.serialise() == t.serialise());
    CHECK(back.box().slip_min == 0.0);
    CHECK(!back.evaluate(-0.1, W, V).ok());
  }

  SUBCASE("A9 and A10 are part of the table and its file") {
    Problem q = p;
    q.options.skid_sinkage = SkidSinkage::None;
    q.options.braking_efficiency = BrakingEfficiency::NoInput;
    b.slip_min = -0.5;
    const TabulatedWheel t = TabulatedWheel::build(q, b);
    const TabulatedWheel back = TabulatedWheel::deserialise(t.serialise());
    CHECK(back.serialise() == t.serialise());
    CHECK(back.problem().options.skid_sinkage == SkidSinkage::None);
    CHECK(back.problem().options.braking_efficiency == BrakingEfficiency::NoInput);
    // the braked half is that of A9 NONE: no slip sinkage when braking
    Solver solver(q), magnitude(p);
    for (double slip : {-0.37, -0.11, -0.013}) {
      const TabulatedResult a = back.evaluate(slip, W, V);
      const Result r = solver.try_solve(slip, W, V), m = magnitude.try_solve(slip, W, V);
      CHECK(std::abs(a.s - r.s) <= 1e-6 * p.wheel.radius);
      CHECK(std::abs(a.wheel_sinkage - r.wheel_sinkage) <= 1e-6 * p.wheel.radius);
      CHECK(std::abs(m.s - r.s) > 1e-4 * p.wheel.radius);  // the option matters there
    }
  }
}

TEST_CASE("random plausible wheels and soils: every field within 1e-6 of its scale") {
  int built = 0, braked_ends = 0;
  for (int index = 0; index < 40 && built < 3; ++index) {
    const Problem p = census::make_case(20240611, index);
    std::optional<TabulatedWheel> table;
    try {
      table.emplace(TabulatedWheel::build(p, box_around(p.wheel, 0.3)));
    } catch (const std::invalid_argument&) {  // the branch's end jumps within the box: another case
      continue;
    } catch (const NoEquilibriumError&) {  // no branch at some load and speed of the box
      continue;
    }
    const TabulatedWheel& t = *table;
    ++built;
    const Errors e = compare(t, 150, 100 + index);
    char name[32];
    std::snprintf(name, sizeof name, "census case %d", index);
    report(name, t, e);
    for (double v : e.value) CHECK(v <= 1e-6);
    std::snprintf(name, sizeof name, "census case %d, braked", index);
    const Errors braked = compare(t, 100, 200 + index, Half::Braked);
    report(name, t, braked);
    for (double v : braked.value) CHECK(v <= 1e-6);
    // past the braked end: the end's status and where it is, as the solver says
    const double W = p.wheel.load, V = p.wheel.peripheral_speed, bottom = t.bottom_slip(W, V);
    if (t.braked_end() != Status::Converged && bottom > t.box().slip_min) {
      Solver solver(p);
      const Result r = solver.try_solve(-1.0, W, V);
      CHECK(r.status == t.braked_end());
      CHECK(bottom == doctest::Approx(r.last_solved_slip).epsilon(1e-6));
      const TabulatedResult past = t.evaluate(bottom - 1e-4, W, V);
      CHECK(past.status == t.braked_end());
      CHECK(std::string(past.reason) == "past the end of the equilibrium branch");
      CHECK(past.last_solved_slip == bottom);
      CHECK(std::isnan(past.td));
      CHECK(t.evaluate(bottom + 1e-4, W, V).ok());
      ++braked_ends;
    }
  }
  CHECK(built == 3);
  CHECK(braked_ends >= 1);
}

TEST_CASE("bad boxes and resolutions name the parameter, its value and the valid range") {
  const Problem p = paper();
  const TableBox good = box_around(p.wheel);
  auto message = [&](TableBox b, TableResolution r = {}) {
    try {
      TabulatedWheel::build(p, b, r);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  TableBox b = good;
  b.load_max = 0.5 * b.load_min;
  CHECK(message(b).find("box.load_max = ") == 0);
  CHECK(message(b).find(">= box.load_min") != std::string::npos);
  b = good, b.load_min = 0.0;
  CHECK(message(b).find("box.load_min = 0 is invalid: must be finite and > 0") == 0);
  b = good, b.speed_min = NAN;
  CHECK(message(b).find("box.speed_min = nan") == 0);
  b = good, b.slip_max = 1.0;
  CHECK(message(b).find("box.slip_max = 1 is invalid: must be in (0, 1)") == 0);
  TableResolution r;
  r.load_nodes = 40;
  CHECK(message(good, r).find("resolution.load_nodes = 40") == 0);
  r = {}, r.slip_intervals = 2;
  CHECK(message(good, r).find("resolution.slip_intervals = 2") == 0);
  // a box over which the branch ends by a fold at small loads and at the traction limit at large ones
  b = {0.7, 800.0, 1600.0, 0.05, 0.1};
  const std::string jump = message(b);
  CHECK(jump.find("ends differently within the box") != std::string::npos);
  CHECK(jump.find("box.slip_max below") != std::string::npos);
}

TEST_CASE("one load and one speed, and lambda = 0: the degenerate dimensions have one point") {
  Problem p = paper();
  p.terrain.lam = 0.0;
  TableBox b = box_around(p.wheel, 0.3);
  b.load_max = b.load_min;
  const TabulatedWheel t = TabulatedWheel::build(p, b);
  CHECK(t.load_points() == 1);
  CHECK(t.speed_points() == 1);
  Solver solver(p);
  for (double slip : {0.0, 0.013, 0.17, 0.29}) {
    const TabulatedResult a = t.evaluate(slip, b.load_min, 0.07);
    const Result r = solver.try_solve(slip, b.load_min, 0.07, Sensitivities::OperatingParameters);
    CHECK(std::abs(a.td - r.td) <= 1e-6 * b.load_min);
    CHECK(a.dtd[2] == 0.0);
  }
}

TEST_CASE("the batch calls: the scalar answers bit for bit, on any number of threads") {
  const TabulatedWheel& t = paper_table();
  const TableBox& b = t.box();
  census::Random rng(5);
  // points of both halves, past the ends, at the bounds of the box and outside it (-0.0, NaN)
  const std::size_t n = 3 * TabulatedWheel::batch_points + 123;
  std::vector<double> slip(n), load(n), speed(n);
  for (std::size_t k = 0; k < n; ++k) {
    load[k] = rng.log_uniform(0.99 * b.load_min, 1.01 * b.load_max);
    speed[k] = rng.log_uniform(0.99 * b.speed_min, 1.01 * b.speed_max);
    slip[k] = rng.uniform(-1.05, 0.65);
  }
  slip[0] = -0.0, slip[1] = 0.0, slip[2] = NAN, load[3] = b.load_min, speed[4] = b.speed_max, load[5] = NAN;
  const auto same = [](double a, double c) { return std::memcmp(&a, &c, sizeof a) == 0; };
  const auto check_columns = [&](const std::vector<TabulatedResult>& want, auto&& call) {
    for (int threads : {1, 2, 3}) {
      std::vector<Status> status(n);
      std::vector<double> v[7], d[4];
      for (auto& c : v) c.assign(n, 0.0);
      for (auto& c : d) c.assign(3 * n, 0.0);
      call(TabulatedColumns{status.data(), v[0].data(), v[1].data(), v[2].data(), v[3].data(), v[4].data(),
                            d[0].data(), d[1].data(), d[2].data(), d[3].data(), v[5].data()},
           threads);
      std::size_t differ = 0;
      for (std::size_t k = 0; k < want.size(); ++k) {
        const TabulatedResult& r = want[k];
        bool ok = status[k] == r.status && same(v[0][k], r.slip) && same(v[1][k], r.td) && same(v[2][k], r.qd) &&
                  same(v[3][k], r.s) && same(v[4][k], r.wheel_sinkage) && same(v[5][k], r.last_solved_slip);
        for (int j = 0; j < 3; ++j)
          ok = ok && same(d[0][3 * k + j], r.dtd[j]) && same(d[1][3 * k + j], r.dqd[j]) &&
               same(d[2][3 * k + j], r.ds[j]) && same(d[3][3 * k + j], r.dwheel_sinkage[j]);
        differ += !ok;
      }
      CHECK_MESSAGE(differ == 0, threads << " threads");
    }
  };
  std::vector<TabulatedResult> want(n);
  for (std::size_t k = 0; k < n; ++k) want[k] = t.evaluate(slip[k], load[k], speed[k]);
  check_columns(want, [&](const TabulatedColumns& out, int threads) {
    t.evaluate(n, slip.data(), load.data(), speed.data(), out, threads);
  });
  CHECK(std::count_if(want.begin(), want.end(), [](const TabulatedResult& r) { return r.ok(); }) > 1000);
  for (std::size_t k = 0; k < n; ++k) want[k] = t.towed(speed[k], load[k]);
  check_columns(want, [&](const TabulatedColumns& out, int threads) {
    t.towed(n, speed.data(), load.data(), out, threads);
  });
  std::vector<Status> status(1);
  std::vector<double> x(3);
  const TabulatedColumns one{status.data(), &x[0], &x[0], &x[0], &x[0], &x[0], x.data(), x.data(), x.data(),
                             x.data(), &x[0]};
  CHECK_THROWS_WITH_AS(t.evaluate(1, slip.data(), load.data(), speed.data(), one, 0),
                       "threads = 0 is invalid: must be an integer >= 1", std::invalid_argument);
}
