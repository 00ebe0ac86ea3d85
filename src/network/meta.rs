//! [`ModelMeta`]: what a model file says about itself, parsed with typed errors.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::geometry::Circle;
use crate::geometry::CollisionModel;
use crate::geometry::{Arm, Chain};
use crate::network::Architecture;
use crate::task::Constraints;
use crate::task::Summary;
use crate::task::{Task, TaskId};

/// Metadata key under which our files keep their [`ModelMeta`] as JSON.
pub const META_KEY: &str = "ldl_ik";
/// Format tag of the current metadata: `ldl-ik/2` files carry a checksum under
/// [`super::CHECKSUM_KEY`] and fail to load without a matching one.
pub const FORMAT: &str = "ldl-ik/2";
/// The format before checksums: still loads, as [`super::Integrity::Unchecked`].
pub const LEGACY_FORMAT: &str = "ldl-ik/1";
/// Name of the encoding every model reads.
pub const ENCODING: &str = "ldl20: gx,gy,jl_min,jl_max,(x,y,r,pad)x4";

/// Everything a model file says about itself, so nothing needs a side file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelMeta {
    /// Always [`FORMAT`].
    pub format: String,
    /// The task it was trained for.
    pub task: TaskId,
    /// The network's shape (checked against the tensors).
    pub architecture: Architecture,
    /// The input encoding (always [`ENCODING`]).
    pub encoding: String,
    /// The arm it was trained on.
    pub arm: Arm,
    /// The chain it was trained on: its links and joint limits. A file without one (every file
    /// written before chains were recorded) is the paper's arm, [`Chain::paper`] at
    /// `joint_limit` (π where the task enforces none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chain: Option<Chain>,
    /// θmax (radians) if the task enforces limits.
    pub joint_limit: Option<f32>,
    /// The task's static obstacles.
    pub static_obstacles: Vec<Circle>,
    /// Which parts of the arm it was trained to keep out of the obstacles (`"joints"`, the
    /// paper's check, when absent).
    #[serde(default)]
    pub collision: CollisionModel,
    /// Capsule radius of the links (metres) under the whole-arm model (0 when absent).
    #[serde(default)]
    pub link_radius: f32,
    /// The final Lagrange multipliers, in constraint order.
    pub multipliers: Vec<f32>,
    /// Where it came from: `ours`, `paper-recipe`, or `paper-checkpoint`.
    pub origin: String,
    /// Training settings, as the trainer recorded them.
    #[serde(default)]
    pub training: serde_json::Value,
    /// The run seed, if trained here.
    #[serde(default)]
    pub seed: Option<u64>,
    /// Metrics recorded at the end of training on fresh instances, if any.
    #[serde(default)]
    pub metrics: Option<Summary>,
}

impl ModelMeta {
    /// Metadata for a model of `task` with the task's own geometry.
    pub fn for_task(task: &Task, architecture: Architecture, origin: &str) -> Self {
        Self {
            format: FORMAT.to_owned(),
            task: task.id,
            architecture,
            encoding: ENCODING.to_owned(),
            arm: Arm::default(),
            chain: Some(task.chain.clone()),
            joint_limit: task.joint_limit(),
            static_obstacles: task.static_obstacles.clone(),
            collision: task.collision,
            link_radius: task.link_radius,
            multipliers: Vec::new(),
            origin: origin.to_owned(),
            training: serde_json::Value::Null,
            seed: None,
            metrics: None,
        }
    }

    /// The chain the model was trained on: the recorded one, or the paper's arm.
    pub fn chain(&self) -> Chain {
        self.chain
            .clone()
            .unwrap_or_else(|| Chain::paper(self.joint_limit.unwrap_or(std::f32::consts::PI)))
    }

    pub(super) fn check(&self, task: &Task) -> Result<()> {
        let bad = |reason: String| Err(Error::BadMetadata { reason });
        if self.format != FORMAT && self.format != LEGACY_FORMAT {
            return bad(format!(
                "format {:?}, expected {FORMAT:?} (or {LEGACY_FORMAT:?})",
                self.format
            ));
        }
        if self.encoding != ENCODING {
            return bad(format!(
                "encoding {:?}, expected {ENCODING:?}",
                self.encoding
            ));
        }
        // The task's fixed scene (the shelf) is named by the task and not repeated here: it
        // would take the shelf model past the page's 300 KB budget per file.
        if self.joint_limit != task.joint_limit() || self.static_obstacles != task.static_obstacles
        {
            return bad(format!(
                "joint limit or static obstacles differ from task {}",
                task.id
            ));
        }
        let chain = self.chain();
        if chain != task.chain {
            return bad(format!(
                "chain {:?} differs from task {}'s {:?}",
                chain, task.id, task.chain
            ));
        }
        if self.collision != task.collision {
            return bad(format!(
                "collision model {}, task {} uses {}",
                self.collision, task.id, task.collision
            ));
        }
        let constraints = Constraints::of(task).len();
        if !self.multipliers.is_empty() && self.multipliers.len() != constraints {
            return bad(format!(
                "{} multipliers, task {} has {constraints} constraints",
                self.multipliers.len(),
                task.id,
            ));
        }
        if self
            .arm
            .lengths
            .iter()
            .any(|l| !(l.is_finite() && *l > 0.0))
        {
            return bad(format!(
                "arm lengths {:?} must be finite and positive",
                self.arm.lengths
            ));
        }
        // Every task is posed for the same arm; a model trained on another would be scored
        // (and drawn) with the wrong kinematics.
        let task_arm = Arm::default();
        if self.arm != task_arm {
            return bad(format!(
                "arm lengths {:?} differ from task {}'s {:?}",
                self.arm.lengths, task.id, task_arm.lengths
            ));
        }
        if let Some((i, m)) = self
            .multipliers
            .iter()
            .enumerate()
            .find(|(_, m)| !(m.is_finite() && **m >= 0.0))
        {
            return bad(format!(
                "multiplier {i} is {m}; multipliers must be finite and non-negative"
            ));
        }
        Ok(())
    }
}

/// Parses our metadata, with a typed error for an unknown collision model.
pub(super) fn parse_meta(json: &str) -> Result<ModelMeta> {
    let bad = |e: serde_json::Error| Error::BadMetadata {
        reason: format!("{META_KEY}: {e}"),
    };
    let value: serde_json::Value = serde_json::from_str(json).map_err(bad)?;
    match value.get("collision") {
        None => {}
        Some(serde_json::Value::String(name)) => {
            name.parse::<CollisionModel>()?;
        }
        Some(other) => {
            return Err(Error::UnknownCollisionModel {
                found: other.to_string(),
            })
        }
    }
    serde_json::from_value(value).map_err(bad)
}
