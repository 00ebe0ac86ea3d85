#![doc = include_str!("../README.md")]

mod aim;
mod arm;
mod checkpoint;
mod collision;
mod constraint;
mod encoding;
mod error;
mod kernel;
mod metrics;
mod model;
mod obstacle;
mod path;
mod penalty;
mod refine;
mod scene;
mod solver;
mod task;
pub mod train;

// Public so the wasm tests (tests/web_api.rs) call the JS-facing API directly.
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use aim::{aimable, reaim_head, AIM_FROM_M, AIM_UP_TO_M};
pub use arm::{at_limits, joint_change, Arm, Fold, DOF, LIMIT_BAND_RAD};
pub use checkpoint::{
    dims_bytes, field_digest, Integrity, Model, ModelMeta, Precision, CHECKSUM_KEY, ENCODING,
    FORMAT, LEGACY_FORMAT, MAX_FILE_BYTES, MAX_HEADER_BYTES, MAX_TENSORS, META_KEY, MULTIPLIERS,
};
pub use collision::{
    closest_fraction, link_segments, segment_clearance, segment_distance, segment_distance_tensor,
    CollisionModel,
};
pub use constraint::{
    constraint_values, constraint_values_tensor, score_of, selection_score, Constraint,
    Constraints, Part, VIOLATION_WEIGHT,
};
pub use encoding::{
    decode, encode, encode_batch, INPUT_DIM, MAX_OBSTACLES, OBSTACLE_WIDTH, STATIC_PAD,
};
pub use error::{Error, Result};
pub use kernel::Kernel;
pub use metrics::{quantile, Outcome, Summary, Violations};
pub use model::{Architecture, BaseAngle, Mlp};
pub use obstacle::{collides, Circle, Obstacle};
pub use path::{
    nearest_pose, sample_path, solve_drag, solve_near, solve_path, PathStep, JUMP_RAD,
    MAX_WAYPOINTS, NEAREST_POSE_STEPS, REACH_M, SWING_RAD,
};
pub use penalty::{joint_limit_violation, obstacle_violation, position_term, Slopes};
pub use refine::{mirrored, refine, Iterate, RefineOptions, Refined, Start, HOME_POSE};
pub use scene::Scene;
pub use solver::{Pick, Solution, Solver, MAX_OUTPUT_ANGLE};
pub use task::{
    shelf, DynamicObstacles, Instance, Problem, Split, Task, TaskId, CLEAR_MARGIN_M, COORD_LIMIT,
};
