//! From problems to joint angles: the solver, refinement, and continuity along paths.

mod aim;
mod cost;
mod path;
mod refine;
mod solver;

pub use aim::{aimable, reaim_head, AIM_FROM_M, AIM_PASSES, AIM_UP_TO_M};
pub(crate) use aim::{better, reaim};

pub use cost::REACH_M;
pub(crate) use cost::{node_cost, SCORE_WEIGHT};
pub use path::{
    nearest_pose, sample_path, solve_drag, solve_each, solve_near, solve_path, PathStep, JUMP_RAD,
    MAX_WAYPOINTS, NEAREST_POSE_STEPS, SWING_RAD,
};
pub use refine::{mirrored, refine, Iterate, RefineOptions, Refined, Start, HOME_POSE};
pub(crate) use refine::{mirrored_about, refine_starts};
pub use solver::{Pick, Solution, Solver, MAX_OUTPUT_ANGLE};
