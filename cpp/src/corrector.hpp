// SPDX-License-Identifier: MIT
#pragma once
/// \file corrector.hpp
/// The correctors of the continuation: Newton's method (KINSOL) on F(x) = 0 at one operating point, and on
/// F(x, slip) = 0 with the arclength constraint near a fold; their residuals and exact dual-number Jacobians, the
/// work bound of a call, and the linearisation kept for the rest of the call. A Corrector is the user data of its
/// own KINSOL callbacks.

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

#include "branch.hpp"
#include "kinsol.hpp"
#include "linearisation.hpp"
#include "terrawheel/detail/dual.hpp"
#include "terrawheel/forces.hpp"
#include "terrawheel/solver.hpp"
#include "tuning.hpp"

namespace terrawheel {
namespace detail {

using Vec4 = std::array<double, 4>;

/// Where a corrector in slip starts: the predicted state and what bounds its correction.
struct Prediction {
  Vec3 x{};                ///< the predicted state, the first iterate
  Vec3 from{};             ///< the accepted state it was predicted from
  double reach = INFINITY; ///< the step as a fraction of the largest (INFINITY: the correction is unbounded)
  double sign = 0.0;       ///< det(dF/dx) of the branch (0: either sign)
  const Eigen::Matrix3d* seed = nullptr;  ///< dF/dx at `from`, the first Jacobian (nullptr: evaluated at x)
  /// The tangent's prediction where x is a cubic's (predict()): the step that bounds the correction is then its,
  /// so that a cubic's curvature does not widen the bound. nullptr: x is the tangent's.
  const Vec3* tangent = nullptr;
  int iterations = tuning::corrector_iterations;
  /// x is expected to meet the tolerance (the previous warm start met it at its prediction): its residuals come from
  /// the dual-number pass, which the solution needs anyway (see residual3), not from one in doubles as well.
  bool expect_converged = false;
};

/// The tangent's prediction at |slip| = sigma from the branch point p, bounded by the step's reach.
inline Prediction along(const BranchPoint& p, double sigma, double sign) noexcept {
  Prediction pr;
  for (int k = 0; k < 3; ++k) pr.x[k] = p.x[k] + p.dx[k] * (sigma - p.slip);
  pr.from = p.x;
  pr.reach = std::abs(sigma - p.slip) / tuning::max_step;
  pr.sign = sign;
  pr.seed = &p.fx;
  return pr;
}

class Corrector {
 public:
  /// The correctors of `problem` (kept by reference: it outlives the Corrector).
  Corrector(const Problem& problem, const QuadratureRule& rule)
      : pb_(problem), rule_(rule),
        newton_(3, &Corrector::residual3, &Corrector::jacobian3, this, problem.numerics.tolerance,
                tuning::max_newton_step),
        arclength_(4, &Corrector::residual4, &Corrector::jacobian4, this, problem.numerics.tolerance,
                   tuning::max_newton_step) {}
  Corrector(const Corrector&) = delete;
  Corrector& operator=(const Corrector&) = delete;

  /// The work of one call.
  struct Work {
    int evaluations = 0, iterations = 0, flag = 0;
    double cost = 0.0;  ///< against numerics.max_evaluations (see count())
    const char* reason = "";
  };

  const Problem& problem() const noexcept { return pb_; }
  const QuadratureRule& rule() const noexcept { return rule_; }

  /// Starts a call: no work done, no linearisation kept, the full one at solutions.
  void begin_call() noexcept {
    work_ = Work{};
    kept4_.valid = kept6_.valid = false;
    slip_only_ = false;
  }
  /// Whether the solutions of correct() are linearised in the slip alone (Linearisation<4>: a warm start along a
  /// sweep at fixed load and speed) or in the whole operating point (Linearisation<6>, the default).
  void linearise_slip_only(bool on) noexcept { slip_only_ = on; }
  bool slip_only() const noexcept { return slip_only_; }
  const Work& work() const noexcept { return work_; }
  /// Why the call fails, where the continuation gives up (a static string).
  void fail(const char* reason) noexcept { work_.reason = reason; }

  bool out_of_work() const noexcept { return work_.cost >= pb_.numerics.max_evaluations; }
  /// One evaluation of the residuals: a dual-number pass costs 1 of the work bound, one in doubles a third.
  void count(bool dual) noexcept {
    ++work_.evaluations;
    work_.cost += dual ? 1.0 : 1.0 / 3.0;
  }

  /// Residuals at (op, x), x = (theta_f, theta_r, Td/W), in doubles. False outside the physical domain.
  bool evaluate(const OperatingPoint& op, const Vec3& x, double* f) noexcept {
    ws_.op = op;
    return evaluate3(x.data(), f);
  }

  /// linearise<N> at (op, x), counted.
  template <int N>
  Linearisation<N> linearise(const OperatingPoint& op, const Vec3& x) noexcept {
    count(true);
    return detail::linearise<N>(pb_, rule_, op, x);
  }
  /// linearise<N> (N = 4 or 6) at (op, x), kept for the rest of the call: correct() checks the solution with it,
  /// and the branch point or the Result at that solution is made from it.
  template <int N = 6>
  const Linearisation<N>& linearised(const OperatingPoint& op, const Vec3& x) noexcept {
    Kept<N>& k = kept<N>();
    if (!k.at(op, x)) {
      k.lin = linearise<N>(op, x);
      k.op = op, k.x = x, k.valid = true;
    }
    return k.lin;
  }
  /// linearised<N>(op, x) is kept.
  template <int N>
  bool is_linearised(const OperatingPoint& op, const Vec3& x) noexcept {
    return kept<N>().at(op, x);
  }

  /// KINSOL from the prediction at op. Accepts the solution only on the branch it was predicted from: inside the
  /// domain with theta_f above min_entry_angle, no farther from the prediction than half the predicted step or
  /// max_correction (reach / 1)^min(c2, 1) (near slip 0 the slip sinkage grows as slip^c2, faster than any tangent
  /// when c2 < 1), and with det(dF/dx) of the branch's sign (it changes sign at a fold: beyond it lies the other
  /// half of the fold).
  bool correct(const OperatingPoint& op, const Prediction& pr, Vec3& x) noexcept {
    // the kept Jacobian first; where that fails (near a fold it may converge too slowly, or elsewhere), exact
    // Newton from the same predictor; not where the kept Jacobian met a root far beyond the distance bound (a step
    // too long for its predictor, e.g. the first from slip 0: Newton meets the same root; a shorter step is next)
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (attempt > 0 && out_of_work()) return false;
      switch (correct_once(op, pr, x, attempt > 0)) {
        case Correction::Accepted: return true;
        case Correction::FarBeyond: return false;
        case Correction::Rejected: break;
      }
    }
    return false;
  }

  /// The arclength corrector on the half `half`: from y0 = (x, |slip|) along t0 by ds.
  bool arc_correct(const Branch& half, const Vec4& y0, const Vec4& t0, double ds, Vec4& y) noexcept {
    ws_.half = &half;
    ws_.y0 = y0;
    ws_.tangent = t0;
    ws_.ds = ds;
    ws_.has_jacobian4 = false;
    double* u = arclength_.u();
    for (int k = 0; k < 4; ++k) u[k] = y0[k] + ds * t0[k];
    work_.flag = arclength_.solve(tuning::corrector_iterations, work_.iterations);
    if (work_.flag < 0) return false;
    for (int k = 0; k < 4; ++k) y[k] = u[k];
    return y[0] >= min_entry_angle;
  }

 private:
  using Dual3 = Dual<3>;

  /// State of the correctors (what the KINSOL callbacks read and write).
  struct Workspace {
    OperatingPoint op{};                  ///< the operating point of the 3-unknown corrector
    Domain domain = Domain::Inside;       ///< of the last evaluation
    bool exact = false;                   ///< a fresh Jacobian at every iteration
    bool has_jacobian = false;            ///< jacobian is the corrector's (seeded or evaluated)
    bool last_expected = false;           ///< the next iterate is expected to converge (see residual3)
    bool dual_tried = false;              ///< an iterate of this corrector was evaluated by linearised()
    Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();
    double last_norm = INFINITY;          ///< max-norm of the residual at the previous iteration (inf: none)
    Eigen::Vector3d last_u = Eigen::Vector3d::Zero(), last_f = Eigen::Vector3d::Zero();  ///< that iterate
    const Branch* half = nullptr;         ///< the half of the arclength corrector
    Vec4 y0{}, tangent{};                 ///< the arclength constraint
    double ds = 0.0;
    bool has_jacobian4 = false;
    Vec4 jacobian4_at{};
    Eigen::Matrix4d jacobian4 = Eigen::Matrix4d::Zero();
  };

  /// Rejected: no root, or one off the branch; FarBeyond: a root at more than twice the distance bound.
  enum class Correction { Accepted, Rejected, FarBeyond };
  Correction correct_once(const OperatingPoint& op, const Prediction& pr, Vec3& x, bool exact) noexcept {
    ws_.op = op;
    ws_.exact = exact;
    const Eigen::Matrix3d* seed = exact ? nullptr : pr.seed;
    ws_.has_jacobian = seed;
    if (seed) ws_.jacobian = *seed;
    ws_.last_norm = INFINITY;
    ws_.last_expected = pr.expect_converged;
    ws_.dual_tried = false;
    double* u = newton_.u();
    std::copy(pr.x.begin(), pr.x.end(), u);
    work_.flag = newton_.solve(pr.iterations, work_.iterations);
    // the line search finds no decrease where the residual is already within tolerance but not 100 times below
    // it (KINSOL's test of a first guess): converged, as at a state solved before
    double f[3];
    if (work_.flag == KIN_LINESEARCH_NONCONV && !out_of_work() && evaluate3(u, f) &&
        std::max({std::abs(f[0]), std::abs(f[1]), std::abs(f[2])}) <= pb_.numerics.tolerance)
      work_.flag = KIN_SUCCESS;
    if (work_.flag < 0) return Correction::Rejected;
    std::copy(u, u + 3, x.begin());
    if (!(x[0] >= min_entry_angle)) return Correction::Rejected;
    const Vec3& xt = pr.tangent ? *pr.tangent : pr.x;
    double step = 0.0, change = 0.0;
    for (int k = 0; k < 3; ++k) {
      step = std::max(step, std::abs(xt[k] - pr.from[k]));
      change = std::max(change, std::abs(x[k] - pr.x[k]));
    }
    // the bound on the correction scales with the step as the branch near slip 0 does (slip^c2)
    const double floor =
        tuning::max_correction * std::pow(std::min(pr.reach, 1.0), std::min(pb_.terrain.c2, 1.0));
    const double bound = std::max({floor, 0.5 * step, 1e-9});
    if (std::isfinite(pr.reach) && !(change <= bound))
      return change > 2.0 * bound ? Correction::FarBeyond : Correction::Rejected;
    const auto accept = [&](const auto& lin) {
      if (lin.forces.domain != Domain::Inside || !(std::abs(lin.forces.ed.v) < pb_.wheel.radius))
        return Correction::Rejected;
      return pr.sign == 0.0 || lin.fx.determinant() * pr.sign > 0.0 ? Correction::Accepted : Correction::Rejected;
    };
    return slip_only_ ? accept(linearised<4>(op, x)) : accept(linearised<6>(op, x));
  }

  /// Residuals at x = (theta_f, theta_r, Td/W) and ws_.op, in doubles. False outside the physical domain.
  bool evaluate3(const double* x, double* f) noexcept {
    count(false);
    const ContactForces r = evaluate_forces<double, double>(pb_.wheel, ws_.op, pb_.terrain, pb_.options, rule_, x[0],
                                                            x[1], x[2] * ws_.op.load);
    ws_.domain = r.domain;
    if (r.domain != Domain::Inside) return false;
    for (int i = 0; i < 3; ++i) f[i] = r.residual[i];
    return true;
  }

  /// dF/dx at x in one Dual<3> pass (the same residual values as evaluate3). False outside the domain.
  bool jacobian_at(const double* x) noexcept {
    count(true);
    const BasicContactForces<Dual3> r = evaluate_forces<Dual3, double>(
        pb_.wheel, ws_.op, pb_.terrain, pb_.options, rule_, Dual3::variable(x[0], 0), Dual3::variable(x[1], 1),
        Dual3::variable(x[2], 2) * ws_.op.load);
    if (r.domain != Domain::Inside) return false;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) ws_.jacobian(i, j) = r.residual[i].g[j];
    ws_.has_jacobian = true;
    return true;
  }

  /// A linearisation kept within a call, with where it was made.
  template <int N>
  struct Kept {
    Linearisation<N> lin;
    OperatingPoint op{};
    Vec3 x{};
    bool valid = false;
    bool at(const OperatingPoint& o, const Vec3& y) const noexcept {
      // slip -0.0 is not +0.0: the braked side's one-sided derivatives (speed_ratios)
      return valid && x == y && op.slip == o.slip && braking(op.slip) == braking(o.slip) && op.load == o.load &&
             op.speed == o.speed;
    }
  };
  template <int N>
  Kept<N>& kept() noexcept {
    static_assert(N == 4 || N == 6, "a kept linearisation is in the slip (4) or the operating point (6)");
    if constexpr (N == 4) return kept4_;
    else return kept6_;
  }
  /// dF/dx of a linearisation kept at (op, x), or nullptr.
  const Eigen::Matrix3d* kept_fx(const OperatingPoint& op, const Vec3& x) noexcept {
    return kept6_.at(op, x) ? &kept6_.lin.fx : kept4_.at(op, x) ? &kept4_.lin.fx : nullptr;
  }

  /// Where the next iterate is predicted to converge, its residuals come from linearised(): that pass gives the
  /// same values as evaluate3 and the linearisation the solution needs anyway, so a converged corrector ends with
  /// no evaluation in doubles that the dual-number pass repeats.
  static int residual3(N_Vector u, N_Vector fu, void* self_ptr) {
    auto* self = static_cast<Corrector*>(self_ptr);
    if (self->out_of_work()) return -1;  // unrecoverable: the work bound of this call is reached
    const double* x = N_VGetArrayPointer(u);
    double* f = N_VGetArrayPointer(fu);
    if (!self->ws_.last_expected) return self->evaluate3(x, f) ? 0 : 1;  // 1: KINSOL shortens the step
    self->ws_.dual_tried = true;
    const auto values = [&](const auto& lin) {
      self->ws_.domain = lin.forces.domain;
      if (lin.forces.domain != Domain::Inside) return 1;
      for (int i = 0; i < 3; ++i) f[i] = lin.forces.residual[i].v;
      return 0;
    };
    const Vec3 at{x[0], x[1], x[2]};
    return self->slip_only_ ? values(self->linearised<4>(self->ws_.op, at))
                            : values(self->linearised<6>(self->ws_.op, at));
  }

  /// KINSOL asks at every iteration (KINSetMaxSetupCalls 1). The corrector's Jacobian, seeded with dF/dx at the
  /// state it predicts from, is kept with Broyden's update by the last step while each iteration divides the
  /// residual by 1 / jacobian_reuse or more, and evaluated afresh at the iterate otherwise: Newton's convergence
  /// at the cost of residuals in doubles.
  static int jacobian3(N_Vector u_vec, N_Vector fu, SUNMatrix jac, void* self_ptr, N_Vector, N_Vector) {
    auto* self = static_cast<Corrector*>(self_ptr);
    Workspace& ws = self->ws_;
    const Eigen::Map<const Eigen::Vector3d> u(N_VGetArrayPointer(u_vec)), f(N_VGetArrayPointer(fu));
    const double norm = f.cwiseAbs().maxCoeff();
    if (const Eigen::Matrix3d* fx = self->kept_fx(ws.op, {u[0], u[1], u[2]})) {
      ws.jacobian = *fx;  // this iterate was evaluated by linearised(): its exact dF/dx
      ws.has_jacobian = true;
    } else if (!ws.exact && ws.has_jacobian && norm <= tuning::jacobian_reuse * ws.last_norm) {
      const Eigen::Vector3d s = u - ws.last_u;
      const double ss = s.squaredNorm();
      if (ss > 0.0 && ws.last_norm < INFINITY) ws.jacobian += (f - ws.last_f - ws.jacobian * s) * (s.transpose() / ss);
    } else if (!self->jacobian_at(u.data())) {
      return 1;
    }
    // the next iterate is expected to converge if the residual falling by the same factor again (linear
    // convergence, the least the kept Jacobian gives) brings it near the tolerance: Broyden's update does better
    // (once per corrector: where the residuals stall at their rounding floor every iteration would be predicted so)
    ws.last_expected = !ws.dual_tried && ws.last_norm < INFINITY &&
                       norm * (norm / ws.last_norm) <= tuning::expected_convergence * self->pb_.numerics.tolerance;
    ws.last_norm = norm;
    ws.last_u = u;
    ws.last_f = f;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) SM_ELEMENT_D(jac, i, j) = ws.jacobian(i, j);
    return 0;
  }

  /// Residuals of the arclength corrector: F(x, slip) = 0 and t . (y - y0) = ds, y = (x, |slip|).
  bool evaluate4(const double* y, double* f) noexcept {
    const Branch& half = *ws_.half;
    if (!(y[3] >= 0.0 && half.in_reach(y[3]))) return false;
    const Linearisation<4> lin = linearise<4>(half.point(y[3]), {y[0], y[1], y[2]});  // the slip's column alone
    if (lin.forces.domain != Domain::Inside) return false;
    double c = -ws_.ds;
    for (int k = 0; k < 4; ++k) c += ws_.tangent[k] * (y[k] - ws_.y0[k]);
    for (int i = 0; i < 3; ++i) {
      if (f) f[i] = lin.forces.residual[i].v;
      for (int j = 0; j < 3; ++j) ws_.jacobian4(i, j) = lin.fx(i, j);
      ws_.jacobian4(i, 3) = lin.fp(i, 0) * half.dir;
    }
    if (f) f[3] = c;
    for (int k = 0; k < 4; ++k) ws_.jacobian4(3, k) = ws_.tangent[k], ws_.jacobian4_at[k] = y[k];
    ws_.has_jacobian4 = true;
    return true;
  }

  static int residual4(N_Vector u, N_Vector fu, void* self_ptr) {
    auto* self = static_cast<Corrector*>(self_ptr);
    if (self->out_of_work()) return -1;
    return self->evaluate4(N_VGetArrayPointer(u), N_VGetArrayPointer(fu)) ? 0 : 1;
  }

  static int jacobian4(N_Vector u, N_Vector, SUNMatrix jac, void* self_ptr, N_Vector, N_Vector) {
    auto* self = static_cast<Corrector*>(self_ptr);
    const double* y = N_VGetArrayPointer(u);
    const bool cached = self->ws_.has_jacobian4 && std::equal(y, y + 4, self->ws_.jacobian4_at.begin());
    if (!cached && !self->evaluate4(y, nullptr)) return 1;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) SM_ELEMENT_D(jac, i, j) = self->ws_.jacobian4(i, j);
    return 0;
  }

  const Problem& pb_;
  const QuadratureRule& rule_;
  Kinsol newton_;     // 3 unknowns: the corrector in slip
  Kinsol arclength_;  // 4 unknowns: the corrector in arclength near a fold
  Workspace ws_;
  Work work_;
  Kept<4> kept4_;  // linearised(): valid within one call
  Kept<6> kept6_;
  bool slip_only_ = false;
};

}  // namespace detail
}  // namespace terrawheel
