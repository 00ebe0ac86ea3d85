//! `trainer`: generates data, trains with Lagrangian dual learning, evaluates and solves.

mod atomic;
mod compare;
mod eval;
mod path;
mod path_bench;
mod report;
mod seal;
mod snapshots;
mod solve;
mod tasks;
mod train;

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use ldl_ik::{Solver, TaskId};

#[derive(Debug, Parser)]
#[command(
    name = "trainer",
    about = "Lagrangian dual learning for constrained planar IK"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Scores a model on fresh instances of its task.
    Eval(eval::Args),
    /// Solves JSON-lines problems with a model.
    Solve(solve::Args),
    /// Solves one path of JSON-lines waypoints in one batch, without branch flips.
    Path(path::Args),
    /// Path methods side by side on seeded smooth paths (markdown): jumps, reach, time.
    PathBench(path_bench::Args),
    /// Network, network + refinement and numerical IK on the same instances (markdown).
    Compare(compare::Args),
    /// Trains models with Lagrangian dual learning.
    Train(Box<train::Args>),
    /// Prints the README's results table (paper checkpoint, paper recipe, ours).
    Report(report::Args),
    /// Redraws a training run's SVG plot from its metrics log.
    Plot(train::plot::Args),
    /// Re-runs a committed model's training to write the network at a few iterations (F16
    /// files and an index, for the page's replay), checked against the run's metrics log.
    Snapshots(snapshots::Args),
    /// Lists the tasks the core knows (`--json`: one array, for scripts and the page's checks).
    Tasks(tasks::Args),
    /// Adds the checksum to `ldl-ik/1` model files (metadata only; tensors byte-identical).
    Seal(seal::Args),
}

/// Options every model-reading command shares.
#[derive(Debug, clap::Args)]
pub struct ModelArgs {
    /// Model file (ours, or a paper checkpoint with --task).
    #[arg(long)]
    pub model: PathBuf,
    /// Task name; required for files without ldl-ik metadata.
    #[arg(long)]
    pub task: Option<TaskId>,
}

impl ModelArgs {
    /// Reads and validates the model file.
    pub fn load(&self) -> Result<Solver> {
        let bytes = std::fs::read(&self.model)
            .with_context(|| format!("reading model file {}", self.model.display()))?;
        Solver::from_bytes(&bytes, self.task)
            .with_context(|| format!("loading model file {}", self.model.display()))
    }
}

fn main() -> Result<()> {
    // candle re-reads the thread count on every matmul unless this is set; one thread is
    // fastest for this small network on two cores. Set before any candle work.
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        std::env::set_var("RAYON_NUM_THREADS", "1");
    }
    match Cli::parse().command {
        Command::Eval(args) => eval::run(&args),
        Command::Solve(args) => solve::run(&args),
        Command::Path(args) => path::run(&args),
        Command::PathBench(args) => path_bench::run(&args),
        Command::Train(args) => train::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Plot(args) => train::plot::run(&args),
        Command::Compare(args) => compare::run(&args),
        Command::Seal(args) => seal::run(&args),
        Command::Tasks(args) => tasks::run(&args),
        Command::Snapshots(args) => snapshots::run(&args),
    }
}
