// SPDX-License-Identifier: MIT
#pragma once
/// \file continuation.hpp
/// The equilibrium branch of eqs. 21, 17 and 35 in (theta_f, theta_r, Td/W) followed in slip from the rest state
/// (docs/model.md, "The equilibrium branch"): the rest state and the homotopy from it, predictor-corrector steps in
/// slip, pseudo-arclength past steep parts, folds, and the other ends located where their conditions are met.

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

#include "branch.hpp"
#include "corrector.hpp"
#include "end_conditions.hpp"
#include "linearisation.hpp"
#include "rest_state.hpp"
#include "terrawheel/detail/dual.hpp"
#include "terrawheel/detail/search.hpp"
#include "terrawheel/forces.hpp"
#include "terrawheel/results.hpp"
#include "terrawheel/stress.hpp"
#include "tracked_end.hpp"
#include "tuning.hpp"

namespace terrawheel {
namespace detail {

/// Follows both halves of the branch of one problem on its Corrector; the branches and the tracked end are the
/// caller's (engine::Solver holds them), the continuation works on them.
class Continuation {
 public:
  Continuation(Corrector& corrector, Branches& branches, TrackedEnd& tracked) noexcept
      : c_(corrector), pb_(corrector.problem()), branches_(branches), tracked_(tracked) {}
  Continuation(const Continuation&) = delete;
  Continuation& operator=(const Continuation&) = delete;

  /// The half of the current call.
  Branch& half() const noexcept { return *half_; }
  /// Makes the half of direction dir (+1 driving, -1 braking) current.
  void select(double dir) noexcept { half_ = &branches_.half[dir > 0.0 ? 0 : 1]; }

  /// Starts both halves of the branch at (load, speed): the driving half from the rest state (start_driving), the
  /// braking half at the same slip-0 state with the tangent of slip -> 0- (slip -0.0 takes the braked side's
  /// kinematics, speed_ratios). Leaves the half of `dir` current.
  void start_branch(const OperatingPoint& op, double dir) noexcept {
    branches_ = Branches{};
    half_ = &branches_.half[0];
    start_driving(op);
    Branch& back = branches_.half[1];
    back.op = half_->op;
    back.start = half_->start, back.start_reason = half_->start_reason, back.sign = half_->sign;
    if (half_->start == Status::Converged) {
      const Vec3 x = half_->points[0].x;
      half_ = &back;
      BranchPoint p;
      if (make_point(0.0, x, p)) {
        push(p);
      } else {
        back.start = Status::SolverFailure;
        back.start_reason = "the Jacobian is singular at slip 0";
      }
    }
    half_ = &branches_.half[dir > 0.0 ? 0 : 1];
  }

  /// The state of the branch at `slip` (the branch of (load, speed) is current).
  Status on_branch(double slip, Vec3& x) noexcept {
    if (slip > half_->end_slip) return half_->end;
    int k = half_->count - 1;
    while (k > 0 && half_->points[k].slip > slip) --k;
    const BranchPoint& p = half_->points[k];
    if (slip == p.slip) {
      x = p.x;
      return Status::Converged;
    }
    if (k + 1 < half_->count || slip <= p.slip) {  // within the followed range: one corrector from the point below
      Prediction pr = along(p, slip, half_->sign);
      Vec3 xt = pr.x;
      Eigen::Matrix3d seed = p.fx;
      const BranchPoint* q = k + 1 < half_->count ? &half_->points[k + 1] : nullptr;
      if (q && q->slip > slip && !steep(p) && !steep(*q))
        predict(p, *q, p, slip, pr.x, xt, seed);  // between the points below and above
      pr.seed = &seed;
      pr.tangent = &xt;
      if (c_.correct(half_->point(slip), pr, x)) return Status::Converged;
      // rare (near a fold): small steps from the point below, not recorded
      const Branch saved = *half_;
      half_->count = k + 1;
      half_->step = std::min(half_->step, 0.25 * (slip - p.slip));
      half_->end = Status::Converged;
      half_->end_slip = INFINITY;
      const Status s = follow(slip, x);
      *half_ = saved;
      return s;
    }
    return follow(slip, x);
  }

 private:
  /// The driving half: the rest state, then Newton from it at slip 0 (the rest state is only a start: at slip 0
  /// the equilibrium has alpha != 0).
  void start_driving(const OperatingPoint& op) noexcept {
    half_->op = {0.0, op.load, op.speed};
    half_->start_reason = "";
    Vec3 rest{}, x{};
    if (!rest_state(c_, *half_, rest)) return;
    Prediction from_rest;
    from_rest.x = from_rest.from = rest;
    from_rest.iterations = pb_.numerics.max_iterations;
    if (!c_.correct(half_->op, from_rest, x) &&
        !(c_.work().flag >= 0 && x[0] >= min_entry_angle) && !rest_homotopy(c_, *half_, rest, x))
      return;
    BranchPoint p;
    if (!make_point(0.0, x, p)) {
      half_->start = Status::SolverFailure;
      half_->start_reason = "the Jacobian is singular at slip 0";
      return;
    }
    half_->sign = p.fx.determinant() > 0.0 ? 1.0 : -1.0;
    half_->start = Status::Converged;
    push(p);
  }

  /// A branch point at a converged state: its tangent in slip and the depth, from the linearisation the corrector
  /// kept there (the slip's alone, Linearisation<4>, unless the call wants the whole operating point's).
  bool make_point(double slip, const Vec3& x, BranchPoint& p) noexcept {
    const OperatingPoint at = half_->point(slip);
    const auto from = [&](const auto& lin) {
      if (lin.ok) p = point_from(lin, half_->dir, slip, x);
      return lin.ok;
    };
    return c_.is_linearised<6>(at, x) || !c_.slip_only() ? from(c_.linearised<6>(at, x))
                                                         : from(c_.linearised<4>(at, x));
  }

  void push(const BranchPoint& p) noexcept {
    if (half_->count < Branch::capacity) half_->points[half_->count++] = p;
  }

  /// Records the end of the current half at |slip| and state x, and tracks it in load and speed.
  Status end_branch(Status end, double slip, const Vec3& x) noexcept {
    half_->end = end;
    half_->end_slip = slip;
    half_->end_state = {x[0], x[1], x[2] * half_->op.load};
    const OperatingPoint at = half_->point(slip);
    tracked_ = TrackedEnd{};
    tracked_ = track_end(c_.linearise<6>(at, x), end, *half_, at.slip, x);
    return end;
  }

  /// Locates where the end condition `kind` is met after p, by Newton in slip along the branch (the corrector at
  /// each slip, the tangent for the slope), approaching from inside: a slip the corrector cannot reach halves the
  /// step. Returns the branch point there (g <= 1e-13).
  bool locate_event(const BranchPoint& p, Status kind, BranchPoint& at) noexcept {
    const EndCondition cond = condition_of(kind, p.x);
    const double R = pb_.wheel.radius;
    if (meet_condition(p, cond, at)) return true;
    BranchPoint base = p, trial;
    double step = -end_value(cond, p.x, p.depth, R) / end_slope(cond, p.dx, p.ddepth);
    for (int it = 0; it < 60 && !c_.out_of_work(); ++it) {
      if (!(step > 0.0) || !std::isfinite(step)) return false;
      const double s = std::min(base.slip + step, half_->reach_max());
      Vec3 x;
      if (!c_.correct(half_->point(s), along(base, s, half_->sign), x) || !make_point(s, x, trial)) {
        step *= 0.5;  // beyond the condition, or too far for the corrector
        continue;
      }
      base = trial;
      const double g = end_value(cond, trial.x, trial.depth, R);
      if (g <= tuning::end_met) {
        at = trial;
        return g >= 0.0;
      }
      if (meet_condition(trial, cond, at)) return true;
      step = -g / end_slope(cond, trial.dx, trial.ddepth);
    }
    return false;
  }

  /// The end condition g = 0 met exactly (Td/W = -+(1 - end_margin), theta_f = min_entry_angle, or s0 + s_s =
  /// R (1 - end_margin)): Newton on the four equations F(x, slip) = 0, g(x, slip) = 0 in (x, slip), from the
  /// tangent's prediction at p, with the exact Jacobian of both (one Dual<6> evaluation per iteration). Newton in
  /// slip alone converges only linearly there: wherever the branch steepens towards the condition its steps overshoot
  /// into the outside of the domain (|Td| > W, s0 + s_s > R). Accepted on the branch only (ahead of p, inside the
  /// domain, det(dF/dx) of the branch's sign).
  bool meet_condition(const BranchPoint& p, EndCondition cond, BranchPoint& at) noexcept {
    const double R = pb_.wheel.radius, slope = end_slope(cond, p.dx, p.ddepth);
    if (!(slope < 0.0)) return false;
    double slip = p.slip - end_value(cond, p.x, p.depth, R) / slope;
    Vec3 x;
    for (int k = 0; k < 3; ++k) x[k] = p.x[k] + p.dx[k] * (slip - p.slip);
    const double scale = end_scale(cond, R);
    for (int it = 0; it < tuning::corrector_iterations && !c_.out_of_work(); ++it) {
      if (!(slip > p.slip && half_->in_reach(slip))) return false;
      const Linearisation<4> lin = c_.linearise<4>(half_->point(slip), x);  // the slip's column alone
      if (lin.forces.domain != Domain::Inside) return false;
      Eigen::Matrix4d j = Eigen::Matrix4d::Zero();
      Eigen::Vector4d r;
      for (int i = 0; i < 3; ++i) {
        r[i] = lin.forces.residual[i].v;
        for (int c = 0; c < 3; ++c) j(i, c) = lin.fx(i, c);
        j(i, 3) = lin.fp(i, 0) * half_->dir;
      }
      r[3] = end_value(cond, x, depth_of(lin).v, R);  // in |slip|: the row's slip column times dir
      const std::array<double, 6> g = end_row(cond, lin);
      for (int c = 0; c < 3; ++c) j(3, c) = g[c];
      j(3, 3) = g[3] * half_->dir;
      if (r.head<3>().cwiseAbs().maxCoeff() <= pb_.numerics.tolerance && std::abs(r[3]) <= tuning::end_met * scale) {
        if (!lin.ok || !(lin.fx.determinant() * half_->sign > 0.0) ||
            !(x[0] >= min_entry_angle - tuning::end_met) || !(std::abs(lin.forces.ed.v) < pb_.wheel.radius))
          return false;
        at = point_from(lin, half_->dir, slip, x);
        return true;
      }
      const Eigen::Vector4d d = j.partialPivLu().solve(r);
      if (!d.allFinite()) return false;
      for (int k = 0; k < 3; ++k) x[k] -= d[k];
      slip -= d[3];
    }
    return false;
  }

  /// Follows the branch in slip from its last point to `target`, recording the points, and locates its end on the
  /// way. Returns Converged with x at target, or the end's status.
  Status follow(double target, Vec3& x) noexcept {
    BranchPoint cur = half_->points[half_->count - 1];
    double h = half_->step;
    bool record = true;  // false after a restart from the first point: its points would not be in slip order
    while (true) {
      if (c_.out_of_work()) return Status::WorkLimit;
      double next = std::min(target, cur.slip + h);
      const Event e = next_event(cur, cur.slip, cur.dx, cur.ddepth, pb_.wheel.radius);
      if (e.at <= next) {  // an end condition would be crossed within this step: locate it
        BranchPoint at;
        if (locate_event(cur, e.kind, at)) {
          if (record) push(at);
          const Status end = end_branch(e.kind, at.slip, at.x);
          if (at.slip < target) return end;
          // the end lies at or beyond the target: from the nearer point (steep near the end: from the end back)
          const bool nearer_end = at.slip - target < target - cur.slip;
          if (from_point(nearer_end ? at : cur, target, x) || from_point(nearer_end ? cur : at, target, x))
            return Status::Converged;
          record = false;  // the end is recorded: points stepped to the target now would not be in slip order
          next = target;
        } else if (c_.out_of_work()) {
          return Status::WorkLimit;
        }
        // the linear prediction was pessimistic, or the event could not be reached: step carefully
        next = std::min(next, cur.slip + std::max(0.5 * (e.at - cur.slip), tuning::min_step));
      }
      if (cur.slip > 0.0 && steep(cur)) return follow_fold(cur, target, x);  // a turning point may be near
      // at slip 0 the slip sinkage grows as slip^c2: with c2 < 1 the branch leaves with an infinite slope, with
      // 1 <= c2 < 2 its slope jumps from the tangent's at 0 to ~ slip^(c2-1) within any practical step; either way
      // no tangent at 0 predicts the first step
      const bool singular_start = cur.slip == 0.0 && pb_.terrain.c2 < 2.0;
      Prediction pr = along(cur, next, half_->sign);
      if (singular_start) pr.x = cur.x, pr.reach = 1.0;
      Vec3 xc;
      const int before = c_.work().iterations;
      BranchPoint np;
      if (c_.correct(half_->point(next), pr, xc) && make_point(next, xc, np)) {
        const int used = c_.work().iterations - before;
        if (used <= tuning::easy_step_iterations) h = std::min(2.0 * h, tuning::max_step);
        cur = np;
        if (record) push(np), half_->step = h;
        if (next >= target) {
          x = xc;
          return Status::Converged;
        }
        continue;
      }
      if (c_.out_of_work()) return Status::WorkLimit;
      h = 0.25 * (next - cur.slip);
      if (h < tuning::fold_search_step && cur.slip > 0.0 && fold_ahead(cur)) return follow_fold(cur, target, x);
      if (h < tuning::min_step) {
        if (record && half_->count > 1) {  // the steps from this point stall: follow again from the start
          record = false;
          cur = half_->points[0];
          h = tuning::first_step;
          continue;
        }
        c_.fail("the continuation in slip stalled (the corrector failed for every step)");
        return Status::SolverFailure;
      }
    }
  }

  /// A fold is ahead when the tangent in slip is steep: the corrector in slip fails there because the branch turns.
  static double steepness(const BranchPoint& p) noexcept {
    return std::max({std::abs(p.dx[0]), std::abs(p.dx[1]), std::abs(p.dx[2])});
  }
  static bool fold_ahead(const BranchPoint& p) noexcept { return steepness(p) > tuning::fold_ahead; }
  /// So steep (more than 0.03 rad or W per 1e-3 in slip) that arclength is the better parameter.
  static bool steep(const BranchPoint& p) noexcept { return steepness(p) > tuning::steep_tangent; }

  // ---- pseudo-arclength near a fold ------------------------------------------------------------------------------

  /// Unit tangent of the solution curve at y: [dF/dx dF/dslip; t0^T] t = (0, 0, 0, 1), normalised, oriented
  /// along t0. False where the state is outside the domain.
  bool arc_tangent(const Vec4& y, const Vec4& t0, Vec4& t, BranchPoint& p) noexcept {
    const Linearisation<4> lin = c_.linearise<4>(half_->point(y[3]), {y[0], y[1], y[2]});  // the slip's column
    if (lin.forces.domain != Domain::Inside) return false;
    Eigen::Matrix4d a;
    a.topLeftCorner<3, 3>() = lin.fx;
    a.topRightCorner<3, 1>() = lin.fp.col(0) * half_->dir;
    for (int k = 0; k < 4; ++k) a(3, k) = t0[k];
    const Eigen::Vector4d z = a.fullPivLu().solve(Eigen::Vector4d(0.0, 0.0, 0.0, 1.0));
    const double n = z.norm();
    if (!(n > 0.0) || !z.allFinite()) return false;
    for (int k = 0; k < 4; ++k) t[k] = z[k] / n;
    p = point_from(lin, half_->dir, y[3], {y[0], y[1], y[2]});
    const Dual<4> depth = depth_of(lin);  // along the arc: d depth / d|slip| from the arc's tangent
    p.ddepth = t[3] != 0.0
                   ? (depth.g[0] * t[0] + depth.g[1] * t[1] + depth.g[2] * t[2]) / t[3] + depth.g[3] * half_->dir
                   : NAN;
    return true;
  }

  /// Past a steep point the branch is followed in arclength; a turning point (the slip component of the tangent
  /// changing sign) is the end Status::Fold, located by regula falsi on that component. The other ends are located
  /// along the arc by regula falsi on their conditions.
  Status follow_fold(const BranchPoint& from, double target, Vec3& x) noexcept {
    Vec4 y{from.x[0], from.x[1], from.x[2], from.slip}, t{};
    BranchPoint p;
    if (!arc_tangent(y, {from.dx[0], from.dx[1], from.dx[2], 1.0}, t, p)) return Status::SolverFailure;
    double ds = tuning::first_arc_step;
    for (int step = 0; step < tuning::max_arc_steps; ++step) {
      if (c_.out_of_work()) return Status::WorkLimit;
      // an end condition g(y) >= 0 predicted to be crossed within ds: locate it along the arc
      const Event e = next_event(p, 0.0, {t[0], t[1], t[2]}, p.ddepth * t[3], pb_.wheel.radius);
      if (e.at < ds) {
        const double hi = std::min(ds, 2.0 * e.at);
        Vec4 ye;
        const double sigma = locate_arc_event(y, t, hi, e.kind, ye);
        if (std::isfinite(sigma)) {
          Vec4 te;  // met past a turning point (the slip going back): the fold is the end
          if (!arc_tangent(ye, t, te, p)) return end_branch(e.kind, ye[3], {ye[0], ye[1], ye[2]});
          if (te[3] <= 0.0) {
            double sigma_fold;
            const Status end = locate_fold(y, t, sigma, sigma_fold);
            if (half_->end_slip < target) return end;
            if (arc_to_target(y, t, sigma_fold, target, x) || fold_answers(target, x)) return Status::Converged;
            c_.fail("the correctors failed just before a located fold of the branch");
            return Status::SolverFailure;
          }
          // the bisection ends where the corrector stops reaching, near the condition: Newton in slip meets it
          BranchPoint at;
          const bool met = locate_event(p, e.kind, at);
          const Status end = met ? end_branch(e.kind, at.slip, at.x) : end_branch(e.kind, ye[3], {ye[0], ye[1], ye[2]});
          if (half_->end_slip < target) return end;
          // the end lies at or beyond the target
          if (arc_to_target(y, t, sigma, target, x) || (met && from_point(at, target, x))) return Status::Converged;
          c_.fail("the correctors failed just before a located end of the branch");
          return Status::SolverFailure;
        }
        ds = hi;  // not crossed within hi after all
      }
      // the corrector in slip at the target from the arc point y below it
      auto at_target = [&] {
        Prediction pr;
        for (int k = 0; k < 3; ++k) pr.x[k] = y[k] + t[k] / t[3] * (target - y[3]);
        pr.from = {y[0], y[1], y[2]};
        pr.reach = (target - y[3]) / tuning::max_step;
        pr.sign = half_->sign;
        pr.seed = &p.fx;
        return c_.correct(half_->point(target), pr, x);
      };
      Vec4 yc, tc;
      BranchPoint pc;
      if (!c_.arc_correct(*half_, y, t, ds, yc) || !arc_tangent(yc, t, tc, pc)) {
        // a step past the target may leave the slip range (the braked half ends at slip -1, the locked wheel): the
        // arc point past it does not exist, so the target is met from y
        if (t[3] > 0.0 && y[3] + ds * t[3] >= target && at_target()) return Status::Converged;
        ds *= 0.5;
        if (ds < 1e-12) {
          c_.fail("the continuation in arclength stalled near a steep part of the branch");
          return Status::SolverFailure;
        }
        continue;
      }
      if (tc[3] <= 0.0) {  // the slip turned back between y and yc
        double sigma_fold;
        const Status end = locate_fold(y, t, ds, sigma_fold);
        if (half_->end_slip < target) return end;
        if (arc_to_target(y, t, sigma_fold, target, x) || fold_answers(target, x)) return Status::Converged;
        c_.fail("the correctors failed just before a located fold of the branch");
        return Status::SolverFailure;
      }
      if (yc[3] >= target) {  // passed the target going forward: the corrector in slip from the arc point below
        if (at_target()) return Status::Converged;
        ds *= 0.5;
        continue;
      }
      if (yc[3] > half_->points[half_->count - 1].slip + 1e-6) push(pc);
      y = yc, t = tc, p = pc;
      ds = std::min(2.0 * ds, tuning::max_arc_step);
    }
    c_.fail("the continuation in arclength took too many steps");
    return Status::SolverFailure;
  }

  /// Arclength in (0, hi] from y along t where the end condition `kind` is met, by bisection (an arc point the
  /// corrector cannot reach counts as beyond it: past the condition the state leaves the domain), with the state
  /// there in ye; NaN if it is not crossed by hi.
  double locate_arc_event(const Vec4& y, const Vec4& t, double hi, Status kind, Vec4& ye) noexcept {
    const EndCondition cond = condition_of(kind, {y[0], y[1], y[2]});
    auto inside = [&](double sigma, Vec4& yc) {
      Vec4 tc;
      BranchPoint pc;
      return c_.arc_correct(*half_, y, t, sigma, yc) && arc_tangent(yc, t, tc, pc) &&
             end_value(cond, pc.x, pc.depth, pb_.wheel.radius) >= 0.0;
    };
    Vec4 yc;
    if (inside(hi, yc)) return NAN;
    double lo = 0.0;
    ye = y;
    for (int it = 0; it < 60 && hi - lo > 1e-15 * (1.0 + hi) && !c_.out_of_work(); ++it) {
      const double mid = 0.5 * (lo + hi);
      if (inside(mid, yc)) lo = mid, ye = yc;
      else hi = mid;
    }
    return lo;
  }

  /// The turning point between y (tangent slip component > 0) and the arc point at distance ds (< 0), and its
  /// arclength from y in sigma_fold.
  Status locate_fold(const Vec4& y, const Vec4& t, double ds, double& sigma_fold) noexcept {
    Vec4 best = y;
    sigma_fold = 0.0;
    auto component = [&](double sigma) -> double {
      Vec4 yc, tc;
      BranchPoint pc;
      if (!c_.arc_correct(*half_, y, t, sigma, yc) || !arc_tangent(yc, t, tc, pc)) return NAN;
      if (yc[3] > best[3]) best = yc, sigma_fold = sigma;
      return tc[3];
    };
    // near the turning point slip(sigma) = slip_fold - c (sigma - sigma*)^2: sigma* to 1e-5 ds gives the slip of
    // the fold to c 1e-10 ds^2
    double a = 0.0, b = ds, fa = t[3], fb = component(b);
    if (std::isfinite(fb) && fb < 0.0) {
      illinois([&](double s) { const double v = component(s); return std::isfinite(v) ? v : -1.0; }, a, b,
                       fa, fb, 1e-5 * ds, 30);
    }
    polish_fold(best);
    return end_branch(Status::Fold, best[3], {best[0], best[1], best[2]});
  }

  /// The fold near y = (x, |slip|) exactly, whatever the arc it was bracketed on: Newton on the fold system
  /// F(x, s) = 0, F_x phi = 0, phi0 . phi = 1 (phi the null vector of dF/dx), with the derivatives of F_x phi taken
  /// as central differences of the exact F_x and F_s along phi (d/de F_x(x + e phi) = F_xx phi, by the symmetry of
  /// second derivatives). The slip of the fold then agrees to rounding between calls that bracketed it on
  /// different arcs, so a cold call just past it answers Fold. Keeps y where Newton does not converge nearby.
  void polish_fold(Vec4& y) noexcept {
    using Vec7 = Eigen::Matrix<double, 7, 1>;
    auto jacobians = [&](const Eigen::Vector3d& x, double s, Eigen::Matrix3d& fx, Eigen::Vector3d& fs,
                         Eigen::Vector3d* f) {
      const Linearisation<4> lin = c_.linearise<4>(half_->point(s), {x[0], x[1], x[2]});  // the slip's column
      if (lin.forces.domain != Domain::Inside) return false;
      fx = lin.fx;
      fs = lin.fp.col(0) * half_->dir;
      if (f)
        for (int i = 0; i < 3; ++i) (*f)[i] = lin.forces.residual[i].v;
      return true;
    };
    Eigen::Vector3d x(y[0], y[1], y[2]), f, fs;
    double s = y[3];
    Eigen::Matrix3d fx;
    if (!jacobians(x, s, fx, fs, &f)) return;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(fx, Eigen::ComputeFullV);
    Eigen::Vector3d phi = svd.matrixV().col(2);
    const Eigen::Vector3d l = phi;
    constexpr double h = 1e-6;
    for (int it = 0; it < 8 && !c_.out_of_work(); ++it) {
      Eigen::Matrix3d fx_p, fx_m;
      Eigen::Vector3d fs_p, fs_m;
      if (!jacobians(x + h * phi, s, fx_p, fs_p, nullptr) || !jacobians(x - h * phi, s, fx_m, fs_m, nullptr)) return;
      Eigen::Matrix<double, 7, 7> j = Eigen::Matrix<double, 7, 7>::Zero();
      Vec7 g;
      g << f, fx * phi, l.dot(phi) - 1.0;
      j.block<3, 3>(0, 0) = fx;
      j.block<3, 1>(0, 3) = fs;
      j.block<3, 3>(3, 0) = (fx_p - fx_m) / (2.0 * h);
      j.block<3, 1>(3, 3) = (fs_p - fs_m) / (2.0 * h);
      j.block<3, 3>(3, 4) = fx;
      j.block<1, 3>(6, 4) = l.transpose();
      const Vec7 d = j.fullPivLu().solve(g);
      if (!d.allFinite()) return;
      x -= d.head<3>();
      s -= d[3];
      phi -= d.tail<3>();
      if (!(std::abs(s - y[3]) <= 1e-8) || !((x - Eigen::Vector3d(y[0], y[1], y[2])).cwiseAbs().maxCoeff() <= 1e-3) ||
          !(s >= 0.0 && half_->in_reach(s)) || !jacobians(x, s, fx, fs, &f))
        return;
      if (std::abs(d[3]) <= 1e-15 * (1.0 + s) && f.cwiseAbs().maxCoeff() <= pb_.numerics.tolerance) {
        y = {x[0], x[1], x[2], s};
        return;
      }
    }
  }

  /// Where the correctors cannot reach a target within the fold's rounding of it (the branch is flat in slip
  /// there), the fold's state answers it if it meets the tolerance at the target.
  bool fold_answers(double target, Vec3& x) noexcept {
    if (!(target <= half_->end_slip && target >= half_->end_slip - 1e-9)) return false;
    double f[3];
    const Vec3 xf = half_->end_x();
    if (!c_.evaluate(half_->point(target), xf, f) || !(std::max({std::abs(f[0]), std::abs(f[1]), std::abs(f[2])}) <=
                                      pb_.numerics.tolerance))
      return false;
    x = xf;
    return true;
  }

  /// The state at `target` on the arc from y along t, where y[3] <= target <= slip(hi) and the slip grows along
  /// [0, hi] (before a fold or a located end): regula falsi on slip(sigma) - target, then the corrector in slip.
  bool arc_to_target(const Vec4& y, const Vec4& t, double hi, double target, Vec3& x) noexcept {
    Vec4 best = y;
    auto gap = [&](double sigma) -> double {
      Vec4 yc;
      if (!c_.arc_correct(*half_, y, t, sigma, yc)) return NAN;
      if (std::abs(yc[3] - target) < std::abs(best[3] - target)) best = yc;
      return yc[3] - target;
    };
    const double fa = y[3] - target, fb = gap(hi);
    if (!(fa <= 0.0) || !(fb >= 0.0)) return false;
    if (fa < 0.0 && fb > 0.0)
      illinois([&](double sg) { const double v = gap(sg); return std::isfinite(v) ? v : 1.0; }, 0.0, hi, fa,
                       fb, 1e-15 * (1.0 + hi), 60);
    Prediction pr;
    pr.x = pr.from = {best[0], best[1], best[2]};
    pr.reach = 1e-3;  // the arc point is within rounding of the target: a small correction
    pr.sign = half_->sign;
    return c_.correct(half_->point(target), pr, x);
  }

  /// The state at `slip` by the corrector from the branch point p and its tangent (either side of p).
  bool from_point(const BranchPoint& p, double slip, Vec3& x) noexcept {
    return c_.correct(half_->point(slip), along(p, slip, half_->sign), x);
  }

  Corrector& c_;
  const Problem& pb_;
  Branches& branches_;
  TrackedEnd& tracked_;
  Branch* half_ = &branches_.half[0];
};

}  // namespace detail
}  // namespace terrawheel
