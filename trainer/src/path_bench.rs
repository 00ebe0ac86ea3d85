//! `trainer path-bench`: the ways of solving a path side by side on seeded smooth paths that
//! a continuous feasible joint motion traces (`ldl_ik::sample_path`; moving obstacles on
//! `p-jl-4d`), so a flip-free answer exists: reach, violations, the largest per-step joint
//! change, steps above `JUMP_RAD`, and time per waypoint; then why the network alone jumps.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use ldl_ik::geometry::{joint_change, DOF};
use ldl_ik::solve::{reaim_head, HOME_POSE};
use ldl_ik::task::encode_batch;
use ldl_ik::{
    refine, sample_path, solve_near, solve_path, Outcome, Pick, Problem, RefineOptions, Solution,
    Solver, TaskId, JUMP_RAD, REACH_M,
};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Paths per task.
    #[arg(long, default_value_t = 12)]
    pub paths: usize,
    /// Waypoints per path.
    #[arg(long, default_value_t = 200)]
    pub waypoints: usize,
    /// First path seed (paths use seeds from here on; the tests use 1000–1005 and 2000).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Only this task.
    #[arg(long)]
    pub task: Option<TaskId>,
    /// Timed solves of each path per method; the fastest counts (1 to 100).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=100))]
    pub repeat: u32,
    /// Folder of the models (`<task>.safetensors`).
    #[arg(long, default_value = "www/models/ours")]
    pub models: PathBuf,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Way {
    EachAlone,
    EachAloneRefined,
    Near,
    NearRefined,
    Programme,
    ProgrammeRefined,
    NumericalWarm,
}

impl Way {
    const ALL: [Way; 7] = [
        Way::EachAlone,
        Way::EachAloneRefined,
        Way::Near,
        Way::NearRefined,
        Way::Programme,
        Way::ProgrammeRefined,
        Way::NumericalWarm,
    ];

    fn label(self) -> &'static str {
        match self {
            Way::EachAlone => "each waypoint alone, best score (today)",
            Way::EachAloneRefined => "each waypoint alone + refine",
            Way::Near => "nearest feasible to the last pose",
            Way::NearRefined => "nearest feasible to the last pose + refine",
            Way::Programme => "network + dynamic programming",
            Way::ProgrammeRefined => "network + dynamic programming + refine",
            Way::NumericalWarm => "numerical IK warm-started from the last waypoint",
        }
    }

    fn refined(self) -> bool {
        !matches!(self, Way::EachAlone | Way::Near | Way::Programme)
    }

    /// The angles for every waypoint of `path`.
    fn solve(self, solver: &Solver, path: &[Problem]) -> Result<Vec<[f32; DOF]>> {
        let options = RefineOptions::NETWORK;
        let out = match self {
            Way::EachAlone => solver.solve_batch(path)?.iter().map(|s| s.theta).collect(),
            Way::EachAloneRefined => solver
                .solve_refined_batch(path, &options)?
                .iter()
                .map(|r| r.theta)
                .collect(),
            Way::Near | Way::NearRefined => {
                let refine = self.refined().then_some(&options);
                let mut prev = solver.solve(&path[0])?.theta;
                let mut out = Vec::with_capacity(path.len());
                for p in path {
                    prev = solve_near(solver, p, &prev, refine)?.theta;
                    out.push(prev);
                }
                out
            }
            Way::Programme | Way::ProgrammeRefined => {
                let refine = self.refined().then_some(&options);
                solve_path(solver, path, refine)?
                    .iter()
                    .map(|s| s.solution.theta)
                    .collect()
            }
            Way::NumericalWarm => {
                let mut prev = HOME_POSE;
                let mut out = Vec::with_capacity(path.len());
                for p in path {
                    let r = refine(
                        solver.task(),
                        solver.arm(),
                        p,
                        &[prev],
                        &RefineOptions::NUMERICAL.without_restarts(),
                    )?;
                    prev = r.theta;
                    out.push(prev);
                }
                out
            }
        };
        Ok(out)
    }
}

/// The last of `repeat` runs of `run` (the answers are identical) and the fastest run's
/// seconds: one solve of a path takes well under a millisecond, where this shared machine's
/// noise lives.
fn fastest_of<T>(repeat: u32, mut run: impl FnMut() -> Result<T>) -> Result<(T, f64)> {
    let mut fastest = f64::INFINITY;
    let mut out = None;
    for _ in 0..repeat.max(1) {
        let start = Instant::now();
        out = Some(std::hint::black_box(run()?));
        fastest = fastest.min(start.elapsed().as_secs_f64());
    }
    Ok((out.expect("invariant: at least one run"), fastest))
}

/// The median of per-path times as the table gives it: the upper middle of the sorted times.
fn middle(mut times: Vec<f64>) -> f64 {
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

#[derive(Default)]
struct Tally {
    waypoints: usize,
    reached: usize,
    violated: usize,
    error_m: f64,
    jumps: usize,
    largest: f32,
    /// Seconds per waypoint, one figure per path.
    times: Vec<f64>,
}

pub fn run(args: &Args) -> Result<()> {
    anyhow::ensure!(
        args.paths >= 1 && args.waypoints >= 2,
        "need at least 1 path of 2 waypoints"
    );
    let tasks: Vec<TaskId> = args.task.map_or(TaskId::ALL.to_vec(), |t| vec![t]);
    println!(
        "{} paths of {} waypoints per task (seeds {}..{}); reached = error below 1 cm (1 mm refined) and no violation; a jump = a joint moving more than {JUMP_RAD} rad in one step; time = the median over paths of the fastest of {} solves, per waypoint.\n",
        args.paths,
        args.waypoints,
        args.seed,
        args.seed + args.paths as u64,
        args.repeat
    );
    let mut forward_only = Vec::new();
    let mut why = Vec::new();
    println!("| task | method | reached | violated | mean error | largest step | steps > {JUMP_RAD} rad | µs per waypoint |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|");
    for id in tasks {
        let file = args.models.join(format!("{}.safetensors", id.name()));
        let bytes = std::fs::read(&file).with_context(|| format!("reading {}", file.display()))?;
        let solver = Solver::from_bytes(&bytes, None)
            .with_context(|| format!("loading {}", file.display()))?;
        let paths: Vec<Vec<Problem>> = (0..args.paths as u64)
            .map(|k| {
                sample_path(solver.task(), solver.arm(), args.waypoints, args.seed + k)
                    .into_iter()
                    .map(|i| i.problem)
                    .collect()
            })
            .collect();
        // The floor under every method: the network's batched forward pass over a path.
        let mut times = Vec::with_capacity(paths.len());
        for path in &paths {
            let rows = ldl_ik::task::encode_batch(solver.task(), path)?;
            let (_, fastest) = fastest_of(args.repeat, || Ok(solver.forward_raw(&rows)?))?;
            times.push(fastest / path.len() as f64);
        }
        forward_only.push((id, middle(times)));
        let mut causes = Causes::default();
        for path in &paths {
            causes.add(&solver, path)?;
        }
        why.push((id, causes));
        for way in Way::ALL {
            let tol = if way.refined() { 1e-3 } else { 1e-2 };
            let mut t = Tally::default();
            for path in &paths {
                let (thetas, fastest) = fastest_of(args.repeat, || way.solve(&solver, path))?;
                t.times.push(fastest / path.len() as f64);
                for (k, (theta, p)) in thetas.iter().zip(path).enumerate() {
                    let o = ldl_ik::Outcome::of(solver.task(), solver.arm(), theta, p);
                    t.waypoints += 1;
                    t.reached += usize::from(o.success(tol));
                    t.violated += usize::from(!o.violations.none());
                    t.error_m += f64::from(o.error_m);
                    if k > 0 {
                        let d = joint_change(&thetas[k - 1], theta);
                        t.largest = t.largest.max(d);
                        t.jumps += usize::from(d > JUMP_RAD);
                    }
                }
            }
            let time = middle(std::mem::take(&mut t.times));
            let pct = |n: usize| 100.0 * n as f64 / t.waypoints as f64;
            println!(
                "| {} | {} | {:.2} % | {:.2} % | {:.3} mm | {:.2} rad | {} | {:.2} |",
                id.label(),
                way.label(),
                pct(t.reached),
                pct(t.violated),
                1e3 * t.error_m / t.waypoints as f64,
                t.largest,
                t.jumps,
                1e6 * time
            );
        }
    }
    println!("\nThe network's batched forward pass alone (encoded rows in, hypotheses out), timed the same way:\n");
    println!("| task | forward pass, µs per waypoint |");
    println!("|---|---:|");
    for (id, t) in forward_only {
        println!("| {} | {:.2} |", id.label(), 1e6 * t);
    }
    println!("\nWhy network + dynamic programming (no refinement) still jumps: at each jump, the candidate the path was on (a head, its mirror, or a fold of either), followed on from the jump to where it first stops being a continuation; a jump counts in every column that applies there.\n");
    println!(
        "| task | jumps | it misses the goal by > 1 cm | it crosses a joint limit | it collides | its own angles jump (at a goal within {} cm of the base) | it never stops (the programme's trade) |",
        100.0 * NEAR_BASE_M
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for (id, c) in &why {
        println!(
            "| {} | {} | {} | {} | {} | {} ({}) | {} |",
            id.label(),
            c.jumps,
            c.misses,
            c.limit,
            c.collides,
            c.swings,
            c.swings_near_base,
            c.never
        );
    }
    println!("\nThe jumps network + dynamic programming spread instead (`Pick::Spread`: one joint turned a share of the way at each waypoint either side, the other two re-closed on the goal):\n");
    println!("| task | paths | waypoints spread |");
    println!("|---|---:|---:|");
    for (id, c) in &why {
        println!("| {} | {} | {} |", id.label(), c.spread_paths, c.spread);
    }
    Ok(())
}

/// Why network + dynamic programming jumps (the last table), summed over paths.
#[derive(Debug, Default)]
struct Causes {
    jumps: usize,
    misses: usize,
    limit: usize,
    collides: usize,
    swings: usize,
    /// Of `swings`, those at a goal within [`NEAR_BASE_M`] of the base.
    swings_near_base: usize,
    never: usize,
    /// Waypoints the path spread a jump over (`Pick::Spread`), and the paths they are on.
    spread: usize,
    spread_paths: usize,
}

/// A goal this close to the base (metres) turns its direction fast as it passes: where a
/// network gives the base angle relative to the goal's direction (`p`), its own angles swing.
const NEAR_BASE_M: f32 = 0.05;

impl Causes {
    /// Solves `path` without refinement and, at each jump, follows the candidate the path was
    /// on before it (same head, same mirror, same fold, put at a limit or not) from the jump on
    /// until it first fails: its error above `REACH_M`, a violation, or a step of its own above
    /// `JUMP_RAD`.
    fn add(&mut self, solver: &Solver, path: &[Problem]) -> Result<()> {
        let (task, arm) = (solver.task(), solver.arm());
        let steps = solve_path(solver, path, None)?;
        let spread = steps
            .iter()
            .filter(|s| s.solution.pick == Pick::Spread)
            .count();
        self.spread += spread;
        self.spread_paths += usize::from(spread > 0);
        let raw = solver.forward_raw(&encode_batch(task, path)?)?;
        let heads = raw.len() / path.len() / DOF;
        // The candidate as the programme could have had it at waypoint `t`: its head re-aimed
        // where that head misses and the second pass does better (`reaim_head`).
        let candidate = |t: usize, on: &Solution| -> Result<[f32; DOF]> {
            let mut hyps = raw[t * heads * DOF..][..heads * DOF].to_vec();
            if let Some((theta, _)) = reaim_head(solver, &path[t], &hyps, on.head)? {
                hyps[on.head * DOF..][..DOF].copy_from_slice(&theta);
            }
            Ok(on.candidate(task, arm, &hyps, &path[t]))
        };
        for t in 1..steps.len() {
            if steps[t].change <= JUMP_RAD {
                continue;
            }
            self.jumps += 1;
            let on = steps[t - 1].solution;
            let mut last = on.theta;
            let mut stop = None;
            for (s, problem) in (t..).zip(&path[t..]) {
                let theta = candidate(s, &on)?;
                let swing = joint_change(&last, &theta) > JUMP_RAD;
                last = theta;
                let o = Outcome::of(task, arm, &theta, problem);
                if swing || !o.success(REACH_M) {
                    stop = Some((swing, o));
                    break;
                }
            }
            match stop {
                None => self.never += 1,
                Some((swing, o)) => {
                    self.swings += usize::from(swing);
                    self.swings_near_base +=
                        usize::from(swing && path[t].goal.length() < NEAR_BASE_M);
                    self.misses += usize::from(!swing && o.error_m >= REACH_M);
                    self.limit += usize::from(!swing && o.violations.any_joint_limit());
                    self.collides += usize::from(!swing && o.violations.any_collision());
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    //! The cause table follows each jump's candidate to where it fails: on jumps of the compact
    //! models (www/models/compact, whose paths still jump; the `ours` models' no longer do on
    //! the README's sets) it must find where and why, and on a path with no jump count nothing.

    use super::*;
    use std::path::Path;

    fn problems(id: TaskId, models: &str, seed: u64) -> (Solver, Vec<Problem>) {
        let file = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../www/models/{models}/{}.safetensors", id.name()));
        let solver = Solver::from_bytes(&std::fs::read(file).unwrap(), None).unwrap();
        let path = sample_path(solver.task(), solver.arm(), 200, seed)
            .into_iter()
            .map(|i| i.problem)
            .collect();
        (solver, path)
    }

    #[test]
    fn each_jump_is_followed_to_its_cause() {
        // `p`'s compact model on path 18: its one jump, where the candidate's own angles swung
        // with the goal near the base, is spread over 8 waypoints, so none is left.
        let (solver, path) = problems(TaskId::P, "compact", 18);
        let mut c = Causes::default();
        c.add(&solver, &path).unwrap();
        assert_eq!((c.jumps, c.spread_paths, c.spread), (0, 1, 8), "{c:?}");
        // `p-jl-1s`'s on path 105: one jump, where the candidate's own angles swing, away
        // from the base.
        let (solver, path) = problems(TaskId::PJl1s, "compact", 105);
        let mut c = Causes::default();
        c.add(&solver, &path).unwrap();
        assert_eq!((c.jumps, c.never), (1, 0), "{c:?}");
        assert_eq!((c.swings, c.swings_near_base), (1, 0), "{c:?}");
        // `p-jl-4d-arm`'s on path 48: the branch runs into an obstacle.
        let (solver, path) = problems(TaskId::PJl4dArm, "compact", 48);
        let mut c = Causes::default();
        c.add(&solver, &path).unwrap();
        assert_eq!((c.jumps, c.never, c.swings), (1, 0, 0), "{c:?}");
        assert_eq!((c.collides, c.misses, c.limit), (1, 0, 0), "{c:?}");
        // `p-jl-4s`'s on path 8: the branch stops reaching the goal.
        let (solver, path) = problems(TaskId::PJl4s, "compact", 8);
        let mut c = Causes::default();
        c.add(&solver, &path).unwrap();
        assert_eq!((c.jumps, c.never, c.swings), (1, 0, 0), "{c:?}");
        assert_eq!((c.misses, c.collides), (1, 0), "{c:?}");
        // The first bench path of `p-jl-4d` has no jump: nothing is counted.
        let (solver, path) = problems(TaskId::PJl4d, "ours", 0);
        let mut c = Causes::default();
        c.add(&solver, &path).unwrap();
        assert_eq!(
            (c.jumps, c.misses, c.limit, c.collides, c.swings, c.never),
            (0, 0, 0, 0, 0, 0)
        );
        assert_eq!((c.spread, c.spread_paths), (0, 0));
    }
}
