//! `trainer solve`: JSON lines of problems in, JSON lines of angles out, in order.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use glam::Vec2;
use ldl_ik::{Circle, Problem, RefineOptions, Solver, Task};
use serde::{Deserialize, Serialize};

use crate::ModelArgs;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// JSON lines `{"goal":[x,y],"obstacles":[[x,y,r],...]}` ("-" for stdin).
    #[arg(long)]
    pub input: PathBuf,
    /// Where to write one `{"theta":[a,b,c]}` line per input line ("-" for stdout).
    #[arg(long)]
    pub output: PathBuf,
    /// Refine the network's answers to exact feasibility; each line then also carries
    /// `error_m` and `success` (error below 10 µm and no constraint violated).
    #[arg(long)]
    pub refine: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Line {
    goal: [f32; 2],
    #[serde(default)]
    obstacles: Option<Vec<[f32; 3]>>,
}

#[derive(Debug, Serialize)]
struct Answer {
    theta: [f32; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    error_m: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    success: Option<bool>,
}

pub fn run(args: &Args) -> Result<()> {
    let solver = args.model.load()?;
    let problems = read_problems(&args.input, solver.task())?;
    let answers = if args.refine {
        refine_all(&solver, &problems)?
    } else {
        solve_all(&solver, &problems)?
    };
    write_lines(&args.output, &answers)
}

/// The problems of a JSON-lines input (`-` for stdin), in order; every bad line is reported
/// with its number, and then nothing is returned.
pub fn read_problems(input: &Path, task: &Task) -> Result<Vec<Problem>> {
    let reader: Box<dyn BufRead> = if input.as_os_str() == "-" {
        Box::new(BufReader::new(std::io::stdin()))
    } else {
        let f = std::fs::File::open(input)
            .with_context(|| format!("opening input {}", input.display()))?;
        Box::new(BufReader::new(f))
    };
    let mut problems = Vec::new();
    let mut errors = Vec::new();
    for (i, line) in reader.lines().enumerate() {
        let line = line.with_context(|| format!("reading input line {}", i + 1))?;
        match parse_line(task, &line) {
            Ok(p) => problems.push(p),
            Err(e) => errors.push(format!("line {}: {e:#}", i + 1)),
        }
    }
    if !errors.is_empty() {
        bail!(
            "{} bad input line(s), nothing written:\n{}",
            errors.len(),
            errors.join("\n")
        );
    }
    Ok(problems)
}

/// Writes one JSON line per item to `output` (`-` for stdout), all at once.
pub fn write_lines<T: Serialize>(output: &Path, items: &[T]) -> Result<()> {
    let mut text = String::new();
    for a in items {
        text.push_str(&serde_json::to_string(a)?);
        text.push('\n');
    }
    if output.as_os_str() == "-" {
        std::io::stdout().write_all(text.as_bytes())?;
    } else {
        std::fs::write(output, text)
            .with_context(|| format!("writing output {}", output.display()))?;
    }
    Ok(())
}

fn solve_all(solver: &Solver, problems: &[Problem]) -> Result<Vec<Answer>> {
    let mut out = Vec::with_capacity(problems.len());
    for chunk in problems.chunks(1024) {
        out.extend(solver.solve_batch(chunk)?.iter().map(|s| Answer {
            theta: s.theta,
            error_m: None,
            success: None,
        }));
    }
    Ok(out)
}

fn refine_all(solver: &Solver, problems: &[Problem]) -> Result<Vec<Answer>> {
    let mut out = Vec::with_capacity(problems.len());
    for chunk in problems.chunks(1024) {
        let refined = solver.solve_refined_batch(chunk, &RefineOptions::NETWORK)?;
        out.extend(refined.iter().map(|r| Answer {
            theta: r.theta,
            error_m: Some(r.outcome.error_m),
            success: Some(r.success),
        }));
    }
    Ok(out)
}

/// One input line as a problem of `task`.
fn parse_line(task: &Task, line: &str) -> Result<Problem> {
    let parsed: Line = serde_json::from_str(line).context("not a problem object")?;
    let goal = Vec2::from(parsed.goal);
    let given: Vec<Circle> = parsed
        .obstacles
        .unwrap_or_default()
        .iter()
        .map(|&[x, y, r]| Circle::try_new(Vec2::new(x, y), r))
        .collect::<ldl_ik::Result<_>>()?;
    let dynamic = if task.dynamic.is_some() {
        given
    } else {
        if !given.is_empty() && given != task.static_obstacles {
            bail!(
                "task {} has fixed obstacles {:?}; omit \"obstacles\" or give exactly those",
                task.id,
                task.static_obstacles
                    .iter()
                    .map(|c| [c.center.x, c.center.y, c.radius])
                    .collect::<Vec<_>>()
            );
        }
        Vec::new()
    };
    Ok(task.problem(goal, &dynamic)?)
}
