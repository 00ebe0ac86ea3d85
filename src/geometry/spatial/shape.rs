//! Collision primitives in 3-D (spheres and capsules) and their signed clearances.
//!
//! A clearance is the distance between two shapes' surfaces: positive when they are apart,
//! zero when they touch, negative (minus the depth) when they overlap. Both primitives are a
//! core (a point or a segment) thickened by a radius, so every clearance is the distance
//! between the cores minus the two radii.

use glam::{DAffine3, DVec3};
use serde::{Deserialize, Serialize};

/// A ball: centre (m) and radius (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sphere {
    /// Centre, in metres.
    pub center: DVec3,
    /// Radius, in metres.
    pub radius: f64,
}

/// The points within `radius` of the segment from `a` to `b` (m); a URDF cylinder read as the
/// capsule around its axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Capsule {
    /// One end of the core segment, in metres.
    pub a: DVec3,
    /// The other end of the core segment, in metres.
    pub b: DVec3,
    /// Radius, in metres.
    pub radius: f64,
}

/// One collision primitive.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// A ball.
    Sphere(Sphere),
    /// A swept ball along a segment.
    Capsule(Capsule),
}

/// A collision primitive fixed to a link, in the frame of the chain segment that carries it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinkShape {
    /// The URDF link whose `<collision>` element this is.
    pub link: String,
    /// The segment that moves it: 0 for the base, `i` for the frame after the `i`-th joint.
    pub segment: usize,
    /// The primitive, in that segment's frame.
    pub shape: Shape,
}

impl Sphere {
    /// A sphere at `center` (m) with `radius` (m).
    pub fn new(center: DVec3, radius: f64) -> Sphere {
        Sphere { center, radius }
    }
}

impl Shape {
    /// The same primitive moved rigidly by `pose` (radii are unchanged).
    pub fn transformed(&self, pose: &DAffine3) -> Shape {
        match *self {
            Shape::Sphere(s) => Shape::Sphere(Sphere {
                center: pose.transform_point3(s.center),
                radius: s.radius,
            }),
            Shape::Capsule(c) => Shape::Capsule(Capsule {
                a: pose.transform_point3(c.a),
                b: pose.transform_point3(c.b),
                radius: c.radius,
            }),
        }
    }

    /// The signed clearance (m) between this primitive and `sphere`.
    pub fn clearance_to(&self, sphere: &Sphere) -> f64 {
        match self {
            Shape::Sphere(s) => sphere_clearance(s, sphere),
            Shape::Capsule(c) => capsule_sphere_clearance(c, sphere),
        }
    }
}

/// The signed clearance (m) between two spheres: centre distance minus both radii.
pub fn sphere_clearance(a: &Sphere, b: &Sphere) -> f64 {
    a.center.distance(b.center) - a.radius - b.radius
}

/// The signed clearance (m) between a capsule and a sphere: the distance from the sphere's
/// centre to the capsule's core segment, minus both radii.
pub fn capsule_sphere_clearance(capsule: &Capsule, sphere: &Sphere) -> f64 {
    point_segment_distance(sphere.center, capsule.a, capsule.b) - capsule.radius - sphere.radius
}

/// The distance (m) from `p` to the closest point of the segment `a`–`b` (a point where
/// `a == b`).
pub fn point_segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}
