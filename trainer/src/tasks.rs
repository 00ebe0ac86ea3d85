//! `trainer tasks`: the tasks the core knows, as a table or as JSON for scripts and the page's
//! checks (one owner: the names and labels are the core's).

use anyhow::Result;
use ldl_ik::geometry::DOF;
use ldl_ik::{CollisionModel, TaskId};
use serde::Serialize;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// One JSON array of the tasks instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// One task as `trainer tasks --json` prints it.
#[derive(Debug, Serialize)]
struct Row {
    /// The short name (`p-jl-4d`), as in file names, flags and the page.
    id: &'static str,
    /// The paper's label (`P + JL + 4D`).
    label: &'static str,
    /// One of the paper's five tasks.
    paper: bool,
    /// Joints of the chain.
    joints: usize,
    /// `|θj|` limit (radians) where joint limits are a constraint.
    joint_limit: Option<f32>,
    /// `joints` (the paper's checked points) or `arm` (every link).
    collision: CollisionModel,
    /// Fixed obstacles the input carries, and those drawn per instance.
    static_obstacles: usize,
    dynamic_obstacles: usize,
    /// Circles of the fixed scene the input does not carry (the shelf).
    scene_circles: usize,
}

fn row(id: TaskId) -> Row {
    let task = id.task();
    Row {
        id: id.name(),
        label: id.label(),
        paper: TaskId::PAPER.contains(&id),
        joints: DOF,
        joint_limit: task.joint_limit(),
        collision: task.collision,
        static_obstacles: task.static_obstacles.len(),
        dynamic_obstacles: task.dynamic.as_ref().map_or(0, |d| d.count),
        scene_circles: task.scene.len(),
    }
}

pub fn run(args: &Args) -> Result<()> {
    let rows: Vec<Row> = TaskId::ALL.into_iter().map(row).collect();
    if args.json {
        println!("{}", serde_json::to_string(&rows)?);
        return Ok(());
    }
    println!(
        "| task | label | joints | limit (rad) | collision | obstacles (fixed + moving + scene) |"
    );
    println!("|---|---|---|---|---|---|");
    for r in rows {
        let limit = r.joint_limit.map_or("none".into(), |l| format!("{l:.3}"));
        let collision = if r.collision == CollisionModel::Arm {
            "every link"
        } else {
            "joints"
        };
        println!(
            "| `{}` | {} | {} | {limit} | {collision} | {} + {} + {} |",
            r.id, r.label, r.joints, r.static_obstacles, r.dynamic_obstacles, r.scene_circles
        );
    }
    Ok(())
}
