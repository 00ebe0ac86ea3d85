//! Robots in 3-D read from URDF files: serial chains of revolute joints with forward
//! kinematics of every frame, the tip's position Jacobian, and collision primitives (spheres
//! and capsules) with their signed clearances to spheres. The Franka Panda ships with the crate
//! ([`SpatialChain::panda`]), with its obstacle rule ([`PANDA_SPHERES`]) and instances drawn as
//! the independent checks draw them ([`SpatialChain::sample_many`]). In `f64` throughout
//! (glam's `DVec3`, `DAffine3`).

mod chain;
mod describe;
mod nesting;
mod panda;
mod sample;
mod shape;
mod urdf;

pub use chain::{LinkFrame, SpatialChain, SpatialJoint};
pub use describe::{ChainDescription, JointDescription, LinkDescription};
pub use panda::{PANDA_BASE, PANDA_COLLISION_URDF, PANDA_TIP, PANDA_URDF};
pub use sample::{SpatialInstance, SphereRule, MAX_POSES, PANDA_SPHERES};
pub use shape::{
    capsule_sphere_clearance, point_segment_distance, sphere_clearance, Capsule, LinkShape, Shape,
    Sphere,
};
pub use urdf::{MAX_URDF_BYTES, MAX_URDF_DEPTH};
