//! A waypoint's candidates: the network's hypotheses, their folds and their limit poses, each
//! with the slot that says where it came from.

use glam::Vec2;

use crate::geometry::{Arm, Fold, DOF};
use crate::solve::{mirrored_about, Start};
use crate::solve::{Solution, Solver};
use crate::task::{Problem, Task};

/// The network's candidates for one problem, with their points, into `out` (`2 × heads`
/// slots): each hypothesis, then each one's mirrored pose, so candidate `c` is head
/// `c % heads`, mirrored when `c ≥ heads`. A mirrored pose's points are its hypothesis's
/// reflected across the base–goal line (`mirrored`'s axis): no second forward kinematics.
/// `hyps` come from `Solver::forward_raw`, which has already refused non-finite outputs.
pub(super) fn candidates_into(arm: &Arm, hyps: &[f32], goal: Vec2, out: &mut [Candidate]) {
    let heads = hyps.len() / DOF;
    debug_assert_eq!(out.len(), 2 * heads);
    let axis = goal.y.atan2(goal.x);
    let u = goal.normalize_or(Vec2::X);
    for h in 0..heads {
        let theta: [f32; DOF] = std::array::from_fn(|j| hyps[h * DOF + j]);
        let points = arm.joint_positions(&theta);
        out[heads + h] = (
            mirrored_about(&theta, axis),
            points.map(|q| 2.0 * q.dot(u) * u - q),
        );
        out[h] = (theta, points);
    }
}

/// A candidate's angles and its points (p1, p2, end effector).
pub(super) type Candidate = ([f32; DOF], [Vec2; DOF]);

/// Both [`Fold`]s of each of a problem's `base` candidates (`candidates_into`'s) into `out`
/// (`2 × base.len()` slots): every inner fold, then every outer fold, so that after the base
/// candidates candidate `c` of the `6 × heads` is [`slot`]'s.
pub(super) fn folds_into(base: &[Candidate], out: &mut [Candidate]) {
    debug_assert_eq!(out.len(), 2 * base.len());
    for (f, fold) in Fold::BOTH.into_iter().enumerate() {
        for (c, (theta, points)) in base.iter().enumerate() {
            out[f * base.len() + c] = fold.apply(theta, points);
        }
    }
}

/// What a candidate's [`slot`] says of it: its head, whether it is the head's mirrored pose,
/// its fold, and whether it is mended, its joints near a limit put at it or turned clear.
pub(super) struct Slot {
    pub(super) head: usize,
    pub(super) mirror: bool,
    pub(super) fold: Option<Fold>,
    pub(super) at_limit: bool,
    pub(super) cleared: bool,
}

/// Candidate `c` of a problem's `2 × heads` ([`candidates_into`]), `6 × heads` (then
/// [`folds_into`]) or `18 × heads` (then each of those [`mended`]: `6 × heads` slots [`limited`],
/// then `6 × heads` turned clear, [`Task::turned_clear`]).
pub(super) fn slot(c: usize, heads: usize) -> Slot {
    let mend = c / (6 * heads);
    let c = c % (6 * heads);
    let base = c % (2 * heads);
    let fold = match c / (2 * heads) {
        0 => None,
        f => Some(Fold::BOTH[f - 1]),
    };
    Slot {
        head: base % heads,
        mirror: base >= heads,
        fold,
        at_limit: mend == 1,
        cleared: mend == 2,
    }
}

/// A candidate with its joints near a limit put at it (where that is one joint, the other two
/// re-closed on `goal`: [`Family::at_limits_on`](crate::geometry::Family::at_limits_on)), and its points; `None` where no joint is near one, or the task has
/// no limits.
pub(super) fn limited(
    task: &Task,
    arm: &Arm,
    (theta, _): &Candidate,
    goal: Vec2,
) -> Option<Candidate> {
    let max = task.joint_limit()?;
    let theta = arm.family().at_limits_on(theta, max, goal)?;
    Some((theta, arm.joint_positions(&theta)))
}

/// How [`mended`] mended a candidate.
#[derive(Clone, Copy)]
pub(super) enum Mend {
    /// Its joints near a limit put at it ([`limited`]).
    AtLimit,
    /// Its base turned until its first joint is out of an obstacle ([`Task::turned_clear`]).
    Cleared,
}

impl Mend {
    /// The [`slot`] of base or fold candidate `c` (below `6 × heads`) mended this way.
    pub(super) fn slot(self, c: usize, heads: usize) -> usize {
        match self {
            Mend::AtLimit => 6 * heads + c,
            Mend::Cleared => 12 * heads + c,
        }
    }
}

/// A candidate mended where the network's margins and misses leave it just infeasible: its
/// joints near a limit put at it ([`limited`]), or else, where its first joint is inside an
/// obstacle, its base turned until that joint is out ([`Task::turned_clear`]); `None` where
/// neither applies.
pub(super) fn mended(
    task: &Task,
    arm: &Arm,
    cand: &Candidate,
    problem: &Problem,
) -> Option<(Candidate, Mend)> {
    if let Some(at) = limited(task, arm, cand, problem.goal) {
        return Some((at, Mend::AtLimit));
    }
    let theta = task.turned_clear(arm, &cand.0, problem)?;
    Some(((theta, arm.joint_positions(&theta)), Mend::Cleared))
}

/// A [`Solution`] of the network alone's candidate `c` ([`slot`]) at `theta`, its head
/// re-aimed at `aim` if that is set.
pub(super) fn candidate_solution(
    solver: &Solver,
    problem: &Problem,
    theta: [f32; DOF],
    c: usize,
    aim: Option<Vec2>,
) -> Solution {
    let slot = slot(c, solver.model().meta.architecture.heads);
    Solution {
        mirror: slot.mirror,
        fold: slot.fold,
        aim,
        at_limit: solver.task().joint_limit().filter(|_| slot.at_limit),
        cleared: slot.cleared,
        ..solver.solution(theta, problem, slot.head)
    }
}

/// Candidate `c` of `candidates_into`'s order as a refinement start: hypothesis `c % heads`,
/// its mirror when `c ≥ heads`.
pub(super) fn start_of(c: usize, heads: usize) -> Start {
    if c >= heads {
        Start::Mirror(c % heads)
    } else {
        Start::Hypothesis(c)
    }
}
