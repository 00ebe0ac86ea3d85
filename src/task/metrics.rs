//! Per-instance outcomes and the summary the paper's Table 1 reports (with the true Euclidean error).

use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::geometry::{link_segments, segment_clearance, CollisionModel, LinkBounds};
use crate::geometry::{Arm, DOF};
use crate::task::{Problem, Task, TaskId};

/// Which constraints a solution violates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Violations {
    /// Joint `j` is past its limit (`|θj| > θmax`).
    pub joint_limit: [bool; DOF],
    /// Part `j` checked by the task's collision model (point p1, p2, end effector, or link
    /// j + 1) overlaps some obstacle: what success means.
    pub collision: [bool; DOF],
    /// Checked point `j` is strictly inside some obstacle (the paper's check, every task).
    #[serde(default)]
    pub point_collision: [bool; DOF],
    /// Link `j + 1` (with the task's link radius) overlaps some obstacle (every task).
    #[serde(default)]
    pub link_collision: [bool; DOF],
}

impl Violations {
    /// Whether any joint is past its limit.
    pub fn any_joint_limit(&self) -> bool {
        self.joint_limit.iter().any(|&v| v)
    }
    /// Whether any part the task's collision model checks collides.
    pub fn any_collision(&self) -> bool {
        self.collision.iter().any(|&v| v)
    }
    /// Whether any checked point (p1, p2, end effector) is inside an obstacle.
    pub fn any_point_collision(&self) -> bool {
        self.point_collision.iter().any(|&v| v)
    }
    /// Whether any link overlaps an obstacle.
    pub fn any_link_collision(&self) -> bool {
        self.link_collision.iter().any(|&v| v)
    }
    /// Whether nothing is violated.
    pub fn none(&self) -> bool {
        !self.any_joint_limit() && !self.any_collision()
    }
}

/// How one solution scores on its problem.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// Euclidean end-effector error in metres (not the paper's `‖Δ‖/√2`).
    pub error_m: f32,
    /// The violated constraints.
    pub violations: Violations,
}

impl Outcome {
    /// Scores `theta` (radians) on `problem`.
    pub fn of(task: &Task, arm: &Arm, theta: &[f32; DOF], problem: &Problem) -> Self {
        Self::at(task, theta, &arm.joint_positions(theta), problem)
    }

    /// [`Outcome::of`] `theta` whose joint positions `points` the caller already has.
    pub(crate) fn at(
        task: &Task,
        theta: &[f32; DOF],
        points: &[Vec2; DOF],
        problem: &Problem,
    ) -> Self {
        let joint_limit = match task.joint_limit() {
            Some(max) => theta.map(|t| t.abs() > max),
            None => [false; DOF],
        };
        let mut point_collision = [false; DOF];
        let mut link_collision = [false; DOF];
        // Both models, whichever the task checks (the page and `eval` report both), over
        // the circles the links' bounds may reach (`Task::near_circles`); a point or link its
        // own bound clears is clear.
        let links = link_segments(points);
        let bounds = LinkBounds::of(points, task.link_radius);
        for circle in task.near_circles(&bounds, problem) {
            for j in 0..DOF {
                let near = |model| !bounds.part_clear(model, j, points, 0.0, circle);
                point_collision[j] |=
                    near(CollisionModel::Joints) && circle.clearance(points[j]) < 0.0;
                let (a, b) = links[j];
                link_collision[j] |= near(CollisionModel::Arm)
                    && segment_clearance(a, b, task.link_radius, circle) < 0.0;
            }
        }
        let collision = match task.collision {
            CollisionModel::Joints => point_collision,
            CollisionModel::Arm => link_collision,
        };
        Self {
            error_m: (points[DOF - 1] - problem.goal).length(),
            violations: Violations {
                joint_limit,
                collision,
                point_collision,
                link_collision,
            },
        }
    }

    /// Error below `tolerance_m` metres and no constraint violated.
    pub fn success(&self, tolerance_m: f32) -> bool {
        self.error_m < tolerance_m && self.violations.none()
    }
}

/// The evaluation summary; field names are the `eval --json` keys.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Task name.
    pub task: TaskId,
    /// Number of instances scored.
    pub instances: usize,
    /// Mean end-effector error (cm).
    pub pos_err_cm_mean: f64,
    /// Median end-effector error (cm).
    pub pos_err_cm_median: f64,
    /// 95th-percentile end-effector error (cm).
    pub pos_err_cm_p95: f64,
    /// Percentage of instances with any joint past its limit; `None` for `p`.
    pub jl_violation_pct: Option<f64>,
    /// Percentage of instances colliding under the task's own collision model; `None`
    /// without obstacles.
    pub collision_pct: Option<f64>,
    /// Percentage with any checked point (p1, p2, end effector) inside an obstacle: the
    /// paper's check, for every model; `None` without obstacles.
    #[serde(default)]
    pub collision_joints_pct: Option<f64>,
    /// Percentage with any link overlapping an obstacle (whole arm), for every model; `None`
    /// without obstacles.
    #[serde(default)]
    pub collision_arm_pct: Option<f64>,
    /// Percentage with error < 1 cm and no violation.
    pub success_1cm_pct: f64,
    /// Percentage with error < 1 mm and no violation.
    pub success_1mm_pct: f64,
}

impl Summary {
    /// Summarises outcomes of `task`.
    pub fn new(task: &Task, outcomes: &[Outcome]) -> Self {
        let n = outcomes.len();
        let pct = |count: usize| {
            if n == 0 {
                0.0
            } else {
                100.0 * count as f64 / n as f64
            }
        };
        let count = |f: &dyn Fn(&Outcome) -> bool| outcomes.iter().filter(|o| f(o)).count();
        let mut errors_cm: Vec<f64> = outcomes.iter().map(|o| o.error_m as f64 * 100.0).collect();
        errors_cm.sort_by(f64::total_cmp);
        let mean = if n == 0 {
            0.0
        } else {
            errors_cm.iter().sum::<f64>() / n as f64
        };
        Self {
            task: task.id,
            instances: n,
            pos_err_cm_mean: mean,
            pos_err_cm_median: quantile(&errors_cm, 0.5),
            pos_err_cm_p95: quantile(&errors_cm, 0.95),
            jl_violation_pct: task
                .limits_enforced
                .then(|| pct(count(&|o| o.violations.any_joint_limit()))),
            collision_pct: (task.circle_count() > 0)
                .then(|| pct(count(&|o| o.violations.any_collision()))),
            collision_joints_pct: (task.circle_count() > 0)
                .then(|| pct(count(&|o| o.violations.any_point_collision()))),
            collision_arm_pct: (task.circle_count() > 0)
                .then(|| pct(count(&|o| o.violations.any_link_collision()))),
            success_1cm_pct: pct(count(&|o| o.success(0.01))),
            success_1mm_pct: pct(count(&|o| o.success(0.001))),
        }
    }
}

/// Linear-interpolated quantile `q` of sorted values (0 for none).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => 0.0,
        n => {
            let pos = q.clamp(0.0, 1.0) * (n - 1) as f64;
            let lo = pos.floor() as usize;
            let hi = pos.ceil() as usize;
            sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
        }
    }
}
