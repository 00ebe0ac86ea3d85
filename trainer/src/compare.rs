//! `trainer compare`: network alone, network + refinement and the numerical baseline on the
//! same fresh instances, one markdown table per task.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use ldl_ik::{Problem, RefineOptions, Solver, TaskId};
use measure::{timed_turns, warm_up, Method, Timing, ROUNDS, TURN};

use crate::eval::test_instances;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folder with one `<task>.safetensors` per task (ours, or the paper's checkpoints).
    #[arg(long, default_value = "www/models/ours")]
    pub models: PathBuf,
    /// Folder with the compact models (one `<task>.safetensors` per task) for the fast path.
    #[arg(long, default_value = "www/models/compact")]
    pub compact: PathBuf,
    /// Tasks to compare (default: all).
    #[arg(long, value_delimiter = ',')]
    pub tasks: Vec<TaskId>,
    /// Fresh instances per task, 1 to 1,000,000.
    #[arg(long, default_value_t = 4000, value_parser = crate::eval::instance_count)]
    pub instances: usize,
    /// Seed of the test stream (the same instances as `eval --seed`).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Wasm timings to merge as a column: JSON lines `{"task":"p","network":µs,…}` as
    /// tests/wasm_compare.rs prints them (scripts/compare.sh does both).
    #[arg(long)]
    pub wasm: Option<PathBuf>,
}

/// The table's label of a method, with its budget (and the model's shape, for the networks).
fn label(method: Method, solver: &Solver) -> String {
    let n = RefineOptions::NETWORK;
    let m = RefineOptions::NUMERICAL;
    let a = solver.model().meta.architecture;
    let shape = format!(
        "{}×{}, {} head{}",
        a.depth,
        a.width,
        a.heads,
        if a.heads == 1 { "" } else { "s" }
    );
    let refine = format!(
        "refine ({} it/start, heads and mirrors, then ≤{} restarts of {} it)",
        n.iterations, n.restarts, n.restart_iterations
    );
    match method {
        Method::Network => format!("network alone ({shape})"),
        Method::NetworkRefined => format!("network ({shape}) + {refine}"),
        Method::CompactRefined => format!("compact network ({shape}) + {refine}"),
        Method::FixedPose => format!("numerical, fixed pose ({} it)", m.iterations),
        Method::Restarts => format!(
            "numerical, fixed pose + ≤{} random restarts ({} it each)",
            m.restarts, m.iterations
        ),
    }
}

/// The summary table's short label of a method (and the model's shape, for the networks).
fn short_label(method: Method, solver: &Solver) -> String {
    let a = solver.model().meta.architecture;
    match method {
        Method::Network => format!("network alone ({}×{})", a.depth, a.width),
        Method::NetworkRefined => format!("network ({}×{}) + refine", a.depth, a.width),
        Method::CompactRefined => format!("**compact ({}×{}) + refine**", a.depth, a.width),
        Method::FixedPose => "numerical, fixed pose".to_owned(),
        Method::Restarts => format!(
            "numerical + ≤{} restarts",
            RefineOptions::NUMERICAL.restarts
        ),
    }
}

/// One method's figures on one task.
#[derive(Clone, Debug)]
pub struct Row {
    pub method: Method,
    pub label: String,
    pub short: String,
    pub success_1mm_pct: f64,
    pub error_mm_mean: f64,
    pub time_us_median: f64,
    pub time_us_mean: f64,
}

/// Median µs per method name, per task name.
type WasmTimes = BTreeMap<String, BTreeMap<String, f64>>;

/// Reads the wasm timings: one JSON object per line, a `task` name and µs per method name.
fn wasm_times(path: &Path) -> Result<WasmTimes> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading wasm timings {}", path.display()))?;
    let mut times = WasmTimes::new();
    for (i, line) in text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
    {
        let context = || format!("wasm timings {} line {}", path.display(), i + 1);
        let mut obj: BTreeMap<String, serde_json::Value> =
            serde_json::from_str(line).with_context(context)?;
        let task = match obj.remove("task") {
            Some(serde_json::Value::String(t)) => t,
            _ => bail!("{}: no \"task\" name", context()),
        };
        let methods = obj
            .into_iter()
            .map(|(k, v)| match v.as_f64() {
                Some(us) => Ok((k, us)),
                None => bail!("{}: {k} is not a number of µs", context()),
            })
            .collect::<Result<_>>()?;
        times.insert(task, methods);
    }
    Ok(times)
}

pub fn run(args: &Args) -> Result<()> {
    let tasks = if args.tasks.is_empty() {
        TaskId::ALL.to_vec()
    } else {
        args.tasks.clone()
    };
    let wasm = args.wasm.as_deref().map(wasm_times).transpose()?;
    println!(
        "{} fresh instances per task (test seed {}), one solve at a time, one thread, methods \
         taking turns of {TURN} instances, median of {ROUNDS} passes' medians; \
         success@1mm = error < 1 mm and no violation.\n",
        args.instances, args.seed
    );
    let mut all = Vec::new();
    for task in tasks {
        let load = |dir: &Path| -> Result<Solver> {
            let path = dir.join(format!("{task}.safetensors"));
            let bytes = std::fs::read(&path)
                .with_context(|| format!("reading model {}", path.display()))?;
            Solver::from_bytes(&bytes, Some(task))
                .with_context(|| format!("loading model {}", path.display()))
        };
        let (main, compact) = (load(&args.models)?, load(&args.compact)?);
        let rows = compare(&main, &compact, args.instances, args.seed)?;
        println!(
            "### {} — {} ({}) and {} ({})\n",
            task.label(),
            args.models.join(format!("{task}.safetensors")).display(),
            main.model().meta.origin,
            args.compact.join(format!("{task}.safetensors")).display(),
            compact.model().meta.origin,
        );
        print!(
            "{}",
            table(&rows, wasm.as_ref().and_then(|w| w.get(task.name())))
        );
        println!();
        all.push((task, rows));
    }
    println!("### All tasks (the README's table)\n");
    print!("{}", summary(&all, wasm.as_ref()));
    Ok(())
}

/// Every task's rows in one table with short labels, and each method's median time beside
/// numerical IK with restarts' (how many times faster, natively and in wasm).
pub fn summary(all: &[(TaskId, Vec<Row>)], wasm: Option<&WasmTimes>) -> String {
    let mut s = String::from(
        "| task | method | success@1mm | mean error | median native | vs restarts | median wasm | vs restarts |\n\
         |---|---|---:|---:|---:|---:|---:|---:|\n",
    );
    let speedup = |base: Option<f64>, t: Option<f64>| match (base, t) {
        (Some(b), Some(t)) if t > 0.0 => format!("{:.2}×", b / t),
        _ => "–".to_owned(),
    };
    for (task, rows) in all {
        let w = wasm.and_then(|w| w.get(task.name()));
        let wasm_of = |m: Method| w.and_then(|w| w.get(m.name()).copied());
        let base = rows.iter().find(|r| r.method == Method::Restarts);
        for r in rows {
            s.push_str(&format!(
                "| {} | {} | {:.2} % | {} | {} | {} | {} | {} |\n",
                task.label().replace(' ', ""),
                r.short,
                r.success_1mm_pct,
                millimetres(r.error_mm_mean),
                micros(r.time_us_median),
                speedup(base.map(|b| b.time_us_median), Some(r.time_us_median)),
                wasm_of(r.method).map_or_else(|| "–".to_owned(), micros),
                speedup(wasm_of(Method::Restarts), wasm_of(r.method)),
            ));
        }
    }
    s
}

/// Every method on the same `n` fresh instances of the task, each solve timed alone by
/// [`timed_turns`]: the compact model for [`Method::CompactRefined`], the main one for the others.
pub fn compare(main: &Solver, compact: &Solver, n: usize, seed: u64) -> Result<Vec<Row>> {
    let problems: Vec<Problem> = test_instances(main, n, seed)
        .into_iter()
        .map(|i| i.problem)
        .collect();
    // Warm caches and the allocator before timing.
    warm_up(main, compact, &problems[..problems.len().min(50)])?;
    let origin = Instant::now();
    let timings = timed_turns(main, compact, &problems, || {
        origin.elapsed().as_secs_f64() * 1e6
    })?;
    Ok(timings.into_iter().map(|t| row(t, main, compact)).collect())
}

fn row(t: Timing, main: &Solver, compact: &Solver) -> Row {
    let solver = t.method.solver(main, compact);
    let n = t.outcomes.len().max(1) as f64;
    Row {
        method: t.method,
        label: label(t.method, solver),
        short: short_label(t.method, solver),
        success_1mm_pct: 100.0 * t.outcomes.iter().filter(|o| o.success(0.001)).count() as f64 / n,
        error_mm_mean: t
            .outcomes
            .iter()
            .map(|o| o.error_m as f64 * 1e3)
            .sum::<f64>()
            / n,
        time_us_median: t.median_us,
        time_us_mean: t.mean_us,
    }
}

/// A markdown table of one task's rows, with a wasm column if timings are given.
pub fn table(rows: &[Row], wasm: Option<&BTreeMap<String, f64>>) -> String {
    let mut s = String::from(
        "| method | success@1mm | mean error | median time (native) | mean time (native) |",
    );
    if wasm.is_some() {
        s.push_str(" median time (wasm) |");
    }
    s.push_str("\n|---|---:|---:|---:|---:|");
    if wasm.is_some() {
        s.push_str("---:|");
    }
    s.push('\n');
    for r in rows {
        s.push_str(&format!(
            "| {} | {:.2} % | {} | {} | {} |",
            r.label,
            r.success_1mm_pct,
            millimetres(r.error_mm_mean),
            micros(r.time_us_median),
            micros(r.time_us_mean)
        ));
        if let Some(w) = wasm {
            match w.get(r.method.name()) {
                Some(&t) => s.push_str(&format!(" {} |", micros(t))),
                None => s.push_str(" – |"),
            }
        }
        s.push('\n');
    }
    s
}

/// A length in mm with three significant digits, without exponents down to 0.001 µm.
fn millimetres(mm: f64) -> String {
    let digits = if mm <= 0.0 {
        0
    } else {
        (2 - mm.log10().floor() as i32).clamp(0, 6)
    };
    format!("{mm:.*} mm", digits as usize)
}

/// A time in µs: two decimals below 10 µs (the sub-microsecond solves differ in the second).
fn micros(us: f64) -> String {
    if us < 10.0 {
        format!("{us:.2} µs")
    } else {
        format!("{us:.1} µs")
    }
}
