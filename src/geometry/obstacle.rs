//! Circular obstacles and the collision test on the checked points.

use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::error::{finite, Error, Result};

/// A circle in the workspace (metres).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Circle {
    /// Centre in metres.
    pub center: Vec2,
    /// Radius in metres, positive.
    pub radius: f32,
}

impl Circle {
    /// A circle, checked: finite centre, positive finite radius.
    pub fn try_new(center: Vec2, radius: f32) -> Result<Self> {
        finite("obstacle x", center.x)?;
        finite("obstacle y", center.y)?;
        finite("obstacle radius", radius)?;
        if radius <= 0.0 {
            return Err(Error::NotPositive {
                what: "obstacle radius",
                value: radius,
            });
        }
        Ok(Self { center, radius })
    }

    /// Signed clearance of `p` in metres: negative inside the circle, positive outside.
    pub fn clearance(&self, p: Vec2) -> f32 {
        (p - self.center).length() - self.radius
    }

    /// Whether `p` lies strictly inside the circle.
    pub fn contains(&self, p: Vec2) -> bool {
        self.clearance(p) < 0.0
    }
}

/// An obstacle of a task instance: a circle and whether it moves between instances.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Obstacle {
    /// Its shape.
    pub circle: Circle,
    /// Dynamic obstacles are drawn afresh for every instance; static ones belong to the task.
    pub dynamic: bool,
}

/// Whether any of `points` lies strictly inside any of `obstacles`.
pub fn collides(points: &[Vec2], obstacles: &[Obstacle]) -> bool {
    obstacles
        .iter()
        .any(|o| points.iter().any(|&p| o.circle.contains(p)))
}
