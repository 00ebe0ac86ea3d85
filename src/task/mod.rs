//! The tasks as data, the problems they pose, how a problem is encoded for the network, and how
//! a pose is scored against it: constraints, penalties and metrics.

mod constraint;
mod encoding;
mod metrics;
mod penalty;
mod scene;
mod score;
mod tasks;

pub use constraint::{constraint_values, constraint_values_tensor, Constraint, Constraints, Part};
pub use encoding::{
    decode, encode, encode_batch, INPUT_DIM, MAX_OBSTACLES, OBSTACLE_WIDTH, STATIC_PAD,
};
pub use metrics::{quantile, Outcome, Summary, Violations};
pub use penalty::{joint_limit_violation, obstacle_violation, position_term, Slopes};
pub use scene::{shelf, Scene};
pub use score::{score_of, selection_score, VIOLATION_WEIGHT};
pub(crate) use score::{scored, scored_at, scored_many, Scored};
pub use tasks::{
    DynamicObstacles, Instance, Problem, Split, Task, TaskId, CLEAR_MARGIN_M, COORD_LIMIT,
};
// The wasm facade checks a host-given link radius as the task does.
#[cfg(target_arch = "wasm32")]
pub(crate) use tasks::check_link_radius;
