//! `trainer snapshots`: the network at a few moments of a committed run, for the page's replay.
//!
//! Training is deterministic (one thread, seeded streams), so the settings a model file records
//! reproduce its run. This re-runs them up to the last requested iteration, checks every
//! iteration's record against the committed metrics log (every field but the wall time, so a
//! re-run that drifted is an error, never a snapshot), and writes the network at each requested
//! iteration as an F16 model file, plus an index the page reads:
//!
//! ```text
//! www/models/ours/replay/p-jl.json            the index (format REPLAY_FORMAT)
//! www/models/ours/replay/p-jl.i0010.safetensors   the network after 10 iterations (F16)
//! ```
//!
//! The index's last snapshot is the committed model itself (the run's end).

use std::path::{Component, Path, PathBuf};

use anyhow::{bail, ensure, Context, Result};
use ldl_ik::train::{Settings, Training};
use ldl_ik::{Model, Precision};
use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::train::log::{read_log, Record};
use crate::train::run_iteration;

/// The index's format tag.
pub const REPLAY_FORMAT: &str = "ldl-ik-replay/1";

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The committed model whose run to replay (its metadata records the run's settings).
    #[arg(long)]
    pub model: PathBuf,
    /// Iterations to snapshot, comma-separated (0: the initial weights).
    #[arg(long, value_delimiter = ',', default_values_t = [0, 2, 10, 40])]
    pub at: Vec<usize>,
    /// The run's metrics log [default: beside the model, <task>.metrics.jsonl].
    #[arg(long)]
    pub log: Option<PathBuf>,
    /// Folder for the snapshots and the index [default: replay/ beside the model].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// One moment of the run in the index.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Dual iterations completed (0: before any step).
    pub iteration: usize,
    /// Gradient steps taken.
    pub step: usize,
    /// The model file, relative to the index.
    pub file: String,
}

/// The index of a run's snapshots (`<task>.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Replay {
    /// Always [`REPLAY_FORMAT`].
    pub format: String,
    /// The task name.
    pub task: String,
    /// The run's length in dual iterations.
    pub iterations: usize,
    /// Gradient steps per dual iteration.
    pub steps_per_iteration: usize,
    /// The run's metrics log, relative to the index.
    pub log: String,
    /// In iteration order; the last is the committed model.
    pub snapshots: Vec<Snapshot>,
}

/// The settings a model file records (`training.settings`), or why it has none.
pub fn recorded_settings(meta: &ldl_ik::ModelMeta) -> Result<Settings> {
    let value = meta
        .training
        .get("settings")
        .context("the model records no training settings (not trained by `trainer train`)")?;
    ensure!(
        meta.training.get("resumed") == Some(&serde_json::Value::Bool(false)),
        "the model's run was resumed from a checkpoint; snapshots re-run only uninterrupted runs"
    );
    serde_json::from_value(value.clone()).context("reading the model's recorded settings")
}

/// `to` relative to the folder `from` (both made absolute first), with `/` separators.
fn relative(from: &Path, to: &Path) -> Result<String> {
    let abs = |p: &Path| -> Result<Vec<String>> {
        let p = std::path::absolute(p).with_context(|| format!("resolving {}", p.display()))?;
        let mut parts: Vec<String> = Vec::new();
        for c in p.components() {
            match c {
                Component::Normal(s) => parts.push(s.to_string_lossy().into_owned()),
                Component::ParentDir => {
                    parts.pop();
                }
                _ => {}
            }
        }
        Ok(parts)
    };
    let (from, to) = (abs(from)?, abs(to)?);
    let common = from.iter().zip(&to).take_while(|(a, b)| a == b).count();
    let mut out: Vec<String> = vec!["..".to_owned(); from.len() - common];
    out.extend(to[common..].iter().cloned());
    Ok(out.join("/"))
}

/// A snapshot's file name: `<task>.i0010.safetensors`.
pub fn snapshot_name(task: &str, iteration: usize) -> String {
    format!("{task}.i{iteration:04}.safetensors")
}

pub fn run(args: &Args) -> Result<()> {
    let bytes = std::fs::read(&args.model)
        .with_context(|| format!("reading model file {}", args.model.display()))?;
    let model = Model::from_bytes(&bytes, None)
        .with_context(|| format!("loading model file {}", args.model.display()))?;
    let settings = recorded_settings(&model.meta)
        .with_context(|| format!("replaying {}", args.model.display()))?;
    let task = model.meta.task;
    let dir = args.model.parent().unwrap_or(Path::new("."));
    let log_path = args
        .log
        .clone()
        .unwrap_or_else(|| dir.join(format!("{task}.metrics.jsonl")));
    let out = args.out.clone().unwrap_or_else(|| dir.join("replay"));
    let log = read_log(&log_path)?;
    ensure!(
        log.len() == settings.iterations,
        "{} holds {} records; the model's run had {} iterations",
        log_path.display(),
        log.len(),
        settings.iterations
    );
    let mut at = args.at.clone();
    at.sort_unstable();
    at.dedup();
    if let Some(&last) = at.last() {
        ensure!(
            last < settings.iterations,
            "--at {last}: the run has {} iterations, and its end is the committed model itself",
            settings.iterations
        );
    }

    let mut training = Training::new(task, settings.clone())?;
    let mut meta = model.meta.clone();
    meta.metrics = None;
    let spi = settings.steps_per_iteration;
    let mut snapshots = Vec::new();
    let mut write = |training: &Training, iteration: usize| -> Result<()> {
        let name = snapshot_name(task.name(), iteration);
        meta.multipliers = training.lambda.clone();
        meta.training = serde_json::json!({
            "command": "trainer snapshots",
            "of": relative(&out, &args.model)?,
            "iteration": iteration,
            "steps": iteration * spi,
            "settings": &settings,
        });
        let file = Model::to_bytes_as(&meta, &training.tensors()?, Precision::F16)?;
        write_atomic(&out.join(&name), &file)?;
        snapshots.push(Snapshot {
            iteration,
            step: iteration * spi,
            file: name,
        });
        Ok(())
    };
    if at.first() == Some(&0) {
        write(&training, 0)?;
    }
    let clock = std::time::Instant::now();
    let end = at.last().copied().unwrap_or(0);
    for (it, committed) in log.iter().enumerate().take(end) {
        let mut record = run_iteration(&mut training, it, || {})
            .with_context(|| format!("{task}: re-running iteration {}", it + 1))?;
        record.elapsed_s = committed.elapsed_s;
        let record = as_logged(&record)?;
        if record != *committed {
            bail!(
                "the re-run left the committed run at iteration {}:\n  committed {}\n  re-run    {}",
                it + 1,
                serde_json::to_string(committed)?,
                serde_json::to_string(&record)?
            );
        }
        eprintln!(
            "{task}: iteration {} matches the log ({:.0} s)",
            it + 1,
            clock.elapsed().as_secs_f64()
        );
        if at.contains(&(it + 1)) {
            write(&training, it + 1)?;
        }
    }
    snapshots.push(Snapshot {
        iteration: settings.iterations,
        step: settings.total_steps(),
        file: relative(&out, &args.model)?,
    });
    let index = Replay {
        format: REPLAY_FORMAT.to_owned(),
        task: task.name().to_owned(),
        iterations: settings.iterations,
        steps_per_iteration: spi,
        log: relative(&out, &log_path)?,
        snapshots,
    };
    let index_path = out.join(format!("{task}.json"));
    write_atomic(
        &index_path,
        format!("{}\n", serde_json::to_string_pretty(&index)?).as_bytes(),
    )?;
    eprintln!(
        "{task}: {} snapshots and {}",
        index.snapshots.len() - 1,
        index_path.display()
    );
    Ok(())
}

/// A record as the log stores it (through its JSON text: what is not logged is dropped).
fn as_logged(r: &Record) -> Result<Record> {
    Ok(serde_json::from_str(&serde_json::to_string(r)?)?)
}

#[cfg(test)]
mod tests {
    //! Guards the committed replay (www/models/ours/replay): every `ours` model has one; each
    //! snapshot is the network of its run at its iteration. The iteration-0 file is the seeded
    //! initial weights rounded to f16, bit for bit; later ones carry the log's multipliers
    //! exactly and score on the run's validation set as the log recorded (within f16 rounding).

    use super::*;
    use candle_core::Device;
    use ldl_ik::train::initial_weights;
    use ldl_ik::Integrity;

    fn ours() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../www/models/ours")
    }

    fn f16_bytes(t: &candle_core::Tensor) -> Vec<u8> {
        t.flatten_all()
            .unwrap()
            .to_vec1::<f32>()
            .unwrap()
            .iter()
            .flat_map(|v| half::f16::from_f32(*v).to_le_bytes())
            .collect()
    }

    #[test]
    fn every_ours_model_has_a_replay_of_its_own_run() {
        let mut tasks = 0;
        for entry in std::fs::read_dir(ours()).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "safetensors") {
                continue;
            }
            tasks += 1;
            check_replay(&path);
        }
        assert_eq!(tasks, ldl_ik::TaskId::ALL.len(), "one ours model per task");
    }

    fn check_replay(model_path: &Path) {
        let model = Model::from_bytes(&std::fs::read(model_path).unwrap(), None).unwrap();
        let task = model.meta.task;
        let settings = recorded_settings(&model.meta).unwrap();
        let dir = ours().join("replay");
        let index_path = dir.join(format!("{task}.json"));
        let index: Replay = serde_json::from_str(
            &std::fs::read_to_string(&index_path)
                .unwrap_or_else(|e| panic!("{}: {e}", index_path.display())),
        )
        .unwrap();
        assert_eq!(index.format, REPLAY_FORMAT);
        assert_eq!(index.task, task.name());
        assert_eq!(index.iterations, settings.iterations);
        assert_eq!(index.steps_per_iteration, settings.steps_per_iteration);
        assert_eq!(index.log, format!("../{task}.metrics.jsonl"));
        let log = read_log(&ours().join(format!("{task}.metrics.jsonl"))).unwrap();
        let (last, moments) = index.snapshots.split_last().unwrap();
        assert_eq!(last.file, format!("../{task}.safetensors"));
        assert_eq!(last.iteration, settings.iterations);
        assert!(moments.len() >= 3, "{task}: a few snapshots");
        assert!(moments.windows(2).all(|w| w[0].iteration < w[1].iteration));

        // The run's validation set, scored as the trainer scores it.
        let training = Training::new(task, settings.clone()).unwrap();
        let layers: Vec<String> = settings
            .architecture
            .layer_shapes()
            .into_iter()
            .map(|(n, _)| n)
            .collect();
        for s in moments {
            assert_eq!(s.file, snapshot_name(task.name(), s.iteration));
            assert_eq!(s.step, s.iteration * settings.steps_per_iteration);
            let bytes = std::fs::read(dir.join(&s.file)).unwrap();
            let snap = Model::from_bytes(&bytes, None).unwrap();
            assert_eq!(snap.integrity(), Integrity::Verified);
            assert_eq!(snap.meta.task, task);
            assert_eq!(snap.meta.architecture, settings.architecture);
            assert_eq!(snap.meta.training["iteration"], s.iteration);
            assert_eq!(snap.meta.training["of"], format!("../{task}.safetensors"));
            let recorded: Settings =
                serde_json::from_value(snap.meta.training["settings"].clone()).unwrap();
            assert_eq!(recorded, settings);
            let tensors = candle_core::safetensors::load_buffer(&bytes, &Device::Cpu).unwrap();
            if s.iteration == 0 {
                for (name, w) in initial_weights(settings.architecture, settings.seed).unwrap() {
                    let stored = tensors[&name].to_dtype(candle_core::DType::F16).unwrap();
                    let stored: Vec<u8> = stored
                        .flatten_all()
                        .unwrap()
                        .to_vec1::<half::f16>()
                        .unwrap()
                        .iter()
                        .flat_map(|v| v.to_le_bytes())
                        .collect();
                    assert_eq!(stored, f16_bytes(&w), "{task} iteration 0: {name}");
                }
                assert!(snap
                    .meta
                    .multipliers
                    .iter()
                    .all(|&m| m == settings.lambda0 as f32));
                continue;
            }
            let logged = &log[s.iteration - 1];
            assert_eq!(
                snap.meta.multipliers, logged.multipliers,
                "{task} at {}",
                s.iteration
            );
            for (name, layer) in layers.iter().zip(snap.mlp.layers()) {
                training.vars[&format!("{name}.weight")]
                    .set(layer.weight())
                    .unwrap();
                training.vars[&format!("{name}.bias")]
                    .set(layer.bias().unwrap())
                    .unwrap();
            }
            let v = training.validate().unwrap();
            let (got, want) = (v.pos_err_cm_mean, logged.validation.pos_err_cm_mean);
            eprintln!(
                "{task} iteration {}: {got:.4} cm from the F16 file, {want:.4} cm in the log",
                s.iteration
            );
            assert!(
                (got - want).abs() <= 0.01 * want + 0.02,
                "{task} at iteration {}: the snapshot scores {got:.4} cm, the log says {want:.4}",
                s.iteration
            );
            for (k, (g, w)) in v
                .violation_pct
                .iter()
                .zip(&logged.validation.violation_pct)
                .enumerate()
            {
                assert!(
                    (g - w).abs() <= 0.5 + 0.02 * w,
                    "{task} at iteration {}: constraint {k} violated on {g} % (log: {w} %)",
                    s.iteration
                );
            }
        }
    }
}
