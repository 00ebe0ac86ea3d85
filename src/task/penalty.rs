//! The piecewise-linear constraint functions g of Eqs. 16 and 17, as scalars and as tensor ops.
//!
//! Every g is written over a violation amount `v` (positive where the constraint is violated,
//! zero on its boundary, negative where it holds): `g(v) = violated·v` for `v > 0`, else
//! `satisfied·v`. For a joint limit `v = |θ| − θmax`; for an obstacle `v = r − ‖p − c‖`
//! (the paper's Eq. 17 prints the opposite sign, which would reward collisions). Which
//! constraints a task has, in which order, is [`Constraints`](crate::Constraints)' to say.

use candle_core::Tensor;
use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::geometry::Circle;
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
    /// Unit slopes: g is then the raw violation amount `v` itself.
    pub const RAW: Slopes = Slopes {
        satisfied: 1.0,
        violated: 1.0,
    };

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
