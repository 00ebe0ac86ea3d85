//! Re-aiming: the network asked a second time for a head, at the goal moved against that head's
//! error.
//!
//! A head's miss varies smoothly with the goal, so where head `h` puts the hand at `g + e`,
//! asking the network for `g − e` puts that head's hand near `g` (to first order the two errors
//! cancel). It is one more forward pass of the same network, no gradient and no optimiser:
//! the path programme and [`solve_near`](crate::solve_near) use it, without refinement, where
//! the heads they follow miss. Only misses between [`AIM_FROM_M`] and [`AIM_UP_TO_M`] are
//! re-aimed, and the callers keep an answer only where it scores better than the head's own.

use glam::Vec2;

use crate::error::{Error, Result};
use crate::geometry::{Arm, DOF};
use crate::solve::Solver;
use crate::solve::{node_cost, REACH_M};
use crate::task::scored;
use crate::task::{encode, INPUT_DIM};
use crate::task::{Problem, Task};

/// Heads that miss the goal by at least this (metres) are re-aimed: the network-alone reach
/// ([`REACH_M`]); a closer head is already a success.
pub const AIM_FROM_M: f32 = REACH_M;

/// ... and by less than this (metres). A head further off is in a part of the goal space it was
/// not trained to cover, where its miss says little about what it does at the moved goal
/// (docs/book/src/lab-continuity.md, "AIM_UP_TO_M").
pub const AIM_UP_TO_M: f32 = 0.1;

/// Whether a head whose hand is `error_m` from the goal is re-aimed.
pub fn aimable(error_m: f32) -> bool {
    (AIM_FROM_M..AIM_UP_TO_M).contains(&error_m)
}

/// One re-aimed head: its angles from the second pass and the goal that pass asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Reaimed {
    /// Row of the batch (the problem) the head belongs to.
    pub row: usize,
    /// The head.
    pub head: usize,
    /// Its angles at `aim`.
    pub theta: [f32; DOF],
    /// The goal the second pass asked for: the problem's moved against the head's miss.
    pub aim: Vec2,
}

/// Passes at most for one head: each after the first asks for the last aim moved against the
/// miss that aim left. On 200 unseen paths a task (seeds 9000 and 11000) three passes reached
/// 0.04–0.31 points more waypoints than one (README, "Continuity and paths").
pub const AIM_PASSES: usize = 3;

/// Re-aims every head of `rows` (encoded problems) whose miss in `raw` (their forward pass,
/// `heads × DOF` values a row) is [`aimable`], of the rows and heads `wanted` says (`wanted(row,
/// head)`): one batched pass over
/// their moved goals, then again for the heads still [`aimable`], up to [`AIM_PASSES`]. Each
/// head's answer is the pass that missed least. Nothing to re-aim is no pass at all.
pub(crate) fn reaim(
    solver: &Solver,
    arm: &Arm,
    rows: &[f32],
    raw: &[f32],
    wanted: impl Fn(usize, usize) -> bool,
) -> Result<Vec<Reaimed>> {
    let n = rows.len() / INPUT_DIM;
    let heads = raw.len() / n.max(1) / DOF;
    let row_of = |t: usize| &rows[t * INPUT_DIM..(t + 1) * INPUT_DIM];
    let goal_of = |t: usize| Vec2::new(rows[t * INPUT_DIM], rows[t * INPUT_DIM + 1]);
    // Every head to re-aim, with the least miss so far (its own, until a pass does better).
    let mut best: Vec<(Reaimed, f32)> = Vec::new();
    // The next pass: which entry of `best` each row is for, and the aim it asks.
    let mut asking: Vec<(usize, Vec2)> = Vec::new();
    for (t, hyps) in raw.chunks_exact(heads * DOF).enumerate() {
        for (head, theta) in hyps.chunks_exact(DOF).enumerate() {
            if !wanted(t, head) {
                continue;
            }
            let theta: [f32; DOF] = std::array::from_fn(|j| theta[j]);
            let miss = arm.end_effector(&theta) - goal_of(t);
            if aimable(miss.length()) {
                asking.push((best.len(), goal_of(t) - miss));
                let own = Reaimed {
                    row: t,
                    head,
                    theta,
                    aim: goal_of(t),
                };
                best.push((own, miss.length()));
            }
        }
    }
    for _ in 0..AIM_PASSES {
        if asking.is_empty() {
            break;
        }
        let mut asked = Vec::with_capacity(asking.len() * INPUT_DIM);
        for &(i, aim) in &asking {
            asked.extend_from_slice(row_of(best[i].0.row));
            let at = asked.len() - INPUT_DIM;
            asked[at] = aim.x;
            asked[at + 1] = aim.y;
        }
        let out = solver.forward_raw(&asked)?;
        let mut next = Vec::new();
        for (&(i, aim), hyps) in asking.iter().zip(out.chunks_exact(heads * DOF)) {
            let (entry, least) = &mut best[i];
            let theta: [f32; DOF] = std::array::from_fn(|j| hyps[entry.head * DOF + j]);
            let miss = arm.end_effector(&theta) - goal_of(entry.row);
            if miss.length() < *least {
                *least = miss.length();
                (entry.theta, entry.aim) = (theta, aim);
            }
            if aimable(miss.length()) {
                next.push((i, aim - miss));
            }
        }
        asking = next;
    }
    // A head no pass brought nearer than its own answer is not re-aimed.
    Ok(best
        .into_iter()
        .map(|(r, _)| r)
        .filter(|r| r.aim != goal_of(r.row))
        .collect())
}

/// Whether a re-aimed head's angles `aimed` replace its own `own` on `problem`: they cost less
/// in the path programme (feasibility first, then the selection score).
pub(crate) fn better(
    task: &Task,
    arm: &Arm,
    problem: &Problem,
    aimed: &[f32; DOF],
    own: &[f32; DOF],
) -> bool {
    let cost = |theta| node_cost(scored(task, arm, theta, problem), REACH_M);
    cost(aimed) < cost(own)
}

/// Head `head` of `problem` re-aimed, as the path programme and [`solve_near`](crate::solve_near)
/// would have it: `Some((angles, aim))` when the head's miss in `hyps` (the problem's forward
/// pass, [`Solver::forward_raw`]) is [`aimable`] and the second pass's answer replaces it, else
/// `None`. Errors: a head the model does not have, `hyps` of another length, or a problem the
/// task refuses.
pub fn reaim_head(
    solver: &Solver,
    problem: &Problem,
    hyps: &[f32],
    head: usize,
) -> Result<Option<([f32; DOF], Vec2)>> {
    let heads = solver.model().meta.architecture.heads;
    if head >= heads || hyps.len() != heads * DOF {
        return Err(Error::BadLength {
            what: "re-aimed head's hypotheses",
            expected: format!("{} values and a head below {heads}", heads * DOF),
            found: hyps.len(),
        });
    }
    let (task, arm) = (solver.task(), solver.arm());
    let row = encode(task, problem)?;
    let own: [f32; DOF] = std::array::from_fn(|j| hyps[head * DOF + j]);
    Ok(reaim(solver, arm, &row, hyps, |_, h| h == head)?
        .into_iter()
        .next()
        .filter(|r| better(task, arm, problem, &r.theta, &own))
        .map(|r| (r.theta, r.aim)))
}
