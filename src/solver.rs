//! From problems to joint angles: encode, run the network, pick the best hypothesis.

use glam::Vec2;

use crate::arm::{Arm, DOF};
use crate::checkpoint::Model;
use crate::encoding::{decode, encode, INPUT_DIM};
use crate::error::{Error, Result};
use crate::kernel::Kernel;
use crate::metrics::Outcome;
use crate::penalty::joint_limit_violation;
use crate::task::{Problem, Task, TaskId};

/// A solved problem: the angles, where they put the arm, and how well they do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution {
    /// Relative joint angles (radians).
    pub theta: [f32; DOF],
    /// p1, p2 and the end effector (metres).
    pub points: [Vec2; DOF],
    /// Error and violations.
    pub outcome: Outcome,
    /// Which of the network's hypotheses was chosen.
    pub head: usize,
}

/// A loaded model ready to solve its task.
#[derive(Clone, Debug)]
pub struct Solver {
    model: Model,
    task: Task,
    /// The network's weights packed for inference; `model.mlp` stays the reference.
    kernel: Kernel,
}

impl Solver {
    /// Wraps a loaded model.
    pub fn new(model: Model) -> Self {
        let task = model.task();
        let kernel = Kernel::from_mlp(&model.mlp)
            .expect("invariant: an Mlp's layers chain from the input row to its outputs");
        Self {
            model,
            task,
            kernel,
        }
    }

    /// Loads a model file (see [`Model::from_bytes`]).
    pub fn from_bytes(bytes: &[u8], task: Option<TaskId>) -> Result<Self> {
        Ok(Self::new(Model::from_bytes(bytes, task)?))
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The task it solves.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The arm it was trained on.
    pub fn arm(&self) -> &Arm {
        &self.model.meta.arm
    }

    /// The raw network on `rows` (`N × INPUT_DIM` values): `N × heads × DOF` angles.
    pub fn forward_raw(&self, rows: &[f32]) -> Result<Vec<f32>> {
        rows_in(rows)?;
        // The packed kernel, held to candle's `Mlp::forward` within 1e-5 by its tests.
        self.kernel.forward(rows)
    }

    /// [`Solver::forward_raw`] into a caller's buffer of `N × heads × DOF` values.
    pub fn forward_raw_into(&self, rows: &[f32], out: &mut [f32]) -> Result<()> {
        rows_in(rows)?;
        self.kernel.forward_into(rows, out)
    }

    /// The network on `rows`, one hypothesis chosen per row: `N × DOF` angles (radians).
    pub fn forward(&self, rows: &[f32]) -> Result<Vec<f32>> {
        let raw = self.forward_raw(rows)?;
        let heads = self.model.meta.architecture.heads;
        if heads == 1 {
            return Ok(raw);
        }
        let mut out = Vec::with_capacity(raw.len() / heads);
        for (row, hyps) in rows
            .chunks_exact(INPUT_DIM)
            .zip(raw.chunks_exact(heads * DOF))
        {
            let problem = decode(row)?;
            let (_, theta) = self.best_head(hyps, &problem);
            out.extend_from_slice(&theta);
        }
        Ok(out)
    }

    /// Solves many problems in one batch.
    pub fn solve_batch(&self, problems: &[Problem]) -> Result<Vec<Solution>> {
        let mut rows = Vec::with_capacity(problems.len() * INPUT_DIM);
        for p in problems {
            rows.extend_from_slice(&encode(&self.task, p)?);
        }
        if problems.is_empty() {
            return Ok(Vec::new());
        }
        let raw = self.forward_raw(&rows)?;
        let heads = self.model.meta.architecture.heads;
        Ok(problems
            .iter()
            .zip(raw.chunks_exact(heads * DOF))
            .map(|(problem, hyps)| {
                let (head, theta) = self.best_head(hyps, problem);
                self.solution(theta, problem, head)
            })
            .collect())
    }

    /// Solves one problem.
    pub fn solve(&self, problem: &Problem) -> Result<Solution> {
        Ok(self.solve_batch(std::slice::from_ref(problem))?[0])
    }

    /// Scores given angles on a problem as a [`Solution`].
    pub fn solution(&self, theta: [f32; DOF], problem: &Problem, head: usize) -> Solution {
        let arm = self.arm();
        Solution {
            theta,
            points: arm.joint_positions(&theta),
            outcome: Outcome::of(&self.task, arm, &theta, problem),
            head,
        }
    }

    /// The hypothesis with the lowest [`selection_score`].
    fn best_head(&self, hyps: &[f32], problem: &Problem) -> (usize, [f32; DOF]) {
        hyps.chunks_exact(DOF)
            .map(|h| [h[0], h[1], h[2]])
            .enumerate()
            .min_by(|a, b| {
                let sa = selection_score(&self.task, self.arm(), &a.1, problem);
                let sb = selection_score(&self.task, self.arm(), &b.1, problem);
                sa.total_cmp(&sb)
            })
            .expect("invariant: a model has at least one head")
    }
}

/// Weight of a unit of violation (radian or metre) against a metre of end-effector error.
pub const VIOLATION_WEIGHT: f32 = 10.0;

/// How bad a hypothesis is: end-effector error (m) plus weighted violation amounts.
pub fn selection_score(task: &Task, arm: &Arm, theta: &[f32; DOF], problem: &Problem) -> f32 {
    let points = arm.joint_positions(theta);
    let mut violation = 0.0;
    if let Some(max) = task.joint_limit() {
        violation += theta
            .iter()
            .map(|&t| joint_limit_violation(t, max).max(0.0))
            .sum::<f32>();
    }
    for circle in task.circles(problem) {
        violation += task
            .collision
            .clearances(&points, task.link_radius, circle)
            .iter()
            .map(|&c| (-c).max(0.0))
            .sum::<f32>();
    }
    (points[DOF - 1] - problem.goal).length() + VIOLATION_WEIGHT * violation
}

fn rows_in(rows: &[f32]) -> Result<usize> {
    if rows.is_empty() || !rows.len().is_multiple_of(INPUT_DIM) {
        return Err(Error::BadLength {
            what: "encoded rows",
            expected: format!("a positive multiple of {INPUT_DIM}"),
            found: rows.len(),
        });
    }
    if let Some(&v) = rows.iter().find(|v| !v.is_finite()) {
        return Err(Error::NonFinite {
            what: "encoded row value",
            value: v,
        });
    }
    Ok(rows.len() / INPUT_DIM)
}
