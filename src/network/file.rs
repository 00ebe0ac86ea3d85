//! Model files: safetensors weights plus self-describing metadata, validated before use.

use std::collections::HashMap;

use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;
use safetensors::tensor::{SafeTensors, View};

use crate::error::{Error, Result};
use crate::network::{Architecture, BaseAngle, Mlp};
use crate::task::Constraints;
use crate::task::INPUT_DIM;
use crate::task::{Task, TaskId};

use super::digest::{content_digest, digest_entries, Integrity};
use super::meta::{parse_meta, ModelMeta, ENCODING, FORMAT, LEGACY_FORMAT, META_KEY};
use super::precision::{EncodedView, Precision};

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
