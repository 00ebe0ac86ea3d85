//! Model files: safetensors weights plus self-describing metadata, validated before use.

use std::collections::HashMap;

use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;
use safetensors::tensor::{Dtype, SafeTensors, View};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::error::{Error, Result};
use crate::geometry::Circle;
use crate::geometry::CollisionModel;
use crate::geometry::{Arm, Chain};
use crate::network::{Architecture, BaseAngle, Mlp};
use crate::task::Constraints;
use crate::task::Summary;
use crate::task::INPUT_DIM;
use crate::task::{Task, TaskId};

/// Metadata key under which our files keep their [`ModelMeta`] as JSON.
pub const META_KEY: &str = "ldl_ik";
/// Format tag of the current metadata: `ldl-ik/2` files carry a checksum under
/// [`CHECKSUM_KEY`] and fail to load without a matching one.
pub const FORMAT: &str = "ldl-ik/2";
/// The format before checksums: still loads, as [`Integrity::Unchecked`].
pub const LEGACY_FORMAT: &str = "ldl-ik/1";
/// Metadata key of the SHA-256 (hex) over our metadata and every tensor (name, dtype, shape,
/// bytes); see [`Integrity`].
pub const CHECKSUM_KEY: &str = "ldl_ik_sha256";
/// Largest model file accepted (bytes), checked before anything is parsed: 16 MiB, 55× the
/// 8 × 100 network.
pub const MAX_FILE_BYTES: usize = 16 << 20;
/// Largest safetensors header accepted (bytes), checked before it is parsed: 64 KiB (ours
/// are under 4 KiB).
pub const MAX_HEADER_BYTES: usize = 64 << 10;
/// Most tensors a model file may hold: weights and biases of up to 31 layers plus the
/// multipliers.
pub const MAX_TENSORS: usize = 64;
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

    fn check(&self, task: &Task) -> Result<()> {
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

/// Whether a loaded file's content was checked against a recorded checksum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Integrity {
    /// The file records a SHA-256 under [`CHECKSUM_KEY`] and its content matches it.
    Verified,
    /// The file records none (the paper's checkpoints, `ldl-ik/1` files): its structure and
    /// values were checked, but a changed weight would go unnoticed.
    Unchecked,
}

impl Integrity {
    /// `verified` or `unchecked`.
    pub fn name(self) -> &'static str {
        match self {
            Integrity::Verified => "verified",
            Integrity::Unchecked => "unchecked",
        }
    }
}

/// A validated model: its metadata and its network.
#[derive(Clone, Debug)]
pub struct Model {
    /// What the file says about itself (synthesised for a paper checkpoint).
    pub meta: ModelMeta,
    /// The network.
    pub mlp: Mlp,
    integrity: Integrity,
}

impl Model {
    /// Loads and validates a model file. `task` is required for files without our metadata
    /// (the paper's checkpoints) and must agree with the metadata where both are given.
    ///
    /// Checked, in this order and before any large allocation: the caps [`MAX_FILE_BYTES`],
    /// [`MAX_HEADER_BYTES`] and [`MAX_TENSORS`]; the checksum, if the file records one (and an
    /// `ldl-ik/2` file must); the metadata; the exact set of tensor names (`fc1…fcN`, `out`,
    /// optional `multipliers`), their dtypes and shapes; every value finite.
    pub fn from_bytes(bytes: &[u8], task: Option<TaskId>) -> Result<Self> {
        let malformed = |e: safetensors::SafeTensorError| Error::MalformedFile {
            reason: e.to_string(),
        };
        check_caps(bytes)?;
        let st = SafeTensors::deserialize(bytes).map_err(malformed)?;
        if st.len() > MAX_TENSORS {
            return Err(Error::TooLarge {
                what: "tensors in a model file",
                limit: MAX_TENSORS,
                found: st.len(),
            });
        }
        let (_, header) = SafeTensors::read_metadata(bytes).map_err(malformed)?;
        let info = header.metadata().as_ref();
        let raw_meta = info.and_then(|m| m.get(META_KEY)).map(String::as_str);
        let integrity = match info.and_then(|m| m.get(CHECKSUM_KEY)) {
            Some(expected) => {
                let views = st.tensors();
                let found = content_digest(raw_meta, digest_entries(&views));
                if *expected != found {
                    return Err(Error::ChecksumMismatch {
                        expected: expected.clone(),
                        found,
                    });
                }
                Integrity::Verified
            }
            None => Integrity::Unchecked,
        };
        let ours = raw_meta.map(parse_meta).transpose()?;
        if let Some(m) = &ours {
            if m.format == FORMAT && integrity == Integrity::Unchecked {
                return Err(Error::BadMetadata {
                    reason: format!("format {FORMAT} records a checksum under {CHECKSUM_KEY:?}; this file has none"),
                });
            }
        }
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
            let Some(precision) = Precision::of(view.dtype()) else {
                return Err(Error::DtypeMismatch {
                    tensor: name,
                    found: format!("{:?}", view.dtype()),
                });
            };
            let values = precision.decode(view.data());
            if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                return Err(Error::NonFiniteWeight {
                    tensor: name,
                    index,
                });
            }
            tensors.insert(name, (view.shape().to_vec(), values));
        }

        let architecture = Architecture {
            base_angle: ours
                .as_ref()
                .map_or(BaseAngle::Absolute, |m| m.architecture.base_angle),
            ..infer_architecture(&tensors)?
        };
        if ours.is_none() {
            check_foreign_metadata(info, &architecture, task_id)?;
        }
        let expected_names: Vec<String> = architecture
            .layer_shapes()
            .into_iter()
            .flat_map(|(name, _)| [format!("{name}.weight"), format!("{name}.bias")])
            .chain(std::iter::once(MULTIPLIERS.to_owned()))
            .collect();
        let mut names: Vec<&String> = tensors.keys().collect();
        names.sort();
        if let Some(extra) = names.into_iter().find(|n| !expected_names.contains(n)) {
            return Err(Error::UnexpectedTensor {
                tensor: extra.clone(),
            });
        }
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
                if let Some((i, m)) = values.iter().enumerate().find(|(_, m)| **m < 0.0) {
                    return Err(Error::BadMetadata {
                        reason: format!(
                            "multiplier {i} is {m}; multipliers must be finite and non-negative"
                        ),
                    });
                }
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
        Ok(Self {
            meta,
            mlp,
            integrity,
        })
    }

    /// Whether the file's content matched a recorded checksum ([`Integrity::Verified`]) or
    /// recorded none ([`Integrity::Unchecked`]: the paper's checkpoints, `ldl-ik/1` files).
    pub fn integrity(&self) -> Integrity {
        self.integrity
    }

    /// Serialises named f32 tensors and `meta` into a model file, with its checksum.
    pub fn to_bytes(meta: &ModelMeta, tensors: &[(String, Tensor)]) -> Result<Vec<u8>> {
        Self::to_bytes_as(meta, tensors, Precision::F32)
    }

    /// [`Model::to_bytes`] with the tensors stored at `precision` (F16: half the size, for the
    /// replay's snapshots); a finite value that the rounding would make infinite is
    /// [`Error::NonFiniteWeight`] (non-finite values are written as they are: loading refuses them).
    pub fn to_bytes_as(
        meta: &ModelMeta,
        tensors: &[(String, Tensor)],
        precision: Precision,
    ) -> Result<Vec<u8>> {
        let views = tensors
            .iter()
            .map(|(name, t)| {
                let shape = t.dims().to_vec();
                let values = t.flatten_all()?.to_dtype(DType::F32)?.to_vec1::<f32>()?;
                let view = EncodedView::new(precision, shape, &values);
                // Only rounding to F16 can make a finite value infinite.
                if precision == Precision::F16 {
                    let rounded = precision.decode(&view.bytes);
                    if let Some(index) = (0..values.len())
                        .find(|&i| values[i].is_finite() && !rounded[i].is_finite())
                    {
                        return Err(Error::NonFiniteWeight {
                            tensor: name.clone(),
                            index,
                        });
                    }
                }
                Ok((name.clone(), view))
            })
            .collect::<Result<Vec<_>>>()?;
        let json = serde_json::to_string(meta).map_err(|e| Error::BadMetadata {
            reason: e.to_string(),
        })?;
        let digest = content_digest(
            Some(&json),
            views
                .iter()
                .map(|(n, v)| {
                    (
                        n.as_str(),
                        v.precision.dtype(),
                        v.shape(),
                        v.bytes.as_slice(),
                    )
                })
                .collect(),
        );
        let info = HashMap::from([
            (META_KEY.to_owned(), json),
            (CHECKSUM_KEY.to_owned(), digest),
        ]);
        safetensors::serialize(views, Some(info)).map_err(|e| Error::MalformedFile {
            reason: e.to_string(),
        })
    }

    /// An `ldl-ik/1` file of ours re-written as `ldl-ik/2` with its checksum (an `ldl-ik/2`
    /// file gets its checksum recomputed): the metadata text changes only in its format tag,
    /// every tensor's bytes stay as they are. Nothing else is validated: load the result
    /// with [`Model::from_bytes`] to check it (`trainer seal` does).
    pub fn sealed(bytes: &[u8]) -> Result<Vec<u8>> {
        let malformed = |e: safetensors::SafeTensorError| Error::MalformedFile {
            reason: e.to_string(),
        };
        check_caps(bytes)?;
        let st = SafeTensors::deserialize(bytes).map_err(malformed)?;
        let (_, header) = SafeTensors::read_metadata(bytes).map_err(malformed)?;
        let raw = header
            .metadata()
            .as_ref()
            .and_then(|m| m.get(META_KEY))
            .ok_or_else(|| Error::BadMetadata {
                reason: format!(
                    "no {META_KEY} metadata to seal (a paper checkpoint stays as it is)"
                ),
            })?;
        let tag = |f: &str| format!("\"format\":\"{f}\"");
        let json = match raw.matches(&tag(LEGACY_FORMAT)).count() {
            1 => raw.replacen(&tag(LEGACY_FORMAT), &tag(FORMAT), 1),
            _ if raw.contains(&tag(FORMAT)) => raw.clone(),
            _ => {
                return Err(Error::BadMetadata {
                    reason: format!("no single {LEGACY_FORMAT:?} format tag to re-write"),
                })
            }
        };
        let views = st.tensors();
        let digest = content_digest(Some(&json), digest_entries(&views));
        let info = HashMap::from([
            (META_KEY.to_owned(), json),
            (CHECKSUM_KEY.to_owned(), digest),
        ]);
        safetensors::serialize(views, Some(info)).map_err(malformed)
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

/// The caps that hold before any parsing: file size and the header length its first 8 bytes give.
fn check_caps(bytes: &[u8]) -> Result<()> {
    if bytes.len() > MAX_FILE_BYTES {
        return Err(Error::TooLarge {
            what: "model file bytes",
            limit: MAX_FILE_BYTES,
            found: bytes.len(),
        });
    }
    if let Some(n) = bytes.get(..8) {
        let n = u64::from_le_bytes(n.try_into().expect("invariant: 8 bytes"));
        if n > MAX_HEADER_BYTES as u64 {
            return Err(Error::TooLarge {
                what: "model file header bytes",
                limit: MAX_HEADER_BYTES,
                found: usize::try_from(n).unwrap_or(usize::MAX),
            });
        }
    }
    Ok(())
}

/// A file without our metadata (a paper checkpoint) may still describe itself: its `layers`
/// (`fc1..fcN …`), `task` and `input` entries must agree with the tensors and the task.
fn check_foreign_metadata(
    info: Option<&HashMap<String, String>>,
    architecture: &Architecture,
    task: TaskId,
) -> Result<()> {
    let Some(info) = info else { return Ok(()) };
    let bad = |reason: String| Err(Error::BadMetadata { reason });
    if let Some(layers) = info.get("layers") {
        let depth = layers
            .strip_prefix("fc1..fc")
            .map(|r| {
                r.chars()
                    .take_while(char::is_ascii_digit)
                    .collect::<String>()
            })
            .and_then(|d| d.parse::<usize>().ok());
        match depth {
            Some(d) if d == architecture.depth => {}
            Some(d) => {
                return bad(format!(
                    "metadata layers {layers:?} say {d} hidden layers, the tensors have {}",
                    architecture.depth
                ))
            }
            None => return bad(format!("metadata layers {layers:?} are not fc1..fcN")),
        }
    }
    if let Some(named) = info.get("task") {
        if named != task.name() {
            return bad(format!(
                "metadata says task {named:?}, loading it as {task}"
            ));
        }
    }
    if let Some(input) = info.get("input") {
        if !ENCODING.ends_with(input.as_str()) || input.is_empty() {
            return bad(format!(
                "metadata input {input:?} is not encoding {ENCODING:?}"
            ));
        }
    }
    Ok(())
}

fn digest_entries<'a>(
    views: &'a [(String, safetensors::tensor::TensorView<'a>)],
) -> Vec<(&'a str, Dtype, &'a [usize], &'a [u8])> {
    views
        .iter()
        .map(|(n, v)| (n.as_str(), v.dtype(), v.shape(), v.data()))
        .collect()
}

/// The checksum of a model file: [`field_digest`] over our metadata text and every tensor in
/// name order (name, dtype, dimensions, bytes).
fn content_digest(meta: Option<&str>, mut tensors: Vec<(&str, Dtype, &[usize], &[u8])>) -> String {
    tensors.sort_by(|a, b| a.0.cmp(b.0));
    let dtypes: Vec<String> = tensors.iter().map(|t| format!("{:?}", t.1)).collect();
    let dims: Vec<Vec<u8>> = tensors.iter().map(|t| dims_bytes(t.2)).collect();
    let mut fields: Vec<&[u8]> = vec![b"ldl-ik content v1", meta.unwrap_or("").as_bytes()];
    for (k, (name, _, _, data)) in tensors.iter().enumerate() {
        fields.extend([name.as_bytes(), dtypes[k].as_bytes(), &dims[k], data]);
    }
    field_digest(&fields)
}

/// A shape as the bytes a digest covers: each dimension as a little-endian u64.
pub fn dims_bytes(shape: &[usize]) -> Vec<u8> {
    shape
        .iter()
        .flat_map(|&d| (d as u64).to_le_bytes())
        .collect()
}

/// SHA-256 (lower-case hex) over `fields`, each prefixed by its length, so no two field lists
/// share a digest by concatenation. Model files and the trainer's checkpoints use it.
pub fn field_digest(fields: &[&[u8]]) -> String {
    let mut h = Sha256::new();
    for f in fields {
        h.update((f.len() as u64).to_le_bytes());
        h.update(f);
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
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
    if out.0.len() != 2 || rows == 0 || !rows.is_multiple_of(crate::geometry::DOF) {
        return Err(Error::ShapeMismatch {
            tensor: out_name,
            expected: vec![crate::geometry::DOF, width],
            found: out.0.clone(),
        });
    }
    Ok(Architecture {
        depth,
        width,
        heads: rows / crate::geometry::DOF,
        // Not in the tensors: an `ldl-ik` file's metadata names it (see `Model::from_bytes`).
        base_angle: BaseAngle::Absolute,
    })
}

/// How a model file stores its values: F32 (the trained models) or F16 (the replay's weight
/// snapshots, half the size; loaded back as f32).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// IEEE single precision, little-endian.
    F32,
    /// IEEE half precision, little-endian.
    F16,
}

impl Precision {
    fn of(dtype: Dtype) -> Option<Self> {
        match dtype {
            Dtype::F32 => Some(Self::F32),
            Dtype::F16 => Some(Self::F16),
            _ => None,
        }
    }

    fn dtype(self) -> Dtype {
        match self {
            Self::F32 => Dtype::F32,
            Self::F16 => Dtype::F16,
        }
    }

    /// The values of little-endian `bytes` (a trailing partial value is ignored; safetensors
    /// has checked the length against the shape).
    fn decode(self, bytes: &[u8]) -> Vec<f32> {
        match self {
            Self::F32 => bytes
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect(),
            Self::F16 => bytes
                .chunks_exact(2)
                .map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32())
                .collect(),
        }
    }

    fn encode(self, values: &[f32]) -> Vec<u8> {
        match self {
            Self::F32 => values.iter().flat_map(|v| v.to_le_bytes()).collect(),
            Self::F16 => values
                .iter()
                .flat_map(|v| half::f16::from_f32(*v).to_le_bytes())
                .collect(),
        }
    }
}

/// A little-endian tensor for `safetensors::serialize`.
struct EncodedView {
    precision: Precision,
    shape: Vec<usize>,
    bytes: Vec<u8>,
}

impl EncodedView {
    fn new(precision: Precision, shape: Vec<usize>, values: &[f32]) -> Self {
        Self {
            precision,
            shape,
            bytes: precision.encode(values),
        }
    }
}

impl View for EncodedView {
    fn dtype(&self) -> Dtype {
        self.precision.dtype()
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
