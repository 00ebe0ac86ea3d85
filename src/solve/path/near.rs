//! One goal at a time with the previous pose in mind: [`solve_near`] and [`solve_drag`].

use glam::Vec2;

use crate::error::{finite, Result};
use crate::geometry::{joint_change, wrap_angle, DOF};
use crate::solve::{refine, RefineOptions, Start};
use crate::solve::{Pick, Solution, Solver};
use crate::task::encode;
use crate::task::scored_at;
use crate::task::{Problem, Task};

use crate::solve::REACH_M;

use super::candidates::{
    candidate_solution, candidates_into, folds_into, mended, slot, start_of, Candidate,
};
use super::step::{JUMP_RAD, SWING_RAD};

/// Solves `problem` preferring the pose nearest to `previous` (radians).
///
/// Among the network's feasible hypotheses and their mirrored poses (feasible: error below
/// [`REACH_M`], or the refinement tolerance when refining, and no violation) it takes the one
/// with the smallest [`joint_change`] from `previous`; with `refine`, every candidate and
/// `previous` itself are refined first and the feasible results compete the same way. Only when
/// nothing is feasible does it fall back to the best score ([`Solver::solve`] or
/// [`Solver::solve_refined`]). Without `refine`, where no feasible candidate is within
/// [`JUMP_RAD`] of `previous`, their [`Fold`](crate::geometry::Fold)s compete too, then those poses mended (their joints
/// near a limit put at it, [`Family::at_limits_on`](crate::geometry::Family::at_limits_on), or else turned out of an obstacle,
/// [`Task::turned_clear`]), then re-aimed heads. The answer's [`Solution::pick`] says which
/// happened ([`Pick::Nearest`] or [`Pick::Best`]), and [`Solution::mirror`], [`Solution::fold`],
/// [`Solution::at_limit`], [`Solution::cleared`] and [`Solution::aim`] how the network alone's
/// answer was made from its hypothesis.
pub fn solve_near(
    solver: &Solver,
    problem: &Problem,
    previous: &[f32; DOF],
    refine_with: Option<&RefineOptions>,
) -> Result<Solution> {
    for &v in previous {
        finite("previous pose angle", v)?;
    }
    let row = encode(solver.task(), problem)?;
    let hyps = solver.forward_raw(&row)?;
    let heads = hyps.len() / DOF;
    let mut cands = vec![([0.0; DOF], [Vec2::ZERO; DOF]); 2 * heads];
    candidates_into(solver.arm(), &hyps, problem.goal, &mut cands);
    match refine_with {
        None => nearest_candidate(solver, problem, previous, (&row, &hyps), &cands),
        Some(options) => nearest_refined(solver, problem, previous, &cands, options),
    }
}

/// [`solve_near`] without refinement: candidates scored from the points [`candidates_into`]
/// already has, and only the answer made a [`Solution`]. Where no feasible candidate is within
/// a jump ([`JUMP_RAD`]) of `previous`, their folds ([`folds_into`]) compete too, then each of
/// those [`mended`], and where still none is, the heads that miss are re-aimed
/// ([`crate::solve::aimable`]: a second pass of `row`, the encoded problem, whose first gave `hyps`)
/// and compete with their mirrors and folds, each also [`mended`]. The
/// fallback is [`Solver::solve`]'s pick, the first head of least score.
pub(super) fn nearest_candidate(
    solver: &Solver,
    problem: &Problem,
    previous: &[f32; DOF],
    (row, hyps): (&[f32], &[f32]),
    cands: &[Candidate],
) -> Result<Solution> {
    let heads = cands.len() / 2;
    let (task, arm) = (solver.task(), solver.arm());
    // The nearest feasible one: (joint change, candidate, its angles, its aim).
    type Near = (f32, usize, [f32; DOF], Option<Vec2>);
    let mut near: Option<Near> = None;
    let consider = |near: &mut Option<Near>, c: usize, (theta, points): &Candidate, aim| {
        let scored = scored_at(task, theta, points, problem);
        let (score, success) = (scored.score, scored.success(REACH_M));
        let d = joint_change(previous, theta);
        if success && near.is_none_or(|(bd, ..)| d < bd) {
            *near = Some((d, c, *theta, aim));
        }
        score
    };
    // (score, head) of the best head.
    let mut top: Option<(f32, usize)> = None;
    for (c, cand) in cands.iter().enumerate() {
        let score = consider(&mut near, c, cand, None);
        if c < heads && top.is_none_or(|(bs, _)| score < bs) {
            top = Some((score, c));
        }
    }
    let far = |near: &Option<Near>| near.is_none_or(|(d, ..)| d > JUMP_RAD);
    // The folds' slots, allocated only where they are needed (a drag's frames mostly do not).
    let mut more = Vec::new();
    if far(&near) {
        more.resize(2 * cands.len(), ([0.0; DOF], [Vec2::ZERO; DOF]));
        folds_into(cands, &mut more);
        for (f, cand) in more.iter().enumerate() {
            consider(&mut near, cands.len() + f, cand, None);
        }
    }
    // Then each of those mended: its joints near a limit put at it, or turned out of an obstacle.
    if far(&near) {
        for (c, cand) in cands.iter().chain(&more).enumerate() {
            if let Some((at, how)) = mended(task, arm, cand, problem) {
                consider(&mut near, how.slot(c, heads), &at, None);
            }
        }
    }
    if far(&near) {
        let mut again = hyps.to_vec();
        let mut aims = vec![None; heads];
        for r in crate::solve::reaim(solver, arm, row, hyps, |_, _| true)? {
            if crate::solve::better(task, arm, problem, &r.theta, &cands[r.head].0) {
                again[r.head * DOF..(r.head + 1) * DOF].copy_from_slice(&r.theta);
                aims[r.head] = Some(r.aim);
            }
        }
        let mut aimed = cands.to_vec();
        candidates_into(arm, &again, problem.goal, &mut aimed);
        more.resize(2 * cands.len(), ([0.0; DOF], [Vec2::ZERO; DOF]));
        folds_into(&aimed, &mut more);
        for (c, cand) in aimed.iter().chain(&more).enumerate() {
            if let Some(aim) = aims[slot(c, heads).head] {
                consider(&mut near, c, cand, Some(aim));
                if let Some((at, how)) = mended(task, arm, cand, problem) {
                    consider(&mut near, how.slot(c, heads), &at, Some(aim));
                }
            }
        }
    }
    let Some((_, c, theta, aim)) = near else {
        let (_, c) = top.expect("invariant: a model has at least one head");
        return Ok(Solution {
            pick: Pick::Best,
            ..candidate_solution(solver, problem, cands[c].0, c, None)
        });
    };
    Ok(Solution {
        pick: Pick::Nearest,
        ..candidate_solution(solver, problem, theta, c, aim)
    })
}

/// [`solve_near`] with refinement: the previous pose refined first (a drag's common case ends
/// there), then every candidate; the feasible result nearest to `previous`, else
/// [`Solver::solve_refined`].
pub(super) fn nearest_refined(
    solver: &Solver,
    problem: &Problem,
    previous: &[f32; DOF],
    cands: &[Candidate],
    options: &RefineOptions,
) -> Result<Solution> {
    let heads = cands.len() / 2;
    let quick = options.without_restarts();
    let (task, arm) = (solver.task(), solver.arm());
    let mut best: Option<(f32, Solution)> = None;
    let mut consider = |s: Solution| {
        if s.outcome.success(options.tolerance_m) {
            let d = joint_change(previous, &s.theta);
            if best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, s));
            }
        }
    };
    let r = refine(task, arm, problem, &[*previous], &quick)?;
    let warm = Solution {
        start: Some(Start::Previous),
        pick: Pick::Nearest,
        ..solver.solution(r.theta, problem, 0)
    };
    // The common case of a drag: the last pose refines to a feasible one a small step away,
    // and no other candidate can be nearer by more than that step.
    if r.success && joint_change(previous, &r.theta) <= JUMP_RAD / 10.0 {
        return Ok(warm);
    }
    consider(warm);
    for (c, &(theta, _)) in cands.iter().enumerate() {
        let r = refine(task, arm, problem, &[theta], &quick)?;
        consider(Solution {
            start: Some(start_of(c, heads)),
            pick: Pick::Nearest,
            ..solver.solution(r.theta, problem, c % heads)
        });
    }
    match best {
        Some((_, s)) => Ok(s),
        None => {
            let r = solver.solve_refined(problem, options)?;
            Ok(solver.refined_solution(&r, problem))
        }
    }
}

/// [`solve_near`] for a drag, where the arm must move continuously: where `solve_near`'s answer
/// is a jump (more than [`JUMP_RAD`] from `previous`: the branch the arm is on ends, or the
/// candidates offer nothing nearer), the arm swings toward it instead, every joint a share of
/// its way round so that none turns more than [`SWING_RAD`] ([`Pick::Swing`]; the other labels
/// name the answer it swings to). Called again from there, frame after frame, with `swinging`
/// (the last call swung), it keeps that pace to the end (it swings wherever the answer is more
/// than `SWING_RAD` away, not only a jump), so the arm arrives in `change / SWING_RAD` frames
/// without a last snap, the hand off the goal on the way. A joint with limits swings within them
/// (not the short way round, which could leave them); where the straight way would run into a
/// violation the previous pose does not have, the frame steps round it ([`swing_step`]'s
/// one-joint and all-but-one-joint steps), and where no step is clear it goes straight on, its
/// frames reporting the violation: the arm never jumps, and every swing arrives.
///
/// Returns the answer and, while swinging, the change still to go to the answer it swings to.
///
/// ```
/// use ldl_ik::geometry::joint_change;
/// use ldl_ik::{solve_drag, Solver, SWING_RAD};
/// let solver = Solver::from_bytes(include_bytes!("../../../www/models/ours/p-jl.safetensors"), None)?;
/// let problem = solver.task().problem(glam::Vec2::new(-1.2, 0.4), &[])?;
/// let mut pose = [0.3, 0.2, 0.1]; // far from every pose that reaches the goal
/// let (step, to_go) = solve_drag(&solver, &problem, &pose, false, None)?;
/// assert!(to_go.is_some() && joint_change(&pose, &step.theta) <= SWING_RAD + 1e-6);
/// // Frame after frame, at that pace, until it arrives on the goal.
/// let mut swinging = to_go.is_some();
/// pose = step.theta;
/// while swinging {
///     let (step, to_go) = solve_drag(&solver, &problem, &pose, true, None)?;
///     assert!(joint_change(&pose, &step.theta) <= SWING_RAD + 1e-6);
///     (pose, swinging) = (step.theta, to_go.is_some());
/// }
/// assert!((solver.arm().end_effector(&pose) - problem.goal).length() < 0.01);
/// # Ok::<(), ldl_ik::Error>(())
/// ```
pub fn solve_drag(
    solver: &Solver,
    problem: &Problem,
    previous: &[f32; DOF],
    swinging: bool,
    refine_with: Option<&RefineOptions>,
) -> Result<(Solution, Option<f32>)> {
    let near = solve_near(solver, problem, previous, refine_with)?;
    let pace = if swinging { SWING_RAD } else { JUMP_RAD };
    if joint_change(previous, &near.theta) <= pace {
        return Ok((near, None));
    }
    let was_free = solver
        .solution(*previous, problem, 0)
        .outcome
        .violations
        .none();
    let theta = swing_step(solver, problem, previous, &near.theta, was_free);
    // The answer's labels (head, mirror, fold, …) stay: they name where the arm swings to.
    let scored = solver.solution(theta, problem, near.head);
    let step = Solution {
        pick: Pick::Swing,
        theta,
        points: scored.points,
        outcome: scored.outcome,
        ..near
    };
    let to_go = joint_change(&theta, &near.theta);
    Ok((step, Some(to_go)))
}

/// One frame of a swing from `previous` toward `to`: the pose where every joint has turned a
/// share of its [`way`] so that none turns more than [`SWING_RAD`] (the straight way in joint
/// space). Where `clear` (the previous pose violates nothing) and that pose would violate, the
/// frame steps round instead: of the poses that turn one joint alone, or every joint but one,
/// at most `SWING_RAD` each toward `to`, the clear one that leaves the least turning to go
/// (summed over the joints); where none is clear, the straight pose all the same. Each frame so
/// leaves less to go than the last, so a swing to a fixed answer ends.
fn swing_step(
    solver: &Solver,
    problem: &Problem,
    previous: &[f32; DOF],
    to: &[f32; DOF],
    clear: bool,
) -> [f32; DOF] {
    let way = way(solver.task(), previous, to);
    // `moves[j]`: whether joint j turns; the moving joints share the pace of the longest.
    let step = |moves: &dyn Fn(usize) -> bool| -> [f32; DOF] {
        let longest = (0..DOF)
            .filter(|&j| moves(j))
            .fold(0.0f32, |m, j| m.max(way[j].abs()));
        let share = if longest > SWING_RAD {
            SWING_RAD / longest
        } else {
            1.0
        };
        std::array::from_fn(|j| previous[j] + if moves(j) { share * way[j] } else { 0.0 })
    };
    let free = |theta: &[f32; DOF]| {
        !clear
            || solver
                .solution(*theta, problem, 0)
                .outcome
                .violations
                .none()
    };
    let straight = step(&|_| true);
    if free(&straight) {
        return straight;
    }
    let left = |theta: &[f32; DOF]| -> f32 { way_left(solver.task(), theta, to) };
    let before = left(previous);
    (0..DOF)
        .flat_map(|k| [step(&move |j| j == k), step(&move |j| j != k)])
        .filter(|theta| left(theta) < before - 1e-6 && free(theta))
        .min_by(|a, b| left(a).total_cmp(&left(b)))
        .unwrap_or(straight)
}

/// The turning still to go from `from` to `to`, summed over the joints (radians).
fn way_left(task: &Task, from: &[f32; DOF], to: &[f32; DOF]) -> f32 {
    way(task, from, to).iter().map(|d| d.abs()).sum()
}

/// How far each joint turns from `from` to `to` (radians, signed): the short way round, or on a
/// task with joint limits the plain difference, which stays within them.
pub(super) fn way(task: &Task, from: &[f32; DOF], to: &[f32; DOF]) -> [f32; DOF] {
    let limited = task.joint_limit().is_some();
    std::array::from_fn(|j| {
        let d = to[j] - from[j];
        if limited {
            d
        } else {
            wrap_angle(d)
        }
    })
}
