//! `trainer path`: one path of waypoints in (the `solve` format, one line per waypoint, in
//! order), one `{"theta":[a,b,c]}` line per waypoint out, solved in one batch with
//! `ldl_ik::solve_path` (dynamic programming over the network's hypotheses, no branch flips
//! where a continuous feasible branch exists). A summary of the joint motion goes to stderr.

use std::path::PathBuf;

use anyhow::Result;
use ldl_ik::{solve_path, RefineOptions, JUMP_RAD};
use serde::Serialize;

use crate::solve::{read_problems, write_lines};
use crate::ModelArgs;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// JSON lines `{"goal":[x,y],"obstacles":[[x,y,r],...]}`, one waypoint per line in path
    /// order ("-" for stdin).
    #[arg(long)]
    pub input: PathBuf,
    /// Where to write one `{"theta":[a,b,c]}` line per waypoint ("-" for stdout).
    #[arg(long)]
    pub output: PathBuf,
    /// Refine each waypoint, warm-started along the path, to exact feasibility.
    #[arg(long)]
    pub refine: bool,
}

#[derive(Debug, Serialize)]
struct Answer {
    theta: [f32; 3],
}

pub fn run(args: &Args) -> Result<()> {
    let solver = args.model.load()?;
    let problems = read_problems(&args.input, solver.task())?;
    let options = args.refine.then_some(RefineOptions::NETWORK);
    let steps = solve_path(&solver, &problems, options.as_ref())?;
    let largest = steps.iter().map(|s| s.change).fold(0.0, f32::max);
    let jumps = steps.iter().filter(|s| s.unavoidable).count();
    let missed = steps
        .iter()
        .filter(|s| {
            !s.solution
                .outcome
                .success(if args.refine { 1e-3 } else { 1e-2 })
        })
        .count();
    eprintln!(
        "path: {} waypoints, largest joint change {largest:.3} rad, {jumps} unavoidable jump(s) above {JUMP_RAD} rad, {missed} waypoint(s) not reached within {} or violating a constraint",
        steps.len(),
        if args.refine { "1 mm" } else { "1 cm" }
    );
    let answers: Vec<Answer> = steps
        .iter()
        .map(|s| Answer {
            theta: s.solution.theta,
        })
        .collect();
    write_lines(&args.output, &answers)
}
