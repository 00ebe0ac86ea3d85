//! Lagrangian dual learning (Eqs. 11 and 13) with distal supervision: the objective, the
//! multiplier update, the data, Adam, the settings and a run that steps. One implementation for
//! the native `trainer` (which adds files, checkpoints and plots) and the page's wasm `Trainer`.

mod adam;
mod data;
mod fast;
#[cfg(test)]
mod fast_tests;
mod lagrangian;
mod objective;
mod run;
mod settings;

pub use adam::{Adam, BETA1, BETA2, EPS};
pub use data::{epoch_order, train_instances, train_seed, Batch, Data, FlatBatch};
pub use fast::KernelStep;
pub use objective::{Objective, Validation};
pub use run::{initial_weights, Training};
#[cfg(feature = "cli")]
pub use settings::Overrides;
pub use settings::{
    DualRule, Penalty, PositionLoss, Preset, Reduce, Schedule, Settings, INTERACTIVE_AVERAGE,
    INTERACTIVE_ITERATIONS, INTERACTIVE_LR, MAX_DEPTH, MAX_HEADS, MAX_INSTANCES, MAX_WIDTH,
};
