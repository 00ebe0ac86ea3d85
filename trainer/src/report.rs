//! `trainer report`: the README's results table, every model scored on the same fresh instances.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use ldl_ik::{Solver, Summary, TaskId};

use crate::eval::evaluate;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folder of the paper's checkpoints (read in place, never copied).
    #[arg(long, default_value = "../shared/reference/paper-checkpoints")]
    pub paper_dir: PathBuf,
    /// Folder of our run of the paper's recipe.
    #[arg(long, default_value = "www/models/paper-recipe")]
    pub paper_recipe_dir: PathBuf,
    /// Folder of our recipe's models.
    #[arg(long, default_value = "www/models/ours")]
    pub ours_dir: PathBuf,
    /// Folder of our recipe's compact models (the refinement's fast start).
    #[arg(long, default_value = "www/models/compact")]
    pub compact_dir: PathBuf,
    /// Fresh test instances per task, 1 to 1,000,000.
    #[arg(long, default_value_t = 4000, value_parser = crate::eval::instance_count)]
    pub instances: usize,
    /// Seed of the test stream (the `eval` seed).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Only these tasks (default: all).
    #[arg(long)]
    pub task: Vec<TaskId>,
}

fn load(path: &Path, task: TaskId) -> Result<Option<Solver>> {
    if !path.exists() {
        return Ok(None);
    }
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    Ok(Some(
        Solver::from_bytes(&bytes, Some(task))
            .with_context(|| format!("loading {}", path.display()))?,
    ))
}

fn pct(v: Option<f64>) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{v:.2} %"))
}

fn row(task: TaskId, label: &str, s: &Summary, wall: Option<f64>) -> String {
    format!(
        "| `{task}` | {label} | {:.2} | {:.2} | {} | {} | {} | {:.1} % | {} |",
        s.pos_err_cm_mean,
        s.pos_err_cm_p95,
        pct(s.jl_violation_pct),
        pct(s.collision_joints_pct),
        pct(s.collision_arm_pct),
        s.success_1cm_pct,
        wall.map_or_else(|| "–".to_owned(), |w| format!("{:.1} min", w / 60.0))
    )
}

pub fn run(args: &Args) -> Result<()> {
    let tasks = if args.task.is_empty() {
        TaskId::ALL.to_vec()
    } else {
        args.task.clone()
    };
    println!(
        "Network alone, {} fresh test instances per task (`eval` seed {}), true Euclidean error; \
         collisions checked at p1, p2 and the end effector (joints, the paper's check) and for \
         every link (whole arm); success@1cm under the task's own model.\n",
        args.instances, args.seed
    );
    println!("| task | model | mean error (cm) | p95 (cm) | joint-limit viol. | collision, joints | collision, whole arm | success@1cm | training wall time |");
    println!("|---|---|---|---|---|---|---|---|---|");
    // (label, folder, show the shape, trained for the whole-arm tasks too)
    let sources = [
        ("paper's checkpoint", &args.paper_dir, false, false),
        (
            "paper's recipe (our run)",
            &args.paper_recipe_dir,
            false,
            false,
        ),
        ("ours", &args.ours_dir, false, true),
        ("ours, compact", &args.compact_dir, true, true),
    ];
    let mut absent = Vec::new();
    for &task in &tasks {
        // The paper has no whole-arm tasks: only our recipes are trained for them.
        let arm_task = task.task().collision == ldl_ik::CollisionModel::Arm;
        for (label, dir, shape, for_arm) in sources {
            if arm_task && !for_arm {
                continue;
            }
            let path = dir.join(format!("{task}.safetensors"));
            match load(&path, task)? {
                Some(solver) => {
                    let s = evaluate(&solver, args.instances, args.seed)?;
                    let wall = solver
                        .model()
                        .meta
                        .training
                        .get("wall_time_s")
                        .and_then(|v| v.as_f64());
                    let a = solver.model().meta.architecture;
                    let label = if shape {
                        format!("{label} ({}×{})", a.depth, a.width)
                    } else {
                        label.to_owned()
                    };
                    println!("{}", row(task, &label, &s, wall));
                }
                None => {
                    println!("| `{task}` | {label} | absent | | | | | | |");
                    absent.push(path.display().to_string());
                }
            }
        }
    }
    if !absent.is_empty() {
        println!("\nAbsent (not scored): {}", absent.join(", "));
    }
    Ok(())
}
