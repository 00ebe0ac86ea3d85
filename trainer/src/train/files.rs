//! Atomic file writes and the training checkpoint (weights, Adam moments, multipliers, progress).

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use candle_core::{Device, Tensor};
use safetensors::tensor::{Dtype, TensorView};
use safetensors::SafeTensors;
use serde::{Deserialize, Serialize};

use super::settings::Settings;

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a
/// reader (or a run killed mid-write) sees either the old file or the new one, never half.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let name = path
        .file_name()
        .with_context(|| format!("{} has no file name", path.display()))?;
    let tmp: PathBuf = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path)
        .with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))
}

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

const STATE_KEY: &str = "ldl_ik_train_state";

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
        let info = HashMap::from([(STATE_KEY.to_owned(), serde_json::to_string(&self.progress)?)]);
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
        let progress: Progress = serde_json::from_str(state)
            .with_context(|| format!("parsing the state of {}", path.display()))?;
        let st = SafeTensors::deserialize(&bytes)?;
        let mut maps: [BTreeMap<String, Tensor>; 3] = Default::default();
        let mut lambda = Vec::new();
        for (name, view) in st.tensors() {
            anyhow::ensure!(view.dtype() == Dtype::F32, "{name} is not f32");
            let values: Vec<f32> = view
                .data()
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect();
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
