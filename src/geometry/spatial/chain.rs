//! A serial chain of revolute joints in 3-D: forward kinematics of every frame, the tip's
//! position Jacobian, and the collision primitives placed at a pose.
//!
//! The chain is a sequence of segments. Segment 0 is the base; segment `i` (1..=dof) is the
//! frame that the `i`-th joint moves: its pose is segment `i - 1`'s pose, then the joint's fixed
//! `origin` (every fixed joint before it folded in), then a rotation by `theta[i - 1]` about the
//! joint's unit `axis`. Every link of the chain, the tip included, is a fixed offset from one
//! segment. All lengths are metres, all angles radians, all poses in the base link's frame.

use glam::{DAffine3, DVec3};
use serde::Serialize;

use super::shape::{LinkShape, Shape, Sphere};
use crate::error::{Error, Result};

/// One revolute joint of a chain.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpatialJoint {
    /// The URDF joint's name.
    pub name: String,
    /// The rotation axis, a unit vector in the joint's own frame.
    pub axis: DVec3,
    /// Lower limit (rad), finite and below `upper`.
    pub lower: f64,
    /// Upper limit (rad).
    pub upper: f64,
    /// The joint frame's pose in the previous segment's frame (fixed joints folded in).
    #[serde(skip)]
    pub origin: DAffine3,
}

/// A link of the chain: a named frame at a fixed offset from one segment.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LinkFrame {
    /// The URDF link's name.
    pub name: String,
    /// The segment it rides on (0 = base, `i` = after the `i`-th joint).
    pub segment: usize,
    /// The link frame's pose in that segment's frame.
    #[serde(skip)]
    pub offset: DAffine3,
}

/// A serial chain from a base link to a tip link, with the collision primitives of the links it
/// carries. Built from a URDF ([`SpatialChain::from_urdf`]); immutable once built.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialChain {
    robot: String,
    joints: Vec<SpatialJoint>,
    links: Vec<LinkFrame>,
    shapes: Vec<LinkShape>,
}

impl SpatialChain {
    /// Assembles a chain; the URDF reader has checked every invariant the methods rely on: at
    /// least one joint, unit axes, finite limits with `lower < upper`, and `links` running from
    /// the base (segment 0) to the tip with segments in range.
    pub(super) fn new(
        robot: String,
        joints: Vec<SpatialJoint>,
        links: Vec<LinkFrame>,
        shapes: Vec<LinkShape>,
    ) -> SpatialChain {
        debug_assert!(!joints.is_empty() && links.len() >= 2);
        SpatialChain {
            robot,
            joints,
            links,
            shapes,
        }
    }

    /// The URDF robot's name.
    pub fn robot(&self) -> &str {
        &self.robot
    }

    /// The number of joints (7 for the Panda).
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joints, base to tip.
    pub fn joints(&self) -> &[SpatialJoint] {
        &self.joints
    }

    /// Each joint's lower limit (rad), base to tip.
    pub fn lower(&self) -> Vec<f64> {
        self.joints.iter().map(|j| j.lower).collect()
    }

    /// Each joint's upper limit (rad), base to tip.
    pub fn upper(&self) -> Vec<f64> {
        self.joints.iter().map(|j| j.upper).collect()
    }

    /// The links along the chain, from the base link to the tip link.
    pub fn links(&self) -> &[LinkFrame] {
        &self.links
    }

    /// The base link's name.
    pub fn base(&self) -> &str {
        &self.links[0].name
    }

    /// The tip link's name.
    pub fn tip(&self) -> &str {
        &self.links[self.links.len() - 1].name
    }

    /// The collision primitives, each in the frame of the segment that carries it.
    pub fn shapes(&self) -> &[LinkShape] {
        &self.shapes
    }

    /// Whether every angle lies within its joint's limits (inclusive).
    pub fn within_limits(&self, theta: &[f64]) -> Result<bool> {
        self.check(theta)?;
        Ok(self
            .joints
            .iter()
            .zip(theta)
            .all(|(j, &t)| (j.lower..=j.upper).contains(&t)))
    }

    /// The pose of every segment's frame in the base frame: `dof + 1` poses, the base's
    /// (identity) first. Errors if `theta` does not hold one angle per joint.
    pub fn segment_poses(&self, theta: &[f64]) -> Result<Vec<DAffine3>> {
        self.check(theta)?;
        let mut poses = Vec::with_capacity(self.dof() + 1);
        let mut pose = DAffine3::IDENTITY;
        poses.push(pose);
        for (joint, &angle) in self.joints.iter().zip(theta) {
            pose = pose * joint.origin * DAffine3::from_axis_angle(joint.axis, angle);
            poses.push(pose);
        }
        Ok(poses)
    }

    /// The pose of every link in [`links`](Self::links), in the base frame.
    pub fn link_poses(&self, theta: &[f64]) -> Result<Vec<DAffine3>> {
        let segments = self.segment_poses(theta)?;
        Ok(self
            .links
            .iter()
            .map(|l| segments[l.segment] * l.offset)
            .collect())
    }

    /// The tip link's pose in the base frame (forward kinematics).
    pub fn fk(&self, theta: &[f64]) -> Result<DAffine3> {
        let segments = self.segment_poses(theta)?;
        let tip = &self.links[self.links.len() - 1];
        Ok(segments[tip.segment] * tip.offset)
    }

    /// The tip origin's position (m) in the base frame.
    pub fn tip_position(&self, theta: &[f64]) -> Result<DVec3> {
        Ok(self.fk(theta)?.translation)
    }

    /// The position Jacobian of the tip origin: one column per joint (3 × dof), column `i`
    /// being d(tip position)/d(theta\[i\]) in metres per radian, in the base frame.
    pub fn jacobian(&self, theta: &[f64]) -> Result<Vec<DVec3>> {
        let segments = self.segment_poses(theta)?;
        let tip = &self.links[self.links.len() - 1];
        let p_tip = (segments[tip.segment] * tip.offset).translation;
        Ok(self
            .joints
            .iter()
            .enumerate()
            .map(|(i, joint)| {
                // The joint frame before its rotation: the rotation leaves its origin and axis.
                let frame = segments[i] * joint.origin;
                let axis = frame.matrix3 * joint.axis;
                axis.cross(p_tip - frame.translation)
            })
            .collect())
    }

    /// Every collision primitive placed at the pose `theta`, in the base frame, in the order of
    /// [`shapes`](Self::shapes).
    pub fn collision_shapes(&self, theta: &[f64]) -> Result<Vec<Shape>> {
        let segments = self.segment_poses(theta)?;
        Ok(self
            .shapes
            .iter()
            .map(|s| s.shape.transformed(&segments[s.segment]))
            .collect())
    }

    /// The smallest signed clearance (m) between any collision primitive at the pose `theta`
    /// and any of `spheres`: negative where the arm is inside one. `f64::INFINITY` when there
    /// are no spheres or no primitives.
    pub fn clearance(&self, theta: &[f64], spheres: &[Sphere]) -> Result<f64> {
        let placed = self.collision_shapes(theta)?;
        Ok(placed
            .iter()
            .flat_map(|shape| spheres.iter().map(move |s| shape.clearance_to(s)))
            .fold(f64::INFINITY, f64::min))
    }

    fn check(&self, theta: &[f64]) -> Result<()> {
        if theta.len() == self.dof() {
            Ok(())
        } else {
            Err(Error::BadLength {
                what: "joint angles of a spatial chain",
                expected: format!("{} (one per joint)", self.dof()),
                found: theta.len(),
            })
        }
    }
}
