//! `trainer eval`: the metrics of Table 1 (true Euclidean error) on fresh instances.

use anyhow::Result;
use ldl_ik::{Instance, Outcome, Problem, RefineOptions, Solver, Split, Summary};

use crate::ModelArgs;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Fresh instances to score, 1 to 1,000,000 (`MAX_INSTANCES`).
    #[arg(long, default_value_t = 4000, value_parser = instance_count)]
    pub instances: usize,
    /// Seed of the test stream (disjoint from every training and validation stream).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Refine the network's answers to exact feasibility (ldl_ik::RefineOptions::NETWORK).
    #[arg(long)]
    pub refine: bool,
}

/// Most instances one `eval` scores: about 100 MB of problems and 8 s of the 8 × 100 network.
pub const MAX_INSTANCES: usize = 1_000_000;

/// Parses `--instances`: an integer in `1..=MAX_INSTANCES`.
pub fn instance_count(s: &str) -> Result<usize, String> {
    let n: usize = s
        .parse()
        .map_err(|e| format!("{s:?} is not a whole number: {e}"))?;
    if (1..=MAX_INSTANCES).contains(&n) {
        Ok(n)
    } else {
        Err(format!("must lie in 1..={MAX_INSTANCES}, found {n}"))
    }
}

pub fn run(args: &Args) -> Result<()> {
    let solver = args.model.load()?;
    let summary = if args.refine {
        evaluate_refined(&solver, args.instances, args.seed, &RefineOptions::NETWORK)?
    } else {
        evaluate(&solver, args.instances, args.seed)?
    };
    if args.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        print!("{}", table(&summary));
    }
    Ok(())
}

/// Fresh test instances of the solver's task for `seed`.
pub fn test_instances(solver: &Solver, n: usize, seed: u64) -> Vec<Instance> {
    solver
        .task()
        .sample_many(solver.arm(), n, Split::Test.seed(seed))
}

/// Scores the network alone on `n` fresh instances.
pub fn evaluate(solver: &Solver, n: usize, seed: u64) -> Result<Summary> {
    summarize(solver, n, seed, |chunk| {
        Ok(solver
            .solve_batch(chunk)?
            .iter()
            .map(|s| s.outcome)
            .collect())
    })
}

/// Scores the network + refinement on the same `n` fresh instances as [`evaluate`].
pub fn evaluate_refined(
    solver: &Solver,
    n: usize,
    seed: u64,
    options: &RefineOptions,
) -> Result<Summary> {
    summarize(solver, n, seed, |chunk| {
        let refined = solver.solve_refined_batch(chunk, options)?;
        Ok(refined.iter().map(|r| r.outcome).collect())
    })
}

/// Summarises `solve` over `n` fresh instances, solved in batches of 1024.
fn summarize(
    solver: &Solver,
    n: usize,
    seed: u64,
    solve: impl Fn(&[Problem]) -> Result<Vec<Outcome>>,
) -> Result<Summary> {
    let problems: Vec<Problem> = test_instances(solver, n, seed)
        .into_iter()
        .map(|i| i.problem)
        .collect();
    let mut outcomes: Vec<Outcome> = Vec::with_capacity(n);
    for chunk in problems.chunks(1024) {
        outcomes.extend(solve(chunk)?);
    }
    Ok(Summary::new(solver.task(), &outcomes))
}

fn rate(v: Option<f64>) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{v:.2} %"))
}

/// A readable table of one summary.
pub fn table(s: &Summary) -> String {
    format!(
        "task                 {}\n\
         instances            {}\n\
         error mean           {:.3} cm\n\
         error median         {:.3} cm\n\
         error p95            {:.3} cm\n\
         joint-limit viol.    {}\n\
         collision            {}\n\
         collision, joints    {}\n\
         collision, arm       {}\n\
         success@1cm          {:.2} %\n\
         success@1mm          {:.2} %\n",
        s.task,
        s.instances,
        s.pos_err_cm_mean,
        s.pos_err_cm_median,
        s.pos_err_cm_p95,
        rate(s.jl_violation_pct),
        rate(s.collision_pct),
        rate(s.collision_joints_pct),
        rate(s.collision_arm_pct),
        s.success_1cm_pct,
        s.success_1mm_pct
    )
}
