//! The two models of collision, and the segment–circle geometry of the whole-arm one.
//!
//! The paper checks only the ends of the links (p1, p2 and the end effector) against each
//! circle, so a link can pass straight through an obstacle while both its ends stay outside.
//! The whole-arm model checks each link as a capsule: the segment from the joint before it to
//! the joint after it (the first link starts at the base), thickened by the task's link radius.

use std::fmt;
use std::str::FromStr;

use candle_core::Tensor;
use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::geometry::Circle;
use crate::geometry::DOF;

/// Which parts of the arm must stay out of the obstacles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CollisionModel {
    /// The paper's check (Sec. 3.3.2): the checked points p1, p2 and the end effector.
    #[default]
    #[serde(rename = "joints")]
    Joints,
    /// Every link as a segment (a capsule with the task's link radius).
    #[serde(rename = "arm")]
    Arm,
}

impl CollisionModel {
    /// Both, the paper's first.
    pub const ALL: [CollisionModel; 2] = [CollisionModel::Joints, CollisionModel::Arm];

    /// The name used in model metadata and on the page (`joints`, `arm`).
    pub fn name(self) -> &'static str {
        match self {
            CollisionModel::Joints => "joints",
            CollisionModel::Arm => "arm",
        }
    }

    /// The signed clearance (metres) of each checked part from `circle`, negative inside:
    /// the checked points for [`CollisionModel::Joints`], the link capsules for
    /// [`CollisionModel::Arm`]. `points` are p1, p2 and the end effector.
    pub fn clearances(self, points: &[Vec2; DOF], link_radius: f32, circle: &Circle) -> [f32; DOF] {
        match self {
            CollisionModel::Joints => points.map(|p| circle.clearance(p)),
            CollisionModel::Arm => {
                link_segments(points).map(|(a, b)| segment_clearance(a, b, link_radius, circle))
            }
        }
    }
}

impl fmt::Display for CollisionModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for CollisionModel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        CollisionModel::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| Error::UnknownCollisionModel {
                found: s.to_owned(),
            })
    }
}

/// How far (metres) a link's bounding circle must clear a circle before [`LinkBounds`] skips
/// the exact check: far above f32 rounding at these lengths, so a skipped link's exact
/// clearance would have come out positive too.
const SKIP_MARGIN: f32 = 1e-3;

/// The three links' bounding circles (centre, radius: half the link plus the link radius), a
/// cheap exact prefilter for scenes of many circles (the shelf's 21, see [`crate::task::Scene`]).
///
/// Every point of a link's capsule lies within its bounding circle, so a circle that the
/// bounding circle clears by more than [`SKIP_MARGIN`] is cleared by the capsule too: leaving
/// it out changes no violation test and no sum of violation amounts. The test is a squared
/// distance, no division or square root, where the exact one has both.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LinkBounds([(Vec2, f32); DOF]);

impl LinkBounds {
    /// The bounds of the links of the pose with joint points `points`.
    pub(crate) fn of(points: &[Vec2; DOF], link_radius: f32) -> Self {
        Self(link_segments(points).map(|(a, b)| (0.5 * (a + b), 0.5 * a.distance(b) + link_radius)))
    }

    /// Whether link `j` is certainly clear of `circle` (false for non-finite points, which
    /// then get the exact check).
    pub(crate) fn clear(&self, j: usize, circle: &Circle) -> bool {
        let (centre, radius) = self.0[j];
        bound_clears(centre, radius, circle)
    }

    /// Whether part `j` of the pose with joint points `points` is certainly clear of `circle`
    /// under `model`, by more than `margin` (metres): joint point `j` under
    /// [`CollisionModel::Joints`], link `j` under [`CollisionModel::Arm`], whose bounds must
    /// then have been built with the link radius plus `margin`. The one skip test of every
    /// check that goes part by part.
    pub(crate) fn part_clear(
        &self,
        model: CollisionModel,
        j: usize,
        points: &[Vec2; DOF],
        margin: f32,
        circle: &Circle,
    ) -> bool {
        match model {
            CollisionModel::Joints => bound_clears(points[j], margin, circle),
            CollisionModel::Arm => self.clear(j, circle),
        }
    }

    /// Whether every link (hence every joint point, at the links' ends) is certainly clear
    /// of `circle`: a bounding circle clears all the circles inside it at once.
    pub(crate) fn clear_all(&self, circle: &Circle) -> bool {
        (0..DOF).all(|j| self.clear(j, circle))
    }
}

/// Whether the disc of `radius` around `centre` clears `circle` by more than [`SKIP_MARGIN`]
/// (radius 0: a point); false for non-finite input.
pub(crate) fn bound_clears(centre: Vec2, radius: f32, circle: &Circle) -> bool {
    let reach = radius + circle.radius + SKIP_MARGIN;
    centre.distance_squared(circle.center) > reach * reach
}

impl CollisionModel {
    /// Calls `f` with the clearance (metres, negative inside) of each checked part of the
    /// pose with joint points `points` (link bounds `bounds`) that may overlap `circle`: the
    /// points not clear of it by more than [`SKIP_MARGIN`] under [`CollisionModel::Joints`],
    /// the links that `bounds` does not clear under [`CollisionModel::Arm`]. Any test for a
    /// negative clearance, and any sum of `max(0, −c)`, is the same over these as over all of
    /// [`CollisionModel::clearances`].
    pub(crate) fn close_clearances(
        self,
        points: &[Vec2; DOF],
        bounds: &LinkBounds,
        link_radius: f32,
        circle: &Circle,
        mut f: impl FnMut(f32),
    ) {
        let links = link_segments(points);
        for j in 0..DOF {
            if bounds.part_clear(self, j, points, 0.0, circle) {
                continue;
            }
            f(match self {
                CollisionModel::Joints => circle.clearance(points[j]),
                CollisionModel::Arm => {
                    segment_clearance(links[j].0, links[j].1, link_radius, circle)
                }
            });
        }
    }
}

/// The three links as segments (metres): base→p1, p1→p2, p2→end effector.
pub fn link_segments(points: &[Vec2; DOF]) -> [(Vec2, Vec2); DOF] {
    std::array::from_fn(|j| (if j == 0 { Vec2::ZERO } else { points[j - 1] }, points[j]))
}

/// Where on the segment `a`–`b` the point closest to `p` lies, as the fraction `t ∈ [0, 1]`
/// from `a` (the clamped projection; 0 for a degenerate segment).
pub fn closest_fraction(a: Vec2, b: Vec2, p: Vec2) -> f32 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Distance (metres) from `p` to the segment `a`–`b`.
///
/// ```
/// use glam::Vec2;
/// let d = ldl_ik::geometry::segment_distance(Vec2::ZERO, Vec2::X, Vec2::new(0.5, 2.0));
/// assert!((d - 2.0).abs() < 1e-6);
/// ```
pub fn segment_distance(a: Vec2, b: Vec2, p: Vec2) -> f32 {
    let t = closest_fraction(a, b, p);
    (a + t * (b - a) - p).length()
}

/// Signed clearance (metres) of the capsule of radius `link_radius` around `a`–`b` from
/// `circle`: negative where they overlap, zero where they touch.
pub fn segment_clearance(a: Vec2, b: Vec2, link_radius: f32, circle: &Circle) -> f32 {
    segment_distance(a, b, circle.center) - circle.radius - link_radius
}

/// [`segment_distance`] elementwise and differentiable: segments from `(ax, ay)` to `(bx, by)`
/// against points `(px, py)`, all broadcast to one shape.
///
/// The projection is clamped to the segment with `relu(t) − relu(t − 1)`, so the gradient
/// follows the closest point; a tiny epsilon keeps the norm's gradient finite at distance 0.
pub fn segment_distance_tensor(
    (ax, ay): (&Tensor, &Tensor),
    (bx, by): (&Tensor, &Tensor),
    (px, py): (&Tensor, &Tensor),
) -> Result<Tensor> {
    let abx = (bx - ax)?;
    let aby = (by - ay)?;
    let apx = px.broadcast_sub(ax)?;
    let apy = py.broadcast_sub(ay)?;
    let len2 = ((abx.sqr()? + aby.sqr()?)? + 1e-12)?;
    let t = ((apx.broadcast_mul(&abx)? + apy.broadcast_mul(&aby)?)?.broadcast_div(&len2))?;
    let t = (t.relu()? - (t - 1.0)?.relu()?)?;
    let dx = (t.broadcast_mul(&abx)? - apx)?;
    let dy = (t.broadcast_mul(&aby)? - apy)?;
    Ok(((dx.sqr()? + dy.sqr()?)? + 1e-12)?.sqrt()?)
}
