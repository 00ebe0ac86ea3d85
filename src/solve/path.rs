//! Continuity: solving with the previous pose in mind, and whole trajectories in one batch.
//!
//! IK has several solution branches (elbow up, elbow down, …), and a network with several heads
//! proposes one hypothesis per branch. Solving each goal on its own picks the best-scoring
//! hypothesis, which can switch branch between two nearby goals: the arm jumps. Here the choice
//! looks at joint motion too:
//! - [`solve_near`] takes, among the feasible hypotheses (and their mirrored poses, and their
//!   refined versions when refining), the one nearest to the previous pose;
//! - [`solve_path`] runs the network once over every waypoint, then picks one candidate per
//!   waypoint by dynamic programming so that the whole path moves least, feasible first, and
//!   marks the steps where no continuous feasible branch exists among the candidates.
//!
//! Without refinement both also try each candidate's [`Fold`]s (two links folded the other
//! way, the end effector where it was) where the other candidates would jump or, on a path,
//! miss: other branches at no cost of the network's; then each of those with its joints near a
//! limit put at it and, where that is one joint, the other two re-closed on the goal
//! ([`Arm::at_limits_on`]: the network holds its joints a margin inside their limits), or else,
//! where a candidate's first joint is inside an obstacle, its base turned until that joint is
//! out and the other two re-closed on the goal ([`Task::turned_clear`]); and the heads that miss
//! asked again ([`crate::solve::reaim_head`]). A path's jump left after all that is spread over the
//! waypoints either side, one joint turning a share of the way at each and the other two
//! re-closed on the goal ([`Pick::Spread`]).

use std::convert::Infallible;
use std::f32::consts::{PI, TAU};

use glam::Vec2;
use pulp::{Arch, Simd, WithSimd};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{finite, Error, Result};
use crate::geometry::Circle;
use crate::geometry::{joint_change, nearer, wrap_angle, Arm, Fold, DOF};
use crate::solve::{mirrored, mirrored_about, refine, RefineOptions, Start};
use crate::solve::{node_cost, SCORE_WEIGHT};
use crate::solve::{Pick, Solution, Solver};
use crate::task::Outcome;
use crate::task::{encode, encode_batch};
use crate::task::{scored, scored_at, scored_many, Scored};
use crate::task::{Instance, Problem, Task};

use crate::solve::REACH_M;

/// A change of any joint above this (radians) between two waypoints counts as a jump.
pub const JUMP_RAD: f32 = 0.5;

/// The most waypoints one [`solve_path`] call takes (about 10 MB of work buffers with 8 heads,
/// and up to 40 MB more where the folds' programme covers the whole path, as it does once on a
/// path that still jumps: every candidate, its two folds, and each of those mended).
pub const MAX_WAYPOINTS: usize = 20_000;

/// The most any joint turns in one frame of a drag's swing to another branch ([`solve_drag`]),
/// radians: a 2 rad change of branch takes 20 frames, a third of a second at 60 frames a second.
pub const SWING_RAD: f32 = 0.1;

/// Cost of a jump, on top of its motion, in radians: fewer jumps come before less motion, and
/// before a short stretch of infeasible waypoints.
const JUMP_COST: f32 = 1e3;
/// The stretches, in waypoints either side of a jump, over which `bridge_jumps` tries to spread
/// it last, and `spread_jumps` first.
const SPREAD_WAYPOINTS: [usize; 3] = [4, 16, 64];

/// Base angles [`nearest_pose`] scans, evenly round the circle: 0.0015 rad apart.
pub const NEAREST_POSE_STEPS: usize = 4096;

/// The feasible pose of the arm nearest `previous` that puts the end effector exactly on
/// `problem`'s goal, with its [`joint_change`] from `previous`; `None` if no pose is feasible.
///
/// Not a solver: a witness of what any pose could do, so a readout can say whether a jump was
/// the network's (some pose was within [`JUMP_RAD`]) or the goal's (none was: the branch the arm
/// was on ends there, at a joint limit or an obstacle). It scans the goal's whole solution
/// family: the base joint at [`NEAREST_POSE_STEPS`] angles round the circle, the other two in
/// closed form ([`Arm::with_joint_at`], both bends), each pose checked as the task checks
/// (limits, collisions).
///
/// ```
/// use ldl_ik::{nearest_pose, Arm, TaskId, JUMP_RAD};
/// let (task, arm) = (TaskId::PJl.task(), Arm::default());
/// // The goal 2 cm from where the last pose put the hand: a pose a little away reaches it.
/// let last = [0.3, 0.5, 0.2];
/// let goal = arm.end_effector(&last) + glam::Vec2::new(0.02, 0.0);
/// let problem = task.problem(goal, &[]).unwrap();
/// let (change, pose) = nearest_pose(&task, &arm, &problem, &last).unwrap();
/// assert!(change < JUMP_RAD);
/// assert!((arm.end_effector(&pose) - goal).length() < 1e-4);
/// ```
pub fn nearest_pose(
    task: &Task,
    arm: &Arm,
    problem: &Problem,
    previous: &[f32; DOF],
) -> Option<(f32, [f32; DOF])> {
    (0..NEAREST_POSE_STEPS)
        .filter_map(|i| {
            arm.with_joint_at(
                0,
                -PI + TAU * i as f32 / NEAREST_POSE_STEPS as f32,
                problem.goal,
            )
        })
        .flatten()
        .filter(|pose| Outcome::of(task, arm, pose, problem).success(REACH_M))
        .map(|pose| (joint_change(previous, &pose), pose))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// One waypoint of a solved path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathStep {
    /// The angles chosen and how they score.
    pub solution: Solution,
    /// [`joint_change`] from the previous waypoint's angles (0 at the first).
    pub change: f32,
    /// A jump ([`JUMP_RAD`]) the solver could not avoid: no continuous feasible branch reaches
    /// this waypoint from the previous one among the network's candidates and their folds
    /// (nor, refining, by tracking one).
    pub unavoidable: bool,
}

/// The network's candidates for one problem, with their points, into `out` (`2 × heads`
/// slots): each hypothesis, then each one's mirrored pose, so candidate `c` is head
/// `c % heads`, mirrored when `c ≥ heads`. A mirrored pose's points are its hypothesis's
/// reflected across the base–goal line (`mirrored`'s axis): no second forward kinematics.
/// `hyps` come from `Solver::forward_raw`, which has already refused non-finite outputs.
fn candidates_into(arm: &Arm, hyps: &[f32], goal: Vec2, out: &mut [Candidate]) {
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
type Candidate = ([f32; DOF], [Vec2; DOF]);

/// Both [`Fold`]s of each of a problem's `base` candidates (`candidates_into`'s) into `out`
/// (`2 × base.len()` slots): every inner fold, then every outer fold, so that after the base
/// candidates candidate `c` of the `6 × heads` is [`slot`]'s.
fn folds_into(base: &[Candidate], out: &mut [Candidate]) {
    debug_assert_eq!(out.len(), 2 * base.len());
    for (f, fold) in Fold::BOTH.into_iter().enumerate() {
        for (c, (theta, points)) in base.iter().enumerate() {
            out[f * base.len() + c] = fold.apply(theta, points);
        }
    }
}

/// What a candidate's [`slot`] says of it: its head, whether it is the head's mirrored pose,
/// its fold, and whether it is mended, its joints near a limit put at it or turned clear.
struct Slot {
    head: usize,
    mirror: bool,
    fold: Option<Fold>,
    at_limit: bool,
    cleared: bool,
}

/// Candidate `c` of a problem's `2 × heads` ([`candidates_into`]), `6 × heads` (then
/// [`folds_into`]) or `18 × heads` (then each of those [`mended`]: `6 × heads` slots [`limited`],
/// then `6 × heads` turned clear, [`Task::turned_clear`]).
fn slot(c: usize, heads: usize) -> Slot {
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
/// re-closed on `goal`: [`Arm::at_limits_on`]), and its points; `None` where no joint is near one, or the task has
/// no limits.
fn limited(task: &Task, arm: &Arm, (theta, _): &Candidate, goal: Vec2) -> Option<Candidate> {
    let max = task.joint_limit()?;
    let theta = arm.at_limits_on(theta, max, goal)?;
    Some((theta, arm.joint_positions(&theta)))
}

/// How [`mended`] mended a candidate.
#[derive(Clone, Copy)]
enum Mend {
    /// Its joints near a limit put at it ([`limited`]).
    AtLimit,
    /// Its base turned until its first joint is out of an obstacle ([`Task::turned_clear`]).
    Cleared,
}

impl Mend {
    /// The [`slot`] of base or fold candidate `c` (below `6 × heads`) mended this way.
    fn slot(self, c: usize, heads: usize) -> usize {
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
fn mended(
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
fn candidate_solution(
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
fn start_of(c: usize, heads: usize) -> Start {
    if c >= heads {
        Start::Mirror(c % heads)
    } else {
        Start::Hypothesis(c)
    }
}

/// Appends `solution` to a path as a step picked along it, with its change from the last step.
fn push_step(steps: &mut Vec<PathStep>, solution: Solution) {
    let change = steps
        .last()
        .map_or(0.0, |s| joint_change(&s.solution.theta, &solution.theta));
    steps.push(PathStep {
        solution: Solution {
            pick: Pick::Path,
            ..solution
        },
        change,
        unavoidable: false,
    });
}

/// Solves `problem` preferring the pose nearest to `previous` (radians).
///
/// Among the network's feasible hypotheses and their mirrored poses (feasible: error below
/// [`REACH_M`], or the refinement tolerance when refining, and no violation) it takes the one
/// with the smallest [`joint_change`] from `previous`; with `refine`, every candidate and
/// `previous` itself are refined first and the feasible results compete the same way. Only when
/// nothing is feasible does it fall back to the best score ([`Solver::solve`] or
/// [`Solver::solve_refined`]). Without `refine`, where no feasible candidate is within
/// [`JUMP_RAD`] of `previous`, their [`Fold`]s compete too, then those poses mended (their joints
/// near a limit put at it, [`Arm::at_limits_on`], or else turned out of an obstacle,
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
/// ([`crate::aimable`]: a second pass of `row`, the encoded problem, whose first gave `hyps`)
/// and compete with their mirrors and folds, each also [`mended`]. The
/// fallback is [`Solver::solve`]'s pick, the first head of least score.
fn nearest_candidate(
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
fn nearest_refined(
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
/// (not the short way round, which could leave them); a swing that would run into a violation
/// the previous pose does not have is not taken, and the jump stands.
///
/// Returns the answer and, while swinging, the change still to go to the answer it swings to.
///
/// ```
/// use ldl_ik::geometry::joint_change;
/// use ldl_ik::{solve_drag, Solver, SWING_RAD};
/// let solver = Solver::from_bytes(include_bytes!("../../www/models/ours/p-jl.safetensors"), None)?;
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
    let way = way(solver.task(), previous, &near.theta);
    let longest = way.iter().fold(0.0f32, |m, d| m.max(d.abs()));
    let share = SWING_RAD / longest;
    let theta: [f32; DOF] = std::array::from_fn(|j| previous[j] + share * way[j]);
    // The answer's labels (head, mirror, fold, …) stay: they name where the arm swings to.
    let scored = solver.solution(theta, problem, near.head);
    let step = Solution {
        pick: Pick::Swing,
        theta,
        points: scored.points,
        outcome: scored.outcome,
        ..near
    };
    let was_free = solver
        .solution(*previous, problem, 0)
        .outcome
        .violations
        .none();
    if was_free && !step.outcome.violations.none() {
        return Ok((near, None));
    }
    let to_go = joint_change(&theta, &near.theta);
    Ok((step, Some(to_go)))
}

/// How far each joint turns from `from` to `to` (radians, signed): the short way round, or on a
/// task with joint limits the plain difference, which stays within them.
fn way(task: &Task, from: &[f32; DOF], to: &[f32; DOF]) -> [f32; DOF] {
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

/// Solves a path of waypoints with one batched forward pass and dynamic programming over the
/// candidates (hypotheses and their mirrored poses), minimising joint motion with feasibility
/// first and jumps (changes above [`JUMP_RAD`]) second; then, with `refine`, refines each
/// waypoint warm-started from the chosen candidate and from the previous waypoint's refined
/// pose, keeping the feasible one nearest to the previous pose, bridges the jumps left
/// (`bridge_jumps`), and if any still remains solves the path again over refined candidates
/// (`refined_programme`) when every waypoint is reached, keeping that if it jumps less and
/// reaches them all. Without `refine`, around each jump the choice is left with, and each
/// infeasible waypoint that some fold would make feasible, the programme runs again with the
/// candidates' folds too (`reprogramme_with_folds`), and a jump still left is spread over the
/// waypoints either side where a continuous turn of one joint reaches them all
/// (`spread_jumps`, [`Pick::Spread`]).
///
/// Errors: an empty path, more than [`MAX_WAYPOINTS`], or any waypoint the task rejects.
///
/// ```
/// use ldl_ik::{sample_path, solve_path, Arm, Solver, TaskId, JUMP_RAD};
/// let solver = Solver::from_bytes(include_bytes!("../../www/models/ours/p-jl.safetensors"), None)?;
/// let path = sample_path(solver.task(), &Arm::default(), 50, 7);
/// let waypoints: Vec<_> = path.into_iter().map(|i| i.problem).collect();
/// let steps = solve_path(&solver, &waypoints, None)?;
/// assert_eq!(steps.len(), 50);
/// assert!(steps.iter().all(|s| s.change <= JUMP_RAD || s.unavoidable));
/// # Ok::<(), ldl_ik::Error>(())
/// ```
pub fn solve_path(
    solver: &Solver,
    waypoints: &[Problem],
    refine_with: Option<&RefineOptions>,
) -> Result<Vec<PathStep>> {
    if waypoints.is_empty() || waypoints.len() > MAX_WAYPOINTS {
        return Err(Error::BadLength {
            what: "path waypoints",
            expected: format!("1 to {MAX_WAYPOINTS}"),
            found: waypoints.len(),
        });
    }
    let task = solver.task();
    let arm = solver.arm();
    let rows = encode_batch(task, waypoints)?;
    let raw = solver.forward_raw(&rows)?;
    let n = waypoints.len();
    let heads = raw.len() / n / DOF;
    // Candidate c of a waypoint is head c % heads, mirrored when c ≥ heads (`candidates_into`'s
    // order), each scored once: its node cost.
    let k = 2 * heads;
    let mut cands = vec![[0.0f32; DOF]; n * k];
    let mut node = vec![0.0f32; n * k];
    let mut one = vec![([0.0; DOF], [Vec2::ZERO; DOF]); k];
    let mut scores = vec![Scored::default(); k];
    for (t, (problem, hyps)) in waypoints
        .iter()
        .zip(raw.chunks_exact(heads * DOF))
        .enumerate()
    {
        candidates_into(arm, hyps, problem.goal, &mut one);
        scored_many(task, &one, problem, &mut scores);
        for (c, ((theta, _), &scored)) in one.iter().zip(&scores).enumerate() {
            cands[t * k + c] = *theta;
            node[t * k + c] = node_cost(scored, REACH_M);
        }
    }
    let chosen = programme(&cands, &node, k);
    // Without refinement, each candidate's folds and the re-aimed heads join where the choice
    // jumps or misses.
    let mut picked: Vec<Picked> = (0..n)
        .map(|t| (chosen[t], cands[t * k + chosen[t]], None))
        .collect();
    let mut spread = vec![false; n];
    if refine_with.is_none() {
        reprogramme_with_folds(solver, waypoints, (&rows, &raw), (&node, k), &mut picked)?;
        spread_jumps(task, arm, waypoints, &mut picked, &mut spread);
    }

    let mut steps: Vec<PathStep> = Vec::with_capacity(waypoints.len());
    for (t, problem) in waypoints.iter().enumerate() {
        let (c, theta, aim) = picked[t];
        if spread[t] {
            let head = slot(c, heads).head;
            push_step(&mut steps, solver.solution(theta, problem, head));
            if let Some(last) = steps.last_mut() {
                last.solution.pick = Pick::Spread;
            }
            continue;
        }
        let solution = match refine_with {
            None => candidate_solution(solver, problem, theta, c, aim),
            Some(options) => {
                let previous = steps.last().map(|s| s.solution.theta);
                let start = (theta, c % heads, start_of(c, heads));
                refine_step(solver, problem, start, previous, options)?
            }
        };
        push_step(&mut steps, solution);
    }
    if let Some(options) = refine_with {
        bridge_jumps(solver, waypoints, &mut steps, (&cands, k), options)?;
        let tally = |steps: &[PathStep]| {
            let jumps = steps.iter().filter(|s| s.change > JUMP_RAD).count();
            let failed = steps
                .iter()
                .filter(|s| !s.solution.outcome.success(options.tolerance_m))
                .count();
            (jumps, failed)
        };
        // Only a path reached at every waypoint: where some goal is out of reach the jump
        // next to it is the reach's, and the second programme would cost ~3x for nothing.
        let (jumps, failed) = tally(&steps);
        if jumps > 0 && failed == 0 {
            let again = refined_programme(solver, waypoints, (&cands, k), options)?;
            let (jumps_again, failed_again) = tally(&again);
            if jumps_again < jumps && failed_again == 0 {
                steps = again;
            }
        }
    }
    // The programme took every jump it could avoid among the candidates (and, refining, the
    // bridges every one they could), so a jump left is one it could not.
    for s in &mut steps {
        s.unavoidable = s.change > JUMP_RAD;
    }
    Ok(steps)
}

/// Waypoints either side of a jump or a miss that [`reprogramme_with_folds`] solves again.
const FOLD_WINDOW: usize = 50;

/// A waypoint's choice: its candidate ([`slot`]), angles, and the goal its head was re-aimed at
/// ([`Solution::aim`]).
type Picked = (usize, [f32; DOF], Option<Vec2>);

/// The programme again, with the heads that miss re-aimed ([`crate::aimable`]), both folds of
/// every candidate ([`folds_into`]) and, on a task with joint limits or obstacles, each of those
/// [`mended`] as well, around each waypoint where the network's choice (`picked`, among
/// candidates with `node` costs, `k` a waypoint; `rows` and `raw` the encoded waypoints and their
/// forward pass)
/// jumps in, or is infeasible where some fold or limited pose would be feasible or some head is
/// re-aimable: over the waypoints within [`FOLD_WINDOW`] of it
/// (overlapping windows merged), held to the choice's poses just outside. A re-aimed head
/// replaces the head's own answer where it scores better, all the windows' heads in one second
/// pass. The folds are poses at the same end effector on other branches; the limited poses
/// reach the goals at the edge of the workspace the limits leave, which the network misses by
/// its margin, and the poses turned clear follow a branch where it passes an obstacle the
/// network's heads put their first joint in. Three (six) times the candidates and nine (36)
/// times the edges a waypoint, so only there; where no head is re-aimed, a window's answer costs
/// no more than the choice it replaces, which is among its own. (The lab log,
/// docs/book/src/lab-continuity.md, has the paths each of these was added for.)
fn reprogramme_with_folds(
    solver: &Solver,
    waypoints: &[Problem],
    (rows, raw): (&[f32], &[f32]),
    (node, k): (&[f32], usize),
    picked: &mut [Picked],
) -> Result<()> {
    let (task, arm) = (solver.task(), solver.arm());
    let n = picked.len();
    let heads = k / 2;
    // Base candidates and their folds, then, on a task with joint limits or obstacles, each of
    // those mended (the same pose at infinite cost where neither mend applies).
    let mends =
        task.joint_limit().is_some() || waypoints.iter().any(|w| task.circles(w).next().is_some());
    let wide = if mends { 6 * k } else { 3 * k };
    let mut base = vec![([0.0; DOF], [Vec2::ZERO; DOF]); k];
    let mut folds = vec![([0.0; DOF], [Vec2::ZERO; DOF]); 2 * k];
    let (mut base_scores, mut fold_scores) =
        (vec![Scored::default(); k], vec![Scored::default(); 2 * k]);
    let mut windows: Vec<(usize, usize)> = Vec::new();
    for t in 0..n {
        let jump = t > 0 && joint_change(&picked[t - 1].1, &picked[t].1) > JUMP_RAD;
        // A miss neither a fold nor a re-aimed head can mend (every candidate far from the
        // goal, say) is left alone.
        let mut mendable = || {
            let hyps = &raw[t * heads * DOF..(t + 1) * heads * DOF];
            candidates_into(arm, hyps, waypoints[t].goal, &mut base);
            folds_into(&base, &mut folds);
            let goal = waypoints[t].goal;
            base[..heads]
                .iter()
                .any(|(_, points)| crate::solve::aimable((points[DOF - 1] - goal).length()))
                || folds.iter().any(|(theta, points)| {
                    scored_at(task, theta, points, &waypoints[t]).success(REACH_M)
                })
                || base.iter().chain(&folds).any(|cand| {
                    mended(task, arm, cand, &waypoints[t]).is_some_and(|((theta, points), _)| {
                        scored_at(task, &theta, &points, &waypoints[t]).success(REACH_M)
                    })
                })
        };
        // A feasible candidate costs below `SCORE_WEIGHT * REACH_M` (its score is its error).
        if jump || (node[t * k + picked[t].0] >= SCORE_WEIGHT * REACH_M && mendable()) {
            let (a, b) = (t.saturating_sub(FOLD_WINDOW), (t + FOLD_WINDOW).min(n - 1));
            match windows.last_mut() {
                Some(last) if a <= last.1 + 1 => last.1 = b,
                _ => windows.push((a, b)),
            }
        }
    }
    if windows.is_empty() {
        return Ok(());
    }
    // Every head that misses in a window, re-aimed in one pass; kept where it scores better.
    let mut inside = vec![false; n];
    for &(a, b) in &windows {
        inside[a..=b].fill(true);
    }
    let mut hyps = raw.to_vec();
    let mut aims: Vec<Option<Vec2>> = vec![None; n * heads];
    for r in crate::solve::reaim(solver, arm, rows, raw, |t, _| inside[t])? {
        let at = (r.row * heads + r.head) * DOF;
        let own: [f32; DOF] = std::array::from_fn(|j| hyps[at + j]);
        if crate::solve::better(task, arm, &waypoints[r.row], &r.theta, &own) {
            hyps[at..at + DOF].copy_from_slice(&r.theta);
            aims[r.row * heads + r.head] = Some(r.aim);
        }
    }
    // Each window, then, where a jump is left and the windows did not cover the path, the whole
    // path once: a window is held to the choice's poses outside it, and where the branch that
    // goes on without the jump is a fold (outside every window, no candidate) that runs past the
    // window's end, the window could only move its jump.
    let whole = (0, n - 1);
    let mut todo = windows;
    let mut next = 0;
    while let Some(&(a, b)) = todo.get(next) {
        next += 1;
        // Rows: the pose before the window (if any), its waypoints, the pose after (if any);
        // a held pose fills its row, at no cost. Every fold stays, the infeasible too: many
        // that end a jump pass a waypoint or two where they collide or meet a limit (kept
        // only when feasible, on seeds 5000 and 7000 they ended 73 of the 261 jumps off `p`
        // instead of 101).
        let before = a.checked_sub(1).map(|t| picked[t].1);
        let after = (b + 1 < n).then(|| picked[b + 1].1);
        let rows = usize::from(before.is_some()) + (b - a + 1) + usize::from(after.is_some());
        let mut all = Vec::with_capacity(rows * wide);
        let mut cost = Vec::with_capacity(rows * wide);
        // The slot of each, where a mended column holds a pose turned clear ([`Mend`]).
        let mut slots = Vec::with_capacity(rows * wide);
        if let Some(pose) = before {
            all.resize(wide, pose);
            cost.resize(wide, 0.0);
            slots.extend(0..wide);
        }
        for t in a..=b {
            let goal = waypoints[t].goal;
            candidates_into(
                arm,
                &hyps[t * heads * DOF..(t + 1) * heads * DOF],
                goal,
                &mut base,
            );
            folds_into(&base, &mut folds);
            scored_many(task, &base, &waypoints[t], &mut base_scores);
            scored_many(task, &folds, &waypoints[t], &mut fold_scores);
            for ((theta, _), &scored) in base
                .iter()
                .chain(&folds)
                .zip(base_scores.iter().chain(&fold_scores))
            {
                all.push(*theta);
                cost.push(node_cost(scored, REACH_M));
            }
            slots.extend(0..3 * k);
            if mends {
                for (c, cand) in base.iter().chain(&folds).enumerate() {
                    let (theta, cost_of, at) = match mended(task, arm, cand, &waypoints[t]) {
                        Some(((theta, points), how)) => (
                            theta,
                            node_cost(scored_at(task, &theta, &points, &waypoints[t]), REACH_M),
                            how.slot(c, heads),
                        ),
                        None => (cand.0, f32::INFINITY, Mend::AtLimit.slot(c, heads)),
                    };
                    all.push(theta);
                    cost.push(cost_of);
                    slots.push(at);
                }
            }
        }
        if let Some(pose) = after {
            all.resize(all.len() + wide, pose);
            cost.resize(cost.len() + wide, 0.0);
            slots.extend(0..wide);
        }
        let chosen = programme(&all, &cost, wide);
        let first = usize::from(before.is_some());
        for (t, &c) in (a..=b).zip(&chosen[first..]) {
            let at = (first + t - a) * wide + c;
            let aim = aims[t * heads + slot(c, heads).head];
            picked[t] = (slots[at], all[at], aim);
        }
        let jumps = || (1..n).any(|t| joint_change(&picked[t - 1].1, &picked[t].1) > JUMP_RAD);
        if next == todo.len() && !todo.contains(&whole) && jumps() {
            todo.push(whole);
        }
    }
    Ok(())
}

/// Spreads each jump the network alone's choice (`picked`) is left with over a stretch of
/// waypoints either side ([`SPREAD_WAYPOINTS`]), as `bridge_jumps` does when refining: at each
/// waypoint of the stretch one joint turns a share of what is left of its way from the pose
/// before the stretch to the pose after, and the other two are re-closed on the goal
/// ([`Arm::with_joint_at`], the bend nearer the last pose). That is where the goals leave a joint
/// free and every candidate turns it at once: a goal passing the base with the links folded,
/// where the base may point anywhere. Each
/// pose must reach its goal within [`REACH_M`] without a violation and move at most
/// [`JUMP_RAD`] from the last; a stretch where one does not is dropped and the jump stays.
/// The spread waypoints are marked in `spread`.
fn spread_jumps(
    task: &Task,
    arm: &Arm,
    waypoints: &[Problem],
    picked: &mut [Picked],
    spread: &mut [bool],
) {
    let n = picked.len();
    for t in 1..n {
        if joint_change(&picked[t - 1].1, &picked[t].1) <= JUMP_RAD {
            continue;
        }
        let found = stretches(t, n)
            .flat_map(|ab| (0..DOF).map(move |j| (j, ab)))
            .find_map(|(j, (a, b))| {
                let to = picked[b].1;
                let turn = |k: usize, pose: &[f32; DOF], left: f32| {
                    let angle = pose[j] + way(task, pose, &to)[j] / left;
                    let theta = arm
                        .with_joint_at(j, angle, waypoints[k].goal)
                        .map(|bends| nearer(pose, bends))
                        .filter(|theta| {
                            let points = arm.joint_positions(theta);
                            scored_at(task, theta, &points, &waypoints[k]).success(REACH_M)
                        });
                    Ok::<_, Infallible>(theta)
                };
                let Ok(poses) = spread_over((a, b), (picked[a].1, to), turn);
                poses.map(|poses| (a, poses))
            });
        if let Some((a, poses)) = found {
            for (k, theta) in (a + 1..).zip(poses) {
                picked[k].1 = theta;
                spread[k] = true;
            }
        }
    }
}

/// The stretches of [`SPREAD_WAYPOINTS`] either side of a jump into waypoint `t` of `n`, as the
/// waypoints just outside them (before, after), the shortest first.
fn stretches(t: usize, n: usize) -> impl Iterator<Item = (usize, usize)> {
    SPREAD_WAYPOINTS
        .into_iter()
        .map(move |w| (t.saturating_sub(w + 1), (t + w).min(n - 1)))
}

/// A jump spread over the waypoints between `a` and `b`, from pose `from` (at `a`) to `to` (at
/// `b`): at each waypoint `k` between, `next(k, pose, left)` turns the last pose (`pose`) a share
/// of the way, `left` the waypoints left to `b`, and gives the pose there, or `None` where it
/// finds none. Every pose must move at most [`JUMP_RAD`] from the last, and the last be within
/// it of `to`; `None` where one does not. What `spread_jumps` and `bridge_jumps` (whose `next`
/// refines, and can fail) share.
fn spread_over<E>(
    (a, b): (usize, usize),
    (from, to): ([f32; DOF], [f32; DOF]),
    mut next: impl FnMut(usize, &[f32; DOF], f32) -> std::result::Result<Option<[f32; DOF]>, E>,
) -> std::result::Result<Option<Vec<[f32; DOF]>>, E> {
    let mut pose = from;
    let mut out = Vec::with_capacity(b.saturating_sub(a + 1));
    for k in a + 1..b {
        match next(k, &pose, (b - k + 1) as f32)? {
            Some(theta) if joint_change(&pose, &theta) <= JUMP_RAD => {
                out.push(theta);
                pose = theta;
            }
            _ => return Ok(None),
        }
    }
    Ok((joint_change(&pose, &to) <= JUMP_RAD).then_some(out))
}

/// The programme again, over refined candidates, for a path that still jumps after the
/// bridges: at every waypoint each of the network's candidates (`cands`, `k` per waypoint) and,
/// on a task with joint limits, each pose with one joint at a limit ([`Arm::with_joint_at`],
/// both bends), refined. The limit poses find the motions that ride a joint limit, where
/// tracking pose by pose slides off the limit into a dead end (`p-jl-4s`'s last jumps on 200
/// unseen paths, README). Up to `k` + 12 refinements a waypoint, so only where jumps remain on
/// a path reached everywhere.
fn refined_programme(
    solver: &Solver,
    waypoints: &[Problem],
    (cands, k): (&[[f32; DOF]], usize),
    options: &RefineOptions,
) -> Result<Vec<PathStep>> {
    let (task, arm) = (solver.task(), solver.arm());
    let quick = options.without_restarts();
    let heads = k / 2;
    let limits: Vec<(usize, f32)> = task
        .joint_limit()
        .map(|max| (0..DOF).flat_map(|j| [(j, max), (j, -max)]).collect())
        .unwrap_or_default();
    let slots = k + 2 * limits.len();
    let n = waypoints.len();
    let mut poses = vec![[0.0f32; DOF]; n * slots];
    // A limit pose beyond the goal's reach stays at infinite cost: the programme never takes it.
    let mut node = vec![f32::INFINITY; n * slots];
    let mut starts = vec![Start::Previous; n * slots];
    for (t, problem) in waypoints.iter().enumerate() {
        let network = (0..k).map(|c| (Some(cands[t * k + c]), start_of(c, heads)));
        let at_limits = limits.iter().flat_map(|&(j, angle)| {
            let both = arm.with_joint_at(j, angle, problem.goal);
            [0, 1].map(|bend| (both.map(|p| p[bend]), Start::JointLimit(j)))
        });
        for (slot, (from, start)) in network.chain(at_limits).enumerate() {
            let i = t * slots + slot;
            starts[i] = start;
            poses[i] = cands[t * k];
            if let Some(from) = from {
                let r = refine(task, arm, problem, &[from], &quick)?;
                poses[i] = r.theta;
                node[i] = node_cost(scored(task, arm, &r.theta, problem), options.tolerance_m);
            }
        }
    }
    let chosen = programme(&poses, &node, slots);
    let mut steps: Vec<PathStep> = Vec::with_capacity(n);
    for (t, problem) in waypoints.iter().enumerate() {
        let i = t * slots + chosen[t];
        let head = match starts[i] {
            Start::Hypothesis(h) | Start::Mirror(h) => h,
            _ => 0,
        };
        let solution = Solution {
            start: Some(starts[i]),
            ..solver.solution(poses[i], problem, head)
        };
        push_step(&mut steps, solution);
    }
    Ok(steps)
}

/// The dynamic programme: one candidate per waypoint (`k` candidates each, `node` their costs)
/// minimising node costs plus joint motion, each jump ([`JUMP_RAD`]) costing [`JUMP_COST`]
/// more. Angles are wrapped once into [-π, π] and kept one array per joint, and each waypoint
/// relaxes its `k` candidates from every predecessor at once ([`Relax`]); ties go to the first
/// predecessor.
fn programme(cands: &[[f32; DOF]], node: &[f32], k: usize) -> Vec<usize> {
    let n = cands.len() / k;
    let wrapped: [Vec<f32>; DOF] =
        std::array::from_fn(|j| cands.iter().map(|t| wrap_angle(t[j])).collect());
    let mut cost = node[..k].to_vec();
    let mut best = vec![0.0f32; k];
    let mut arg = vec![0u32; k];
    let mut from = vec![0u32; n * k];
    let arch = Arch::new();
    for t in 1..n {
        let now: [&[f32]; DOF] = std::array::from_fn(|j| &wrapped[j][t * k..(t + 1) * k]);
        let prev: [&[f32]; DOF] = std::array::from_fn(|j| &wrapped[j][(t - 1) * k..t * k]);
        arch.dispatch(Relax {
            prev,
            now,
            cost: &cost,
            best: &mut best,
            arg: &mut arg,
        });
        for c in 0..k {
            cost[c] = best[c] + node[t * k + c];
            from[t * k + c] = arg[c];
        }
    }
    let mut chosen = vec![0usize; n];
    chosen[n - 1] = (0..k)
        .min_by(|&a, &b| cost[a].total_cmp(&cost[b]))
        .expect("invariant: a model has at least one head");
    for t in (1..n).rev() {
        chosen[t - 1] = from[t * k + chosen[t]] as usize;
    }
    chosen
}

/// One waypoint of [`programme`]: for each candidate (angles `now`, one slice per joint), the
/// cheapest way in from the previous waypoint's candidates (`prev`, at `cost`): `best` its cost,
/// `arg` its predecessor (the first of equal ones). Dispatched by `pulp` so the loop over the
/// candidates is compiled, and vectorised, for the widest SIMD the CPU has (the lab log,
/// docs/book/src/lab-continuity.md, has what it saves).
struct Relax<'a> {
    prev: [&'a [f32]; DOF],
    now: [&'a [f32]; DOF],
    cost: &'a [f32],
    best: &'a mut [f32],
    arg: &'a mut [u32],
}

impl WithSimd for Relax<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) {
        let Relax {
            prev,
            now,
            cost,
            best,
            arg,
        } = self;
        best.fill(f32::INFINITY);
        // Every slice cut to the same length, so the loop below needs no bounds checks.
        let k = best.len();
        let (now, arg) = (now.map(|s| &s[..k]), &mut arg[..k]);
        for (p, &cp) in cost.iter().enumerate() {
            let a: [f32; DOF] = std::array::from_fn(|j| prev[j][p]);
            let p = p as u32;
            // Selects, not branches, so the loop over the candidates vectorises.
            for c in 0..k {
                // Both angles in [-π, π]: the short way round is the smaller of |Δ| and 2π − |Δ|
                // (what `joint_change` gives, without its branches).
                let mut d = 0.0f32;
                for j in 0..DOF {
                    let e = (now[j][c] - a[j]).abs();
                    let e = if TAU - e < e { TAU - e } else { e };
                    d = if e > d { e } else { d };
                }
                let v = cp + (d + if d > JUMP_RAD { JUMP_COST } else { 0.0 });
                let better = v < best[c];
                best[c] = if better { v } else { best[c] };
                let mask = u32::from(better).wrapping_neg();
                arg[c] = (p & mask) | (arg[c] & !mask);
            }
        }
    }
}

/// Removes the jumps left after refinement where a continuous branch exists that the
/// network's candidates missed: from the pose before a jump, track forward (each waypoint
/// refined from the previous tracked pose) until the path rejoins or ends; failing that, track
/// backward from the pose after the jump until it rejoins or reaches the path's start; failing
/// that, seed another branch and track it both ways until it rejoins the path or reaches its
/// ends: first the mirror of the pose after the jump (for where the side of the arm the path
/// is on, elbow up or down, cannot continue), then each of the network's candidates (`cands`,
/// `k` per waypoint) at the waypoints either side of the jump, refined (for where the path
/// rides a joint limit into a dead end and no neighbour's pose leads out). A tracked pose must
/// succeed and move at most [`JUMP_RAD`] from its neighbour. Last, the jump is spread over a
/// stretch of waypoints either side ([`SPREAD_WAYPOINTS`]): each start a share of the way from
/// the last tracked pose to the pose after the stretch, refined (for where the goals leave a
/// joint free, as a goal on the base does with the links folded onto it: the arm turns there
/// rather than at the waypoint where the freedom ends). A bridge that cannot is dropped and the
/// jump stays.
fn bridge_jumps(
    solver: &Solver,
    waypoints: &[Problem],
    steps: &mut [PathStep],
    (cands, k): (&[[f32; DOF]], usize),
    options: &RefineOptions,
) -> Result<()> {
    let quick = options.without_restarts();
    let refined = |from: [f32; DOF], k: usize| -> Result<Option<[f32; DOF]>> {
        let r = refine(solver.task(), solver.arm(), &waypoints[k], &[from], &quick)?;
        Ok(r.success.then_some(r.theta))
    };
    let tracked = |theta: [f32; DOF], k: usize, head: usize| Solution {
        start: Some(Start::Previous),
        pick: Pick::Path,
        ..solver.solution(theta, &waypoints[k], head)
    };
    // The branch through `pose` over the waypoints `ks` in order, until the path's own pose is
    // within a jump of the last tracked one (it rejoins) or the waypoints run out; `None` if the
    // branch is lost on the way.
    let walk = |mut pose: [f32; DOF],
                ks: &mut dyn Iterator<Item = usize>,
                steps: &[PathStep]|
     -> Result<Option<Vec<(usize, Solution)>>> {
        let mut out = Vec::new();
        for k in ks {
            if joint_change(&pose, &steps[k].solution.theta) <= JUMP_RAD {
                break;
            }
            match refined(pose, k)? {
                Some(theta) if joint_change(&pose, &theta) <= JUMP_RAD => {
                    out.push((k, tracked(theta, k, steps[k].solution.head)));
                    pose = theta;
                }
                _ => return Ok(None),
            }
        }
        Ok(Some(out))
    };
    let n = steps.len();
    for t in 1..n {
        if steps[t].change <= JUMP_RAD {
            continue;
        }
        let mut bridge = walk(steps[t - 1].solution.theta, &mut (t..n), steps)?;
        if bridge.is_none() {
            bridge = walk(steps[t].solution.theta, &mut (0..t).rev(), steps)?;
        }
        // Another branch through the jump, tracked both ways from a seed: the mirror of the
        // pose after the jump, then each candidate of the waypoints either side, refined.
        let seeds = std::iter::once((t, mirrored(&steps[t].solution.theta, waypoints[t].goal)))
            .chain((0..k).map(|c| (t, cands[t * k + c])))
            .chain((0..k).map(|c| (t - 1, cands[(t - 1) * k + c])));
        for (at, from) in seeds {
            if bridge.is_some() {
                break;
            }
            let Some(seed) = refined(from, at)? else {
                continue;
            };
            let back = walk(seed, &mut (0..at).rev(), steps)?;
            let ahead = walk(seed, &mut (at + 1..n), steps)?;
            if let (Some(mut back), Some(ahead)) = (back, ahead) {
                back.push((at, tracked(seed, at, steps[at].solution.head)));
                back.extend(ahead);
                bridge = Some(back);
            }
        }
        // Last, the arm turned over a stretch around the jump: from the pose before it towards
        // the pose after, a share of what is left per waypoint, each refined.
        for (a, b) in stretches(t, n) {
            if bridge.is_some() {
                break;
            }
            let to = steps[b].solution.theta;
            let poses = spread_over((a, b), (steps[a].solution.theta, to), |k, pose, left| {
                refined(
                    std::array::from_fn(|j| pose[j] + wrap_angle(to[j] - pose[j]) / left),
                    k,
                )
            })?;
            bridge = poses.map(|poses| {
                (a + 1..)
                    .zip(poses)
                    .map(|(k, theta)| (k, tracked(theta, k, steps[k].solution.head)))
                    .collect()
            });
        }
        for (k, s) in bridge.into_iter().flatten() {
            steps[k].solution = s;
        }
        for k in 1..n {
            steps[k].change = joint_change(&steps[k - 1].solution.theta, &steps[k].solution.theta);
        }
    }
    Ok(())
}

/// Refines one waypoint from the chosen candidate and from the previous refined pose; the
/// feasible result nearest to the previous pose wins; if neither is feasible, the full
/// options (random restarts) from the candidate.
fn refine_step(
    solver: &Solver,
    problem: &Problem,
    (theta, head, start): ([f32; DOF], usize, Start),
    previous: Option<[f32; DOF]>,
    options: &RefineOptions,
) -> Result<Solution> {
    let task = solver.task();
    let arm = solver.arm();
    let quick = options.without_restarts();
    let mut best: Option<(f32, Solution)> = None;
    let tries = [Some((theta, start)), previous.map(|p| (p, Start::Previous))];
    for (from, start) in tries.into_iter().flatten() {
        let r = refine(task, arm, problem, &[from], &quick)?;
        if r.success {
            let d = previous.map_or(0.0, |p| joint_change(&p, &r.theta));
            if best.is_none_or(|(bd, _)| d < bd) {
                best = Some((
                    d,
                    Solution {
                        start: Some(start),
                        ..solver.solution(r.theta, problem, head)
                    },
                ));
            }
        }
    }
    if let Some((_, s)) = best {
        return Ok(s);
    }
    let r = refine(task, arm, problem, &[theta], options)?;
    Ok(Solution {
        start: Some(match r.start {
            Start::Given(_) => start,
            other => other,
        }),
        ..solver.solution(r.theta, problem, head)
    })
}

/// A seeded smooth path of `waypoints` instances for `task`: problems that a continuous,
/// feasible joint motion (the instances' angles) traces, so a flip-free answer exists: the joints follow a sum of slow sinusoids
/// around a feasible pose, and on tasks with dynamic obstacles the obstacles drift smoothly
/// too; a drawn path on which any pose violates a constraint is drawn again, with motions
/// 5 % smaller each time (so it ends: at zero motion the feasible pose itself is the path).
pub fn sample_path(task: &Task, arm: &Arm, waypoints: usize, seed: u64) -> Vec<Instance> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x7061_7468); // "path"
    let range = task.joint_limit().unwrap_or(PI);
    let mut shrink = 1.0f32;
    loop {
        let base = task.sample(arm, &mut rng);
        // Per joint: amplitude up to 0.6 rad, one or two periods over the path.
        let waves: Vec<[f32; 3]> = (0..DOF)
            .map(|_| {
                [
                    shrink * rng.random_range(0.1..0.6),
                    rng.random_range(1.0..2.0),
                    rng.random_range(0.0..TAU),
                ]
            })
            .collect();
        // Dynamic obstacles drift up to 0.25 m around where the instance put them.
        let drift: Vec<[f32; 3]> = base
            .problem
            .obstacles
            .iter()
            .map(|_| {
                [
                    shrink * rng.random_range(0.0..0.25),
                    rng.random_range(0.5..1.5),
                    rng.random_range(0.0..TAU),
                ]
            })
            .collect();
        let mut path = Vec::with_capacity(waypoints);
        let ok = (0..waypoints).all(|i| {
            let s = i as f32 / waypoints.max(2).saturating_sub(1) as f32;
            let theta: [f32; DOF] = std::array::from_fn(|j| {
                let [a, f, p] = waves[j];
                (base.theta[j] + a * ((TAU * f * s + p).sin() - p.sin())).clamp(-range, range)
            });
            let moved: Vec<Circle> = base
                .problem
                .obstacles
                .iter()
                .zip(&drift)
                .filter(|(o, _)| o.dynamic)
                .map(|(o, [a, f, p])| {
                    let w = TAU * f * s + p;
                    Circle {
                        center: o.circle.center
                            + *a * Vec2::new(w.cos() - p.cos(), w.sin() - p.sin()),
                        radius: o.circle.radius,
                    }
                })
                .collect();
            let Ok(problem) = task.problem(arm.end_effector(&theta), &moved) else {
                return false;
            };
            let clear = Outcome::of(task, arm, &theta, &problem).violations.none()
                && moved.iter().all(|c| c.clearance(Vec2::ZERO) > 0.0);
            path.push(Instance { problem, theta });
            clear
        });
        if ok {
            return path;
        }
        shrink *= 0.95;
    }
}
