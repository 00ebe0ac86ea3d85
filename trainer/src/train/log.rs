//! The per-iteration metrics log (JSON lines) and the live progress bar.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};

use super::files::write_atomic;
use super::objective::Validation;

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

/// An append-only metrics log that a resumed run first cuts back to its checkpoint.
#[derive(Debug)]
pub struct MetricsLog {
    path: PathBuf,
    file: std::fs::File,
}

impl MetricsLog {
    /// Opens `path`, keeping only the records up to `keep_through` iterations (a fresh run: 0).
    pub fn open(path: &Path, keep_through: usize) -> Result<Self> {
        let kept = if keep_through > 0 && path.exists() {
            read_log(path)?
                .into_iter()
                .filter(|r| r.iteration <= keep_through)
                .collect()
        } else {
            Vec::new()
        };
        let mut text = String::new();
        for r in &kept {
            text.push_str(&serde_json::to_string(r)?);
            text.push('\n');
        }
        write_atomic(path, text.as_bytes())?;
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
