//! The dynamic programme that picks one candidate per waypoint so the whole path moves least,
//! feasible first, and its refined variant.

use std::f32::consts::TAU;

use pulp::{Arch, Simd, WithSimd};

use crate::error::Result;
use crate::geometry::{wrap_angle, DOF};
use crate::solve::node_cost;
use crate::solve::{refine, RefineOptions, Start};
use crate::solve::{Solution, Solver};
use crate::task::scored;
use crate::task::Problem;

use super::candidates::start_of;
use super::step::{push_step, PathStep, JUMP_RAD};

/// Cost of a jump, on top of its motion, in radians: fewer jumps come before less motion, and
/// before a short stretch of infeasible waypoints.
const JUMP_COST: f32 = 1e3;

/// The programme again, over refined candidates, for a path that still jumps after the
/// bridges: at every waypoint each of the network's candidates (`cands`, `k` per waypoint) and,
/// on a task with joint limits, each pose with one joint at a limit ([`Arm::with_joint_at`](crate::geometry::Arm::with_joint_at),
/// both bends), refined. The limit poses find the motions that ride a joint limit, where
/// tracking pose by pose slides off the limit into a dead end (`p-jl-4s`'s last jumps on 200
/// unseen paths, README). Up to `k` + 12 refinements a waypoint, so only where jumps remain on
/// a path reached everywhere.
pub(super) fn refined_programme(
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
pub(super) fn programme(cands: &[[f32; DOF]], node: &[f32], k: usize) -> Vec<usize> {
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
pub(super) struct Relax<'a> {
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
