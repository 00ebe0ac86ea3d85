//! Guards the committed models (www/models/{ours,compact,paper-recipe}): each one decodes into the
//! current architecture, says what it is, fits the page's size budget, and still scores, on a
//! small fresh sample, within the metrics recorded in it at the end of training.
//!
//! The files are embedded, so the same test runs natively and in wasm.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use ldl_ik::{Constraints, Outcome, Problem, Solver, Split, Summary, TaskId};

macro_rules! models {
    ($dir:literal) => {
        [
            (
                TaskId::P,
                &include_bytes!(concat!("../www/models/", $dir, "/p.safetensors"))[..],
            ),
            (
                TaskId::PJl,
                &include_bytes!(concat!("../www/models/", $dir, "/p-jl.safetensors"))[..],
            ),
            (
                TaskId::PJl1s,
                &include_bytes!(concat!("../www/models/", $dir, "/p-jl-1s.safetensors"))[..],
            ),
            (
                TaskId::PJl4s,
                &include_bytes!(concat!("../www/models/", $dir, "/p-jl-4s.safetensors"))[..],
            ),
            (
                TaskId::PJl4d,
                &include_bytes!(concat!("../www/models/", $dir, "/p-jl-4d.safetensors"))[..],
            ),
        ]
    };
}

/// The whole-arm tasks' models (ours and compact only: the paper has no such tasks).
macro_rules! arm_models {
    ($dir:literal) => {
        [
            (
                TaskId::PJl1sArm,
                &include_bytes!(concat!("../www/models/", $dir, "/p-jl-1s-arm.safetensors"))[..],
            ),
            (
                TaskId::PJl4sArm,
                &include_bytes!(concat!("../www/models/", $dir, "/p-jl-4s-arm.safetensors"))[..],
            ),
            (
                TaskId::PJl4dArm,
                &include_bytes!(concat!("../www/models/", $dir, "/p-jl-4d-arm.safetensors"))[..],
            ),
            (
                TaskId::PJlShelfArm,
                &include_bytes!(concat!(
                    "../www/models/",
                    $dir,
                    "/p-jl-shelf-arm.safetensors"
                ))[..],
            ),
        ]
    };
}

/// Instances in the fresh sample (the recorded metrics used 4,000 others).
const SAMPLE: usize = 2_000;
/// Seed of the fresh sample: a test stream no training run or recorded metric uses.
const SAMPLE_SEED: u64 = 9_001;
/// Allowed deviation in standard errors of the sample statistic.
const Z: f64 = 4.0;

/// `|sample − recorded|` allowed for a rate (%) with `n` draws: Z binomial standard errors
/// plus two instances' worth for discreteness.
fn rate_tolerance(recorded_pct: f64, n: usize) -> f64 {
    let p = (recorded_pct / 100.0).clamp(0.0, 1.0);
    100.0 * (Z * (p * (1.0 - p) / n as f64).sqrt() + 2.0 / n as f64)
}

/// The page's budget per model file, 300 KB of 1,024 bytes: the one `scripts/build-wasm.sh`
/// enforces on every shipped model. (This test used to allow 300,000 bytes, less than the
/// 75,000 weights allowed below take with the metadata.)
const MODEL_BUDGET_BYTES: usize = 300 * 1024;

fn check(dir: &str, task: TaskId, bytes: &[u8]) {
    let name = format!("{dir}/{task}");
    assert!(
        bytes.len() <= MODEL_BUDGET_BYTES,
        "{name}: {} bytes > 300 KB ({MODEL_BUDGET_BYTES} B)",
        bytes.len()
    );
    let solver = Solver::from_bytes(bytes, Some(task)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let meta = &solver.model().meta;
    assert_eq!(meta.origin, dir, "{name}: origin");
    assert_eq!(meta.task, task, "{name}: task");
    assert!(
        meta.architecture.parameters() <= 75_000,
        "{name}: too many parameters"
    );
    assert_eq!(
        meta.multipliers.len(),
        Constraints::of(&task.task()).len(),
        "{name}: multipliers"
    );
    assert!(
        meta.seed.is_some() && meta.training.is_object(),
        "{name}: training metadata"
    );
    let recorded = meta
        .metrics
        .as_ref()
        .unwrap_or_else(|| panic!("{name}: no recorded metrics"));
    assert!(
        recorded.instances >= 1000,
        "{name}: recorded on too few instances"
    );

    let problems: Vec<Problem> = task
        .task()
        .sample_many(solver.arm(), SAMPLE, Split::Test.seed(SAMPLE_SEED))
        .into_iter()
        .map(|i| i.problem)
        .collect();
    let outcomes: Vec<Outcome> = solver
        .solve_batch(&problems)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .iter()
        .map(|s| s.outcome)
        .collect();
    let fresh = Summary::new(&task.task(), &outcomes);

    // Error: the share of fresh errors below the recorded median is 50 % within Z binomial
    // standard errors. Not the mean: the errors have a heavy tail of rare large misses, so a
    // sample's mean moves more than its own spread says (on the 8-head shelf model, 400 fresh
    // instances gave 0.182 cm against 0.235 recorded, ± 0.034 by their spread; 4,000 of four
    // streams give 0.207–0.235 cm), while a quantile's share is binomial whatever the tail.
    let below = outcomes
        .iter()
        .filter(|o| (o.error_m as f64 * 100.0) < recorded.pos_err_cm_median)
        .count();
    let share = 100.0 * below as f64 / SAMPLE as f64;
    let tol = rate_tolerance(50.0, SAMPLE);
    assert!(
        (share - 50.0).abs() <= tol,
        "{name}: {share:.1} % of fresh errors below the recorded median {:.3} cm (50 ± {tol:.1} %)",
        recorded.pos_err_cm_median
    );
    // Files recorded before the whole-arm check existed hold only their own model's rate,
    // which for the paper's tasks is the joints one.
    let recorded_joints = recorded
        .collision_joints_pct
        .or(match task.task().collision {
            ldl_ik::CollisionModel::Joints => recorded.collision_pct,
            ldl_ik::CollisionModel::Arm => None,
        });
    let rates = [
        (
            "joint-limit",
            fresh.jl_violation_pct,
            recorded.jl_violation_pct,
        ),
        ("collision", fresh.collision_pct, recorded.collision_pct),
        (
            "collision, joints",
            fresh.collision_joints_pct,
            recorded_joints,
        ),
        (
            "success@1cm",
            Some(fresh.success_1cm_pct),
            Some(recorded.success_1cm_pct),
        ),
    ];
    for (what, f, r) in rates {
        assert_eq!(f.is_some(), r.is_some(), "{name}: {what} rate presence");
        if let (Some(f), Some(r)) = (f, r) {
            let tol = rate_tolerance(r, SAMPLE);
            assert!(
                (f - r).abs() <= tol,
                "{name}: {what} {f:.2} % on a fresh sample, recorded {r:.2} % (± {tol:.2})"
            );
        }
    }
}

#[test]
fn our_models_load_and_score_as_recorded() {
    for (task, bytes) in models!("ours").into_iter().chain(arm_models!("ours")) {
        check("ours", task, bytes);
    }
}

#[test]
fn compact_models_load_and_score_as_recorded() {
    for (task, bytes) in models!("compact").into_iter().chain(arm_models!("compact")) {
        check("compact", task, bytes);
    }
}

#[test]
fn paper_recipe_models_load_and_score_as_recorded() {
    for (task, bytes) in models!("paper-recipe") {
        check("paper-recipe", task, bytes);
    }
}
