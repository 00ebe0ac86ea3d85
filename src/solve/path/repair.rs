//! Jumps left on a path after the programme: folds re-programmed in windows, spreads over the
//! waypoints either side, and refined bridges.

use std::convert::Infallible;

use glam::Vec2;

use crate::error::Result;
use crate::geometry::{joint_change, nearer, wrap_angle, Arm, DOF};
use crate::solve::{mirrored, refine, RefineOptions, Start};
use crate::solve::{node_cost, SCORE_WEIGHT};
use crate::solve::{Pick, Solution, Solver};
use crate::task::{scored_at, scored_many, Scored};
use crate::task::{Problem, Task};

use crate::solve::REACH_M;

use super::candidates::{candidates_into, folds_into, mended, slot, Mend};
use super::near::way;
use super::programme::programme;
use super::step::{PathStep, JUMP_RAD};

/// The stretches, in waypoints either side of a jump, over which `bridge_jumps` tries to spread
/// it last, and `spread_jumps` first.
const SPREAD_WAYPOINTS: [usize; 3] = [4, 16, 64];

/// Waypoints either side of a jump or a miss that [`reprogramme_with_folds`] solves again.
pub(super) const FOLD_WINDOW: usize = 50;

/// A waypoint's choice: its candidate ([`slot`]), angles, and the goal its head was re-aimed at
/// ([`Solution::aim`]).
pub(super) type Picked = (usize, [f32; DOF], Option<Vec2>);

/// The programme again, with the heads that miss re-aimed ([`crate::solve::aimable`]), both folds of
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
pub(super) fn reprogramme_with_folds(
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
/// ([`Arm::with_joint_at`]: the pose projected onto the goal's [`Family`](crate::geometry::Family), the bend nearer the last pose). That is where the goals leave a joint
/// free and every candidate turns it at once: a goal passing the base with the links folded,
/// where the base may point anywhere. Each
/// pose must reach its goal within [`REACH_M`] without a violation and move at most
/// [`JUMP_RAD`] from the last; a stretch where one does not is dropped and the jump stays.
/// The spread waypoints are marked in `spread`.
pub(super) fn spread_jumps(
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
pub(super) fn stretches(t: usize, n: usize) -> impl Iterator<Item = (usize, usize)> {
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
pub(super) fn spread_over<E>(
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
pub(super) fn bridge_jumps(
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
pub(super) fn refine_step(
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
