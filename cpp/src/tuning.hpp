// SPDX-License-Identifier: MIT
#pragma once
/// \file tuning.hpp
/// The engine's tuning constants, each with why it has its value (docs/model.md, "The equilibrium branch"). None
/// changes what the model is: they decide how the branch is followed, not where it lies.

namespace terrawheel {
namespace tuning {

/// Largest scaled Newton step of either corrector (KINSOL): the iterates stay near the branch they start on.
inline constexpr double max_newton_step = 0.25;
/// Newton iterations per corrector attempt: a step that needs more is too long for its predictor (halved instead).
inline constexpr int corrector_iterations = 8;
/// The kept Jacobian is updated by Broyden while each iteration divides the residual by 1 / jacobian_reuse or more.
inline constexpr double jacobian_reuse = 0.1;
/// An iterate whose residual, falling by the last factor once more, comes within this many tolerances is expected
/// to converge: its residual comes from the dual-number pass the solution needs anyway.
inline constexpr double expected_convergence = 4.0;
/// Largest correction of a continuation step (in rad and W): beyond it the corrector has jumped to another branch.
inline constexpr double max_correction = 0.05;

/// The first continuation step in slip, and the step after a restart from the branch's first point: small against
/// the slip range, large against the ~1e-3 where the branch from slip 0 bends (slip sinkage ~ slip^c2).
inline constexpr double first_step = 0.02;
/// Largest and smallest continuation steps in slip: a step longer than max_step skips the curvature a tangent
/// predictor needs; below min_step the continuation has stalled.
inline constexpr double max_step = 0.05, min_step = 1e-9;
/// A step that took at most this many Newton iterations doubles the next (up to max_step).
inline constexpr int easy_step_iterations = 5;

/// The warm-start reach: a call within warm_slip_reach in slip and warm_relative_reach of the load and speed of the
/// previous solution starts from it; beyond it the call goes through the branch.
inline constexpr double warm_slip_reach = 0.05, warm_relative_reach = 0.25;

/// The ends are located where Td/W = -1 + margin, depth = R (1 - margin): just inside the model's bounds, where
/// the forces are still defined.
inline constexpr double end_margin = 1e-12;
/// An end condition counts as met at g <= end_met (its scale: 1 for Td/W and theta_f, R for the depth).
inline constexpr double end_met = 1e-13;

/// A fold may be ahead where the branch's tangent exceeds fold_ahead (rad or W per unit slip) and the corrector in
/// slip fails; beyond steep_tangent (0.03 rad or W per 1e-3 in slip) arclength is the better parameter.
inline constexpr double fold_ahead = 1.0, steep_tangent = 30.0;
/// The step in slip below which a failing corrector with a tangent beyond fold_ahead hands over to arclength.
inline constexpr double fold_search_step = 1e-4;
/// Steps in arclength: the first (in the scaled (x, slip) space), the largest, and how many before the
/// continuation past a steep part gives up (the branch near a fold takes some tens).
inline constexpr double first_arc_step = 1e-3, max_arc_step = 0.05;
inline constexpr int max_arc_steps = 400;

/// The homotopy from the rest state: its first and largest steps in h, and the step below which it stalls.
inline constexpr double first_homotopy_step = 0.125, max_homotopy_step = 0.25, min_homotopy_step = 1e-6;

/// A try_solve_motion call moved from the tracked end by at most track_reach of its load and speed (relative) and
/// more than track_band + |predicted move of the end's slip| past the predicted end is answered at once: the first
/// order prediction of the end is good to about track_reach^2 there.
inline constexpr double track_reach = 0.05, track_band = 1e-3;

}  // namespace tuning
}  // namespace terrawheel
