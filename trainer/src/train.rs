//! `trainer train`: Lagrangian dual learning (Eqs. 11 and 13) with distal supervision.

mod adam;
pub mod data;
pub mod files;
pub mod log;
pub mod objective;
pub mod settings;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{VarBuilder, VarMap};
use indicatif::ProgressBar;
use ldl_ik::{Architecture, Arm, Mlp, Model, ModelMeta, Solver, Split, Task, TaskId, MULTIPLIERS};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use adam::Adam;
use data::{epoch_order, train_instances, Batch, Data};
use files::{write_atomic, Checkpoint, Progress};
use log::{message, progress_bar, MetricsLog, Record};
use objective::Objective;
use settings::{Overrides, Preset, Settings};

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
    /// Fresh test instances scored at the end and recorded in the model file.
    #[arg(long, default_value_t = 4000)]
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

/// PyTorch's `nn.Linear` initialisation, U(±1/√fan_in) for weights and biases, from the run seed.
fn initial_weights(arch: Architecture, seed: u64) -> Result<BTreeMap<String, Tensor>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x1417_0000);
    let mut out = BTreeMap::new();
    for (name, [rows, cols]) in arch.layer_shapes() {
        let bound = 1.0 / (cols as f32).sqrt();
        let mut draw =
            |n: usize| -> Vec<f32> { (0..n).map(|_| rng.random_range(-bound..bound)).collect() };
        let w = draw(rows * cols);
        let b = draw(rows);
        out.insert(
            format!("{name}.weight"),
            Tensor::from_vec(w, (rows, cols), &Device::Cpu)?,
        );
        out.insert(
            format!("{name}.bias"),
            Tensor::from_vec(b, rows, &Device::Cpu)?,
        );
    }
    Ok(out)
}

fn vars_of(map: &VarMap) -> BTreeMap<String, Var> {
    map.data()
        .lock()
        .expect("invariant: varmap lock")
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect()
}

/// Where a run stands: the network's variables, the optimiser, the multipliers and the
/// iterations done (all from the checkpoint when resumed).
struct State {
    vars: BTreeMap<String, Var>,
    adam: Adam,
    lambda: Vec<f32>,
    /// Iterations completed.
    start: usize,
    /// Training wall time before this process (s).
    elapsed_before: f64,
    resumed: bool,
}

impl State {
    /// A fresh run from the seeded initial weights, or the checkpoint's state with `--resume`.
    fn start_or_resume(
        id: TaskId,
        settings: &Settings,
        args: &Args,
        paths: &Paths,
        map: &VarMap,
        constraints: usize,
    ) -> Result<Self> {
        let vars = vars_of(map);
        let resumed = args.resume && paths.checkpoint.exists();
        if !resumed {
            for (name, w) in initial_weights(settings.architecture, settings.seed)? {
                vars.get(&name)
                    .with_context(|| format!("invariant: network has {name}"))?
                    .set(&w)?;
            }
            return Ok(Self {
                adam: Adam::new(vars.clone())?,
                vars,
                lambda: vec![settings.lambda0 as f32; constraints],
                start: 0,
                elapsed_before: 0.0,
                resumed,
            });
        }
        let ck = Checkpoint::load(&paths.checkpoint)?;
        anyhow::ensure!(
            ck.progress.task == id.name() && ck.progress.settings == *settings,
            "checkpoint {} was written with other settings (or task); run without --resume to start over",
            paths.checkpoint.display()
        );
        for (name, var) in &vars {
            let w = ck
                .weights
                .get(name)
                .with_context(|| format!("checkpoint lacks {name}"))?;
            var.set(w)?;
        }
        let mut adam = Adam::new(vars.clone())?;
        adam.m = ck.m;
        adam.v = ck.v;
        adam.t = ck.progress.adam_t;
        anyhow::ensure!(
            adam.m.len() == vars.len()
                && adam.v.len() == vars.len()
                && ck.lambda.len() == constraints,
            "checkpoint {} does not match the network",
            paths.checkpoint.display()
        );
        Ok(Self {
            vars,
            adam,
            lambda: ck.lambda,
            start: ck.progress.iteration,
            elapsed_before: ck.progress.elapsed_s,
            resumed,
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
        Checkpoint {
            progress: Progress {
                task: id.name().to_owned(),
                settings: settings.clone(),
                iteration,
                adam_t: self.adam.t,
                elapsed_s,
            },
            weights: self
                .vars
                .iter()
                .map(|(k, v)| (k.clone(), v.as_tensor().clone()))
                .collect(),
            m: self.adam.m.clone(),
            v: self.adam.v.clone(),
            lambda: self.lambda.clone(),
        }
        .save(path)
    }
}

/// The training instances of each epoch, drawn (or reshuffled) when the epoch starts.
struct Epochs<'a> {
    task: &'a Task,
    arm: &'a Arm,
    settings: &'a Settings,
    order: Option<(u64, Vec<u32>)>,
    data: Option<Data>,
}

impl Epochs<'_> {
    /// The batch of gradient step `step` (0-based over the whole run).
    fn batch(&mut self, step: usize) -> Result<Batch> {
        let s = self.settings;
        let spe = s.steps_per_epoch();
        let epoch = (step / spe) as u64;
        if self.order.as_ref().is_none_or(|(e, _)| *e != epoch) {
            if s.fresh || self.data.is_none() {
                let instances = train_instances(
                    self.task,
                    self.arm,
                    s.train_instances,
                    s.seed,
                    epoch,
                    s.fresh,
                );
                self.data = Some(Data::new(self.task, &instances)?);
            }
            self.order = Some((epoch, epoch_order(s.train_instances, s.seed, epoch)));
        }
        let (_, order) = self.order.as_ref().expect("invariant: epoch order set");
        let data = self.data.as_ref().expect("invariant: epoch data set");
        let pos = (step % spe) * s.batch;
        data.batch(&order[pos..pos + s.batch])
    }
}

/// Trains one task; returns the summary line.
fn train_task(
    id: TaskId,
    settings: &Settings,
    args: &Args,
    paths: &Paths,
    pb: &ProgressBar,
) -> Result<String> {
    let task = Task::new(id);
    let arm = Arm::default();
    let map = VarMap::new();
    let mlp = Mlp::new(
        VarBuilder::from_varmap(&map, DType::F32, &Device::Cpu),
        settings.architecture,
    )?;
    let objective = Objective::new(task.clone(), settings.clone());
    let mut state =
        State::start_or_resume(id, settings, args, paths, &map, objective.constraints())?;
    let clock = Instant::now();
    let elapsed_before = state.elapsed_before;
    let elapsed = |c: &Instant| elapsed_before + c.elapsed().as_secs_f64();

    let validation = Data::new(
        &task,
        &task.sample_many(
            &arm,
            settings.validation_instances,
            Split::Validation.seed(settings.seed),
        ),
    )?;
    let mut log = MetricsLog::open(&paths.log, state.start)?;
    let mut epochs = Epochs {
        task: &task,
        arm: &arm,
        settings,
        order: None,
        data: None,
    };
    pb.set_position((state.start * settings.steps_per_iteration) as u64);
    if state.resumed {
        pb.println(format!("{id}: resumed at iteration {}", state.start));
    }

    for it in state.start..settings.iterations {
        let mut loss_sum = 0.0;
        let mut lr = settings.lr;
        for s in 0..settings.steps_per_iteration {
            let step = it * settings.steps_per_iteration + s;
            let batch = epochs.batch(step)?;
            let loss = objective.loss(&mlp, &batch, &state.lambda)?;
            let grads = loss.backward()?;
            lr = settings.lr_at(step);
            state.adam.step(&grads, lr)?;
            let l = loss.to_scalar::<f32>()? as f64;
            anyhow::ensure!(l.is_finite(), "{id}: loss became {l} at step {step}");
            loss_sum += l;
            pb.inc(1);
        }
        let val = objective.validate(&mlp, &validation)?;
        objective.update_multipliers(&mut state.lambda, &val);
        let record = Record {
            iteration: it + 1,
            step: (it + 1) * settings.steps_per_iteration,
            elapsed_s: elapsed(&clock),
            lr,
            loss: loss_sum / settings.steps_per_iteration as f64,
            multipliers: state.lambda.clone(),
            validation: val,
        };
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
    finish(id, &task, settings, args, paths, &state, wall)
}

/// Writes the trained model (plain MLP tensors plus the final multipliers), scored on fresh
/// test instances through the same loading path every user of the file takes, and its plot;
/// returns the summary line.
fn finish(
    id: TaskId,
    task: &Task,
    settings: &Settings,
    args: &Args,
    paths: &Paths,
    state: &State,
    wall: f64,
) -> Result<String> {
    let arch = settings.architecture;
    let lambda = &state.lambda;
    let mut tensors: Vec<(String, Tensor)> = Vec::new();
    for (name, _) in arch.layer_shapes() {
        for part in ["weight", "bias"] {
            let key = format!("{name}.{part}");
            let var = state
                .vars
                .get(&key)
                .with_context(|| format!("invariant: network has {key}"))?;
            tensors.push((key, var.as_tensor().clone()));
        }
    }
    tensors.push((
        MULTIPLIERS.to_owned(),
        Tensor::from_slice(lambda, lambda.len(), &Device::Cpu)?,
    ));
    let mut meta = ModelMeta::for_task(task, arch, args.preset.origin());
    meta.multipliers = lambda.clone();
    meta.seed = Some(settings.seed);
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
    crate::plot::training_plot(&paths.log, &paths.plot, id)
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
