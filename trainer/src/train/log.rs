//! The per-iteration metrics log (JSON lines) and the live progress bar.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use ldl_ik::train::Validation;

/// One line of the metrics log: the state after a dual iteration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// Completed iterations.
    pub iteration: usize,
    /// Gradient steps taken.
    pub step: usize,
    /// Training wall time so far (s).
    pub elapsed_s: f64,
    /// Learning rate of the last step.
    pub lr: f64,
    /// Mean training loss over the iteration's steps.
    pub loss: f64,
    /// Multipliers after the update, in constraint order.
    pub multipliers: Vec<f32>,
    /// The validation pass after the iteration (its keys inline in the record).
    #[serde(flatten)]
    pub validation: Validation,
}

/// Reads a metrics log.
pub fn read_log(path: &Path) -> Result<Vec<Record>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .enumerate()
        .map(|(i, l)| {
            serde_json::from_str(l)
                .with_context(|| format!("{} line {}: not a metrics record", path.display(), i + 1))
        })
        .collect()
}

/// The records of a metrics log up to a checkpoint, kept as their original text so that a
/// resumed log is byte-identical to an uninterrupted one (no re-serialisation).
#[derive(Clone, Debug, Default)]
pub struct ResumedLog {
    /// The kept lines, each ending in a newline.
    pub text: String,
    /// The record of the checkpoint's iteration.
    pub last: Option<Record>,
}

/// Reads the log at `path` up to `iteration` (a checkpoint's), checking that its first
/// `iteration` lines are the records of iterations 1, 2, … with `steps_per_iteration` steps
/// each. Later lines (a run killed after logging, before checkpointing) are dropped unread.
pub fn resume_log(path: &Path, iteration: usize, steps_per_iteration: usize) -> Result<ResumedLog> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading log {}", path.display()))?;
    let mut kept = ResumedLog::default();
    let mut lines = text.split_inclusive('\n');
    for k in 1..=iteration {
        let line = lines.next().with_context(|| {
            format!(
                "log {} ends after {} records, the checkpoint is at iteration {iteration}",
                path.display(),
                k - 1
            )
        })?;
        anyhow::ensure!(
            line.ends_with('\n'),
            "log {} line {k} is cut short",
            path.display()
        );
        let r: Record = serde_json::from_str(line.trim_end_matches('\n'))
            .with_context(|| format!("log {} line {k}: not a metrics record", path.display()))?;
        anyhow::ensure!(
            r.iteration == k && r.step == k * steps_per_iteration,
            "log {} line {k} records iteration {} at step {}, expected iteration {k} at step {}",
            path.display(),
            r.iteration,
            r.step,
            k * steps_per_iteration
        );
        kept.text.push_str(line);
        kept.last = Some(r);
    }
    Ok(kept)
}

/// An append-only metrics log.
#[derive(Debug)]
pub struct MetricsLog {
    path: PathBuf,
    file: std::fs::File,
}

impl MetricsLog {
    /// Writes `kept` (a fresh run: nothing; a resumed one: [`resume_log`]'s text) to `path`
    /// and opens it for appending.
    pub fn create(path: &Path, kept: &str) -> Result<Self> {
        write_atomic(path, kept.as_bytes())?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .with_context(|| format!("opening {}", path.display()))?;
        Ok(Self {
            path: path.to_owned(),
            file,
        })
    }

    /// Appends one record.
    pub fn append(&mut self, r: &Record) -> Result<()> {
        writeln!(self.file, "{}", serde_json::to_string(r)?)
            .with_context(|| format!("appending to {}", self.path.display()))
    }
}

/// A progress bar over a run's gradient steps.
pub fn progress_bar(task: &str, total: u64, hidden: bool) -> ProgressBar {
    if hidden {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(total);
    pb.set_style(
        ProgressStyle::with_template(
            "{prefix:>8} [{elapsed_precise}<{eta_precise}] {bar:24} {percent:>3}% {msg}",
        )
        .expect("invariant: valid template"),
    );
    pb.set_prefix(task.to_owned());
    pb
}

/// The bar's live message: loss, validation error and rates, multiplier range.
pub fn message(r: &Record) -> String {
    let (lo, hi) = r
        .multipliers
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &l| {
            (a.min(l), b.max(l))
        });
    let mut m = format!(
        "it {} loss {:.4} err {:.2}/{:.2} cm",
        r.iteration, r.loss, r.validation.pos_err_cm_mean, r.validation.pos_err_cm_median
    );
    if let Some(jl) = r.validation.jl_violation_pct {
        m.push_str(&format!(" jl {jl:.2}%"));
    }
    if let Some(c) = r.validation.collision_pct {
        m.push_str(&format!(" col {c:.2}%"));
    }
    m.push_str(&format!(" λ {lo:.3}..{hi:.3}"));
    m
}
