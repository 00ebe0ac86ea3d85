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
//! Without refinement both also try each candidate's [`Fold`](crate::geometry::Fold)s (two links folded the other
//! way, the end effector where it was) where the other candidates would jump or, on a path,
//! miss: other branches at no cost of the network's; then each of those with its joints near a
//! limit put at it and, where that is one joint, the other two re-closed on the goal
//! ([`Family::at_limits_on`](crate::geometry::Family::at_limits_on): the network holds its joints a margin inside their limits), or else,
//! where a candidate's first joint is inside an obstacle, its base turned until that joint is
//! out and the other two re-closed on the goal ([`Task::turned_clear`]); and the heads that miss
//! asked again ([`crate::solve::reaim_head`]). A path's jump left after all that is spread over the
//! waypoints either side, one joint turning a share of the way at each and the other two
//! re-closed on the goal ([`Pick::Spread`]).

use std::f32::consts::{PI, TAU};

use glam::Vec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::Result;
use crate::geometry::Circle;
use crate::geometry::{joint_change, Arm, DOF};
use crate::solve::node_cost;
use crate::solve::RefineOptions;
use crate::solve::{Pick, Solver};
use crate::task::encode_batch;
use crate::task::Outcome;
use crate::task::{scored_many, Scored};

use crate::task::{Instance, Problem, Task};
use candidates::{candidate_solution, candidates_into, slot, start_of};
use programme::{programme, refined_programme};
use repair::{bridge_jumps, refine_step, reprogramme_with_folds, spread_jumps, Picked};

use crate::solve::REACH_M;

mod candidates;
mod each;
mod near;
mod programme;
mod repair;
mod step;

pub use each::solve_each;
pub use near::{solve_drag, solve_near};
use step::{check_waypoints, push_step};
pub use step::{PathStep, JUMP_RAD, MAX_WAYPOINTS, SWING_RAD};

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
/// let solver = Solver::from_bytes(include_bytes!("../../../www/models/ours/p-jl.safetensors"), None)?;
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
    check_waypoints(waypoints)?;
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
