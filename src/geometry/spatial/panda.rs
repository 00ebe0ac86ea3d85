//! The Franka Emika Panda, from the URDFs vendored in `robots/panda/` (see its SOURCE.md).

use super::chain::SpatialChain;

/// The Panda's URDF with its kinematics and mesh geometry (example-robot-data 6.0.0).
pub const PANDA_URDF: &str = include_str!("../../../robots/panda/panda.urdf");

/// The Panda's URDF with spheres and cylinders as collision geometry (example-robot-data 6.0.0).
pub const PANDA_COLLISION_URDF: &str = include_str!("../../../robots/panda/panda_collision.urdf");

/// The Panda chain's base link.
pub const PANDA_BASE: &str = "panda_link0";

/// The Panda chain's tip link: the tool centre point between the fingers.
pub const PANDA_TIP: &str = "panda_hand_tcp";

impl SpatialChain {
    /// The Panda from `panda_link0` to `panda_hand_tcp`: its 7 revolute joints with the URDF's
    /// limits, and every collision primitive of `panda_collision.urdf` (the hand and the
    /// fingers, closed, ride on the last joint).
    pub fn panda() -> SpatialChain {
        SpatialChain::from_urdf(PANDA_COLLISION_URDF, PANDA_BASE, PANDA_TIP)
            .expect("invariant: the vendored Panda URDF reads as a chain")
    }
}
