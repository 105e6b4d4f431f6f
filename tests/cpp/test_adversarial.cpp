// SPDX-License-Identifier: MIT
// Adversarial inputs: every field of Wheel and Terrain at NaN, +-inf, negative, zero, huge and just outside its
// range; bad slips and loads; absurd loads; options outside their ranges. Bad input must be rejected with
// std::invalid_argument naming the field and its valid range; valid extremes must end in a clean Status (never a
// crash, a hang, or a non-finite result reported as converged).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <terrawheel/terrawheel.hpp>

using namespace terrawheel;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double qnan = std::numeric_limits<double>::quiet_NaN();
constexpr double huge = 1e300;

/// Constructs (and destroys) a Solver: throws what the constructor throws.
void construct(const Wheel& w, const Terrain& t, const ModelOptions& o = {}, const NumericalOptions& n = {}) {
  const Solver solver(w, t, o, n);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// The message of the std::invalid_argument that `f` throws ("" if it throws nothing; other exceptions escape).
template <class F>
std::string invalid_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// A status is clean when it is one of the enum's values and the result agrees with it: a converged result has
/// finite outputs (ld may be infinite when Lcd = 0, the efficiency when Qd ~ 0) and residuals within 10x the
/// tolerance; any other has NaN outputs.
void check_clean(const Result& r, const NumericalOptions& numerics = {}) {
  const int s = static_cast<int>(r.status);
  REQUIRE(s >= static_cast<int>(Status::Converged));
  REQUIRE(s <= static_cast<int>(Status::InvalidInput));
  INFO("status " << std::string(to_string(r.status)) << " at slip " << r.slip << ", load " << r.load);
  if (r.converged()) {
    for (const ResultField& f : result_fields) {
      INFO(std::string(f.name) << " = " << r.*f.member);
      CHECK(std::isfinite(r.*f.member));
    }
    for (double v : r.residual) CHECK(std::abs(v) <= 10.0 * numerics.tolerance);
    CHECK(r.theta_f > 0.0);
    CHECK(r.theta_f < 0.5 * M_PI);
    CHECK(std::abs(r.td) < r.load);
  } else {
    for (const ResultField& f : result_fields) {
      if (f.member == &Result::slip || f.member == &Result::load || f.member == &Result::peripheral_speed) continue;
      INFO(std::string(f.name) << " = " << r.*f.member);
      CHECK(std::isnan(r.*f.member));
    }
  }
}

/// Solves a few slips with a Solver that must construct, and checks each outcome is clean; solve() must throw
/// only the documented errors.
void check_solves_cleanly(const Wheel& w, const Terrain& t, const ModelOptions& o = {},
                          const NumericalOptions& n = {}) {
  Solver solver(w, t, o, n);
  for (double slip : {0.0, 0.1, 0.35}) {
    check_clean(solver.try_solve(slip), n);
    try {
      const Result r = solver.solve(slip);
      CHECK(r.converged());
      check_clean(r, n);
    } catch (const NoEquilibriumError&) {
    } catch (const SolverError&) {
    }
  }
}

enum class Kind { Positive, NonNegative, Range };

struct WheelField {
  const char* name;
  double Wheel::*member;
};

const WheelField wheel_fields[] = {
    {"wheel.load", &Wheel::load},
    {"wheel.radius", &Wheel::radius},
    {"wheel.width", &Wheel::width},
    {"wheel.peripheral_speed", &Wheel::peripheral_speed},
};

struct TerrainField {
  const char* name;
  double Terrain::*member;
  Kind kind;
  double hi;          ///< upper end of a Range (lo is 0, excluded)
  const char* range;  ///< what the message must state
};

const TerrainField terrain_fields[] = {
    {"terrain.kc1", &Terrain::kc1, Kind::NonNegative, 0, "finite and >= 0"},
    {"terrain.kphi1", &Terrain::kphi1, Kind::NonNegative, 0, "finite and >= 0"},
    {"terrain.n1", &Terrain::n1, Kind::Range, 2.0, "in (0, 2]"},
    {"terrain.kc2", &Terrain::kc2, Kind::NonNegative, 0, "finite and >= 0"},
    {"terrain.kphi2", &Terrain::kphi2, Kind::NonNegative, 0, "finite and >= 0"},
    {"terrain.n2", &Terrain::n2, Kind::Range, 2.0, "in (0, 2]"},
    {"terrain.lam", &Terrain::lam, Kind::NonNegative, 0, "finite and >= 0"},
    {"terrain.kappa", &Terrain::kappa, Kind::Range, 3.0, "in (0, 3]"},
    {"terrain.v0", &Terrain::v0, Kind::Positive, 0, "finite and > 0"},
    {"terrain.ca", &Terrain::ca, Kind::NonNegative, 0, "finite and >= 0"},
    {"terrain.tan_phi", &Terrain::tan_phi, Kind::Range, 5.0, "in (0, 5]"},
    {"terrain.a", &Terrain::a, Kind::Positive, 0, "finite and > 0"},
    {"terrain.c0", &Terrain::c0, Kind::NonNegative, 0, "finite and >= 0"},
    {"terrain.c1", &Terrain::c1, Kind::Range, 5.0, "in (0, 5]"},
    {"terrain.c2", &Terrain::c2, Kind::Range, 5.0, "in (0, 5]"},
};

}  // namespace

TEST_CASE("every Wheel field: NaN, inf, -inf, negative and zero are rejected by name and range") {
  for (const WheelField& f : wheel_fields) {
    for (double bad : {qnan, -qnan, inf, -inf, -1.0, -huge, -0.0, 0.0, -std::numeric_limits<double>::denorm_min()}) {
      Wheel w = presets::muro1993_wheel();
      w.*f.member = bad;
      INFO(std::string(f.name) << " = " << bad);
      const std::string what = invalid_message([&] { construct(w, presets::muro1993_terrain()); });
      CHECK(contains(what, std::string(f.name) + " = "));
      CHECK(contains(what, "must be finite and > 0"));
      // the sweep front end validates the same way, before any thread starts
      CHECK(invalid_message([&] { sweep(Problem{w, presets::muro1993_terrain()}, {0.1}); }) == what);
    }
  }
}

TEST_CASE("every Wheel field: huge and tiny valid values end in a clean status") {
  for (const WheelField& f : wheel_fields) {
    for (double extreme : {huge, 1e-300, std::numeric_limits<double>::max(), std::numeric_limits<double>::min()}) {
      Wheel w = presets::muro1993_wheel();
      w.*f.member = extreme;
      INFO(std::string(f.name) << " = " << extreme);
      check_solves_cleanly(w, presets::muro1993_terrain());
    }
  }
}

TEST_CASE("every Terrain field: non-finite, negative, and out-of-range values are rejected by name and range") {
  for (const TerrainField& f : terrain_fields) {
    std::vector<double> bad{qnan, -qnan, inf, -inf, -1.0, -huge, -std::numeric_limits<double>::denorm_min()};
    if (f.kind != Kind::NonNegative) bad.push_back(0.0);
    if (f.kind != Kind::NonNegative) bad.push_back(-0.0);
    if (f.kind == Kind::Range) {
      bad.push_back(std::nextafter(f.hi, inf));
      bad.push_back(f.hi + 1e-4);
      bad.push_back(huge);
    }
    for (double v : bad) {
      Terrain t = presets::muro1993_terrain();
      t.*f.member = v;
      INFO(std::string(f.name) << " = " << v);
      const std::string what = invalid_message([&] { construct(presets::muro1993_wheel(), t); });
      CHECK(contains(what, std::string(f.name) + " = "));
      CHECK(contains(what, std::string("must be ") + f.range));
    }
  }
}

TEST_CASE("every Terrain field: valid extremes (zero, huge, the ends of ranges) end in a clean status") {
  for (const TerrainField& f : terrain_fields) {
    std::vector<double> extremes;
    switch (f.kind) {
      case Kind::NonNegative: extremes = {0.0, 1e-300, huge}; break;
      case Kind::Positive: extremes = {1e-300, huge}; break;
      case Kind::Range: extremes = {std::numeric_limits<double>::denorm_min(), 1e-6, f.hi}; break;
    }
    for (double v : extremes) {
      Terrain t = presets::muro1993_terrain();
      t.*f.member = v;
      INFO(std::string(f.name) << " = " << v);
      check_solves_cleanly(presets::muro1993_wheel(), t);
    }
  }
}

TEST_CASE("a soil without loading or unloading stiffness is rejected") {
  Terrain t = presets::muro1993_terrain();
  t.kc1 = 0.0;
  t.kphi1 = 0.0;
  CHECK(contains(invalid_message([&] { construct(presets::muro1993_wheel(), t); }), "terrain.kc1 + terrain.kphi1 = 0"));
  t = presets::muro1993_terrain();
  t.kc2 = 0.0;
  t.kphi2 = 0.0;
  CHECK(contains(invalid_message([&] { construct(presets::muro1993_wheel(), t); }), "terrain.kc2 + terrain.kphi2 = 0"));
  // one of the two alone is enough
  t = presets::muro1993_terrain();
  t.kc1 = 0.0;
  check_solves_cleanly(presets::muro1993_wheel(), t);
  t = presets::muro1993_terrain();
  t.kphi2 = 0.0;
  check_solves_cleanly(presets::muro1993_wheel(), t);
}

TEST_CASE("exponents at and just outside their ranges") {
  struct Case {
    double Terrain::*member;
    const char* name;
    double value;
    bool valid;
  };
  const Case cases[] = {
      {&Terrain::n1, "terrain.n1", 0.0, false},        {&Terrain::n1, "terrain.n1", 2.0, true},
      {&Terrain::n1, "terrain.n1", 2.0001, false},     {&Terrain::n2, "terrain.n2", 0.0, false},
      {&Terrain::n2, "terrain.n2", 2.0, true},         {&Terrain::n2, "terrain.n2", 2.0001, false},
      {&Terrain::kappa, "terrain.kappa", 0.0, false},  {&Terrain::kappa, "terrain.kappa", 3.0, true},
      {&Terrain::kappa, "terrain.kappa", 3.0001, false}, {&Terrain::c1, "terrain.c1", 0.0, false},
      {&Terrain::c1, "terrain.c1", 5.0, true},         {&Terrain::c1, "terrain.c1", 5.0001, false},
      {&Terrain::c2, "terrain.c2", 0.0, false},        {&Terrain::c2, "terrain.c2", 5.0, true},
      {&Terrain::c2, "terrain.c2", 5.0001, false},     {&Terrain::tan_phi, "terrain.tan_phi", 0.0, false},
      {&Terrain::tan_phi, "terrain.tan_phi", 5.0, true}, {&Terrain::tan_phi, "terrain.tan_phi", 5.0001, false},
  };
  for (const Case& c : cases) {
    Terrain t = presets::muro1993_terrain();
    t.*c.member = c.value;
    INFO(std::string(c.name) << " = " << c.value);
    if (c.valid) {
      check_solves_cleanly(presets::muro1993_wheel(), t);
    } else {
      const std::string what = invalid_message([&] { construct(presets::muro1993_wheel(), t); });
      CHECK(contains(what, std::string(c.name) + " = "));
      CHECK(contains(what, "is invalid: must be in (0, "));
    }
  }
}

TEST_CASE("slip outside [-1, 1): InvalidInput from try_solve, invalid_argument naming the slip from solve") {
  Solver solver(presets::muro1993_wheel(), presets::muro1993_terrain());
  const Result good = solver.try_solve(0.1);
  REQUIRE(good.converged());
  for (double slip : {std::nextafter(-1.0, -2.0), -1.5, -1e300, 1.0, std::nextafter(1.0, 2.0), 1.5, 1e300, qnan, -qnan,
                      inf, -inf}) {
    INFO("slip " << slip);
    const Result r = solver.try_solve(slip);
    CHECK(r.status == Status::InvalidInput);
    check_clean(r);
    const std::string what = invalid_message([&] { solver.solve(slip); });
    CHECK(contains(what, "slip = "));
    CHECK(contains(what, "must be in [-1, 1)"));
    CHECK_THROWS_AS(throw_if_failed(r), std::invalid_argument);
  }
  // the Solver is unharmed: the same state solves again
  solver.reset();
  const Result again = solver.try_solve(0.1);
  CHECK(again.converged());
  CHECK(again.td == good.td);
  // the ends of the range are accepted
  check_clean(solver.try_solve(0.0));
  check_clean(solver.try_solve(-0.0));
  check_clean(solver.try_solve(-1.0));  // the locked wheel
  check_clean(solver.try_solve(std::nextafter(1.0, 0.0)));
}

TEST_CASE("load not finite and > 0: InvalidInput from try_solve, invalid_argument naming the load from solve") {
  Solver solver(presets::muro1993_wheel(), presets::muro1993_terrain());
  for (double load : {0.0, -0.0, -1.0, -huge, qnan, inf, -inf}) {
    INFO("load " << load);
    const Result r = solver.try_solve(0.1, load);
    CHECK(r.status == Status::InvalidInput);
    check_clean(r);
    const std::string what = invalid_message([&] { solver.solve(0.1, load); });
    CHECK(contains(what, "load = "));
    CHECK(contains(what, "must be finite and > 0"));
  }
  CHECK(solver.wheel().load == presets::muro1993_wheel().load);  // a rejected load is not kept
  CHECK(solver.try_solve(0.1).converged());
}

TEST_CASE("absurd loads: 1e7 N sinks past the radius, 1e-6 N ends cleanly") {
  Solver solver(presets::muro1993_wheel(), presets::muro1993_terrain());
  for (double load : {1e7, 1e12, huge}) {
    INFO("load " << load);
    const Result r = solver.try_solve(0.1, load);
    CHECK(r.status == Status::SinksPastRadius);
    check_clean(r);
    try {
      solver.solve(0.1, load);
      FAIL("solve() returned under an absurd load");
    } catch (const NoEquilibriumError& e) {
      CHECK(e.reason() == Status::SinksPastRadius);
      CHECK(contains(e.what(), "sinks to its axle"));
    }
  }
  for (double load : {1e-6, 1e-12, 1e-300}) {
    INFO("load " << load);
    check_clean(solver.try_solve(0.1, load));
    check_clean(solver.try_solve(0.3, load));
  }
  // back to the paper's load: as from a fresh Solver
  Solver fresh(presets::muro1993_wheel(), presets::muro1993_terrain());
  solver.reset();
  const Result a = solver.try_solve(0.1, presets::muro1993_wheel().load), b = fresh.try_solve(0.1);
  REQUIRE(a.converged());
  CHECK(a.td == b.td);
  CHECK(a.theta_f == b.theta_f);
}

TEST_CASE("ModelOptions and NumericalOptions outside their ranges are rejected by name") {
  const Wheel w = presets::muro1993_wheel();
  const Terrain t = presets::muro1993_terrain();
  for (int steps : {0, -1, 100001, std::numeric_limits<int>::min()}) {
    ModelOptions o;
    o.slip_sinkage_steps = steps;
    INFO("steps " << steps);
    CHECK(contains(invalid_message([&] { construct(w, t, o); }), "options.slip_sinkage_steps = "));
  }
  for (int nodes : {-1, 0, 1, 257, std::numeric_limits<int>::max()}) {
    NumericalOptions n;
    n.quadrature_nodes = nodes;
    INFO("nodes " << nodes);
    CHECK(contains(invalid_message([&] { construct(w, t, {}, n); }), "numerics.quadrature_nodes = "));
  }
  for (double tol : {qnan, inf, -inf, 0.0, -1e-11, 1e-16, 2e-3, 1.0}) {
    NumericalOptions n;
    n.tolerance = tol;
    INFO("tolerance " << tol);
    CHECK(contains(invalid_message([&] { construct(w, t, {}, n); }), "numerics.tolerance = "));
  }
  for (int it : {0, -5, 10001}) {
    NumericalOptions n;
    n.max_iterations = it;
    INFO("iterations " << it);
    CHECK(contains(invalid_message([&] { construct(w, t, {}, n); }), "numerics.max_iterations = "));
  }
}

TEST_CASE("numerical options at the ends of their ranges end in a clean status") {
  NumericalOptions coarse;
  coarse.quadrature_nodes = 2;
  coarse.max_iterations = 1;
  coarse.tolerance = 1e-3;
  check_solves_cleanly(presets::muro1993_wheel(), presets::muro1993_terrain(), {}, coarse);
  NumericalOptions strict;
  strict.tolerance = 1e-15;
  check_solves_cleanly(presets::muro1993_wheel(), presets::muro1993_terrain(), {}, strict);
  ModelOptions literal;
  literal.slip_sinkage = SlipSinkage::LiteralSum;
  literal.slip_sinkage_steps = 1;
  check_solves_cleanly(presets::muro1993_wheel(), presets::muro1993_terrain(), literal);
}

TEST_CASE("every combination of the readings ends in a clean status") {
  const Wheel w = presets::muro1993_wheel();
  const Terrain t = presets::muro1993_terrain();
  for (int k = 0; k < 3 * 2 * 2 * 3 * 2 * 2 * 3 * 2; ++k) {
    int c = k;
    auto next = [&c](int n) {
      const int v = c % n;
      c /= n;
      return v;
    };
    ModelOptions o;
    o.switch_point = static_cast<SwitchPoint>(next(3));
    o.velocity_effect = static_cast<VelocityEffect>(next(2));
    o.slip_sinkage = static_cast<SlipSinkage>(next(2));
    o.compaction_speed = static_cast<CompactionSpeed>(next(3));
    o.rut_plate = static_cast<RutPlate>(next(2));
    o.eccentricity_moment = static_cast<EccentricityMoment>(next(2));
    o.resultant_angle = static_cast<ResultantAngle>(next(3));
    o.corrected_entry = static_cast<CorrectedEntry>(next(2));
    o.slip_sinkage_steps = 20;
    INFO("combination " << k);
    Solver solver(w, t, o);
    for (double slip : {0.0, 0.1, 0.2}) check_clean(solver.try_solve(slip));
  }
}
