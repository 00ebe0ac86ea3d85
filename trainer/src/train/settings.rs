//! Every training setting, the two presets, and the command-line overrides.

use clap::ValueEnum;
use ldl_ik::{Architecture, TaskId};
use serde::{Deserialize, Serialize};

/// A named set of defaults.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// The original recipe (reference README): batch 8, Adam 5e-5, signed dual ascent every 500 steps.
    Paper,
    /// Our recipe, chosen by the ablation in the README.
    Ours,
    /// Our recipe on a compact network (3 × 16; one head, two on `p-jl-4s`): a cheap start
    /// for refinement.
    Compact,
}

impl Preset {
    /// The `origin` recorded in the model file and the default output folder name.
    pub fn origin(self) -> &'static str {
        match self {
            Preset::Paper => "paper-recipe",
            Preset::Ours => "ours",
            Preset::Compact => "compact",
        }
    }
}

/// What each constraint contributes to the loss.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Penalty {
    /// λ·g with the paper's signed piecewise-linear g (a "bonus" where the constraint holds).
    Paper,
    /// λ·max(0, v + margin) (+ ρ/2·max(0, v + margin)²): no bonus, only violations push.
    Hinge,
}

/// How the position constraint enters the loss.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum PositionLoss {
    /// The paper's 0.5·‖FK(θ) − goal‖² (m²).
    Squared,
    /// ‖FK(θ) − goal‖ (m): a gradient that does not vanish near the goal.
    Distance,
}

/// The multiplier update after each iteration, from the validation instances.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum DualRule {
    /// The paper's Eq. 13 as trained: λ ← max(0, λ + η·Σ_validation g) with signed g.
    Signed,
    /// λ ← λ + η·mean_validation max(0, v + margin): ascent on violations only.
    Violation,
    /// λ ← λ + η·(fraction of validation instances violating the constraint).
    Rate,
    /// Multipliers stay at λ0.
    Fixed,
}

/// Learning-rate schedule over all steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Schedule {
    /// `lr` throughout.
    Constant,
    /// Cosine from `lr` to `lr_final`.
    Cosine,
}

/// How per-instance losses combine over a batch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Reduce {
    /// Sum over the batch (the original).
    Sum,
    /// Mean over the batch.
    Mean,
}

/// Defines [`Settings`] and its command-line [`Overrides`] (one optional flag per setting,
/// its help the setting's doc) from one list, so a setting is written once.
macro_rules! settings {
    ($($(#[doc = $doc:literal])* $field:ident: $ty:ty,)*) => {
        /// Every setting of one training run; recorded in the model file's `training` metadata.
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub struct Settings {
            /// The preset the run started from.
            pub preset: Preset,
            /// Network shape.
            pub architecture: Architecture,
            $($(#[doc = $doc])* pub $field: $ty,)*
        }

        /// Command-line overrides of the preset; each is a setting of [`Settings`].
        #[derive(Debug, Default, clap::Args)]
        pub struct Overrides {
            /// Hidden layers.
            #[arg(long)]
            pub depth: Option<usize>,
            /// Units per hidden layer.
            #[arg(long)]
            pub width: Option<usize>,
            /// Hypotheses per input (trained winner-takes-all).
            #[arg(long)]
            pub heads: Option<usize>,
            $($(#[doc = $doc])* #[arg(long)] pub $field: Option<$ty>,)*
        }

        impl Overrides {
            /// The preset's settings with every given flag applied.
            pub fn apply(&self, mut s: Settings) -> Settings {
                $(if let Some(v) = self.$field {
                    s.$field = v;
                })*
                if let Some(v) = self.depth {
                    s.architecture.depth = v;
                }
                if let Some(v) = self.width {
                    s.architecture.width = v;
                }
                if let Some(v) = self.heads {
                    s.architecture.heads = v;
                }
                s
            }
        }
    };
}

settings! {
    /// Instances per gradient step.
    batch: usize,
    /// Adam learning rate (start of the schedule).
    lr: f64,
    /// Learning rate at the last step (cosine only).
    lr_final: f64,
    /// Learning-rate schedule.
    schedule: Schedule,
    /// Dual iterations (each `steps_per_iteration` gradient steps, then a multiplier update).
    iterations: usize,
    /// Gradient steps per dual iteration (the paper: 500).
    steps_per_iteration: usize,
    /// Training instances per epoch (the paper: 40,000).
    train_instances: usize,
    /// Validation instances for the multiplier updates (the paper: 4,000).
    validation_instances: usize,
    /// Draw a fresh set of training instances every epoch instead of reusing one.
    fresh: bool,
    /// Constraint penalty form.
    penalty: Penalty,
    /// Position term form.
    position_loss: PositionLoss,
    /// Whether the position term's multiplier is updated like the others (the paper: yes).
    learn_position_multiplier: bool,
    /// Multiplier update rule.
    dual: DualRule,
    /// Multiplier step size η.
    dual_step: f64,
    /// Initial multipliers λ0.
    lambda0: f64,
    /// Joint-limit margin (radians) of the hinge penalty.
    margin_joint: f32,
    /// Obstacle margin (metres) of the hinge penalty.
    margin_obstacle: f32,
    /// Augmented-Lagrangian weight ρ of the squared hinge (0: none).
    quadratic: f64,
    /// Weight of the mean over all heads added to the winner-takes-all loss (keeps heads alive).
    wta_others: f64,
    /// Batch reduction.
    reduce: Reduce,
    /// Run seed: weights, batch order and instance streams.
    seed: u64,
    /// Write a checkpoint every this many iterations.
    checkpoint_every: usize,
}

impl Settings {
    /// The defaults of `preset` for `task`.
    pub fn preset(preset: Preset, task: TaskId) -> Self {
        match preset {
            Preset::Paper => Self {
                preset,
                architecture: Architecture::PAPER,
                batch: 8,
                lr: 5e-5,
                lr_final: 5e-5,
                schedule: Schedule::Constant,
                iterations: 400,
                steps_per_iteration: 500,
                train_instances: 40_000,
                validation_instances: 4_000,
                fresh: false,
                penalty: Penalty::Paper,
                position_loss: PositionLoss::Squared,
                learn_position_multiplier: true,
                dual: DualRule::Signed,
                dual_step: 1e-4,
                lambda0: 1.0,
                margin_joint: 0.0,
                margin_obstacle: 0.0,
                quadratic: 0.0,
                wta_others: 0.0,
                reduce: Reduce::Sum,
                seed: 0,
                checkpoint_every: 20,
            },
            Preset::Ours => Self {
                preset,
                // Several heads (winner-takes-all) cut collisions 4x on p-jl-4d; on p, with no
                // constraint to choose between branches, one head measured better (ablation).
                architecture: Architecture {
                    depth: 8,
                    width: 100,
                    heads: if task == TaskId::P { 1 } else { 4 },
                },
                batch: 256,
                lr: 1e-3,
                lr_final: 1e-5,
                schedule: Schedule::Cosine,
                iterations: 250,
                steps_per_iteration: 200,
                train_instances: 40_000,
                validation_instances: 4_000,
                fresh: true,
                penalty: Penalty::Hinge,
                position_loss: PositionLoss::Distance,
                learn_position_multiplier: false,
                dual: DualRule::Rate,
                dual_step: 1.0,
                lambda0: 1.0,
                margin_joint: 0.02,
                margin_obstacle: 0.02,
                quadratic: 0.0,
                wta_others: 0.01,
                reduce: Reduce::Mean,
                seed: 0,
                checkpoint_every: 10,
            },
            // A forward pass of ~0.1 µs instead of ~4 µs (native; ~0.12 µs instead of ~5 µs in
            // wasm), answers within a few cm that two refinement iterations finish. One head:
            // ranking heads costs more than the iterations it saves, except among four fixed
            // obstacles, where a second head lifted refined success 99.3 → 99.8 % (docs/training).
            Preset::Compact => Self {
                preset,
                architecture: Architecture {
                    heads: if matches!(task, TaskId::PJl4s | TaskId::PJl4sArm) {
                        2
                    } else {
                        1
                    },
                    ..Architecture::COMPACT
                },
                ..Self::preset(Preset::Ours, task)
            },
        }
    }

    /// Total gradient steps.
    pub fn total_steps(&self) -> usize {
        self.iterations * self.steps_per_iteration
    }

    /// Gradient steps per epoch (incomplete last batches are dropped).
    pub fn steps_per_epoch(&self) -> usize {
        (self.train_instances / self.batch).max(1)
    }

    /// Learning rate at `step` (0-based).
    pub fn lr_at(&self, step: usize) -> f64 {
        match self.schedule {
            Schedule::Constant => self.lr,
            Schedule::Cosine => {
                let t = step as f64 / self.total_steps().max(1) as f64;
                self.lr_final
                    + 0.5 * (self.lr - self.lr_final) * (1.0 + (std::f64::consts::PI * t).cos())
            }
        }
    }

    /// Checks the settings make a run.
    pub fn validate(&self) -> anyhow::Result<()> {
        let a = self.architecture;
        anyhow::ensure!(
            a.depth >= 1 && a.width >= 1 && a.heads >= 1,
            "depth, width and heads must be at least 1"
        );
        anyhow::ensure!(
            self.batch >= 1 && self.batch <= self.train_instances,
            "batch {} must be between 1 and the {} training instances",
            self.batch,
            self.train_instances
        );
        anyhow::ensure!(
            self.iterations >= 1 && self.steps_per_iteration >= 1,
            "iterations and steps per iteration must be at least 1"
        );
        anyhow::ensure!(
            self.validation_instances >= 1,
            "at least one validation instance"
        );
        anyhow::ensure!(
            self.lr > 0.0 && self.lr_final > 0.0,
            "learning rates must be positive"
        );
        anyhow::ensure!(
            self.checkpoint_every >= 1,
            "checkpoint every >= 1 iteration"
        );
        Ok(())
    }
}
