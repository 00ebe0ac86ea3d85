//! The piecewise-linear constraint functions g of Eqs. 16 and 17, as scalars and as tensor ops.
//!
//! Every g is written over a violation amount `v` (positive where the constraint is violated,
//! zero on its boundary, negative where it holds): `g(v) = violated·v` for `v > 0`, else
//! `satisfied·v`. For a joint limit `v = |θ| − θmax`; for an obstacle `v = r − ‖p − c‖`
//! (the paper's Eq. 17 prints the opposite sign, which would reward collisions).

use candle_core::{Tensor, D};
use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::arm::{Arm, DOF};
use crate::collision::{segment_distance_tensor, CollisionModel};
use crate::obstacle::Circle;
use crate::task::{Problem, Task};
use crate::Result;

/// The two slopes of a piecewise-linear penalty.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Slopes {
    /// Slope where the constraint holds (the paper's "bonus"; α_in for joints, α_out for obstacles).
    pub satisfied: f32,
    /// Slope where it is violated (α_out for joints, α_in for obstacles).
    pub violated: f32,
}

impl Slopes {
    /// g(v) for a violation amount `v`.
    pub fn apply(self, v: f32) -> f32 {
        if v > 0.0 {
            self.violated * v
        } else {
            self.satisfied * v
        }
    }

    /// g(v) elementwise over a tensor of violation amounts.
    pub fn apply_tensor(self, v: &Tensor) -> Result<Tensor> {
        let pos = v.relu()?;
        let neg = v.neg()?.relu()?;
        Ok(((pos * self.violated as f64)? - (neg * self.satisfied as f64)?)?)
    }
}

/// Violation amount of a joint limit (radians): `|θ| − θmax`.
pub fn joint_limit_violation(theta: f32, max: f32) -> f32 {
    theta.abs() - max
}

/// Violation amount of an obstacle at a checked point (metres): `r − ‖p − c‖`.
pub fn obstacle_violation(p: Vec2, circle: &Circle) -> f32 {
    -circle.clearance(p)
}

/// The distal position term `0.5·‖FK(θ) − goal‖²` (m²), itself a constraint with a multiplier.
pub fn position_term(ee: Vec2, goal: Vec2) -> f32 {
    0.5 * (ee - goal).length_squared()
}

/// Constraint values g for one instance, in multiplier order: position term, then each
/// limited joint, then for each circle of [`Task::circles`] its checked parts (circle-major):
/// the points p1, p2, end effector, or under the whole-arm model the links 1, 2, 3, with
/// `v = −clearance`.
pub fn constraint_values(
    task: &Task,
    arm: &Arm,
    theta: &[f32; DOF],
    problem: &Problem,
    joint: Slopes,
    obstacle: Slopes,
) -> Vec<f32> {
    let points = arm.joint_positions(theta);
    let mut g = vec![position_term(points[DOF - 1], problem.goal)];
    if let Some(max) = task.joint_limit() {
        g.extend(
            theta
                .iter()
                .map(|&t| joint.apply(joint_limit_violation(t, max))),
        );
    }
    for circle in task.circles(problem) {
        g.extend(
            task.collision
                .clearances(&points, task.link_radius, circle)
                .map(|c| obstacle.apply(-c)),
        );
    }
    g
}

/// The same values as [`constraint_values`] for a batch, differentiable in `theta`.
///
/// `theta` `[N, DOF]`, `goal` `[N, 2]`, `obstacles` `[N, K, 3]` (x, y, r; K may be 0) the
/// problems' obstacles (the task's scene is appended here); returns
/// `[N, task.constraint_count()]`.
pub fn constraint_values_tensor(
    task: &Task,
    arm: &Arm,
    theta: &Tensor,
    goal: &Tensor,
    obstacles: &Tensor,
    joint: Slopes,
    obstacle: Slopes,
) -> Result<Tensor> {
    let (x, y) = arm.joint_positions_tensor(theta)?;
    let ee_x = x.narrow(1, DOF - 1, 1)?;
    let ee_y = y.narrow(1, DOF - 1, 1)?;
    let dx = (ee_x - goal.narrow(1, 0, 1)?)?;
    let dy = (ee_y - goal.narrow(1, 1, 1)?)?;
    let mut columns = vec![((dx.sqr()? + dy.sqr()?)? * 0.5)?];
    if let Some(max) = task.joint_limit() {
        let v = (theta.abs()? - max as f64)?;
        columns.push(joint.apply_tensor(&v)?);
    }
    let obstacles = with_scene(task, obstacles)?;
    let k = obstacles.dim(1)?;
    if k > 0 {
        // [N, K, 1] centre and radius against [N, 1, DOF] points or links -> [N, K, DOF].
        let cx = obstacles.narrow(2, 0, 1)?;
        let cy = obstacles.narrow(2, 1, 1)?;
        let r = obstacles.narrow(2, 2, 1)?;
        let px = x.unsqueeze(1)?;
        let py = y.unsqueeze(1)?;
        let dist = match task.collision {
            CollisionModel::Joints => {
                let ddx = px.broadcast_sub(&cx)?;
                let ddy = py.broadcast_sub(&cy)?;
                // A tiny epsilon keeps the gradient of the norm finite when a point sits on a centre.
                ((ddx.sqr()? + ddy.sqr()?)? + 1e-12)?.sqrt()?
            }
            CollisionModel::Arm => {
                // Link j runs from point j − 1 (the base for j = 0) to point j.
                let start = |p: &Tensor| -> Result<Tensor> {
                    let base = p.narrow(2, 0, 1)?.zeros_like()?;
                    Ok(Tensor::cat(&[&base, &p.narrow(2, 0, DOF - 1)?], 2)?)
                };
                let (ax, ay) = (start(&px)?, start(&py)?);
                let d = segment_distance_tensor((&ax, &ay), (&px, &py), (&cx, &cy))?;
                (d - f64::from(task.link_radius))?
            }
        };
        let v = r.broadcast_sub(&dist)?;
        columns.push(obstacle.apply_tensor(&v)?.flatten_from(1)?);
    }
    Ok(Tensor::cat(&columns, D::Minus1)?)
}

/// `obstacles` `[N, K, 3]` with the task's scene appended: `[N, K + S, 3]`.
fn with_scene(task: &Task, obstacles: &Tensor) -> Result<Tensor> {
    if task.scene.is_empty() {
        return Ok(obstacles.clone());
    }
    let n = obstacles.dim(0)?;
    let values: Vec<f32> = task
        .scene
        .iter()
        .flat_map(|c| [c.center.x, c.center.y, c.radius])
        .collect();
    let scene = Tensor::from_vec(values, (1, task.scene.len(), 3), obstacles.device())?
        .broadcast_as((n, task.scene.len(), 3))?
        .contiguous()?;
    Ok(Tensor::cat(&[obstacles, &scene], 1)?)
}
