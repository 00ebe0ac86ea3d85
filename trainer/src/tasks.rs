//! `trainer tasks`: the tasks the core knows, as a table or as JSON for scripts and the page's
//! checks (one owner: the names and labels are the core's).

use anyhow::Result;
use ldl_ik::geometry::Circle;
use ldl_ik::train::{Preset, Settings};
use ldl_ik::{CollisionModel, TaskId};
use serde::Serialize;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// One JSON array of the tasks instead of a table.
    #[arg(long, conflicts_with = "js")]
    pub json: bool,
    /// The page's task module (`www/ik/tasks.js`): the same rows as `--json`, as an ES module,
    /// so that the page's list of tasks is generated from the core, never written by hand.
    #[arg(long, conflicts_with = "recipes_js")]
    pub js: bool,
    /// The Train panel's recipe module (`www/ik/recipes.js`): the recipes it offers with their
    /// starting rates (a module of its own, so the embeddable element does not carry it).
    #[arg(long)]
    pub recipes_js: bool,
}

/// One task as `trainer tasks --json` prints it: what an independent check needs to draw its
/// own instances (the chain, the obstacles and their rule, the collision model).
#[derive(Debug, Serialize)]
struct Row {
    /// The short name (`p-jl-4d`), as in file names, flags and the page.
    name: &'static str,
    /// The same name, under the key the page's checks read.
    id: &'static str,
    /// The paper's label (`P + JL + 4D`).
    label: &'static str,
    /// What the task asks, in a few words (`4 moving obstacles`).
    summary: &'static str,
    /// One of the paper's five tasks.
    paper: bool,
    /// The arm: link lengths (metres) and each joint's limits (radians).
    chain: ChainRow,
    /// Whether the joint limits are a constraint (`p`'s chain turns freely within ±π).
    limits_enforced: bool,
    /// The fixed obstacles the input carries, `[x, y, r]` (metres).
    static_obstacles: Vec<[f32; 3]>,
    /// The obstacles drawn per instance, if any: centres uniform in `[-half_box, half_box]²`,
    /// each redrawn while it covers the base or overlaps the instance's pose (under the task's
    /// collision model).
    dynamic_obstacles: Option<DynamicRow>,
    /// The fixed scene the input does not carry (the shelf), `[x, y, r]`.
    scene: Vec<[f32; 3]>,
    /// `joints` (the paper's checked points) or `arm` (every link).
    collision: CollisionModel,
    /// Capsule radius of the links (metres) under the whole-arm model.
    link_radius: f32,
}

#[derive(Debug, Serialize)]
struct ChainRow {
    links: Vec<f32>,
    lower: Vec<f32>,
    upper: Vec<f32>,
}

#[derive(Debug, Serialize)]
struct DynamicRow {
    count: usize,
    radius: f32,
    half_box: f32,
}

fn circles<'a>(circles: impl IntoIterator<Item = &'a Circle>) -> Vec<[f32; 3]> {
    circles
        .into_iter()
        .map(|c| [c.center.x, c.center.y, c.radius])
        .collect()
}

fn row(id: TaskId) -> Row {
    let task = id.task();
    Row {
        name: id.name(),
        id: id.name(),
        label: id.label(),
        summary: id.summary(),
        paper: TaskId::PAPER.contains(&id),
        chain: ChainRow {
            links: task.chain.links().to_vec(),
            lower: task.chain.lower().to_vec(),
            upper: task.chain.upper().to_vec(),
        },
        limits_enforced: task.limits_enforced,
        static_obstacles: circles(&task.static_obstacles),
        dynamic_obstacles: task.dynamic.map(|d| DynamicRow {
            count: d.count,
            radius: d.radius,
            half_box: d.half_box,
        }),
        scene: circles(&task.scene),
        collision: task.collision,
        link_radius: task.link_radius,
    }
}

pub fn run(args: &Args) -> Result<()> {
    let rows: Vec<Row> = TaskId::ALL.into_iter().map(row).collect();
    if args.json {
        println!("{}", serde_json::to_string(&rows)?);
        return Ok(());
    }
    if args.js {
        print!("{}", module(&rows)?);
        return Ok(());
    }
    if args.recipes_js {
        print!("{}", recipes_module()?);
        return Ok(());
    }
    println!(
        "| task | label | joints | limit (rad) | collision | obstacles (fixed + moving + scene) |"
    );
    println!("|---|---|---|---|---|---|");
    for r in rows {
        let (lo, hi) = (r.chain.lower[0], r.chain.upper[0]);
        let same = r.chain.lower.iter().all(|&l| l == lo) && r.chain.upper.iter().all(|&u| u == hi);
        let limit = match (r.limits_enforced, same) {
            (false, _) => "none".into(),
            (true, true) => format!("[{lo:.3}, {hi:.3}] each"),
            (true, false) => "per joint".into(),
        };
        let collision = if r.collision == CollisionModel::Arm {
            "every link"
        } else {
            "joints"
        };
        println!(
            "| `{}` | {} | {} | {limit} | {collision} | {} + {} + {} |",
            r.name,
            r.label,
            r.chain.links.len(),
            r.static_obstacles.len(),
            r.dynamic_obstacles.map_or(0, |d| d.count),
            r.scene.len()
        );
    }
    Ok(())
}

/// One recipe the page's Train panel offers: the wasm `Trainer`'s `recipe` name, its label, and
/// the learning rate and dual step the page's run starts from (`Settings::interactive`).
#[derive(Serialize)]
struct Recipe {
    id: &'static str,
    label: &'static str,
    #[serde(rename = "learningRate")]
    learning_rate: f64,
    #[serde(rename = "dualStep")]
    dual_step: f64,
}

fn recipe(preset: Preset) -> Recipe {
    // The rates are the preset's own, the same for every task.
    let s = Settings::interactive(preset, TaskId::PJl);
    Recipe {
        id: preset.name(),
        label: preset.summary(),
        learning_rate: s.lr,
        dual_step: s.dual_step,
    }
}

/// The text of `www/ik/tasks.js`: a header saying who writes it, and the rows as one frozen array.
fn module(rows: &[Row]) -> Result<String> {
    let mut out = String::from(
        "// Generated by `trainer tasks --js > www/ik/tasks.js` from the core's tasks (src/task/):\n\
         // do not edit. scripts/check.d/05-js-unit.sh fails when this copy is stale.\n\
         export const CORE_TASKS = Object.freeze([\n",
    );
    for row in rows {
        out.push_str("  ");
        out.push_str(&serde_json::to_string(row)?);
        out.push_str(",\n");
    }
    out.push_str("]);\n");
    Ok(out)
}

/// The text of `www/ik/recipes.js`: a header saying who writes it, and the page's recipes as one
/// frozen array.
fn recipes_module() -> Result<String> {
    let mut out = String::from(
        "// Generated by `trainer tasks --recipes-js > www/ik/recipes.js` from the core's training\n\
         // recipes (src/train/settings.rs): do not edit. 05-js-unit.sh fails when it is stale.\n\
         export const CORE_RECIPES = Object.freeze([\n",
    );
    for preset in Preset::IN_PAGE {
        out.push_str("  ");
        out.push_str(&serde_json::to_string(&recipe(preset))?);
        out.push_str(",\n");
    }
    out.push_str("]);\n");
    Ok(out)
}
