//! [`Solution`]: one solved goal and its facts as typed-array getters.

use wasm_bindgen::prelude::*;

use crate::geometry::CollisionModel;
use crate::geometry::DOF;
use crate::solve;
use crate::solve::Solution as CoreSolution;
use crate::solve::Start;
use crate::task::{Problem, Task};

/// A solved goal: angles, joint points, error and violated constraints.
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct Solution {
    pub(super) inner: CoreSolution,
    /// Bit `k` set where a checked point is inside obstacle `k` of the problem (static first).
    pub(super) hits: u8,
    /// Obstacles of the problem (at most `MAX_OBSTACLES`).
    pub(super) obstacles: u8,
    /// Bit `DOF·k + j` set where link `j` overlaps circle `k` of the problem's obstacles and
    /// then the task's scene (the whole-arm check, whatever the model).
    pub(super) crossings: u128,
    /// Circles checked: the problem's obstacles and the task's scene.
    pub(super) circles: u8,
    /// After `solveNear` or `solveDrag`, the [`joint_change`](crate::joint_change) from the
    /// previous pose.
    pub(super) change: Option<f32>,
    /// After a `solveNear` that jumped (or a `solveDrag` that swings), the [`solve::nearest_pose`]
    /// witness: `Some(None)` where no
    /// pose of the arm is feasible at the goal, else the nearest one's change.
    pub(super) witness: Option<Option<f32>>,
    /// How far the goal the network was asked ([`CoreSolution::aim`]) is from the problem's.
    pub(super) aim_offset: Option<f32>,
    /// After a `solveDrag` that swings, the change still to go to the answer it swings to.
    pub(super) swing: Option<f32>,
}

impl Solution {
    /// A core solution with, per obstacle of `problem`, whether a checked point is inside it,
    /// and per circle (obstacles, then `task`'s scene) which links overlap it.
    pub(super) fn new(inner: CoreSolution, task: &Task, problem: &Problem) -> Self {
        let hits = problem
            .obstacles
            .iter()
            .enumerate()
            .filter(|(_, o)| inner.points.iter().any(|&p| o.circle.contains(p)))
            .fold(0u8, |bits, (k, _)| bits | (1 << k));
        let mut crossings = 0u128;
        let mut circles = 0u8;
        for (k, circle) in task.circles(problem).enumerate() {
            let links = CollisionModel::Arm.clearances(&inner.points, task.link_radius, circle);
            for (j, c) in links.into_iter().enumerate() {
                if c < 0.0 {
                    crossings |= 1 << (DOF * k + j);
                }
            }
            circles += 1;
        }
        Self {
            inner,
            hits,
            obstacles: problem.obstacles.len() as u8,
            crossings,
            circles,
            change: None,
            witness: None,
            swing: None,
            aim_offset: inner.aim.map(|aim| (aim - problem.goal).length()),
        }
    }
}

#[wasm_bindgen]
impl Solution {
    /// Relative joint angles θ0, θ1, θ2 (radians).
    #[wasm_bindgen(getter)]
    pub fn theta(&self) -> Vec<f32> {
        self.inner.theta.to_vec()
    }

    /// p1, p2 and the end effector as `x, y` pairs (metres).
    #[wasm_bindgen(getter)]
    pub fn points(&self) -> Vec<f32> {
        self.inner.points.iter().flat_map(|p| [p.x, p.y]).collect()
    }

    /// Euclidean end-effector error (metres).
    #[wasm_bindgen(getter)]
    pub fn error(&self) -> f32 {
        self.inner.outcome.error_m
    }

    /// 1 where joint `j` is past its limit, else 0.
    #[wasm_bindgen(getter, js_name = jointLimit)]
    pub fn joint_limit(&self) -> Vec<u8> {
        self.inner
            .outcome
            .violations
            .joint_limit
            .map(u8::from)
            .to_vec()
    }

    /// 1 where part `j` checked by the task's collision model (point p1, p2, end effector
    /// under `"joints"`; link j + 1 under `"arm"`) overlaps an obstacle, else 0.
    #[wasm_bindgen(getter)]
    pub fn collision(&self) -> Vec<u8> {
        self.inner
            .outcome
            .violations
            .collision
            .map(u8::from)
            .to_vec()
    }

    /// 1 where checked point `j` (p1, p2, end effector) is inside an obstacle, else 0 (the
    /// paper's check, whatever the model).
    #[wasm_bindgen(getter, js_name = pointCollision)]
    pub fn point_collision(&self) -> Vec<u8> {
        self.inner
            .outcome
            .violations
            .point_collision
            .map(u8::from)
            .to_vec()
    }

    /// 1 where link `j` (0: base→p1, 1: p1→p2, 2: p2→end effector) overlaps an obstacle,
    /// else 0 (the whole-arm check, whatever the model).
    #[wasm_bindgen(getter, js_name = linkCollision)]
    pub fn link_collision(&self) -> Vec<u8> {
        self.inner
            .outcome
            .violations
            .link_collision
            .map(u8::from)
            .to_vec()
    }

    /// Which link crosses which obstacle: `circles × 3` flags, row `k` for circle `k` in the
    /// order static obstacles, dynamic obstacles (as passed), then the task's `scene`; column
    /// `j` for link `j`. 1 where the link (with the task's link radius) overlaps the circle.
    #[wasm_bindgen(getter)]
    pub fn crossings(&self) -> Vec<u8> {
        (0..DOF * usize::from(self.circles))
            .map(|b| ((self.crossings >> b) & 1) as u8)
            .collect()
    }

    /// Per obstacle of the problem (static ones first, then the dynamic ones as passed): 1 where
    /// a checked point (p1, p2, end effector) is inside it, else 0.
    #[wasm_bindgen(getter, js_name = obstacleHits)]
    pub fn obstacle_hits(&self) -> Vec<u8> {
        (0..self.obstacles).map(|k| (self.hits >> k) & 1).collect()
    }

    /// Whether no constraint of the task's own model is violated (limits, and collisions as
    /// its model checks them: a joints-only model can be "feasible" with a link through an
    /// obstacle, see `wholeArmFree`) and the error is finite (never true otherwise).
    #[wasm_bindgen(getter)]
    pub fn feasible(&self) -> bool {
        self.inner.outcome.violations.none() && self.inner.outcome.error_m.is_finite()
    }

    /// Whether no link overlaps any obstacle.
    #[wasm_bindgen(getter, js_name = wholeArmFree)]
    pub fn whole_arm_free(&self) -> bool {
        !self.inner.outcome.violations.any_link_collision()
    }

    /// Which of the network's hypotheses it chose (0-based, below `hypotheses`); after
    /// `solveRefined` too, where `start` says what the refinement started from.
    #[wasm_bindgen(getter)]
    pub fn head(&self) -> usize {
        self.inner.head
    }

    /// How many hypotheses the network proposes per goal.
    #[wasm_bindgen(getter)]
    pub fn hypotheses(&self) -> usize {
        self.inner.hypotheses
    }

    /// How the answer was picked: `best` (the lowest error + violation score: `solve`,
    /// `solveRefined`, and `solveNear` when nothing is feasible), `nearest` (`solveNear`: the
    /// feasible candidate nearest the previous pose), `swing` (`solveDrag` on its way to
    /// another branch), `path` or `given` (`pose`).
    #[wasm_bindgen(getter)]
    pub fn pick(&self) -> String {
        self.inner.pick.name().to_owned()
    }

    /// After `solveNear` or `solveDrag`, how far the answer moved from the previous pose: the
    /// largest change of any joint (radians, each the short way round); above `jumpRad` the arm
    /// jumped, because no feasible candidate was nearer (with `pick` `best`, none was feasible).
    /// `undefined` after the other solves.
    #[wasm_bindgen(getter)]
    pub fn change(&self) -> Option<f32> {
        self.change
    }

    /// After `solveDrag`, while the arm swings to another branch (`pick` `swing`), the change
    /// (radians, like `change`) still to go to the answer it swings to; `undefined` otherwise.
    #[wasm_bindgen(getter)]
    pub fn swing(&self) -> Option<f32> {
        self.swing
    }

    /// After `solveNear` or `solveDrag`, whether `change` is above `jumpRad` (the arm jumped);
    /// `false` after the other solves.
    #[wasm_bindgen(getter)]
    pub fn jumped(&self) -> bool {
        self.change.is_some_and(|c| c > solve::JUMP_RAD)
    }

    /// After a `solveNear` that jumped or a `solveDrag` that swings, how far (radians, like
    /// `change`) the feasible pose of the arm nearest the previous one is, among all that put
    /// the hand exactly on the goal (the core's `nearest_pose`, a scan of the goal's whole
    /// solution family, not the network's); `undefined` where the arm did not jump or swing, or
    /// where no pose is feasible at all.
    #[wasm_bindgen(getter, js_name = nearestPoseChange)]
    pub fn nearest_pose_change(&self) -> Option<f32> {
        self.witness.flatten()
    }

    /// After a `solveNear` that jumped or a `solveDrag` that swings, whether the jump was the
    /// goal's, not the network's: no feasible pose of the arm is within `jumpRad` of the previous
    /// one (the branch it was on ends here, at a joint limit or an obstacle), so any choice made
    /// frame by frame jumps. `false` where some pose was within it (the network had no
    /// hypothesis there), `undefined` where the arm did not jump or swing.
    #[wasm_bindgen(getter, js_name = branchEnded)]
    pub fn branch_ended(&self) -> Option<bool> {
        self.witness.map(|w| w.is_none_or(|d| d > solve::JUMP_RAD))
    }

    /// Whether the network alone's answer is hypothesis `head`'s mirrored pose (the arm
    /// reflected across the base–goal line), not the hypothesis itself; a refined answer says
    /// where it started in `start`.
    #[wasm_bindgen(getter)]
    pub fn mirror(&self) -> bool {
        self.inner.mirror
    }

    /// Whether the network alone's answer is that pose (hypothesis `head`'s, mirrored when
    /// `mirror`) with two links folded the other way across the line between their ends, the
    /// end effector where it was: `inner` (links 1 and 2) or `outer` (links 2 and 3);
    /// `undefined` for the pose itself. `solveNear` tries these only where no other candidate
    /// is within a jump of the last pose.
    #[wasm_bindgen(getter)]
    pub fn fold(&self) -> Option<String> {
        self.inner.fold.map(|f| f.name().to_owned())
    }

    /// How far from the goal the network was asked for this answer's hypothesis (metres): the
    /// goal moved against the head's miss, a second pass `solveNear` and `solvePath` make
    /// without refinement where the heads they follow miss; `undefined` when the network was
    /// asked for the goal itself.
    #[wasm_bindgen(getter, js_name = aimOffset)]
    pub fn aim_offset(&self) -> Option<f32> {
        self.aim_offset
    }

    /// Whether the network alone's answer is that pose (hypothesis `head`'s, mirrored, folded,
    /// asked again) with its joints within 0.04 rad of a joint limit put at it, and where that
    /// is one joint the other two re-closed on the goal: the network keeps its joints a margin
    /// inside their limits, so at the edge of the workspace they leave it misses by a few cm.
    /// `solveNear` and `solvePath` try these without refinement where the other candidates miss
    /// or jump.
    #[wasm_bindgen(getter, js_name = atLimit)]
    pub fn at_limit(&self) -> bool {
        self.inner.at_limit.is_some()
    }

    /// Whether the network alone's answer is that pose (hypothesis `head`'s, mirrored, folded,
    /// asked again) with its base turned until its first joint is out of the obstacle it was
    /// in, and the other two joints re-closed on the goal. `solveNear` and `solvePath` try
    /// these without refinement where the other candidates miss or jump.
    #[wasm_bindgen(getter)]
    pub fn cleared(&self) -> bool {
        self.inner.cleared
    }

    /// After `solveRefined`, the start refinement succeeded from, readable and 1-based
    /// (`hypothesis 2`, `mirror of hypothesis 2`, `restart 3`); `undefined` after `solve`.
    #[wasm_bindgen(getter)]
    pub fn start(&self) -> Option<String> {
        self.inner.start.map(|s| s.to_string())
    }

    /// The kind of `start`: `hypothesis`, `mirror` or `restart`; `undefined` after `solve`.
    #[wasm_bindgen(getter, js_name = startKind)]
    pub fn start_kind(&self) -> Option<String> {
        self.inner.start.map(|s| s.kind().to_owned())
    }

    /// The 0-based index of `start` within its kind (a hypothesis, or a restart's number).
    #[wasm_bindgen(getter, js_name = startIndex)]
    pub fn start_index(&self) -> Option<usize> {
        self.inner.start.map(Start::index)
    }
}
