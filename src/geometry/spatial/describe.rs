//! A spatial chain as plain data (names, limits, frames), for `tasks --json`-style listings
//! and the page: JSON-safe, in metres and radians.

use serde::Serialize;

use super::chain::SpatialChain;

/// A chain's description: the robot, its joints with their limits, and its link frames.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChainDescription {
    /// The URDF robot's name.
    pub robot: String,
    /// The base link, whose frame every pose is given in.
    pub base: String,
    /// The tip link, whose origin a goal is a position of.
    pub tip: String,
    /// The joints, base to tip.
    pub joints: Vec<JointDescription>,
    /// The links, base to tip.
    pub links: Vec<LinkDescription>,
    /// How many collision primitives the chain carries (spheres and capsules).
    pub collision_primitives: usize,
}

/// One revolute joint.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointDescription {
    /// The URDF joint's name.
    pub name: String,
    /// Limits (rad).
    pub lower: f64,
    pub upper: f64,
    /// The unit rotation axis in the joint's frame.
    pub axis: [f64; 3],
    /// The joint frame in the previous segment's frame: translation (m) and rotation as a
    /// unit quaternion `[x, y, z, w]`.
    pub origin_xyz: [f64; 3],
    pub origin_quat: [f64; 4],
}

/// One link frame along the chain.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LinkDescription {
    /// The URDF link's name.
    pub name: String,
    /// The segment it rides on (0 = base, `i` = after the `i`-th joint).
    pub segment: usize,
    /// Its frame in that segment's frame: translation (m) and unit quaternion `[x, y, z, w]`.
    pub offset_xyz: [f64; 3],
    pub offset_quat: [f64; 4],
}

fn quat(m: glam::DMat3) -> [f64; 4] {
    glam::DQuat::from_mat3(&m).normalize().to_array()
}

impl SpatialChain {
    /// The chain as plain data.
    pub fn describe(&self) -> ChainDescription {
        ChainDescription {
            robot: self.robot().to_owned(),
            base: self.base().to_owned(),
            tip: self.tip().to_owned(),
            joints: self
                .joints()
                .iter()
                .map(|j| JointDescription {
                    name: j.name.clone(),
                    lower: j.lower,
                    upper: j.upper,
                    axis: j.axis.to_array(),
                    origin_xyz: j.origin.translation.to_array(),
                    origin_quat: quat(j.origin.matrix3),
                })
                .collect(),
            links: self
                .links()
                .iter()
                .map(|l| LinkDescription {
                    name: l.name.clone(),
                    segment: l.segment,
                    offset_xyz: l.offset.translation.to_array(),
                    offset_quat: quat(l.offset.matrix3),
                })
                .collect(),
            collision_primitives: self.shapes().len(),
        }
    }
}
