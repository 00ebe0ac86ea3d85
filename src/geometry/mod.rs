//! Geometry: the planar arm as data (its [`Chain`]) and its forward kinematics, circles, and
//! distances between links and circles; robots in 3-D from URDF files ([`spatial`]). Nothing
//! here knows of tasks, networks or solvers.

mod arm;
mod chain;
mod collision;
mod family;
mod obstacle;
pub mod spatial;

pub(crate) use arm::wrap_angle;
pub use arm::{joint_change, Arm, DOF};
pub use chain::Chain;
pub(crate) use collision::LinkBounds;
pub use collision::{
    closest_fraction, link_segments, segment_clearance, segment_distance, segment_distance_tensor,
    CollisionModel,
};
pub(crate) use family::nearer;
pub use family::{at_limits, Family, Fold, LIMIT_BAND_RAD};
pub use obstacle::{collides, Circle, Obstacle};
