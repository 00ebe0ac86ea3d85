//! Model files: safetensors weights plus self-describing metadata, validated before use.

use std::collections::HashMap;

use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;
use safetensors::tensor::{Dtype, SafeTensors, View};
use serde::{Deserialize, Serialize};

use crate::arm::Arm;
use crate::collision::CollisionModel;
use crate::constraint::Constraints;
use crate::encoding::INPUT_DIM;
use crate::error::{Error, Result};
use crate::metrics::Summary;
use crate::model::{Architecture, Mlp};
use crate::obstacle::Circle;
use crate::task::{Task, TaskId};

/// Metadata key under which our files keep their [`ModelMeta`] as JSON.
pub const META_KEY: &str = "ldl_ik";
/// Format tag of the current metadata.
pub const FORMAT: &str = "ldl-ik/1";
/// Name of the final-multipliers tensor.
pub const MULTIPLIERS: &str = "multipliers";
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

    fn check(&self, task: &Task) -> Result<()> {
        let bad = |reason: String| Err(Error::BadMetadata { reason });
        if self.format != FORMAT {
            return bad(format!("format {:?}, expected {FORMAT:?}", self.format));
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
                "arm lengths {:?} must be positive",
                self.arm.lengths
            ));
        }
        Ok(())
    }
}

/// A validated model: its metadata and its network.
#[derive(Clone, Debug)]
pub struct Model {
    /// What the file says about itself (synthesised for a paper checkpoint).
    pub meta: ModelMeta,
    /// The network.
    pub mlp: Mlp,
}

impl Model {
    /// Loads and validates a model file. `task` is required for files without our metadata
    /// (the paper's checkpoints) and must agree with the metadata where both are given.
    pub fn from_bytes(bytes: &[u8], task: Option<TaskId>) -> Result<Self> {
        let malformed = |e: safetensors::SafeTensorError| Error::MalformedFile {
            reason: e.to_string(),
        };
        let (_, header) = SafeTensors::read_metadata(bytes).map_err(malformed)?;
        let st = SafeTensors::deserialize(bytes).map_err(malformed)?;
        let ours = header
            .metadata()
            .as_ref()
            .and_then(|m| m.get(META_KEY))
            .map(|json| parse_meta(json))
            .transpose()?;
        let task_id = match (&ours, task) {
            (Some(m), Some(t)) if m.task != t => {
                return Err(Error::BadMetadata {
                    reason: format!("model was trained for task {}, not {t}", m.task),
                })
            }
            (Some(m), _) => m.task,
            (None, Some(t)) => t,
            (None, None) => return Err(Error::TaskRequired),
        };
        let task_def = match &ours {
            // The link radius is the model's (checked), the rest the task's own.
            Some(m) => task_id.task().with_link_radius(m.link_radius)?,
            None => task_id.task(),
        };

        let mut tensors = HashMap::new();
        for (name, view) in st.tensors() {
            if view.dtype() != Dtype::F32 {
                return Err(Error::DtypeMismatch {
                    tensor: name,
                    found: format!("{:?}", view.dtype()),
                });
            }
            let values: Vec<f32> = view
                .data()
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect();
            if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                return Err(Error::NonFiniteWeight {
                    tensor: name,
                    index,
                });
            }
            tensors.insert(name, (view.shape().to_vec(), values));
        }

        let architecture = infer_architecture(&tensors)?;
        let shape_of = |name: &str| {
            tensors
                .get(name)
                .map(|(s, _)| s.clone())
                .ok_or_else(|| Error::MissingTensor {
                    tensor: name.to_owned(),
                })
        };
        for (name, [rows, cols]) in architecture.layer_shapes() {
            expect_shape(
                &format!("{name}.weight"),
                shape_of(&format!("{name}.weight"))?,
                &[rows, cols],
            )?;
            expect_shape(
                &format!("{name}.bias"),
                shape_of(&format!("{name}.bias"))?,
                &[rows],
            )?;
        }
        let multipliers = match tensors.get(MULTIPLIERS) {
            Some((shape, values)) => {
                expect_shape(
                    MULTIPLIERS,
                    shape.clone(),
                    &[Constraints::of(&task_def).len()],
                )?;
                values.clone()
            }
            None => Vec::new(),
        };

        let meta = match ours {
            Some(meta) => {
                if meta.architecture != architecture {
                    return Err(Error::BadMetadata {
                        reason: format!(
                            "metadata says {:?}, tensors are {architecture:?}",
                            meta.architecture
                        ),
                    });
                }
                meta.check(&task_def)?;
                meta
            }
            None => ModelMeta {
                multipliers,
                ..ModelMeta::for_task(&task_def, architecture, "paper-checkpoint")
            },
        };

        let device = Device::Cpu;
        let map = tensors
            .into_iter()
            .map(|(name, (shape, values))| Ok((name, Tensor::from_vec(values, shape, &device)?)))
            .collect::<Result<HashMap<_, _>>>()?;
        let vb = VarBuilder::from_tensors(map, DType::F32, &device);
        let mlp = Mlp::new(vb, architecture)?;
        Ok(Self { meta, mlp })
    }

    /// Serialises named f32 tensors and `meta` into a model file.
    pub fn to_bytes(meta: &ModelMeta, tensors: &[(String, Tensor)]) -> Result<Vec<u8>> {
        let views = tensors
            .iter()
            .map(|(name, t)| {
                let shape = t.dims().to_vec();
                let values = t.flatten_all()?.to_dtype(DType::F32)?.to_vec1::<f32>()?;
                Ok((name.clone(), F32View::new(shape, &values)))
            })
            .collect::<Result<Vec<_>>>()?;
        let json = serde_json::to_string(meta).map_err(|e| Error::BadMetadata {
            reason: e.to_string(),
        })?;
        let info = HashMap::from([(META_KEY.to_owned(), json)]);
        safetensors::serialize(views, Some(info)).map_err(|e| Error::MalformedFile {
            reason: e.to_string(),
        })
    }

    /// The task definition this model solves (with the link radius it was trained for).
    pub fn task(&self) -> Task {
        let task = self.meta.task.task();
        Task {
            link_radius: self.meta.link_radius,
            ..task
        }
    }
}

/// Parses our metadata, with a typed error for an unknown collision model.
fn parse_meta(json: &str) -> Result<ModelMeta> {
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

fn expect_shape(tensor: &str, found: Vec<usize>, expected: &[usize]) -> Result<()> {
    if found != expected {
        return Err(Error::ShapeMismatch {
            tensor: tensor.to_owned(),
            expected: expected.to_vec(),
            found,
        });
    }
    Ok(())
}

type Tensors = HashMap<String, (Vec<usize>, Vec<f32>)>;

/// Depth from the `fcN.weight` tensors present, width from `fc1`, heads from `out`.
fn infer_architecture(tensors: &Tensors) -> Result<Architecture> {
    let missing = |t: &str| Error::MissingTensor {
        tensor: t.to_owned(),
    };
    let depth = (0..)
        .take_while(|&i| tensors.contains_key(&format!("{}.weight", Architecture::hidden_name(i))))
        .count();
    let first = tensors
        .get("fc1.weight")
        .ok_or_else(|| missing("fc1.weight"))?;
    let out_name = format!("{}.weight", Architecture::OUTPUT_NAME);
    let out = tensors.get(&out_name).ok_or_else(|| missing(&out_name))?;
    let width = first.0.first().copied().unwrap_or(0);
    if first.0.len() != 2 || first.0[1] != INPUT_DIM || width == 0 {
        return Err(Error::ShapeMismatch {
            tensor: "fc1.weight".into(),
            expected: vec![width.max(1), INPUT_DIM],
            found: first.0.clone(),
        });
    }
    let rows = out.0.first().copied().unwrap_or(0);
    if out.0.len() != 2 || rows == 0 || !rows.is_multiple_of(crate::DOF) {
        return Err(Error::ShapeMismatch {
            tensor: out_name,
            expected: vec![crate::DOF, width],
            found: out.0.clone(),
        });
    }
    Ok(Architecture {
        depth,
        width,
        heads: rows / crate::DOF,
    })
}

/// A little-endian f32 tensor for `safetensors::serialize`.
struct F32View {
    shape: Vec<usize>,
    bytes: Vec<u8>,
}

impl F32View {
    fn new(shape: Vec<usize>, values: &[f32]) -> Self {
        Self {
            shape,
            bytes: values.iter().flat_map(|v| v.to_le_bytes()).collect(),
        }
    }
}

impl View for F32View {
    fn dtype(&self) -> Dtype {
        Dtype::F32
    }
    fn shape(&self) -> &[usize] {
        &self.shape
    }
    fn data(&self) -> std::borrow::Cow<'_, [u8]> {
        std::borrow::Cow::Borrowed(&self.bytes)
    }
    fn data_len(&self) -> usize {
        self.bytes.len()
    }
}
