//! What a candidate pose costs where several compete: the path programme's node cost and the
//! reach below which a pose counts as on its goal.

use crate::task::Scored;

/// Without refinement, a candidate counts as feasible within this end-effector error (metres).
pub const REACH_M: f32 = 0.01;

/// Cost of an infeasible candidate, against a jump's (`JUMP_COST` in path.rs): a path takes
/// up to a hundred infeasible waypoints to avoid one jump. Tuned on path-bench
/// (docs/book/src/lab-continuity.md, "INFEASIBLE_COST").
const INFEASIBLE_COST: f32 = 10.0;
/// Radians of joint motion a metre of selection score is worth (1 cm ≈ 0.1 rad).
pub(crate) const SCORE_WEIGHT: f32 = 10.0;

/// A candidate's cost in the programme, from its score and whether it succeeds within
/// `reach_m`.
pub(crate) fn node_cost(scored: Scored, reach_m: f32) -> f32 {
    SCORE_WEIGHT * scored.score
        + if scored.success(reach_m) {
            0.0
        } else {
            INFEASIBLE_COST
        }
}
