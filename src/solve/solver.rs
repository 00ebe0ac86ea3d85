//! From problems to joint angles: encode, run the network, pick the best hypothesis, and
//! refine the hypotheses to exact feasibility (with [`crate::refine`]'s method).

use glam::Vec2;

use crate::error::{Error, Result};
use crate::geometry::{Arm, Fold, DOF};
use crate::network::Kernel;
use crate::network::Model;
use crate::solve::{mirrored, refine_starts, Iterate, RefineOptions, Refined, Start};
use crate::task::selection_score;
use crate::task::Outcome;
use crate::task::{decode, encode, INPUT_DIM};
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
    /// Which of the network's hypotheses it chose (0-based, below `hypotheses`).
    pub head: usize,
    /// How many hypotheses the network proposes (its heads).
    pub hypotheses: usize,
    /// Where refinement started from, if the angles were refined ([`Solver::refined_solution`]).
    pub start: Option<Start>,
    /// How the candidate was picked ([`Pick`]): the best score, the feasible one nearest the
    /// previous pose, along a path, or not at all (angles given).
    pub pick: Pick,
    /// Whether the angles are hypothesis `head`'s mirrored pose rather than the hypothesis
    /// itself (the network alone; a refined answer says where it started in `start`).
    pub mirror: bool,
    /// Whether the network alone's answer is that pose (hypothesis `head`'s, mirrored when
    /// `mirror`) with two links folded the other way ([`Fold`]): a candidate the path programme
    /// and [`solve_near`](crate::solve_near) try only where the others would jump.
    pub fold: Option<Fold>,
    /// The goal the network was asked for this answer's hypothesis when it is not the
    /// problem's: the problem's goal moved against the head's miss there, a second pass
    /// ([`reaim_head`](crate::solve::reaim_head)) the path programme and [`solve_near`](crate::solve_near) make, without
    /// refinement, where the heads they follow miss. `None`: the network at the problem's goal.
    pub aim: Option<Vec2>,
    /// `Some(max)` where the network alone's answer is that candidate (hypothesis `head`'s,
    /// mirrored, folded) with its joints near a limit `±max` put at it and, where that is one
    /// joint, the other two re-closed on the goal ([`Family::at_limits_on`](crate::geometry::Family::at_limits_on)): a candidate the path
    /// programme and [`solve_near`](crate::solve_near) try only where the others would miss or
    /// jump.
    pub at_limit: Option<f32>,
    /// Whether the network alone's answer is that candidate (hypothesis `head`'s, mirrored,
    /// folded) with its base turned until its first joint is out of the obstacle it was in and
    /// the other two joints re-closed on the goal ([`Task::turned_clear`]): a candidate the path
    /// programme and [`solve_near`](crate::solve_near) try only where the others would miss or
    /// jump.
    pub cleared: bool,
}

impl Solution {
    /// The network-alone candidate this answer's labels name: hypothesis `head` of `hyps`
    /// (one problem's raw outputs, `hypotheses × DOF` values from [`Solver::forward_raw`], at
    /// `aim` when that is set: `problem` with its goal replaced), its mirrored pose across the
    /// base–goal line (`problem`'s goal) when `mirror`, then folded by `fold`, then its joints
    /// near a limit put at it (where that is one joint, the other two re-closed on the goal:
    /// [`Family::at_limits_on`](crate::geometry::Family::at_limits_on)) when `at_limit`, or its base turned until its first joint is out
    /// of the obstacle it was in ([`Task::turned_clear`]) when `cleared`. A network-alone
    /// answer's `theta` is this candidate; a refined one started from it or from `start`.
    pub fn candidate(&self, task: &Task, arm: &Arm, hyps: &[f32], problem: &Problem) -> [f32; DOF] {
        let goal = problem.goal;
        let theta: [f32; DOF] = std::array::from_fn(|j| hyps[self.head * DOF + j]);
        let theta = if self.mirror {
            mirrored(&theta, goal)
        } else {
            theta
        };
        let theta = match self.fold {
            Some(fold) => fold.apply(&theta, &arm.joint_positions(&theta)).0,
            None => theta,
        };
        let theta = self
            .at_limit
            .and_then(|max| arm.family().at_limits_on(&theta, max, goal))
            .unwrap_or(theta);
        if self.cleared {
            task.turned_clear(arm, &theta, problem).unwrap_or(theta)
        } else {
            theta
        }
    }
}

/// How a [`Solution`]'s candidate was picked among the network's hypotheses (and their
/// mirrored poses, and their refined versions when refining).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pick {
    /// The lowest selection score (error + violations): [`Solver::solve`], and
    /// [`solve_near`](crate::solve_near) when no candidate is feasible.
    Best,
    /// The feasible candidate nearest to the previous pose ([`solve_near`](crate::solve_near)).
    Nearest,
    /// The path's dynamic programme ([`solve_path`](crate::solve_path)).
    Path,
    /// A drag's swing to another branch ([`solve_drag`](crate::solve_drag)): the previous pose
    /// moved part of the way to the answer [`solve_near`](crate::solve_near) picked, which was
    /// a jump away (or, keeping a swing's pace, more than a swing's step); the other labels name
    /// that answer.
    Swing,
    /// A pose of a jump the path's programme was left with, spread over a stretch of waypoints
    /// ([`solve_path`](crate::solve_path) without refinement): one joint a share of the way from
    /// the pose before the stretch to the pose after it, the other two re-closed on the goal
    /// ([`Arm::with_joint_at`](crate::Arm::with_joint_at)). No candidate of the network's:
    /// `head` is that of the candidate it replaced, and the other labels are unset.
    Spread,
    /// No pick: angles the caller gave, scored ([`Solver::solution`]).
    Given,
}

impl Pick {
    /// One word: `best`, `nearest`, `path`, `swing`, `spread` or `given`.
    pub fn name(self) -> &'static str {
        match self {
            Pick::Best => "best",
            Pick::Nearest => "nearest",
            Pick::Path => "path",
            Pick::Swing => "swing",
            Pick::Spread => "spread",
            Pick::Given => "given",
        }
    }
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
        let out = self.kernel.forward(rows)?;
        finite_outputs(&out)?;
        Ok(out)
    }

    /// [`Solver::forward_raw`] into a caller's buffer of `N × heads × DOF` values.
    pub fn forward_raw_into(&self, rows: &[f32], out: &mut [f32]) -> Result<()> {
        rows_in(rows)?;
        self.kernel.forward_into(rows, out)?;
        finite_outputs(out)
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
                Solution {
                    pick: Pick::Best,
                    ..self.solution(theta, problem, head)
                }
            })
            .collect())
    }

    /// Solves one problem.
    pub fn solve(&self, problem: &Problem) -> Result<Solution> {
        Ok(self.solve_batch(std::slice::from_ref(problem))?[0])
    }

    /// Scores given angles on a problem as a [`Solution`] of hypothesis `head` ([`Pick::Given`],
    /// not mirrored, not folded, not refined).
    pub fn solution(&self, theta: [f32; DOF], problem: &Problem, head: usize) -> Solution {
        let points = self.arm().joint_positions(&theta);
        Solution {
            theta,
            points,
            outcome: Outcome::at(&self.task, &theta, &points, problem),
            head,
            hypotheses: self.model.meta.architecture.heads,
            start: None,
            pick: Pick::Given,
            mirror: false,
            fold: None,
            aim: None,
            at_limit: None,
            cleared: false,
        }
    }

    /// A [`Refined`] answer of [`Solver::solve_refined`] as a [`Solution`]: its angles, the
    /// hypothesis the network chose and the start refinement succeeded from, apart.
    pub fn refined_solution(&self, refined: &Refined, problem: &Problem) -> Solution {
        Solution {
            start: Some(refined.start),
            pick: Pick::Best,
            ..self.solution(refined.theta, problem, refined.head.unwrap_or(0))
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

/// Output values of one problem that [`Solver::solve_refined`] keeps on the stack (eight
/// heads); a model with more heads uses the heap.
const STACK_OUTPUTS: usize = 8 * DOF;

/// Network hypotheses as refinement starts: best first, then their mirror images.
impl Solver {
    /// Solves with the network, then refines its hypotheses best first (by
    /// [`selection_score`]), then their [`mirrored`] poses and, if none succeeds, random restarts.
    pub fn solve_refined_batch(
        &self,
        problems: &[Problem],
        options: &RefineOptions,
    ) -> Result<Vec<Refined>> {
        if problems.is_empty() {
            return Ok(Vec::new());
        }
        let mut rows = Vec::with_capacity(problems.len() * INPUT_DIM);
        for p in problems {
            rows.extend_from_slice(&encode(self.task(), p)?);
        }
        let raw = self.forward_raw(&rows)?;
        let outputs = raw.len() / problems.len();
        problems
            .iter()
            .zip(raw.chunks_exact(outputs))
            .map(|(problem, hyps)| self.refine_hypotheses(problem, hyps, options, &mut |_| {}))
            .collect()
    }

    /// [`Solver::solve_refined_batch`] for one problem, without allocating for models of up
    /// to eight heads (the path a live page or a control loop takes).
    pub fn solve_refined(&self, problem: &Problem, options: &RefineOptions) -> Result<Refined> {
        let row = encode(self.task(), problem)?;
        let outputs = self.model().meta.architecture.heads * DOF;
        let mut stack = [0f32; STACK_OUTPUTS];
        let mut heap = Vec::new();
        let hyps = if outputs <= STACK_OUTPUTS {
            &mut stack[..outputs]
        } else {
            heap.resize(outputs, 0.0);
            &mut heap[..]
        };
        self.forward_raw_into(&row, hyps)?;
        self.refine_hypotheses(problem, hyps, options, &mut |_| {})
    }

    /// [`Solver::solve_refined`] that also returns every Levenberg–Marquardt iterate of every
    /// start it tried, in order (each start named as in [`Refined::start`]): what a page shows
    /// when it steps through a refinement.
    pub fn refine_iterates(
        &self,
        problem: &Problem,
        options: &RefineOptions,
    ) -> Result<(Refined, Vec<Iterate>)> {
        let row = encode(self.task(), problem)?;
        let hyps = self.forward_raw(&row)?;
        let mut iterates = Vec::new();
        let r = self.refine_hypotheses(problem, &hyps, options, &mut |i| iterates.push(i))?;
        Ok((r, iterates))
    }

    /// Refines one problem's raw network outputs (`heads × DOF` angles); `visit` sees every
    /// iterate, its start named as the result's is.
    fn refine_hypotheses(
        &self,
        problem: &Problem,
        hyps: &[f32],
        options: &RefineOptions,
        visit: &mut impl FnMut(Iterate),
    ) -> Result<Refined> {
        // `hyps` come from `forward_raw`/`forward_raw_into`, which refuse non-finite outputs.
        let heads = hyps.len() / DOF;
        let head = |h: usize| -> [f32; DOF] { std::array::from_fn(|j| hyps[h * DOF + j]) };
        // Heads best first, each scored once.
        let mut order: Vec<(f32, usize)> = Vec::new();
        if heads > 1 {
            order.extend((0..heads).map(|h| {
                let score = selection_score(self.task(), self.arm(), &head(h), problem);
                (score, h)
            }));
            order.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        let ranked = |k: usize| order.get(k).map_or(k, |&(_, h)| h);
        let start = |k: usize| {
            if k < heads {
                head(ranked(k))
            } else {
                mirrored(&head(ranked(k - heads)), problem.goal)
            }
        };
        // The caller's start k is a hypothesis (the k-th best) or the mirror of one.
        let named = |s: Start| match s {
            Start::Given(k) if k < heads => Start::Hypothesis(ranked(k)),
            Start::Given(k) => Start::Mirror(ranked(k - heads)),
            other => other,
        };
        let mut r = refine_starts(
            self.task(),
            self.arm(),
            problem,
            2 * heads,
            start,
            options,
            &mut |i: Iterate| {
                visit(Iterate {
                    start: named(i.start),
                    ..i
                })
            },
        )?;
        r.start = named(r.start);
        r.head = Some(ranked(0));
        Ok(r)
    }
}

/// Largest |angle| (radians) accepted from the network: far beyond any trained model's
/// outputs, and small enough that sums of angles and their sines stay finite.
pub const MAX_OUTPUT_ANGLE: f32 = 1e3;

/// Finite weights can still overflow to ∞ (or ∞ − ∞ = NaN) on a large input, or give angles
/// so large that forward kinematics overflows: such an output is an error, never an answer.
fn finite_outputs(out: &[f32]) -> Result<()> {
    match out
        .iter()
        .position(|v| !v.is_finite() || v.abs() > MAX_OUTPUT_ANGLE)
    {
        Some(index) if !out[index].is_finite() => Err(Error::NonFiniteOutput {
            index,
            value: out[index],
        }),
        Some(index) => Err(Error::OutOfRange {
            what: "network output angle (radians)",
            min: -MAX_OUTPUT_ANGLE,
            max: MAX_OUTPUT_ANGLE,
            value: out[index],
        }),
        None => Ok(()),
    }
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
