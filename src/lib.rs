//! Learned, constrained inverse kinematics for a planar arm: the paper "A Lagrange Dual Learning
//! Framework for Solving Constrained Inverse Kinematics Tasks", in Rust, native and wasm32.
//!
//! A network maps a goal, the joint limits and the obstacles to joint angles; it is trained with
//! Lagrangian dual learning ([`train`]), and its answer can be refined to exact feasibility
//! ([`refine`]) or followed continuously along a path ([`solve_path`]).
//!
//! The crate is four folders, each depending only on those before it:
//!
//! - [`geometry`]: the arm's forward kinematics and Jacobians, obstacles, and the two collision
//!   models (the hand and joints, or every link).
//! - [`task`]: the tasks as data, the problems they pose, the network's input row, and how a pose
//!   is scored: constraints, penalties, metrics.
//! - [`network`]: the MLP, its model files, and the fused f32 kernel the page runs.
//! - [`solve`]: from problems to joint angles: the [`Solver`], refinement, continuity along paths.
//!
//! [`train`] builds on all four (shared by the native trainer and the page's worker); `web`, on
//! wasm32 only, is the one module that names wasm-bindgen. Errors are one [`Error`] type.
//!
//! ```
//! use ldl_ik::{encode, Arm, Solver, TaskId};
//!
//! let task = TaskId::PJl4d.task();
//! let arm = Arm::default();
//! // A feasible instance drawn as in the paper's Sec. 3.4, and its network input.
//! let instance = &task.sample_many(&arm, 1, 42)[0];
//! let row = encode(&task, &instance.problem)?;
//! assert_eq!(row.len(), ldl_ik::INPUT_DIM);
//! assert!((arm.end_effector(&instance.theta) - instance.problem.goal).length() < 1e-6);
//!
//! // The committed model for the task: within a few centimetres, with no side file.
//! let solver = Solver::from_bytes(include_bytes!("../www/models/ours/p-jl-4d.safetensors"), None)?;
//! let solution = solver.solve(&instance.problem)?;
//! assert!(solution.outcome.error_m < 0.05);
//! # Ok::<(), ldl_ik::Error>(())
//! ```

mod error;
pub mod geometry;
pub mod network;
pub mod solve;
pub mod task;
pub mod train;

// Public so the wasm tests (tests/web_api.rs) call the JS-facing API directly.
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use error::{Error, Result};
pub use geometry::{Arm, Circle, CollisionModel, Obstacle};
pub use network::{Architecture, BaseAngle, Integrity, Kernel, Mlp, Model, ModelMeta, Precision};
pub use solve::{
    nearest_pose, refine, sample_path, solve_drag, solve_each, solve_near, solve_path, Iterate,
    PathStep, Pick, RefineOptions, Refined, Solution, Solver, Start, JUMP_RAD, REACH_M, SWING_RAD,
};
pub use task::{
    encode, Constraint, Constraints, Instance, Outcome, Problem, Split, Summary, Task, TaskId,
    Violations, INPUT_DIM,
};
