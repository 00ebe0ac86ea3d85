//! `trainer train`: Lagrangian dual learning (Eqs. 11 and 13) with distal supervision.

#[cfg(test)]
mod corruption_tests;
pub mod files;
pub mod log;
pub mod plot;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::ProgressBar;
use ldl_ik::train::{Overrides, Preset, Settings, Training};
use ldl_ik::{Model, Solver, TaskId};

use crate::atomic::write_atomic;
use files::{Checkpoint, Progress, Resume};
use log::{message, progress_bar, MetricsLog, Record};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Task to train.
    #[arg(long, required_unless_present = "all", conflicts_with = "all")]
    pub task: Option<TaskId>,
    /// Train all five tasks.
    #[arg(long)]
    pub all: bool,
    /// Defaults to start from: `paper` (the original recipe) or `ours`.
    #[arg(long, value_enum, default_value_t = Preset::Ours)]
    pub preset: Preset,
    #[command(flatten)]
    pub overrides: Overrides,
    /// Folder for the model files and plots [default: www/models/<origin>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Folder for the metrics logs [default: the --out folder].
    #[arg(long)]
    pub log_dir: Option<PathBuf>,
    /// Folder for the checkpoints [default: target/train/<origin>].
    #[arg(long)]
    pub checkpoint_dir: Option<PathBuf>,
    /// Continue from the task's checkpoint (same settings) instead of starting over.
    #[arg(long)]
    pub resume: bool,
    /// Tasks trained at once, one thread each (this machine has 2 cores).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Fresh test instances scored at the end and recorded in the model file, 1 to 1,000,000.
    #[arg(long, default_value_t = 4000, value_parser = crate::eval::instance_count)]
    pub eval_instances: usize,
    /// Seed of those test instances (the `eval` seed).
    #[arg(long, default_value_t = 0)]
    pub eval_seed: u64,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Stop (as if killed) after this many iterations, leaving the checkpoint; for testing resume.
    #[arg(long)]
    pub stop_after: Option<usize>,
}

/// Where one run writes.
#[derive(Clone, Debug)]
struct Paths {
    model: PathBuf,
    log: PathBuf,
    plot: PathBuf,
    checkpoint: PathBuf,
}

impl Paths {
    fn new(args: &Args, task: TaskId) -> Self {
        let origin = args.preset.origin();
        let out = args
            .out
            .clone()
            .unwrap_or_else(|| Path::new("www/models").join(origin));
        let log_dir = args.log_dir.clone().unwrap_or_else(|| out.clone());
        let ckpt = args
            .checkpoint_dir
            .clone()
            .unwrap_or_else(|| Path::new("target/train").join(origin));
        Self {
            model: out.join(format!("{task}.safetensors")),
            log: log_dir.join(format!("{task}.metrics.jsonl")),
            plot: out.join(format!("{task}.training.svg")),
            checkpoint: ckpt.join(format!("{task}.ckpt.safetensors")),
        }
    }
}

pub fn run(args: &Args) -> Result<()> {
    let tasks: Vec<TaskId> = match args.task {
        Some(t) => vec![t],
        None => TaskId::ALL.to_vec(),
    };
    if args.jobs > 1 && tasks.len() > 1 {
        return run_in_processes(&tasks, args.jobs);
    }
    let mut failures = Vec::new();
    for task in tasks {
        let settings = args.overrides.apply(Settings::preset(args.preset, task));
        settings.validate()?;
        let pb = progress_bar(task.name(), settings.total_steps() as u64, args.quiet);
        match train_task(task, &settings, args, &Paths::new(args, task), &pb) {
            Ok(line) => {
                pb.finish_with_message(line.clone());
                if pb.is_hidden() {
                    eprintln!("{task}: {line}");
                }
            }
            Err(e) => {
                pb.abandon_with_message("failed");
                failures.push(format!("{task}: {e:#}"));
            }
        }
    }
    anyhow::ensure!(
        failures.is_empty(),
        "training failed:\n{}",
        failures.join("\n")
    );
    Ok(())
}

/// Trains `tasks` in up to `jobs` child processes (one thread each), each with this command's
/// flags and `--task T`. Processes, not threads: candle's CPU ops share one rayon pool, so
/// threads in one process would queue behind each other.
fn run_in_processes(tasks: &[TaskId], jobs: usize) -> Result<()> {
    let exe = std::env::current_exe().context("finding the trainer executable")?;
    let mut passed: Vec<String> = Vec::new();
    let mut raw = std::env::args().skip(2);
    while let Some(a) = raw.next() {
        match a.as_str() {
            "--all" | "--quiet" => {}
            "--jobs" => {
                raw.next();
            }
            _ if a.starts_with("--jobs=") => {}
            _ => passed.push(a),
        }
    }
    let mut pending = tasks.iter().copied();
    let mut running: Vec<(TaskId, std::process::Child)> = Vec::new();
    let mut failures = Vec::new();
    loop {
        while running.len() < jobs {
            let Some(task) = pending.next() else { break };
            let child = std::process::Command::new(&exe)
                .arg("train")
                .args(&passed)
                .args(["--task", task.name(), "--quiet"])
                .spawn()
                .with_context(|| format!("starting the {task} training process"))?;
            running.push((task, child));
        }
        if running.is_empty() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
        let mut i = 0;
        while i < running.len() {
            if let Some(status) = running[i].1.try_wait()? {
                let (task, _) = running.remove(i);
                if !status.success() {
                    failures.push(format!("{task}: {status}"));
                }
            } else {
                i += 1;
            }
        }
    }
    anyhow::ensure!(
        failures.is_empty(),
        "training failed: {}",
        failures.join(", ")
    );
    Ok(())
}

/// Where a run stands: the core's training state (weights, optimiser, multipliers, steps),
/// fresh or from the checkpoint when resumed, and what this process adds to it.
struct State {
    training: Training,
    /// Iterations completed.
    start: usize,
    /// Training wall time before this process (s).
    elapsed_before: f64,
    resumed: bool,
    /// The metrics log's records up to the checkpoint, as their original text (fresh: none).
    kept_log: String,
}

impl State {
    /// A fresh run from the seeded initial weights, or the checkpoint's state with `--resume`.
    fn start_or_resume(
        id: TaskId,
        settings: &Settings,
        args: &Args,
        paths: &Paths,
    ) -> Result<Self> {
        let mut training = Training::new(id, settings.clone())?;
        let resumed = args.resume && paths.checkpoint.exists();
        if !resumed {
            return Ok(Self {
                training,
                start: 0,
                elapsed_before: 0.0,
                resumed,
                kept_log: String::new(),
            });
        }
        // Everything is checked, reading only, before anything is written.
        let Resume {
            checkpoint: ck,
            log,
        } = Resume::check(
            &paths.checkpoint,
            &paths.log,
            id.name(),
            settings,
            &training.vars,
            training.lambda.len(),
        )?;
        for (name, var) in &training.vars {
            var.set(&ck.weights[name])?;
        }
        training.adam.m = ck.m;
        training.adam.v = ck.v;
        training.adam.t = ck.progress.adam_t;
        training.lambda = ck.lambda;
        training.steps = ck.progress.iteration * settings.steps_per_iteration;
        Ok(Self {
            training,
            start: ck.progress.iteration,
            elapsed_before: ck.progress.elapsed_s,
            resumed,
            kept_log: log.text,
        })
    }

    /// Writes the checkpoint after `iteration` completed iterations.
    fn save(
        &self,
        id: TaskId,
        settings: &Settings,
        path: &Path,
        iteration: usize,
        elapsed_s: f64,
    ) -> Result<()> {
        let t = &self.training;
        Checkpoint {
            progress: Progress {
                task: id.name().to_owned(),
                settings: settings.clone(),
                iteration,
                adam_t: t.adam.t,
                elapsed_s,
            },
            weights: t
                .vars
                .iter()
                .map(|(k, v)| (k.clone(), v.as_tensor().clone()))
                .collect(),
            m: t.adam.m.clone(),
            v: t.adam.v.clone(),
            lambda: t.lambda.clone(),
        }
        .save(path)
    }
}

/// Dual iteration `it` (0-based) of a run: its gradient steps (`on_step` after each), then the
/// validation and the multiplier update; returns its log record with `elapsed_s` 0 (the
/// caller's clock).
pub fn run_iteration(
    training: &mut Training,
    it: usize,
    mut on_step: impl FnMut(),
) -> Result<Record> {
    let spi = training.settings().steps_per_iteration;
    let mut loss_sum = 0.0;
    let mut lr = training.settings().lr;
    for _ in 0..spi {
        let (l, step_lr) = training.step()?;
        lr = step_lr;
        loss_sum += l;
        on_step();
    }
    // A weight that turned NaN or infinite stops the run here, before it is checkpointed.
    let validation = training
        .end_iteration()
        .with_context(|| format!("training diverged in iteration {}", it + 1))?;
    Ok(Record {
        iteration: it + 1,
        step: (it + 1) * spi,
        elapsed_s: 0.0,
        lr,
        loss: loss_sum / spi as f64,
        multipliers: training.lambda.clone(),
        validation,
    })
}

/// Trains one task; returns the summary line.
fn train_task(
    id: TaskId,
    settings: &Settings,
    args: &Args,
    paths: &Paths,
    pb: &ProgressBar,
) -> Result<String> {
    let mut state = State::start_or_resume(id, settings, args, paths)?;
    let clock = Instant::now();
    let elapsed_before = state.elapsed_before;
    let elapsed = |c: &Instant| elapsed_before + c.elapsed().as_secs_f64();
    let mut log = MetricsLog::create(&paths.log, &state.kept_log)?;
    pb.set_position((state.start * settings.steps_per_iteration) as u64);
    if state.resumed {
        pb.println(format!("{id}: resumed at iteration {}", state.start));
    }

    for it in state.start..settings.iterations {
        let mut record = run_iteration(&mut state.training, it, || pb.inc(1))
            .with_context(|| format!("{id}"))?;
        record.elapsed_s = elapsed(&clock);
        log.append(&record)?;
        pb.set_message(message(&record));
        if (it + 1) % settings.checkpoint_every == 0 || it + 1 == settings.iterations {
            state.save(id, settings, &paths.checkpoint, it + 1, elapsed(&clock))?;
        }
        if args.stop_after == Some(it + 1) && it + 1 < settings.iterations {
            return Ok(format!(
                "stopped after iteration {} (checkpoint kept)",
                it + 1
            ));
        }
    }
    let wall = elapsed(&clock);
    finish(id, settings, args, paths, &state, wall)
}

/// Writes the trained model (plain MLP tensors plus the final multipliers), scored on fresh
/// test instances through the same loading path every user of the file takes, and its plot;
/// returns the summary line.
fn finish(
    id: TaskId,
    settings: &Settings,
    args: &Args,
    paths: &Paths,
    state: &State,
    wall: f64,
) -> Result<String> {
    let tensors = state.training.tensors()?;
    let mut meta = state.training.meta(args.preset.origin());
    meta.training = serde_json::json!({
        "command": "trainer train",
        "settings": settings,
        "steps": settings.total_steps(),
        "wall_time_s": wall,
        "resumed": state.resumed,
        "eval_instances": args.eval_instances,
        "eval_seed": args.eval_seed,
    });
    let solver = Solver::new(Model::from_bytes(
        &Model::to_bytes(&meta, &tensors)?,
        Some(id),
    )?);
    let summary = crate::eval::evaluate(&solver, args.eval_instances, args.eval_seed)?;
    meta.metrics = Some(summary.clone());
    let bytes = Model::to_bytes(&meta, &tensors)?;
    write_atomic(&paths.model, &bytes)
        .with_context(|| format!("writing model {}", paths.model.display()))?;
    plot::training_plot(&paths.log, &paths.plot, id)
        .with_context(|| format!("plotting {}", paths.plot.display()))?;

    let mut line = format!(
        "{} in {:.0} s: err {:.2} cm (p95 {:.2})",
        paths.model.display(),
        wall,
        summary.pos_err_cm_mean,
        summary.pos_err_cm_p95
    );
    if let Some(jl) = summary.jl_violation_pct {
        line.push_str(&format!(", jl {jl:.2} %"));
    }
    if let Some(col) = summary.collision_pct {
        line.push_str(&format!(", col {col:.2} %"));
    }
    line.push_str(&format!(", success@1cm {:.2} %", summary.success_1cm_pct));
    Ok(line)
}
