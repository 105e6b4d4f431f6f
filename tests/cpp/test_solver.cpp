// SPDX-License-Identifier: MIT
// The coupled equilibrium (eqs. 21, 17, 35) and everything a Result reports: residuals recomputed independently,
// the identities of eqs. 12, 13, 28, 30, 33, 37-43, every option combination, limits, failure modes and inputs.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <terrawheel/forces.hpp>
#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>
#include <terrawheel/sweep.hpp>

#include "census.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace terrawheel;

namespace {

const Wheel paper_wheel = presets::muro1993_wheel();
const Terrain paper_terrain = presets::muro1993_terrain();

std::vector<double> slip_grid(double lo, double hi, double step) {
  std::vector<double> out;
  for (int k = 0; lo + k * step <= hi + 1e-12; ++k) out.push_back(lo + k * step);
  return out;
}

/// eqs. 21-35 at a Result's state, with the solver's quadrature and the Result's load.
ContactForces recompute(const Result& r, const ModelOptions& o = {}, const Terrain& t = paper_terrain,
                        Wheel w = paper_wheel) {
  w.load = r.load;
  return evaluate_forces(w, t, o, smoothed_gauss_legendre(NumericalOptions{}.quadrature_nodes), r.slip, r.theta_f,
                         r.theta_r, r.td);
}

double max_abs(const std::array<double, 3>& v) {
  return std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
}

/// The identities every converged Result must satisfy, whatever the options.
void check_identities(const Result& r, const ModelOptions& o, const Terrain& t = paper_terrain,
                      const Wheel& wheel = paper_wheel) {
  REQUIRE(r.converged());
  const double R = wheel.radius, W = r.load, V = wheel.peripheral_speed * (1 - r.slip);
  const double omega = wheel.peripheral_speed / R;
  const ContactForces f = recompute(r, o, t, wheel);
  REQUIRE(f.domain == Domain::Inside);
  // the equilibrium: vertical force (eq. 21), exit (eq. 17), Td consistency (eq. 35)
  CHECK(max_abs(f.residual) < 1e-9);
  for (int k = 0; k < 3; ++k) CHECK(r.residual[k] == doctest::Approx(f.residual[k]).scale(1e-13));
  CHECK(f.load == doctest::Approx(W).epsilon(1e-9));
  CHECK(r.td == doctest::Approx(f.td_model).epsilon(1e-9).scale(W));
  // reported forces are those of the state
  CHECK(r.qd == doctest::Approx(f.torque).epsilon(1e-14));
  CHECK(r.driving_force == doctest::Approx(f.torque / R).epsilon(1e-14));
  CHECK(r.lcd == doctest::Approx(f.compaction).epsilon(1e-14).scale(1e-9));
  CHECK(r.ss == doctest::Approx(f.slip_sinkage).epsilon(1e-14).scale(1e-12));
  CHECK(r.ed0 == doctest::Approx(f.ed0).epsilon(1e-14).scale(1e-12));
  // geometry: eqs. 12, 13, 30, contact length, alpha
  CHECK(r.s0 == doctest::Approx(R * (1 - std::cos(r.theta_f))).epsilon(1e-14));
  CHECK(r.u0 == doctest::Approx(R * (1 - std::cos(r.theta_r))).epsilon(1e-14).scale(1e-12));
  CHECK(r.s == doctest::Approx(r.s0 - r.u0 + r.ss).epsilon(1e-15).scale(R));
  CHECK(r.contact_length == doctest::Approx(R * (std::sin(r.theta_f) + std::sin(r.theta_r))).epsilon(1e-14));
  CHECK(r.alpha == doctest::Approx(std::atan(r.td / W)).epsilon(1e-14).scale(1e-12));
  CHECK(f.ground_slip == doctest::Approx(r.contact_length * r.slip / (1 - r.slip)).epsilon(1e-14).scale(1e-15));
  // eccentricity (eq. 33) from ed0 and the corrected entry angle (A8)
  const double depth = o.corrected_entry == CorrectedEntry::WheelDepth ? r.s0 + r.ss : r.s;
  const double tfc = std::acos(1 - depth / R), sr = std::sin(r.theta_r);
  CHECK(r.ed == doctest::Approx((std::sin(tfc) + sr) * (R * sr + r.ed0) / (std::sin(r.theta_f) + sr) - R * sr)
                    .epsilon(1e-12).scale(1e-9));
  CHECK(std::abs(r.ed) < R);
  // angle of G (A7) and eq. 37
  if (o.resultant_angle == ResultantAngle::FromEccentricity) CHECK(r.theta_ed == doctest::Approx(std::asin(r.ed / R)).epsilon(1e-14));
  if (o.resultant_angle == ResultantAngle::MomentBalance) CHECK(r.theta_ed == doctest::Approx(std::atan(r.lcd / W)).epsilon(1e-14));
  if (o.resultant_angle == ResultantAngle::Zero) CHECK(r.theta_ed == 0.0);
  if (r.lcd > 0) CHECK(r.ld == doctest::Approx(W * r.ed / r.lcd).epsilon(1e-14));
  // energies (eqs. 39-43)
  CHECK(r.speed == doctest::Approx(V).epsilon(1e-15));
  CHECK(r.e1 == doctest::Approx(r.qd * omega).epsilon(1e-14));
  CHECK(r.e2 == doctest::Approx(r.lcd * V).epsilon(1e-14).scale(1e-12));
  CHECK(r.e3 == doctest::Approx(r.qd * omega * r.slip).epsilon(1e-14).scale(1e-12));
  CHECK(r.e4 == doctest::Approx(r.td * V).epsilon(1e-14).scale(1e-12));
  CHECK(r.efficiency == doctest::Approx(r.e4 / r.e1).epsilon(1e-13).scale(1e-12));  // Ed = E4/E1 (eq. 43)
  CHECK(r.efficiency == doctest::Approx(r.td * R * (1 - r.slip) / r.qd).epsilon(1e-13).scale(1e-12));
  // E1 - E2 - E3 - E4 = V[(Qd/R)(1 - cos theta_ed)] up to V (Td - Td_model), i.e. V W times the Td residual
  const double balance = V * r.driving_force * (1 - std::cos(r.theta_ed));
  CHECK(std::abs(r.energy_residual - balance) <= 1e-12 * r.e1 + 2 * V * W * std::abs(f.residual[2]));
  CHECK(std::abs(r.energy_residual - (r.e1 - r.e2 - r.e3 - r.e4)) <= 1e-14 * r.e1);
  // largest normal stress
  CHECK(r.theta_n >= -r.theta_r);
  CHECK(r.theta_n <= r.theta_f);
  CHECK(r.sigma_max > 0.0);
}

const char* name(SwitchPoint v) {
  switch (v) {
    case SwitchPoint::MaxDeformation: return "MaxDeformation";
    case SwitchPoint::BottomDeadCentre: return "BottomDeadCentre";
    case SwitchPoint::MaxStress: return "MaxStress";
  }
  return "?";
}

std::string describe(const ModelOptions& o) {
  std::ostringstream s;
  s << name(o.switch_point) << "/" << static_cast<int>(o.velocity_effect) << static_cast<int>(o.slip_sinkage)
    << static_cast<int>(o.compaction_speed) << static_cast<int>(o.rut_plate) << static_cast<int>(o.eccentricity_moment)
    << static_cast<int>(o.resultant_angle) << static_cast<int>(o.corrected_entry);
  return s.str();
}

/// Every combination of the 8 option enums.
std::vector<ModelOptions> all_options() {
  std::vector<ModelOptions> out;
  for (auto sp : {SwitchPoint::MaxDeformation, SwitchPoint::BottomDeadCentre, SwitchPoint::MaxStress})
    for (auto ve : {VelocityEffect::LoadingOnly, VelocityEffect::LoadingAndUnloading})
      for (auto ss : {SlipSinkage::Integral, SlipSinkage::LiteralSum})
        for (auto cs : {CompactionSpeed::DepthFromSurface, CompactionSpeed::Literal, CompactionSpeed::None})
          for (auto rp : {RutPlate::ContactLength, RutPlate::WheelAdvance})
            for (auto em : {EccentricityMoment::VerticalTraction, EccentricityMoment::Literal})
              for (auto ra : {ResultantAngle::FromEccentricity, ResultantAngle::MomentBalance, ResultantAngle::Zero})
                for (auto ce : {CorrectedEntry::WheelDepth, CorrectedEntry::Literal}) {
                  ModelOptions o;
                  o.switch_point = sp;
                  o.velocity_effect = ve;
                  o.slip_sinkage = ss;
                  o.compaction_speed = cs;
                  o.rut_plate = rp;
                  o.eccentricity_moment = em;
                  o.resultant_angle = ra;
                  o.corrected_entry = ce;
                  out.push_back(o);
                }
  return out;
}

}  // namespace

TEST_CASE("paper's case, slips 0 to 0.3: residuals below 1e-9 and every reported identity") {
  const ModelOptions o;
  Solver solver(paper_wheel, paper_terrain, o);
  for (double slip : slip_grid(0.0, 0.3, 0.02)) {
    const Result r = solver.try_solve(slip);
    INFO("slip " << slip << ": " << std::string(to_string(r.status)));
    check_identities(r, o);
    CHECK(r.slip == slip);
    CHECK(r.load == paper_wheel.load);
  }
}

TEST_CASE("paper's case, slips 0 to 0.3: physically sensible trends") {
  Solver solver(paper_wheel, paper_terrain);
  std::vector<Result> rs;
  for (double slip : slip_grid(0.0, 0.3, 0.01)) rs.push_back(solver.solve(slip));
  int e4_turns = 0;
  for (std::size_t k = 1; k < rs.size(); ++k) {
    INFO("slip " << rs[k].slip);
    CHECK(rs[k].driving_force > rs[k - 1].driving_force);  // more slip, more shear (eq. 19)
    CHECK(rs[k].s > rs[k - 1].s);                          // slip sinkage grows (eq. 29)
    CHECK(rs[k].ss > rs[k - 1].ss);
    CHECK(rs[k].lcd > rs[k - 1].lcd);
    if (k >= 2 && (rs[k].e4 - rs[k - 1].e4 < 0) != (rs[k - 1].e4 - rs[k - 2].e4 < 0)) ++e4_turns;
  }
  CHECK(e4_turns == 1);  // a single maximum of E4: the optimum slip
  CHECK(rs.front().ss == 0.0);  // no slip, no slip sinkage
  CHECK(rs.front().td > 0.0);   // j_d > 0 even at i_d = 0: the wheel still pulls
  CHECK(solver.solve(0.45).td < 0.0);  // past Td = 0 (43.5 % with the defaults) the wheel has to be pushed
  const auto best = std::max_element(rs.begin(), rs.end(), [](const Result& a, const Result& b) { return a.e4 < b.e4; });
  MESSAGE("E4 is largest on the 1 % grid at slip " << best->slip << ": E4 = " << best->e4 << " W, Td = " << best->td
                                                  << " N");
  CHECK(best->slip > 0.0);
  CHECK(best->slip < 0.2);
}

TEST_CASE("every combination of the 8 option enums solves at slip 0.1") {
  std::map<Status, int> count;
  std::vector<std::string> failed;
  for (const ModelOptions& o : all_options()) {
    Solver solver(paper_wheel, paper_terrain, o);
    const Result r = solver.try_solve(0.1);
    ++count[r.status];
    if (r.converged()) {
      INFO(describe(o));
      check_identities(r, o);
    } else {
      failed.push_back(describe(o) + ": " + to_string(r.status));
      // the only acceptable failures are the documented ones, with their exception
      if (no_equilibrium(r.status))
        CHECK_THROWS_AS(throw_if_failed(r), NoEquilibriumError);
    }
  }
  std::ostringstream s;
  for (const auto& [status, n] : count) s << to_string(status) << ": " << n << "  ";
  MESSAGE(all_options().size() << " combinations at slip 0.1: " << s.str());
  for (std::size_t k = 0; k < failed.size() && k < 12; ++k) MESSAGE("not converged: " << failed[k]);
  if (failed.size() > 12) MESSAGE("... and " << failed.size() - 12 << " more");
  CHECK(count[Status::SolverFailure] == 0);
  CHECK(count[Status::InvalidInput] == 0);
  CHECK(count[Status::Converged] == static_cast<int>(all_options().size()));
}

TEST_CASE("ResultantAngle::Zero: eq. 38 balances, E1 = E2 + E3 + E4") {
  ModelOptions o;
  o.resultant_angle = ResultantAngle::Zero;
  Solver solver(paper_wheel, paper_terrain, o);
  for (double slip : {0.0, 0.05, 0.1, 0.2}) {
    const Result r = solver.solve(slip);
    check_identities(r, o);
    CHECK(std::abs(r.energy_residual) < 1e-10 * r.e1);
    CHECK(r.td == doctest::Approx(r.driving_force - r.lcd).epsilon(1e-10));
  }
  // with the default angle the residual is the documented, non-zero V (Qd/R)(1 - cos theta_ed)
  Solver d(paper_wheel, paper_terrain);
  const Result r = d.solve(0.1);
  CHECK(r.theta_ed > 0.0);
  CHECK(r.energy_residual > 1e-3 * r.e1);
}

TEST_CASE("CompactionSpeed::None: Lcd = B k1 s^(n1+1)/(n1+1) (eq. 31 without velocity factor)") {
  for (auto plate : {RutPlate::ContactLength, RutPlate::WheelAdvance}) {
    ModelOptions o;
    o.compaction_speed = CompactionSpeed::None;
    o.rut_plate = plate;
    Solver solver(paper_wheel, paper_terrain, o);
    for (double slip : {0.0, 0.1, 0.2}) {
      const Result r = solver.solve(slip);
      check_identities(r, o);
      const double R = paper_wheel.radius, B = paper_wheel.width, n1 = paper_terrain.n1;
      const double b = plate == RutPlate::ContactLength ? r.contact_length : 2 * M_PI * R * (1 - slip);
      const double k1 = paper_terrain.kc1 / b + paper_terrain.kphi1;
      CHECK(r.lcd == doctest::Approx(B * k1 * std::pow(r.s, n1 + 1) / (n1 + 1)).epsilon(1e-14));
    }
  }
}

TEST_CASE("eq. 31 with its velocity factor equals an independent quadrature (A5 readings)") {
  for (auto speed : {CompactionSpeed::DepthFromSurface, CompactionSpeed::Literal})
  for (auto rut : {RutPlate::ContactLength, RutPlate::WheelAdvance})
  for (auto factor : {CompactionFactor::Direct, CompactionFactor::Inverted}) {
    ModelOptions o;
    o.compaction_speed = speed;
    o.rut_plate = rut;
    o.compaction_factor = factor;
    Solver solver(paper_wheel, paper_terrain, o);
    const Result r = solver.solve(0.1);
    const double R = paper_wheel.radius, B = paper_wheel.width, RW = paper_wheel.peripheral_speed;
    const Terrain& t = paper_terrain;
    const double plate = o.rut_plate == RutPlate::ContactLength ? r.contact_length : 2 * M_PI * R * (1 - r.slip);
    const double k1 = t.kc1 / plate + t.kphi1, s = r.s, bottom = r.s0 + r.ss;
    auto F = [&](double v) { return (1 + t.lam * std::pow(v, t.kappa)) / (1 + t.lam * std::pow(t.v0, t.kappa)); };
    // z = s u^8 removes the end-point singularities (z^n1 at the surface, sqrt at the rim's lowest point)
    const double lcd = B * k1 * integrate(gauss_legendre(80), 0.0, 1.0, [&](double u) {
      const double z = s * std::pow(u, 8), dz = 8 * s * std::pow(u, 7);
      const double cz = speed == CompactionSpeed::Literal ? 1 - z / R : 1 - (bottom - z) / R;
      const double f = F(RW * std::sqrt(1 - cz * cz));
      return (factor == CompactionFactor::Inverted ? 1 / f : f) * std::pow(z, t.n1) * dz;
    });
    CHECK(r.lcd == doctest::Approx(lcd).epsilon(1e-9));
  }
}

TEST_CASE("warm start (continuation) and cold start (reset) agree to 1e-9") {
  Solver warm(paper_wheel, paper_terrain), cold(paper_wheel, paper_terrain);
  auto compare = [&](double slip) {
    const Result a = warm.solve(slip);
    cold.reset();
    const Result b = cold.solve(slip);
    INFO("slip " << slip);
    CHECK(a.theta_f == doctest::Approx(b.theta_f).epsilon(1e-9).scale(1.0));
    CHECK(a.theta_r == doctest::Approx(b.theta_r).epsilon(1e-9).scale(1.0));
    CHECK(a.td == doctest::Approx(b.td).epsilon(1e-9).scale(paper_wheel.load));
    CHECK(a.e4 == doctest::Approx(b.e4).epsilon(1e-8));
  };
  for (double slip : slip_grid(0.0, 0.3, 0.03)) compare(slip);
  for (double slip : {0.25, 0.1, 0.0, 0.3, 0.05}) compare(slip);  // big jumps, both directions
}

TEST_CASE("continuity as slip -> 0: theta_f, theta_r and Td move by O(slip)") {
  Solver solver(paper_wheel, paper_terrain);
  const Result r0 = solver.solve(0.0);
  const double W = paper_wheel.load, c2 = paper_terrain.c2;
  std::vector<Result> rs;
  for (double eps : {1e-8, 1e-6, 1e-4}) {
    solver.reset();
    const Result r = solver.solve(eps);
    rs.push_back(r);
    INFO("slip " << eps);
    // the slopes near 0 are ~0.06 rad and ~1.3 W per unit slip: 10 eps bounds them with room
    CHECK(std::abs(r.theta_f - r0.theta_f) <= 10 * eps + 1e-12);
    CHECK(std::abs(r.theta_r - r0.theta_r) <= 10 * eps + 1e-12);
    CHECK(std::abs(r.td - r0.td) <= 10 * W * eps + 1e-12 * W);
    CHECK(r.td > r0.td);  // a little slip, a little more shear
  }
  // the changes are really proportional to slip: the difference quotients stay put over four decades (they
  // drift slowly because the slip sinkage grows like slip^c2 with c2 = 1.074)
  auto quotient = [&](const Result& r, double Result::*m) { return (r.*m - r0.*m) / r.slip; };
  for (auto m : {&Result::theta_f, &Result::theta_r, &Result::td}) {
    CHECK(quotient(rs[0], m) == doctest::Approx(quotient(rs[1], m)).epsilon(0.2));
    CHECK(quotient(rs[1], m) == doctest::Approx(quotient(rs[2], m)).epsilon(0.2));
  }
  // the slip sinkage itself follows eq. 23 through j_s = b i/(1 - i) (eq. 28): s_s / i^c2 tends to a constant
  CHECK(r0.ss == 0.0);
  CHECK(rs[0].ss / std::pow(1e-8, c2) == doctest::Approx(rs[1].ss / std::pow(1e-6, c2)).epsilon(1e-4));
  CHECK(rs[1].ss / std::pow(1e-6, c2) == doctest::Approx(rs[2].ss / std::pow(1e-4, c2)).epsilon(1e-3));
}

TEST_CASE("a load the soil cannot carry: SinksPastRadius, and solve() throws NoEquilibriumError") {
  Wheel heavy = paper_wheel;
  heavy.load = 1e6;
  Solver solver(heavy, paper_terrain);
  const Result r = solver.try_solve(0.1);
  CHECK(r.status == Status::SinksPastRadius);
  CHECK(std::isnan(r.theta_f));
  CHECK(std::isnan(r.td));
  try {
    solver.solve(0.1);
    FAIL("solve() did not throw");
  } catch (const NoEquilibriumError& e) {
    CHECK(e.reason() == Status::SinksPastRadius);
    CHECK(e.slip() == 0.1);
  }
  // the same through the per-call load of a solver built for the paper's wheel
  Solver normal(paper_wheel, paper_terrain);
  REQUIRE(normal.try_solve(0.1).converged());
  CHECK(normal.try_solve(0.1, 1e6).status == Status::SinksPastRadius);
  CHECK_THROWS_AS(normal.solve(0.1, 1e6), NoEquilibriumError);
  // and back to the paper's load
  CHECK(normal.try_solve(0.1, paper_wheel.load).converged());
}

TEST_CASE("past the end of the branch: TractionLimit, last_solved_slip, NoEquilibriumError(TractionLimit)") {
  // locate the end of the branch from the rest state: bisection on whether a fresh solver converges
  auto converges = [](double slip) { return Solver(paper_wheel, paper_terrain).try_solve(slip).converged(); };
  double lo = 0.2, hi = 0.6;
  REQUIRE(converges(lo));
  REQUIRE(!converges(hi));
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    (converges(mid) ? lo : hi) = mid;
  }
  const Result last = Solver(paper_wheel, paper_terrain).solve(lo);
  MESSAGE("the paper's case (default options) stops converging at slip " << lo << " (Td = " << last.td
                                                                          << " N, W = " << paper_wheel.load
                                                                          << " N, theta_r = " << last.theta_r << ")");
  CHECK(lo > 0.5);  // 0.5357 with the defaults (docs/model.md)
  CHECK(lo < 0.55);
  CHECK(last.td < -0.5 * paper_wheel.load);  // the branch ends with the wheel pushed hard (Td -> -W)

  for (double slip : {hi + 1e-3, hi + 0.02, 0.6, 0.9}) {
    Solver solver(paper_wheel, paper_terrain);
    const Result r = solver.try_solve(slip);
    INFO("slip " << slip);
    CHECK(r.status == Status::TractionLimit);
    CHECK(std::isfinite(r.last_solved_slip));
    CHECK(r.last_solved_slip <= hi);
    CHECK(r.last_solved_slip >= lo);  // located to 1e-8, not only bracketed
    CHECK(r.end_state[2] == doctest::Approx(-paper_wheel.load).epsilon(1e-9));
    CHECK(std::isnan(r.td));
    try {
      solver.solve(slip);
      FAIL("solve() did not throw");
    } catch (const NoEquilibriumError& e) {
      CHECK(e.reason() == Status::TractionLimit);
      CHECK(e.slip() == slip);
      CHECK(e.last_solved_slip() == r.last_solved_slip);
      CHECK(std::string(e.what()).find("no equilibrium") != std::string::npos);
    }
  }
  // from a warm start at the end of the branch too, and the solver recovers afterwards
  Solver solver(paper_wheel, paper_terrain);
  for (double slip : slip_grid(0.0, 0.3, 0.05)) REQUIRE(solver.try_solve(slip).converged());
  CHECK(solver.try_solve(hi + 0.01).status == Status::TractionLimit);
  const Result again = solver.try_solve(0.1);
  REQUIRE(again.converged());
  CHECK(again.td == doctest::Approx(Solver(paper_wheel, paper_terrain).solve(0.1).td).epsilon(1e-9));
}

TEST_CASE("bad wheel, terrain and numerical inputs: std::invalid_argument naming the field") {
  auto expect_field = [](auto&& make, const std::string& field) {
    try {
      make();
      FAIL_CHECK("no exception for " << field);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.rfind(field + " = ", 0) == 0);
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();

  struct WheelField {
    const char* name;
    double Wheel::*member;
  };
  for (const WheelField& f : {WheelField{"wheel.load", &Wheel::load}, WheelField{"wheel.radius", &Wheel::radius},
                              WheelField{"wheel.width", &Wheel::width},
                              WheelField{"wheel.peripheral_speed", &Wheel::peripheral_speed}})
    for (double bad : {nan, inf, -inf, -1.0, 0.0}) {
      Wheel w = paper_wheel;
      w.*f.member = bad;
      INFO(std::string(f.name) << " = " << bad);
      expect_field([&] { Solver s(w, paper_terrain); }, f.name);
      expect_field([&] { sweep(Problem{w, paper_terrain}, {0.1}); }, f.name);
    }

  struct TerrainField {
    const char* name;
    double Terrain::*member;
    std::vector<double> bad;   // beyond NaN, inf and -1
    std::vector<double> good;  // edge values that must be accepted
  };
  const std::vector<TerrainField> fields{
      {"terrain.kc1", &Terrain::kc1, {}, {0.0}},
      {"terrain.kphi1", &Terrain::kphi1, {}, {0.0}},
      {"terrain.n1", &Terrain::n1, {0.0, 2.5}, {2.0}},
      {"terrain.kc2", &Terrain::kc2, {}, {0.0}},
      {"terrain.kphi2", &Terrain::kphi2, {}, {}},
      {"terrain.n2", &Terrain::n2, {0.0, 2.5}, {}},
      {"terrain.lam", &Terrain::lam, {}, {0.0}},
      {"terrain.kappa", &Terrain::kappa, {0.0, 3.5}, {}},
      {"terrain.v0", &Terrain::v0, {0.0}, {}},
      {"terrain.ca", &Terrain::ca, {}, {0.0, 2000.0}},
      {"terrain.tan_phi", &Terrain::tan_phi, {0.0, 6.0}, {}},
      {"terrain.a", &Terrain::a, {0.0}, {}},
      {"terrain.c0", &Terrain::c0, {}, {0.0}},
      {"terrain.c1", &Terrain::c1, {0.0, 6.0}, {}},
      {"terrain.c2", &Terrain::c2, {0.0, 6.0}, {}},
  };
  for (const TerrainField& f : fields) {
    std::vector<double> bad{nan, inf, -inf, -1.0};
    bad.insert(bad.end(), f.bad.begin(), f.bad.end());
    for (double value : bad) {
      Terrain t = paper_terrain;
      t.*f.member = value;
      INFO(std::string(f.name) << " = " << value);
      expect_field([&] { Solver s(paper_wheel, t); }, f.name);
      expect_field([&] { sweep(Problem{paper_wheel, t}, {0.1}); }, f.name);
    }
    for (double value : f.good) {
      Terrain t = paper_terrain;
      t.*f.member = value;
      INFO(std::string(f.name) << " = " << value << " is valid");
      CHECK_NOTHROW(Solver(paper_wheel, t));
    }
  }
  // a soil without any resistance to loading or unloading
  Terrain t = paper_terrain;
  t.kc1 = t.kphi1 = 0.0;
  expect_field([&] { Solver s(paper_wheel, t); }, "terrain.kc1 + terrain.kphi1");
  t = paper_terrain;
  t.kc2 = t.kphi2 = 0.0;
  expect_field([&] { Solver s(paper_wheel, t); }, "terrain.kc2 + terrain.kphi2");

  // numerical and model options
  for (int nodes : {1, 0, -3, 257}) {
    NumericalOptions n;
    n.quadrature_nodes = nodes;
    expect_field([&] { Solver s(paper_wheel, paper_terrain, {}, n); }, "numerics.quadrature_nodes");
  }
  for (double tol : {0.0, 1e-16, 1e-2, nan}) {
    NumericalOptions n;
    n.tolerance = tol;
    expect_field([&] { Solver s(paper_wheel, paper_terrain, {}, n); }, "numerics.tolerance");
  }
  for (int it : {0, -1}) {
    NumericalOptions n;
    n.max_iterations = it;
    expect_field([&] { Solver s(paper_wheel, paper_terrain, {}, n); }, "numerics.max_iterations");
  }
  for (int steps : {0, -5, 100001}) {
    ModelOptions o;
    o.slip_sinkage_steps = steps;
    expect_field([&] { Solver s(paper_wheel, paper_terrain, o); }, "options.slip_sinkage_steps");
  }
}

TEST_CASE("bad slip or load per call: InvalidInput from try_solve, std::invalid_argument from solve") {
  Solver solver(paper_wheel, paper_terrain);
  const Result before = solver.solve(0.1);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double slip : {-1.1, std::nextafter(-1.0, -2.0), 1.0, 1.5, nan, inf, -inf}) {
    INFO("slip " << slip);
    const Result r = solver.try_solve(slip);
    CHECK(r.status == Status::InvalidInput);
    CHECK(std::isnan(r.td));
    try {
      solver.solve(slip);
      FAIL_CHECK("no exception");
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).rfind("slip = ", 0) == 0);
    }
    CHECK_THROWS_AS(throw_if_failed(r), std::invalid_argument);
  }
  for (double load : {0.0, -5.0, nan, inf}) {
    INFO("load " << load);
    CHECK(solver.try_solve(0.1, load).status == Status::InvalidInput);
    try {
      solver.solve(0.1, load);
      FAIL_CHECK("no exception");
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).rfind("load = ", 0) == 0);
    }
  }
  // bad calls leave the solver as it was
  const Result after = solver.solve(0.1);
  CHECK(after.td == doctest::Approx(before.td).epsilon(1e-12));
  CHECK(solver.wheel().load == paper_wheel.load);
  // the edges of the valid range
  CHECK(solver.try_solve(0.0).converged());
  CHECK(solver.try_solve(-1.0).converged());  // the locked wheel
  CHECK(solver.try_solve(std::nextafter(1.0, 0.0)).status == Status::TractionLimit);
}

TEST_CASE("per-call load agrees with a solver built for that load") {
  Solver shared(paper_wheel, paper_terrain);
  for (double load : {1000.0, 1520.0, 2000.0, 1200.0}) {
    Wheel w = paper_wheel;
    w.load = load;
    const Result a = shared.solve(0.1, load);
    const Result b = Solver(w, paper_terrain).solve(0.1);
    INFO("load " << load);
    check_identities(a, {});
    CHECK(a.load == load);
    CHECK(a.theta_f == doctest::Approx(b.theta_f).epsilon(1e-9).scale(1.0));
    CHECK(a.td == doctest::Approx(b.td).epsilon(1e-9).scale(load));
  }
}

TEST_CASE("distribution: stresses of a converged state, exit unloaded, sigma_max bounds the profile") {
  Solver solver(paper_wheel, paper_terrain);
  const Result r = solver.solve(0.1);
  const Distribution d = solver.distribution(r, 201);
  REQUIRE(d.theta.size() == 201);
  CHECK(d.theta.front() == -r.theta_r);
  CHECK(d.theta.back() == r.theta_f);
  CHECK(d.q.back() == 0.0);          // entry: no deformation yet
  CHECK(d.jd.back() == 0.0);
  CHECK(d.q.front() < 1e-6 * r.sigma_max);  // exit: fully unloaded (eq. 17 at -theta_r)
  for (std::size_t k = 0; k < d.theta.size(); ++k) {
    CHECK(d.sigma[k] <= r.sigma_max * (1 + 1e-12));
    CHECK(d.tau[k] >= 0.0);
    if (k) CHECK(d.jd[k] <= d.jd[k - 1]);  // slip grows towards the exit
  }
  CHECK_THROWS_AS(solver.distribution(solver.try_solve(0.9)), std::invalid_argument);
}

TEST_CASE("distribution: a converged Result of a loose tolerance is an equilibrium of its own problem") {
  NumericalOptions loose;
  loose.tolerance = 1e-3;
  Solver solver(paper_wheel, paper_terrain, {}, loose);
  const Result r = solver.solve(0.1);
  CHECK_NOTHROW(solver.distribution(r, 11));
  Terrain stiffer = paper_terrain;  // a Result of another terrain is refused (the load is per call, not the problem)
  stiffer.kphi1 *= 2;
  const Result h = Solver(paper_wheel, stiffer).solve(0.1);
  CHECK_THROWS_AS(solver.distribution(h, 11), std::invalid_argument);
}

TEST_CASE("a cold solve at a fold answers the fold: Fold just past it, the state just below it") {
  // census cases whose driving half ends by a fold; before the fold was polished (Newton on the fold system) a
  // cold solve 2e-15 past it could converge (case 53, 114) or fail, the located slips of two calls differing by
  // up to 1.6e-11 (case 56)
  for (int c : {53, 56, 67, 114}) {
    INFO("census case " << c);
    const Problem p = census::make_case(1993, c);
    const Result end = Solver(p).try_solve(0.95);
    REQUIRE(end.status == Status::Fold);
    const double fold = end.last_solved_slip;
    for (double past : {2e-15, 1e-14, 1e-12, 1e-9}) {
      const Result r = Solver(p).try_solve(fold + past);
      CHECK(r.status == Status::Fold);
      CHECK(std::abs(r.last_solved_slip - fold) <= 1e-14);
    }
    for (double below : {1e-15, 1e-9}) {
      const Result r = Solver(p).try_solve(fold - below);
      CHECK(r.status == Status::Converged);
    }
  }
}
