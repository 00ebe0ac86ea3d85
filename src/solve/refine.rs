//! Refinement to exact feasibility, and the numerical IK baseline that is the same method.
//!
//! Projected Levenberg–Marquardt on the end-effector position. Joint limits are kept by
//! projection: angles are clamped to the box, and a joint at its limit that the descent
//! direction pushes outward is held there for the step so the others take up the motion.
//! Obstacles enter as penalty residuals: a checked part (a point, or under the whole-arm model
//! the closest point of a link capsule) closer than a small safety margin to a circle
//! contributes `w · (margin − clearance)`, so a converged part lies strictly outside.
//! Points, errors and clearances are f32 through the same forward kinematics and tests as
//! [`Outcome`], so "converged" here means "succeeds" there; only the 3 × 3 solve is f64.

use std::fmt;

use glam::Vec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::{finite, Error, Result};
use crate::geometry::Circle;
use crate::geometry::{closest_fraction, link_segments, CollisionModel, LinkBounds};
use crate::geometry::{wrap_angle, Arm, DOF};
use crate::task::selection_score;
use crate::task::Outcome;
use crate::task::{Problem, Task};

/// The fixed start of the numerical baseline (radians): bent, away from the straight-arm
/// singularity, inside every task's limits.
pub const HOME_POSE: [f32; DOF] = [0.0, 1.0, 1.0];

/// Damping above which a start counts as stuck in a local minimum (no step lowers the cost).
const STUCK_DAMPING: f64 = 1e8;
/// Smallest damping, so the rank-2 normal equations stay solvable.
const MIN_DAMPING: f64 = 1e-6;
/// Draws per random restart while the drawn pose collides.
const START_DRAWS: usize = 8;

/// How hard to refine: iteration budget, restarts, tolerance and the penalty's settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefineOptions {
    /// Levenberg–Marquardt iterations (cost evaluations) per given start at most.
    pub iterations: usize,
    /// Iterations per random restart at most.
    pub restart_iterations: usize,
    /// Random starts, uniform over the joint range (redrawn while they collide), tried after
    /// the given ones fail; seeded by `seed` and the problem.
    pub restarts: usize,
    /// Success: end-effector error below this (metres) and no constraint violated.
    pub tolerance_m: f32,
    /// Clearance (metres) the obstacle penalty aims for; a point counts as out at half of it.
    pub margin_m: f32,
    /// Weight of a metre of obstacle penetration against a metre of end-effector error.
    pub obstacle_weight: f32,
    /// Initial damping λ (m²).
    pub damping: f32,
    /// Seed of the random restarts (the same seed gives the same answer).
    pub seed: u64,
}

impl RefineOptions {
    /// Refining a network's hypotheses: 20 iterations per start; if none succeeds, the
    /// numerical baseline's random restarts (the same ones, 100 iterations each), so the
    /// network path gives up only where the baseline's restarts would too.
    pub const NETWORK: Self = Self {
        iterations: 20,
        restart_iterations: 100,
        restarts: 10,
        tolerance_m: 1e-5,
        margin_m: 5e-6,
        obstacle_weight: 10.0,
        damping: 1e-3,
        seed: 0,
    };

    /// The numerical baseline, as Jacobian IK libraries run it: 100 iterations per start and
    /// up to 10 random restarts.
    pub const NUMERICAL: Self = Self {
        iterations: 100,
        restart_iterations: 100,
        ..Self::NETWORK
    };

    /// The same options without random restarts.
    pub fn without_restarts(self) -> Self {
        Self {
            restarts: 0,
            ..self
        }
    }

    fn check(&self) -> Result<()> {
        let positive = |what, value: f32, max: f32| {
            finite(what, value)?;
            if value > 0.0 && value <= max {
                Ok(())
            } else {
                Err(Error::OutOfRange {
                    what,
                    min: f32::MIN_POSITIVE,
                    max,
                    value,
                })
            }
        };
        positive("refine tolerance_m", self.tolerance_m, 1.0)?;
        positive("refine margin_m", self.margin_m, 1.0)?;
        positive("refine obstacle_weight", self.obstacle_weight, 1e6)?;
        positive("refine damping", self.damping, 1e6)?;
        Ok(())
    }
}

impl Default for RefineOptions {
    fn default() -> Self {
        Self::NETWORK
    }
}

/// A refined solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Refined {
    /// Relative joint angles (radians).
    pub theta: [f32; DOF],
    /// Error and violations, scored like any solution.
    pub outcome: Outcome,
    /// Whether every constraint holds: error below the tolerance and no violation.
    pub success: bool,
    /// Iterations used over all starts.
    pub iterations: usize,
    /// The start the answer came from.
    pub start: Start,
    /// For [`Solver::solve_refined`](crate::Solver::solve_refined), the hypothesis the network alone would have chosen
    /// (the one [`Solver::solve`](crate::Solver::solve) returns); `None` for [`refine`].
    pub head: Option<usize>,
}

/// Where a refined answer started from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Start {
    /// `starts[k]` of [`refine`].
    Given(usize),
    /// The network's hypothesis (head) `h` ([`Solver::solve_refined`](crate::Solver::solve_refined)).
    Hypothesis(usize),
    /// The [`mirrored`] pose of hypothesis `h`.
    Mirror(usize),
    /// Random restart `k` (0-based), tried after every other start failed.
    Restart(usize),
    /// The previous pose of a drag or a path (`solve_near`, `solve_path`), or, where a path's
    /// jump was bridged, its neighbour's pose or the mirror of the pose there.
    Previous,
    /// A pose with joint `j` at one of its limits and the other two joints reaching the goal
    /// ([`Arm::with_joint_at`](crate::Arm::with_joint_at)): where a path that still jumped was
    /// solved again over refined candidates (`solve_path`).
    JointLimit(usize),
}

impl Start {
    /// The kind of start as one word: `given`, `hypothesis`, `mirror`, `restart`, `previous`
    /// or `limit`.
    pub fn kind(self) -> &'static str {
        match self {
            Start::Given(_) => "given",
            Start::Hypothesis(_) => "hypothesis",
            Start::Mirror(_) => "mirror",
            Start::Restart(_) => "restart",
            Start::Previous => "previous",
            Start::JointLimit(_) => "limit",
        }
    }

    /// The 0-based index within its kind.
    pub fn index(self) -> usize {
        match self {
            Start::Given(k)
            | Start::Hypothesis(k)
            | Start::Mirror(k)
            | Start::Restart(k)
            | Start::JointLimit(k) => k,
            Start::Previous => 0,
        }
    }
}

/// 1-based and readable: `start 1`, `hypothesis 2`, `mirror of hypothesis 2`, `restart 3`,
/// `the previous pose`, `joint 3 at its limit`.
impl fmt::Display for Start {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Start::Given(k) => write!(f, "start {}", k + 1),
            Start::Hypothesis(h) => write!(f, "hypothesis {}", h + 1),
            Start::Mirror(h) => write!(f, "mirror of hypothesis {}", h + 1),
            Start::Restart(k) => write!(f, "restart {}", k + 1),
            Start::Previous => write!(f, "the previous pose"),
            Start::JointLimit(j) => write!(f, "joint {} at its limit", j + 1),
        }
    }
}

/// Refines `starts` in order (then random restarts) until one succeeds; otherwise returns
/// the best by [`selection_score`].
///
/// ```
/// use ldl_ik::{refine, Arm, RefineOptions, TaskId};
/// let task = TaskId::PJl.task();
/// let problem = task.problem(glam::Vec2::new(1.0, 1.5), &[]).unwrap();
/// let r = refine(&task, &Arm::default(), &problem, &[[0.3, 0.5, 0.2]], &RefineOptions::NETWORK).unwrap();
/// assert!(r.success && r.outcome.error_m < 1e-5);
/// ```
pub fn refine(
    task: &Task,
    arm: &Arm,
    problem: &Problem,
    starts: &[[f32; DOF]],
    options: &RefineOptions,
) -> Result<Refined> {
    for &v in starts.iter().flatten() {
        finite("refinement start angle", v)?;
    }
    refine_starts(
        task,
        arm,
        problem,
        starts.len(),
        |k| starts[k],
        options,
        &mut |_| {},
    )
}

/// One Levenberg–Marquardt iterate, as `refine_starts` reports them to its observer: the
/// start being refined (`Start::Given(k)` for the caller's start `k`, or a restart), the
/// angles (the projected start itself, then every accepted step) and their end-effector error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iterate {
    pub start: Start,
    pub theta: [f32; DOF],
    pub error_m: f32,
}

/// [`refine`] over `count` starts made on demand by `start(k)` (finite, checked by the
/// caller), so that starts never needed are never made. `visit` sees every iterate of every
/// start tried, in order (a no-op closure costs nothing).
pub(crate) fn refine_starts(
    task: &Task,
    arm: &Arm,
    problem: &Problem,
    count: usize,
    start: impl Fn(usize) -> [f32; DOF],
    options: &RefineOptions,
    visit: &mut impl FnMut(Iterate),
) -> Result<Refined> {
    options.check()?;
    if count == 0 && options.restarts == 0 {
        return Err(Error::BadLength {
            what: "refinement starts",
            expected: "at least one when there are no restarts".to_owned(),
            found: 0,
        });
    }
    let lm = Lm {
        task,
        arm,
        problem,
        options,
    };
    let mut rng: Option<ChaCha8Rng> = None;
    let mut used = 0;
    let mut best: Option<(f32, [f32; DOF], Start)> = None;
    for k in 0..count + options.restarts {
        let (theta, budget) = if k < count {
            (start(k), options.iterations)
        } else {
            let rng = rng.get_or_insert_with(|| {
                ChaCha8Rng::seed_from_u64(problem_seed(options.seed, problem))
            });
            (lm.random_start(rng), options.restart_iterations)
        };
        let from = if k < count {
            Start::Given(k)
        } else {
            Start::Restart(k - count)
        };
        let (theta, iterations, converged) = lm.run(theta, budget, &mut |theta, error_m| {
            visit(Iterate {
                start: from,
                theta: *theta,
                error_m,
            })
        });
        used += iterations;
        if converged {
            return Ok(lm.result(theta, used, from));
        }
        let score = selection_score(task, arm, &theta, problem);
        if best.is_none_or(|(s, _, _)| score < s) {
            best = Some((score, theta, from));
        }
    }
    let (_, theta, from) = best.expect("invariant: at least one start was refined");
    Ok(lm.result(theta, used, from))
}

/// `theta` reflected across the line from the base through `goal`: the same end-effector
/// position with the bends the other way (radians, base angle wrapped into `[-π, π]`).
///
/// A hypothesis that reaches round the wrong side of an obstacle or into a joint limit often
/// has a feasible mirror image, which makes it a cheap second start.
pub fn mirrored(theta: &[f32; DOF], goal: Vec2) -> [f32; DOF] {
    mirrored_about(theta, goal.y.atan2(goal.x))
}

/// [`mirrored`] across the line from the base at `axis` radians (the goal's direction), for
/// callers that mirror several poses towards one goal.
pub(crate) fn mirrored_about(theta: &[f32; DOF], axis: f32) -> [f32; DOF] {
    let base = wrap_angle(2.0 * axis - theta[0]);
    std::array::from_fn(|j| if j == 0 { base } else { -theta[j] })
}

/// One problem's Levenberg–Marquardt.
struct Lm<'a> {
    task: &'a Task,
    arm: &'a Arm,
    problem: &'a Problem,
    options: &'a RefineOptions,
}

/// The least-squares model at one θ: cost, normal matrix `JᵀJ`, gradient `Jᵀr`, and whether
/// θ already succeeds (with the obstacle margin halved as slack).
struct Linearized {
    cost: f64,
    /// End-effector error (m).
    error: f32,
    normal: [[f64; DOF]; DOF],
    gradient: [f64; DOF],
    converged: bool,
}

impl Lm<'_> {
    /// Refines one start: `(θ, iterations used, converged)`; `visit` sees the projected start
    /// and every accepted iterate with its end-effector error.
    fn run(
        &self,
        start: [f32; DOF],
        budget: usize,
        visit: &mut impl FnMut(&[f32; DOF], f32),
    ) -> ([f32; DOF], usize, bool) {
        let mut theta = self.project(start);
        let mut here = self.linearize(&theta);
        visit(&theta, here.error);
        let mut lambda = f64::from(self.options.damping);
        for it in 0..budget {
            if here.converged {
                return (theta, it, true);
            }
            if lambda > STUCK_DAMPING {
                return (theta, it, false);
            }
            let step = self.step(&theta, &here, lambda);
            let candidate = self.project(std::array::from_fn(|j| theta[j] + step[j] as f32));
            let there = self.linearize(&candidate);
            if there.cost < here.cost {
                theta = candidate;
                here = there;
                visit(&theta, here.error);
                lambda = (lambda * 0.3).max(MIN_DAMPING);
            } else {
                lambda *= 10.0;
            }
        }
        (theta, budget, here.converged)
    }

    /// Scores the final angles.
    fn result(&self, theta: [f32; DOF], iterations: usize, start: Start) -> Refined {
        let outcome = Outcome::of(self.task, self.arm, &theta, self.problem);
        Refined {
            theta,
            outcome,
            success: outcome.success(self.options.tolerance_m),
            iterations,
            start,
            head: None,
        }
    }

    /// A uniform pose within the chain's limits, redrawn a few times while it collides under the
    /// task's model.
    fn random_start(&self, rng: &mut ChaCha8Rng) -> [f32; DOF] {
        let (lower, upper) = (self.task.chain.lower(), self.task.chain.upper());
        let mut theta = [0.0; DOF];
        for _ in 0..START_DRAWS {
            theta = std::array::from_fn(|j| rng.random_range(lower[j]..=upper[j]));
            let points = self.arm.joint_positions(&theta);
            if !self
                .task
                .circles(self.problem)
                .any(|c| self.task.pose_hits(&points, c))
            {
                break;
            }
        }
        theta
    }

    /// Checked part `j` against `circle`: its point nearest the circle, that point's Jacobian
    /// (metres per radian) and the part's clearance (metres).
    fn part(
        &self,
        j: usize,
        points: &[Vec2; DOF],
        jac: &[[Vec2; DOF]; DOF],
        circle: &Circle,
    ) -> (Vec2, [Vec2; DOF], f32) {
        match self.task.collision {
            CollisionModel::Joints => (points[j], jac[j], circle.clearance(points[j])),
            CollisionModel::Arm => {
                // The closest point moves with the link's ends; its fraction is held fixed
                // (the distance's gradient, by the envelope theorem).
                let (a, b) = link_segments(points)[j];
                let t = closest_fraction(a, b, circle.center);
                let q = a + t * (b - a);
                let ja = if j == 0 {
                    [Vec2::ZERO; DOF]
                } else {
                    jac[j - 1]
                };
                let jq = std::array::from_fn(|k| (1.0 - t) * ja[k] + t * jac[j][k]);
                let clearance =
                    (q - circle.center).length() - circle.radius - self.task.link_radius;
                (q, jq, clearance)
            }
        }
    }

    /// Clamps to the joint limits, if the task has them.
    fn project(&self, theta: [f32; DOF]) -> [f32; DOF] {
        match self.task.joint_limit() {
            Some(max) => theta.map(|t| t.clamp(-max, max)),
            None => theta,
        }
    }

    fn linearize(&self, theta: &[f32; DOF]) -> Linearized {
        let (points, jac) = self.arm.joint_jacobians(theta);
        let mut normal = [[0f64; DOF]; DOF];
        let mut gradient = [0f64; DOF];
        let mut add_row = |row: [f64; DOF], residual: f64| {
            for a in 0..DOF {
                gradient[a] += row[a] * residual;
                for b in 0..DOF {
                    normal[a][b] += row[a] * row[b];
                }
            }
        };
        let delta = points[DOF - 1] - self.problem.goal;
        let error = delta.length();
        let ee = &jac[DOF - 1];
        add_row(ee.map(|c| f64::from(c.x)), f64::from(delta.x));
        add_row(ee.map(|c| f64::from(c.y)), f64::from(delta.y));
        let mut cost = 0.5 * f64::from(delta.length_squared());
        let margin = self.options.margin_m;
        let w = f64::from(self.options.obstacle_weight);
        let mut outside = true;
        // A part its bound clears by more than the margin adds no row and is outside: the
        // circles and parts the bounds skip change nothing (`Task::near_circles`).
        let bounds = LinkBounds::of(&points, self.task.link_radius + margin);
        for circle in self.task.near_circles(&bounds, self.problem) {
            for j in 0..DOF {
                if bounds.part_clear(self.task.collision, j, &points, margin, circle) {
                    continue;
                }
                let (p, jp, clearance) = self.part(j, &points, &jac, circle);
                outside &= clearance >= 0.5 * margin;
                if clearance < margin {
                    // Outward normal; a point on the centre is pushed away from the base.
                    let away = (p - circle.center)
                        .try_normalize()
                        .or_else(|| p.try_normalize())
                        .unwrap_or(Vec2::X);
                    let residual = w * f64::from(margin - clearance);
                    cost += 0.5 * residual * residual;
                    add_row(jp.map(|c| -w * f64::from(away.dot(c))), residual);
                }
            }
        }
        Linearized {
            cost,
            error,
            normal,
            gradient,
            converged: outside && error < self.options.tolerance_m,
        }
    }

    /// The damped Gauss–Newton step, holding joints that sit at a limit the descent pushes past.
    fn step(&self, theta: &[f32; DOF], here: &Linearized, lambda: f64) -> [f64; DOF] {
        let held: [bool; DOF] = match self.task.joint_limit() {
            Some(max) => std::array::from_fn(|j| {
                let g = here.gradient[j];
                (theta[j] >= max && g < 0.0) || (theta[j] <= -max && g > 0.0)
            }),
            None => [false; DOF],
        };
        let mut a = here.normal;
        let mut b = here.gradient.map(|g| -g);
        for j in 0..DOF {
            a[j][j] += lambda;
            if held[j] {
                a[j] = [0.0; DOF];
                for row in a.iter_mut() {
                    row[j] = 0.0;
                }
                a[j][j] = 1.0;
                b[j] = 0.0;
            }
        }
        solve3(&a, &b)
    }
}

/// The restart seed for one problem: `seed` mixed with the problem's bits (splitmix64), so
/// that different problems get different restarts and the same problem the same ones.
fn problem_seed(seed: u64, problem: &Problem) -> u64 {
    let mix = |h: u64, v: f32| {
        let mut z = (h ^ u64::from(v.to_bits())).wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let mut h = mix(seed, problem.goal.x);
    h = mix(h, problem.goal.y);
    for o in &problem.obstacles {
        h = mix(h, o.circle.center.x);
        h = mix(h, o.circle.center.y);
        h = mix(h, o.circle.radius);
    }
    h
}

/// Solves the symmetric positive definite 3 × 3 system `a x = b` (Cramer's rule).
fn solve3(a: &[[f64; DOF]; DOF], b: &[f64; DOF]) -> [f64; DOF] {
    let det = |m: &[[f64; DOF]; DOF]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    if d.abs() < f64::MIN_POSITIVE || !d.is_finite() {
        return [0.0; DOF];
    }
    std::array::from_fn(|j| {
        let mut m = *a;
        for (row, &v) in m.iter_mut().zip(b) {
            row[j] = v;
        }
        det(&m) / d
    })
}
