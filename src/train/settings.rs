//! Every training setting, the two presets, and the command-line overrides.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::network::{Architecture, BaseAngle};
use crate::task::{Constraint, Task, TaskId};
use crate::{Error, Result};

/// A named set of defaults.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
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

    /// The recipe in a few words, for the page's Train panel: what its rules and multipliers do.
    pub fn summary(self) -> &'static str {
        match self {
            Preset::Paper => "paper's signed ascent",
            Preset::Ours => "ours (hinge, λ up by the violation rate)",
            Preset::Compact => "ours on a compact network",
        }
    }

    /// The recipes the page's wasm `Trainer` takes by name (`recipe: 'ours' | 'paper'`), ours
    /// first.
    pub const IN_PAGE: [Preset; 2] = [Preset::Ours, Preset::Paper];
}

/// What each constraint contributes to the loss.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Penalty {
    /// λ·g with the paper's signed piecewise-linear g (a "bonus" where the constraint holds).
    Paper,
    /// λ·max(0, v + margin) (+ ρ/2·max(0, v + margin)²): no bonus, only violations push.
    Hinge,
}

/// How the position constraint enters the loss.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum PositionLoss {
    /// The paper's 0.5·‖FK(θ) − goal‖² (m²).
    Squared,
    /// ‖FK(θ) − goal‖ (m): a gradient that does not vanish near the goal.
    Distance,
}

/// The multiplier update after each iteration, from the validation instances.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Schedule {
    /// `lr` throughout.
    Constant,
    /// Cosine from `lr` to `lr_final`.
    Cosine,
}

/// How per-instance losses combine over a batch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Reduce {
    /// Sum over the batch (the original).
    Sum,
    /// Mean over the batch.
    Mean,
}

/// Defines [`Settings`] and its command-line `Overrides` (one optional flag per setting,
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
            /// Decay β of the running average of the weights that a run on the kernel shows
            /// ([`KernelStep::weights`](super::KernelStep::weights): validation, the multipliers'
            /// updates, model files) while it steps the last ones: 0 for none, else in (0, 1), an
            /// average over about 1 / (1 − β) steps. Records written without it read as 0.
            #[serde(default, skip_serializing_if = "is_zero")]
            pub average: f64,
            $($(#[doc = $doc])* pub $field: $ty,)*
        }

        /// Command-line overrides of the preset; each is a setting of [`Settings`].
        #[cfg(feature = "cli")]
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
            /// Frame of the base angle the network outputs (the `ours` preset: `goal` on `p`).
            #[arg(long, value_enum)]
            pub base_angle: Option<BaseAngle>,
            $($(#[doc = $doc])* #[arg(long)] pub $field: Option<$ty>,)*
        }

        #[cfg(feature = "cli")]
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
                if let Some(v) = self.base_angle {
                    s.architecture.base_angle = v;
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

/// Our presets' base-angle frame: relative to the goal on `p`, whose solutions turn with the
/// goal about the base (no limits, no obstacles); absolute elsewhere, where it measured no
/// better (docs/training).
fn base_angle_of(task: TaskId) -> BaseAngle {
    if task == TaskId::P {
        BaseAngle::Goal
    } else {
        BaseAngle::Absolute
    }
}

impl Settings {
    /// The defaults of `preset` for `task`.
    pub fn preset(preset: Preset, task: TaskId) -> Self {
        match preset {
            Preset::Paper => Self {
                preset,
                architecture: Architecture::PAPER,
                average: 0.0,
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
                average: 0.0,
                // Several heads (winner-takes-all) cut collisions 4x on p-jl-4d; on p, with no
                // constraint to choose between branches, one head measured better (ablation).
                // p's base angle is relative to the goal's direction: success@1cm 96.2 → 100 %
                // and no flips on paths (docs/training).
                architecture: Architecture {
                    depth: 8,
                    width: 100,
                    heads: if task == TaskId::P { 1 } else { 4 },
                    base_angle: base_angle_of(task),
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
                    base_angle: base_angle_of(task),
                    ..Architecture::COMPACT
                },
                ..Self::preset(Preset::Ours, task)
            },
        }
    }

    /// The page's defaults (the wasm `Trainer`): `preset`'s recipe on a 4 × 64 network (heads
    /// as the preset gives them) that learns in a minute or two of one thread, its schedule
    /// over [`INTERACTIVE_ITERATIONS`] iterations (a run may go on past them at the final rate).
    /// Our recipe also starts at [`INTERACTIVE_LR`] and shows the weights averaged
    /// ([`INTERACTIVE_AVERAGE`]); the paper's stays as the paper ran it.
    pub fn interactive(preset: Preset, task: TaskId) -> Self {
        let base = Self::preset(preset, task);
        let ours = preset != Preset::Paper;
        Self {
            architecture: Architecture {
                depth: 4,
                width: 64,
                ..base.architecture
            },
            iterations: INTERACTIVE_ITERATIONS,
            lr: if ours { INTERACTIVE_LR } else { base.lr },
            average: if ours { INTERACTIVE_AVERAGE } else { 0.0 },
            ..base
        }
    }

    /// The hinge margin of `constraint` (radians for a joint limit, metres for an obstacle; 0
    /// for the position term, which has none).
    pub fn margin(&self, constraint: Constraint) -> f32 {
        match constraint {
            Constraint::Position => 0.0,
            Constraint::JointLimit { .. } => self.margin_joint,
            Constraint::Collision { .. } => self.margin_obstacle,
        }
    }

    /// What rule `constraint` of `task` adds to the loss per unit of its λ at violation amount
    /// `v` (positive where broken, as [`Slopes`](crate::task::Slopes) takes it): the paper's bent line
    /// `g(v)` with the task's slopes (negative, a reward, on the safe side), or the hinge
    /// `max(0, v + margin)`. `None` for the position term, which is not a rule's penalty.
    pub fn penalty_at(&self, task: &Task, constraint: Constraint, v: f32) -> Option<f32> {
        let slopes = match constraint {
            Constraint::Position => return None,
            Constraint::JointLimit { .. } => task.joint_slopes,
            Constraint::Collision { .. } => task.obstacle_slopes,
        };
        Some(match self.penalty {
            Penalty::Paper => slopes.apply(v),
            Penalty::Hinge => (v + self.margin(constraint)).max(0.0),
        })
    }

    /// Total gradient steps.
    pub fn total_steps(&self) -> usize {
        self.iterations * self.steps_per_iteration
    }

    /// Gradient steps per epoch (incomplete last batches are dropped).
    pub fn steps_per_epoch(&self) -> usize {
        (self.train_instances / self.batch).max(1)
    }

    /// Learning rate at `step` (0-based); past the last step (a run that keeps going, as the
    /// page's) the schedule's final rate.
    pub fn lr_at(&self, step: usize) -> f64 {
        match self.schedule {
            Schedule::Constant => self.lr,
            Schedule::Cosine => {
                let t = (step as f64 / self.total_steps().max(1) as f64).min(1.0);
                self.lr_final
                    + 0.5 * (self.lr - self.lr_final) * (1.0 + (std::f64::consts::PI * t).cos())
            }
        }
    }

    /// Checks the settings make a run: a [`Error::BadSetting`] names the first that does not.
    pub fn validate(&self) -> Result<()> {
        let bad = |setting: &'static str, expected: &'static str, found: String| {
            Err(Error::BadSetting {
                setting,
                expected,
                found,
            })
        };
        let a = self.architecture;
        for (name, v) in [("depth", a.depth), ("width", a.width), ("heads", a.heads)] {
            if v < 1 {
                return bad(name, "at least 1", v.to_string());
            }
        }
        if a.depth > MAX_DEPTH || a.width > MAX_WIDTH || a.heads > MAX_HEADS {
            return bad(
                "architecture",
                "depth ≤ 64, width ≤ 1024 and heads ≤ 16",
                format!("{}×{} with {} heads", a.depth, a.width, a.heads),
            );
        }
        if self.batch < 1 || self.batch > self.train_instances {
            return bad(
                "batch",
                "between 1 and the training instances",
                format!("{} (of {})", self.batch, self.train_instances),
            );
        }
        if self.train_instances > MAX_INSTANCES || self.validation_instances > MAX_INSTANCES {
            return bad(
                "instances",
                "at most 1,000,000 training and validation instances",
                format!("{} and {}", self.train_instances, self.validation_instances),
            );
        }
        if self.iterations < 1 || self.steps_per_iteration < 1 {
            return bad(
                "iterations",
                "at least 1 iteration of at least 1 step",
                format!("{} of {}", self.iterations, self.steps_per_iteration),
            );
        }
        if self.validation_instances < 1 {
            return bad("validation_instances", "at least 1", "0".into());
        }
        for (name, v) in [("lr", self.lr), ("lr_final", self.lr_final)] {
            if !(v > 0.0 && v.is_finite()) {
                return bad(name, "a positive, finite learning rate", v.to_string());
            }
        }
        for (name, v) in [("dual_step", self.dual_step), ("lambda0", self.lambda0)] {
            if !(v >= 0.0 && v.is_finite()) {
                return bad(name, "finite and not negative", v.to_string());
            }
        }
        for (name, v) in [
            ("quadratic", self.quadratic),
            ("wta_others", self.wta_others),
            ("margin_joint", self.margin_joint as f64),
            ("margin_obstacle", self.margin_obstacle as f64),
        ] {
            if !(v >= 0.0 && v.is_finite()) {
                return bad(name, "finite and not negative", v.to_string());
            }
        }
        if self.checkpoint_every < 1 {
            return bad("checkpoint_every", "at least 1 iteration", "0".into());
        }
        if !(self.average >= 0.0 && self.average < 1.0) {
            return bad(
                "average",
                "0 (none) or a decay below 1",
                self.average.to_string(),
            );
        }
        Ok(())
    }
}

/// Iterations of [`Settings::interactive`]: with our recipe 150 × 200 = 30,000 steps, the
/// schedule's length for the page's minute of training on the kernel.
pub const INTERACTIVE_ITERATIONS: usize = 150;

/// Our recipe's starting learning rate in [`Settings::interactive`]: twice the committed runs',
/// which the averaged weights ([`INTERACTIVE_AVERAGE`]) make usable from the first seconds.
pub const INTERACTIVE_LR: f64 = 2e-3;

/// The weights' average in [`Settings::interactive`] for our recipe: over about 500 steps, under
/// a second of the page's training, so the network shown is smooth at any time of a run whose
/// length nobody knows, while the rate stays high enough to keep learning.
pub const INTERACTIVE_AVERAGE: f64 = 0.998;

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// Largest hidden-layer count [`Settings::validate`] accepts.
pub const MAX_DEPTH: usize = 64;
/// Largest hidden-layer width [`Settings::validate`] accepts.
pub const MAX_WIDTH: usize = 1024;
/// Most heads [`Settings::validate`] accepts.
pub const MAX_HEADS: usize = 16;
/// Most training (or validation) instances [`Settings::validate`] accepts.
pub const MAX_INSTANCES: usize = 1_000_000;

impl Preset {
    /// The preset named `name` (`paper`, `ours` or `compact`).
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "paper" => Ok(Preset::Paper),
            "ours" => Ok(Preset::Ours),
            "compact" => Ok(Preset::Compact),
            _ => Err(Error::BadSetting {
                setting: "recipe",
                expected: "one of \"ours\", \"paper\", \"compact\"",
                found: format!("{name:?}"),
            }),
        }
    }

    /// Its name, as [`Preset::from_name`] reads it.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Ours => "ours",
            Preset::Compact => "compact",
        }
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Preset {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Self::from_name(s)
    }
}
