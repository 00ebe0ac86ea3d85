//! The training checkpoint (weights, Adam moments, multipliers, progress).

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use anyhow::{bail, ensure, Context, Result};
use candle_core::{Device, Tensor, Var};
use ldl_ik::network::{dims_bytes, field_digest};
use safetensors::tensor::{Dtype, TensorView};
use safetensors::SafeTensors;
use serde::{Deserialize, Serialize};

use super::log::{resume_log, ResumedLog};
use crate::atomic::write_atomic;
use ldl_ik::train::Settings;

/// Where a run stands, saved with its tensors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// The task name.
    pub task: String,
    /// The run's settings (a resume must use the same ones).
    pub settings: Settings,
    /// Completed iterations.
    pub iteration: usize,
    /// Adam steps taken.
    pub adam_t: u64,
    /// Training wall time so far (s).
    pub elapsed_s: f64,
}

/// Everything needed to continue a run exactly.
#[derive(Debug)]
pub struct Checkpoint {
    /// Progress and settings.
    pub progress: Progress,
    /// Weights by variable name.
    pub weights: BTreeMap<String, Tensor>,
    /// Adam first moments.
    pub m: BTreeMap<String, Tensor>,
    /// Adam second moments.
    pub v: BTreeMap<String, Tensor>,
    /// Multipliers.
    pub lambda: Vec<f32>,
}

pub(super) const STATE_KEY: &str = "ldl_ik_train_state";
/// SHA-256 over the whole resume state: the progress text and every tensor (name, shape, bytes).
pub(super) const CHECKSUM_KEY: &str = "ldl_ik_train_sha256";

/// The checksum of a checkpoint's progress text and tensors, in name order.
pub(super) fn state_digest(progress: &str, tensors: &mut [(&str, &[usize], &[u8])]) -> String {
    tensors.sort_by(|a, b| a.0.cmp(b.0));
    let dims: Vec<Vec<u8>> = tensors.iter().map(|t| dims_bytes(t.1)).collect();
    let mut fields: Vec<&[u8]> = vec![b"ldl-ik training checkpoint v1", progress.as_bytes()];
    for (k, (name, _, data)) in tensors.iter().enumerate() {
        fields.extend([name.as_bytes(), &dims[k], data]);
    }
    field_digest(&fields)
}

fn f32_bytes(t: &Tensor) -> Result<Vec<u8>> {
    Ok(t.flatten_all()?
        .to_vec1::<f32>()?
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect())
}

impl Checkpoint {
    /// Saves atomically to `path`.
    pub fn save(&self, path: &Path) -> Result<()> {
        let mut owned: Vec<(String, Vec<usize>, Vec<u8>)> = Vec::new();
        for (prefix, map) in [("w", &self.weights), ("m", &self.m), ("v", &self.v)] {
            for (name, t) in map {
                owned.push((format!("{prefix}/{name}"), t.dims().to_vec(), f32_bytes(t)?));
            }
        }
        owned.push((
            "lambda".into(),
            vec![self.lambda.len()],
            self.lambda.iter().flat_map(|v| v.to_le_bytes()).collect(),
        ));
        let views = owned
            .iter()
            .map(|(n, shape, bytes)| {
                Ok((
                    n.clone(),
                    TensorView::new(Dtype::F32, shape.clone(), bytes)?,
                ))
            })
            .collect::<Result<Vec<_>>>()?;
        for (name, _, bytes) in &owned {
            if let Some(i) = bytes
                .chunks_exact(4)
                .position(|b| !f32::from_le_bytes([b[0], b[1], b[2], b[3]]).is_finite())
            {
                bail!(
                    "not saving {}: {name} holds a non-finite value at index {i}",
                    path.display()
                );
            }
        }
        let progress = serde_json::to_string(&self.progress)?;
        let mut entries: Vec<(&str, &[usize], &[u8])> = owned
            .iter()
            .map(|(n, shape, bytes)| (n.as_str(), shape.as_slice(), bytes.as_slice()))
            .collect();
        let digest = state_digest(&progress, &mut entries);
        let info = HashMap::from([
            (STATE_KEY.to_owned(), progress),
            (CHECKSUM_KEY.to_owned(), digest),
        ]);
        let bytes = safetensors::serialize(views, Some(info))?;
        write_atomic(path, &bytes)
    }

    /// Loads a checkpoint written by [`Checkpoint::save`].
    pub fn load(path: &Path) -> Result<Self> {
        let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
        let (_, header) = SafeTensors::read_metadata(&bytes)
            .with_context(|| format!("reading checkpoint header {}", path.display()))?;
        let state = header
            .metadata()
            .as_ref()
            .and_then(|m| m.get(STATE_KEY))
            .with_context(|| format!("{} is not a training checkpoint", path.display()))?;
        let st = SafeTensors::deserialize(&bytes)
            .with_context(|| format!("reading checkpoint {}", path.display()))?;
        let recorded = header
            .metadata()
            .as_ref()
            .and_then(|m| m.get(CHECKSUM_KEY))
            .with_context(|| {
                format!(
                    "checkpoint {} records no checksum (corrupted, or written before checksums); \
                     run without --resume to start over",
                    path.display()
                )
            })?;
        let views = st.tensors();
        let mut entries: Vec<(&str, &[usize], &[u8])> = views
            .iter()
            .map(|(n, v)| (n.as_str(), v.shape(), v.data()))
            .collect();
        let found = state_digest(state, &mut entries);
        ensure!(
            *recorded == found,
            "checkpoint {} is corrupted: its content hashes to sha256 {found}, it records {recorded}",
            path.display()
        );
        let progress: Progress = serde_json::from_str(state)
            .with_context(|| format!("parsing the state of {}", path.display()))?;
        let mut maps: [BTreeMap<String, Tensor>; 3] = Default::default();
        let mut lambda = Vec::new();
        for (name, view) in st.tensors() {
            anyhow::ensure!(view.dtype() == Dtype::F32, "{name} is not f32");
            let values: Vec<f32> = view
                .data()
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect();
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                bail!(
                    "checkpoint {}: {name} holds {} at index {i}",
                    path.display(),
                    values[i]
                );
            }
            if name == "lambda" {
                lambda = values;
                continue;
            }
            let (prefix, var) = name
                .split_once('/')
                .with_context(|| format!("unexpected tensor {name} in {}", path.display()))?;
            let slot = match prefix {
                "w" => 0,
                "m" => 1,
                "v" => 2,
                _ => anyhow::bail!("unexpected tensor {name} in {}", path.display()),
            };
            let t = Tensor::from_vec(values, view.shape(), &Device::Cpu)?;
            maps[slot].insert(var.to_owned(), t);
        }
        let [weights, m, v] = maps;
        Ok(Self {
            progress,
            weights,
            m,
            v,
            lambda,
        })
    }
}

/// A checkpoint that may be resumed by the run of `task` and `settings` with network `vars`
/// and `constraints` multipliers, and the part of its metrics log to keep.
#[derive(Debug)]
pub struct Resume {
    /// The checkpoint.
    pub checkpoint: Checkpoint,
    /// The log's records up to the checkpoint, as their original text.
    pub log: ResumedLog,
}

impl Resume {
    /// Loads `path` and checks it against the run and its log at `log`, reading only: any
    /// mismatch is an error naming the file and what is wrong, and nothing is written.
    pub fn check(
        path: &Path,
        log: &Path,
        task: &str,
        settings: &Settings,
        vars: &BTreeMap<String, Var>,
        constraints: usize,
    ) -> Result<Self> {
        let ck = Checkpoint::load(path)?;
        let p = &ck.progress;
        let file = path.display();
        ensure!(
            p.task == task && p.settings == *settings,
            "checkpoint {file} was written with other settings (or task); run without --resume to start over"
        );
        ensure!(
            (1..=settings.iterations).contains(&p.iteration),
            "checkpoint {file}: iteration {} is outside 1..={} of this run",
            p.iteration,
            settings.iterations
        );
        let steps = p.iteration as u64 * settings.steps_per_iteration as u64;
        ensure!(
            p.adam_t == steps,
            "checkpoint {file}: Adam has taken {} steps, but {} iterations of {} steps are {steps}",
            p.adam_t,
            p.iteration,
            settings.steps_per_iteration
        );
        ensure!(
            p.elapsed_s.is_finite() && p.elapsed_s >= 0.0,
            "checkpoint {file}: elapsed time {} s",
            p.elapsed_s
        );
        ensure!(
            ck.lambda.len() == constraints && ck.lambda.iter().all(|l| *l >= 0.0),
            "checkpoint {file}: {} multipliers (need {constraints}, all non-negative)",
            ck.lambda.len()
        );
        for (kind, map) in [
            ("weights", &ck.weights),
            ("first moments", &ck.m),
            ("second moments", &ck.v),
        ] {
            let names: Vec<&String> = map.keys().collect();
            let expected: Vec<&String> = vars.keys().collect();
            ensure!(
                names == expected,
                "checkpoint {file}: its {kind} are {names:?}, the network has {expected:?}"
            );
            for (name, t) in map {
                let want = vars[name].as_tensor().dims();
                ensure!(
                    t.dims() == want,
                    "checkpoint {file}: {kind} {name} has shape {:?}, the network {want:?}",
                    t.dims()
                );
            }
        }
        for (name, v) in &ck.v {
            let min = v.flatten_all()?.min(0)?.to_scalar::<f32>()?;
            ensure!(
                min >= 0.0,
                "checkpoint {file}: second moment {name} is negative ({min})"
            );
        }
        let log = resume_log(log, p.iteration, settings.steps_per_iteration)?;
        let last = log.last.as_ref().with_context(|| {
            format!(
                "checkpoint {file}: the log has no record of iteration {}",
                p.iteration
            )
        })?;
        let same = last.multipliers.len() == ck.lambda.len()
            && last
                .multipliers
                .iter()
                .zip(&ck.lambda)
                .all(|(a, b)| (a - b).abs() <= 1e-6 * a.abs().max(1.0));
        ensure!(
            same,
            "checkpoint {file}: its multipliers {:?} are not those the log records at iteration {}, {:?}",
            ck.lambda,
            p.iteration,
            last.multipliers
        );
        Ok(Self {
            checkpoint: ck,
            log,
        })
    }
}
