//! The JS-facing API (`ldl_ik::web`), called directly in wasm: every kind of bad input is a
//! `JsError` whose message names what was wrong, and good calls give the golden fixture's answers.
#![cfg(target_arch = "wasm32")]

#[macro_use]
mod common;

use std::fmt::Debug;

use common::fixture::{committed, Case, Quantity};
use common::models::MODELS;
use js_sys::{Array, Float32Array, Object, Uint8Array};
use ldl_ik::geometry::DOF;
use ldl_ik::task::decode;
use ldl_ik::web::{
    input_dim, jump_rad, max_rows, segment_clearance_js, swing_rad, Solution, Solver, MAX_ROWS,
};
use ldl_ik::{Arm, Constraints, Problem, TaskId, INPUT_DIM};
use wasm_bindgen::{JsCast, JsError, JsValue};
use wasm_bindgen_test::wasm_bindgen_test as test;

/// The message of a `JsError` as JS sees it (`error.message`).
fn message(e: JsError) -> String {
    JsValue::from(e)
        .unchecked_into::<js_sys::Error>()
        .message()
        .into()
}

/// The error's message; panics if the call succeeded.
fn err<T: Debug>(what: &str, r: Result<T, JsError>) -> String {
    match r {
        Ok(v) => panic!("{what}: expected a JsError, got {v:?}"),
        Err(e) => message(e),
    }
}

/// Asserts the call failed with a message containing `needle`.
fn fails_with<T: Debug>(what: &str, r: Result<T, JsError>, needle: &str) {
    let m = err(what, r);
    assert!(
        m.contains(needle),
        "{what}: message {m:?} does not mention {needle:?}"
    );
}

/// A problem's dynamic obstacles as the JS API takes them: `x, y, r` triples.
fn dynamic_triples(p: &Problem) -> Vec<f32> {
    p.obstacles
        .iter()
        .filter(|o| o.dynamic)
        .flat_map(|o| [o.circle.center.x, o.circle.center.y, o.circle.radius])
        .collect()
}

/// `Solver.fromBytes(bytes, task)` as JS calls it: a `Uint8Array` and a string or `undefined`.
fn load(bytes: &[u8], task: Option<&str>) -> Result<Solver, JsError> {
    let task = task.map_or(JsValue::UNDEFINED, JsValue::from);
    Solver::from_bytes(&Uint8Array::from(bytes).into(), &task)
}

/// Encoded rows as JS passes them to `forward`: a `Float32Array`.
fn rows(values: &[f32]) -> JsValue {
    Float32Array::from(values).into()
}

fn case_of(task: TaskId) -> (&'static Case, &'static [u8]) {
    let golden = committed();
    let i = golden
        .cases
        .iter()
        .position(|c| c.header.task == task)
        .unwrap_or_else(|| panic!("no embedded model of task {task}"));
    (&golden.cases[i], MODELS[i].bytes)
}

fn solver(task: TaskId) -> Solver {
    load(case_of(task).1, None).unwrap()
}

#[test]
fn malformed_model_bytes_are_js_errors() {
    let good = MODELS[0].bytes;
    fails_with("empty", load(&[], None), "safetensors");
    // Its first 8 bytes, read as the header length, are far past the cap.
    fails_with(
        "text",
        load(b"not a model", None),
        "model file header bytes",
    );
    fails_with(
        "truncated",
        load(&good[..good.len() / 2], None),
        "safetensors",
    );
    let mut bad_header = good.to_vec();
    bad_header[8] = b'X';
    fails_with("corrupt header", load(&bad_header, None), "safetensors");
    // A header length far beyond the file.
    let mut huge = good.to_vec();
    huge[..8].copy_from_slice(&u64::MAX.to_le_bytes());
    err("huge header length", load(&huge, None));
}

#[test]
fn unknown_or_contradicting_tasks_are_js_errors() {
    let (case, bytes) = case_of(TaskId::PJl);
    fails_with("unknown task", load(bytes, Some("p-jl-9")), "unknown task");
    fails_with("empty task", load(bytes, Some("")), "unknown task");
    fails_with(
        "other task",
        load(bytes, Some("p-jl-4d")),
        "trained for task",
    );
    // The right name is accepted.
    let s = load(bytes, Some(case.header.task.name())).unwrap();
    assert_eq!(s.task(), case.header.task.name());
}

#[test]
fn bad_rows_are_js_errors() {
    let s = solver(TaskId::PJl4d);
    assert_eq!(input_dim(), INPUT_DIM);
    let row = committed().cases[0].rows[..INPUT_DIM].to_vec();
    fails_with("no rows", s.forward(&rows(&[])), "encoded rows");
    fails_with(
        "19 values",
        s.forward(&rows(&row[..INPUT_DIM - 1])),
        "encoded rows",
    );
    let mut longer = row.clone();
    longer.push(0.0);
    fails_with("21 values", s.forward(&rows(&longer)), "encoded rows");
    for v in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let mut bad = row.repeat(2);
        bad[INPUT_DIM + 5] = v;
        fails_with(&format!("{v} in a row"), s.forward(&rows(&bad)), "finite");
    }
}

#[test]
fn bad_goals_and_obstacles_are_js_errors() {
    let dynamic = solver(TaskId::PJl4d);
    let fixed = solver(TaskId::PJl);
    let ok = [0.5f32, 0.5, 0.3];
    for (what, x, y) in [
        ("NaN goal x", f32::NAN, 1.0),
        ("infinite goal y", 1.0, f32::INFINITY),
        ("-inf goal x", f32::NEG_INFINITY, 1.0),
    ] {
        fails_with(what, dynamic.solve(x, y, &ok), "finite");
        fails_with(what, dynamic.solve_refined(x, y, &ok), "finite");
    }
    fails_with("far goal", dynamic.solve(11.0, 0.0, &ok), "must lie in");
    fails_with(
        "pair, not triple",
        dynamic.solve(1.0, 1.0, &[0.5, 0.5]),
        "multiple of 3",
    );
    fails_with(
        "five obstacles",
        dynamic.solve(1.0, 1.0, &ok.repeat(5)),
        "at most 4",
    );
    fails_with(
        "five obstacles, refined",
        dynamic.solve_refined(1.0, 1.0, &ok.repeat(5)),
        "at most 4",
    );
    fails_with(
        "obstacle on a task without dynamic obstacles",
        fixed.solve(1.0, 1.0, &ok),
        "at most 0",
    );
    for (what, o) in [
        ("zero radius", [0.5, 0.5, 0.0]),
        ("negative radius", [0.5, 0.5, -0.1]),
    ] {
        fails_with(what, dynamic.solve(1.0, 1.0, &o), "radius");
        fails_with(what, dynamic.solve_refined(1.0, 1.0, &o), "radius");
    }
    for (what, o) in [
        ("NaN radius", [0.5, 0.5, f32::NAN]),
        ("infinite x", [f32::INFINITY, 0.5, 0.3]),
        ("NaN y", [0.5, f32::NAN, 0.3]),
    ] {
        fails_with(what, dynamic.solve(1.0, 1.0, &o), "finite");
    }
    fails_with(
        "far obstacle",
        dynamic.solve(1.0, 1.0, &[20.0, 0.0, 0.3]),
        "must lie in",
    );
    // The grid shares the checks and adds its own.
    let grid =
        |o: &[f32], b: [f32; 4], nx, ny| dynamic.solve_grid(o, b[0], b[1], b[2], b[3], nx, ny);
    let unit = [-1.0, 1.0, -1.0, 1.0];
    fails_with("grid nx 0", grid(&ok, unit, 0, 4), "nx");
    fails_with("grid ny 513", grid(&ok, unit, 4, 513), "ny");
    fails_with(
        "grid empty x",
        grid(&ok, [1.0, 1.0, -1.0, 1.0], 4, 4),
        "xmin < xmax",
    );
    fails_with(
        "grid NaN",
        grid(&ok, [f32::NAN, 1.0, -1.0, 1.0], 4, 4),
        "finite",
    );
    fails_with("grid radius", grid(&[0.5, 0.5, 0.0], unit, 4, 4), "radius");
    fails_with(
        "grid far",
        grid(&ok, [-12.0, 1.0, -1.0, 1.0], 4, 4),
        "must lie in",
    );
    fails_with(
        "error grid five obstacles",
        dynamic.error_grid(&ok.repeat(5), -1.0, 1.0, -1.0, 1.0, 4, 4),
        "at most 4",
    );
    // And good calls still work after all that: the error grid is the solved grid's errors.
    assert_eq!(dynamic.solve(1.0, 1.0, &ok).unwrap().theta().len(), DOF);
    let grid = dynamic.solve_grid(&ok, -1.0, 1.0, -2.0, 2.0, 4, 3).unwrap();
    let errors = dynamic.error_grid(&ok, -1.0, 1.0, -2.0, 2.0, 4, 3).unwrap();
    assert_eq!(errors.len(), 12);
    assert_eq!(grid.violated().len(), 12);
    assert_eq!(errors, grid.errors());
}

#[test]
fn good_calls_match_the_fixture() {
    let golden = committed();
    let (mut forward_worst, mut solve_worst, mut points_worst) = (0f32, 0f32, 0f32);
    let bound = Quantity::Network.tolerance();
    for (case, file) in golden.cases.iter().zip(MODELS) {
        let s = load(file.bytes, None).unwrap();
        assert_eq!(s.task(), case.header.task.name(), "{}", file.path);
        assert_eq!(s.heads(), case.header.heads, "{}", file.path);

        let out = s.forward(&rows(&case.rows)).unwrap();
        assert_eq!(out.len(), case.out.selected.len(), "{}", file.path);
        let d = max_diff(&out, &case.out.selected, Quantity::Network);
        assert!(d <= bound, "{}: forward differs by {d:e}", file.path);
        forward_worst = forward_worst.max(d);

        // One goal at a time, as the page asks: the random instances are valid problems.
        let arm = Arm::new(s.link_lengths().try_into().unwrap());
        let random = case.header.groups[0].1;
        for r in (0..random).step_by(5) {
            let row = &case.rows[r * INPUT_DIM..(r + 1) * INPUT_DIM];
            let p = decode(row).unwrap();
            let triples = dynamic_triples(&p);
            let sol = s.solve(p.goal.x, p.goal.y, &triples).unwrap();
            let want = &case.out.selected[r * DOF..(r + 1) * DOF];
            let d = max_diff(&sol.theta(), want, Quantity::Network);
            assert!(d <= bound, "{} row {r}: solve differs by {d:e}", file.path);
            solve_worst = solve_worst.max(d);
            // The points are the forward kinematics of those angles (within what 2e-5 rad moves them).
            let theta = [want[0], want[1], want[2]];
            let native: Vec<f32> = arm
                .joint_positions(&theta)
                .iter()
                .flat_map(|q| [q.x, q.y])
                .collect();
            let d = max_diff(&sol.points(), &native, Quantity::Kinematics);
            assert!(d <= 1e-4, "{} row {r}: points differ by {d:e}", file.path);
            points_worst = points_worst.max(d);
            let ee = glam::Vec2::new(sol.points()[4], sol.points()[5]);
            assert!(((ee - p.goal).length() - sol.error()).abs() <= 1e-6);
        }
    }
    report!("wasm JS API vs fixture: max |diff| forward {forward_worst:.3e} (bound {bound:.0e}, relative above 1), solve theta {solve_worst:.3e} (bound {bound:.0e}, relative above 1), solve points {points_worst:.3e} (bound 1e-4)");
}

#[test]
fn constraint_names_label_every_multiplier() {
    for task in TaskId::ALL {
        let s = solver(task);
        let names = s.constraint_names();
        assert_eq!(names, Constraints::of(&task.task()).names(), "{task}");
        assert_eq!(names.len(), s.multipliers().len(), "{task}");
        assert_eq!(names[0], "position", "{task}");
    }
    let names = solver(TaskId::PJl4d).constraint_names();
    assert_eq!(names[1], "joint 1 limit");
    assert_eq!(names[4], "p1 in obstacle 1");
    assert_eq!(names[15], "hand in obstacle 4");
}

#[test]
fn with_joint_at_walks_the_poses_that_keep_the_hand_on_the_goal() {
    let s = solver(TaskId::PJl);
    let (x, y) = (1.2, 0.8);
    for k in 0..=8 {
        let angle = -1.6 + 0.4 * k as f32;
        let poses = s.with_joint_at(0, angle, x, y).unwrap();
        assert!(poses.len() == 6 || poses.is_empty(), "{poses:?}");
        for pose in poses.chunks(3) {
            assert_eq!(pose[0], angle);
            let points = s.pose(x, y, &[], pose).unwrap().points();
            let hand = (points[4], points[5]);
            assert!(
                (hand.0 - x).hypot(hand.1 - y) < 1e-4,
                "{angle}: {pose:?} puts the hand at {hand:?}"
            );
        }
    }
    // Pointing the base joint away from the goal leaves it out of the last two links' reach.
    assert!(s
        .with_joint_at(0, 0.588 + std::f32::consts::PI, 2.8, 1.9)
        .unwrap()
        .is_empty());
    fails_with("joint", s.with_joint_at(3, 0.0, x, y), "joint 3");
    fails_with("angle", s.with_joint_at(0, f32::NAN, x, y), "angle");
    fails_with("goal", s.with_joint_at(0, 0.0, f32::INFINITY, y), "goal");
}

#[test]
fn project_keeps_the_base_and_re_closes_the_last_two_on_the_goal() {
    let s = solver(TaskId::PJl4d);
    let (x, y) = (1.2, 0.8);
    let obstacles = [0.4, 1.2, 0.3];
    let mut reached = 0;
    let mut violated = 0;
    for k in 0..=40 {
        let base = -3.0 + 0.15 * k as f32;
        let Some(p) = s.project(x, y, &obstacles, &[base, 0.5, -0.5]).unwrap() else {
            continue;
        };
        let theta = p.theta();
        assert!((theta[0] - base).abs() < 1e-6, "{base}: {theta:?}");
        assert!(p.error() < 1e-4, "{base}: the hand {} m off", p.error());
        // The same pose scored by `pose`: the same facts.
        let q = s.pose(x, y, &obstacles, &theta).unwrap();
        assert_eq!((p.feasible(), p.points()), (q.feasible(), q.points()));
        reached += 1;
        violated += usize::from(!p.feasible());
    }
    assert!(
        reached > 10,
        "most base angles leave the goal in reach: {reached}"
    );
    assert!(
        violated > 0 && violated < reached,
        "some poses violate: {violated}"
    );
    // Out of the last two links' reach: nothing.
    assert!(s
        .project(2.8, 1.9, &[], &[0.588 + std::f32::consts::PI, 0.0, 0.0])
        .unwrap()
        .is_none());
    fails_with(
        "angles",
        s.project(x, y, &[], &[0.0, 0.0]),
        "projected angles",
    );
    fails_with(
        "angle",
        s.project(x, y, &[], &[f32::NAN, 0.0, 0.0]),
        "angle",
    );
}

#[test]
fn training_settings_are_the_files_own() {
    for task in TaskId::ALL {
        let s = solver(task);
        let text = s
            .training_settings()
            .expect("our files record their settings");
        let settings: serde_json::Value = serde_json::from_str(&text).unwrap();
        let meta = ldl_ik::Model::from_bytes(case_of(task).1, None)
            .unwrap()
            .meta;
        assert_eq!(settings, meta.training["settings"], "{task}");
        assert!(settings["penalty"].is_string(), "{task}: {text}");
    }
}

#[test]
fn solutions_say_the_hypothesis_and_the_refinement_start_apart() {
    let (mut aimed, mut limited, mut witnessed, mut swung) = (0, 0, 0, 0);
    for task in TaskId::ALL {
        let s = solver(task);
        let core = ldl_ik::Solver::from_bytes(case_of(task).1, None).unwrap();
        let instances = task.task().sample_many(&Arm::default(), 50, 3);
        for i in &instances {
            let triples = dynamic_triples(&i.problem);
            let (x, y) = (i.problem.goal.x, i.problem.goal.y);
            let alone = s.solve(x, y, &triples).unwrap();
            let refined = s.solve_refined(x, y, &triples).unwrap();
            assert_eq!(alone.hypotheses(), s.heads(), "{task}");
            assert!(alone.head() < alone.hypotheses(), "{task}");
            assert_eq!(alone.start(), None, "{task}");
            assert_eq!(
                (
                    alone.pick().as_str(),
                    alone.mirror(),
                    alone.fold(),
                    alone.aim_offset(),
                    alone.at_limit(),
                    alone.cleared()
                ),
                ("best", false, None, None, false, false),
                "{task}"
            );
            assert_eq!(refined.pick(), "best", "{task}");
            assert_eq!((alone.change(), alone.jumped()), (None, false), "{task}");
            let near = s.solve_near(x, y, &triples, &alone.theta(), false).unwrap();
            if alone.feasible() && alone.error() < 0.01 {
                assert_eq!(near.pick(), "nearest", "{task}: near its own pose, itself");
                assert_eq!(near.theta(), alone.theta(), "{task}");
                assert_eq!((near.change(), near.jumped()), (Some(0.0), false), "{task}");
            }
            // From the opposite pose (every joint turned by π), the answer moves by the
            // largest joint change the short way round, and says whether that is a jump.
            let opposite: Vec<f32> = alone
                .theta()
                .iter()
                .map(|t| t + std::f32::consts::PI)
                .collect();
            let far = s.solve_near(x, y, &triples, &opposite, false).unwrap();
            let pose = |v: &[f32]| -> [f32; DOF] { v.try_into().unwrap() };
            let moved = ldl_ik::geometry::joint_change(&pose(&opposite), &pose(&far.theta()));
            assert_eq!(far.change(), Some(moved), "{task}");
            assert_eq!(far.jumped(), moved > jump_rad(), "{task}");
            // A jump carries the core's witness (the nearest pose of the arm that reaches the
            // goal) and whose the jump was; no jump, neither.
            let witness = far.jumped().then(|| {
                ldl_ik::nearest_pose(core.task(), core.arm(), &i.problem, &pose(&opposite))
                    .map(|(d, _)| d)
            });
            assert_eq!(far.nearest_pose_change(), witness.flatten(), "{task}");
            assert_eq!(
                far.branch_ended(),
                witness.map(|w| w.is_none_or(|d| d > jump_rad())),
                "{task}"
            );
            witnessed += usize::from(far.nearest_pose_change().is_some());
            if alone.feasible() && alone.error() < 0.01 {
                assert_eq!(
                    (near.nearest_pose_change(), near.branch_ended()),
                    (None, None),
                    "{task}"
                );
            }
            // solveDrag from there is the core's solve_drag: the same step, and while it swings
            // (`swing`, the change to go) no joint turns more than swingRad; where the answer
            // does not jump, it is solveNear's.
            let dragged = s
                .solve_drag(x, y, &triples, &opposite, false, None)
                .unwrap();
            let (step, to_go) =
                ldl_ik::solve_drag(&core, &i.problem, &pose(&opposite), false, None).unwrap();
            assert_eq!(pose(&dragged.theta()), step.theta, "{task}");
            assert_eq!(
                (dragged.swing(), dragged.pick()),
                (to_go, step.pick.name().to_owned()),
                "{task}"
            );
            match to_go {
                Some(_) => {
                    assert!(dragged.change().unwrap() <= swing_rad() + 1e-5, "{task}");
                    assert_eq!(
                        (dragged.pick(), dragged.jumped()),
                        ("swing".to_owned(), false)
                    );
                    assert_eq!(dragged.nearest_pose_change(), witness.flatten(), "{task}");
                    swung += 1;
                }
                None => assert_eq!(dragged.theta(), far.theta(), "{task}"),
            }
            // Where the core re-aimed the answer's head, the offset is its aim's from the goal.
            let from = ldl_ik::solve_near(&core, &i.problem, &pose(&opposite), None).unwrap();
            let offset = from.aim.map(|aim| (aim - i.problem.goal).length());
            assert_eq!(far.aim_offset(), offset, "{task}");
            assert_eq!(far.at_limit(), from.at_limit.is_some(), "{task}");
            assert_eq!(far.cleared(), from.cleared, "{task}");
            aimed += usize::from(offset.is_some());
            limited += usize::from(far.at_limit());
            // The refined answer keeps the network's choice as its head.
            assert_eq!(refined.head(), alone.head(), "{task}");
            let (kind, index) = (
                refined.start_kind().unwrap(),
                refined.start_index().unwrap(),
            );
            let start = refined.start().unwrap();
            match kind.as_str() {
                "hypothesis" | "mirror" => assert!(index < s.heads(), "{task}: {start}"),
                "restart" => {}
                other => panic!("{task}: start kind {other}"),
            }
            assert!(start.ends_with(&(index + 1).to_string()), "{task}: {start}");
        }
    }
    report!("wasm solveNear from the opposite pose: {aimed} answers re-aimed, {limited} put at a joint limit, {witnessed} jumps with a witness pose; solveDrag swung on {swung}");
    assert!(
        swung > 0,
        "no solveDrag swung: the swing checks above never ran"
    );
    assert!(
        witnessed > 0,
        "no jump carried a witness: the checks above compared None"
    );
    assert!(
        aimed > 0,
        "no answer re-aimed: the offsets above were all checked against None"
    );
}

#[test]
fn refinement_steps_end_where_solve_refined_does() {
    for task in TaskId::ALL {
        let s = solver(task);
        let instances = task.task().sample_many(&Arm::default(), 30, 5);
        for i in &instances {
            let triples = dynamic_triples(&i.problem);
            let (x, y) = (i.problem.goal.x, i.problem.goal.y);
            let refined = s.solve_refined(x, y, &triples).unwrap();
            let steps = s.refine_steps(x, y, &triples).unwrap();
            let n = steps.length();
            assert!(n >= 1, "{task}");
            assert_eq!(steps.theta().len(), DOF * n);
            assert_eq!(steps.points().len(), 2 * DOF * n);
            assert_eq!(steps.starts().len(), n);
            // A success is feasible and within a millimetre.
            assert!(
                !steps.success() || (refined.feasible() && refined.error() < 1e-3),
                "{task}"
            );
            // The answer is the last iterate of its start, and has its error.
            let chosen = steps.chosen();
            assert_eq!(Some(chosen.clone()), refined.start(), "{task}");
            let last = (0..n).rev().find(|&k| steps.starts()[k] == chosen).unwrap();
            assert_eq!(
                &steps.theta()[DOF * last..DOF * last + DOF],
                &refined.theta()[..],
                "{task}: {chosen}"
            );
            assert_eq!(steps.errors()[last], refined.error(), "{task}: {chosen}");
            // Points are the forward kinematics of each iterate, from the core.
            let arm = Arm::default();
            for k in 0..n {
                let t: [f32; DOF] = steps.theta()[DOF * k..DOF * k + DOF].try_into().unwrap();
                let p = arm.joint_positions(&t);
                assert_eq!(steps.points()[6 * k + 4], p[2].x);
                assert!(steps.errors()[k].is_finite());
            }
        }
    }
    // Bad input is a JS error, as for solveRefined.
    let s = solver(TaskId::PJl4d);
    assert!(s.refine_steps(f32::NAN, 1.0, &[]).is_err());
}

/// `pose` scores given angles exactly as `solve` scores the network's, and `hypothesisPoints`
/// holds every head's joint points, the chosen head's among them.
#[test]
fn poses_and_hypotheses_match_the_solution() {
    for task in TaskId::ALL {
        let s = solver(task);
        for i in &task.task().sample_many(&Arm::default(), 20, 5) {
            let triples = dynamic_triples(&i.problem);
            let (x, y) = (i.problem.goal.x, i.problem.goal.y);
            let alone = s.solve(x, y, &triples).unwrap();
            let pose = s.pose(x, y, &triples, &alone.theta()).unwrap();
            assert_eq!(pose.points(), alone.points(), "{task}");
            assert_eq!(pose.error(), alone.error(), "{task}");
            assert_eq!(pose.collision(), alone.collision(), "{task}");
            assert_eq!(pose.joint_limit(), alone.joint_limit(), "{task}");
            assert_eq!(pose.obstacle_hits(), alone.obstacle_hits(), "{task}");
            assert_eq!(pose.point_collision(), alone.point_collision(), "{task}");
            assert_eq!(pose.link_collision(), alone.link_collision(), "{task}");
            assert_eq!(pose.crossings(), alone.crossings(), "{task}");
            assert_eq!(pose.whole_arm_free(), alone.whole_arm_free(), "{task}");
            assert_eq!(pose.pick(), "given", "{task}: a pose is scored, not picked");
            let hyps = s.hypothesis_points(x, y, &triples).unwrap();
            assert_eq!(hyps.len(), s.heads() * 2 * DOF, "{task}");
            let chosen = &hyps[alone.head() * 2 * DOF..(alone.head() + 1) * 2 * DOF];
            assert_eq!(chosen, &alone.points()[..], "{task}");
        }
    }
    let s = solver(TaskId::P);
    fails_with(
        "pose: two angles",
        s.pose(1.0, 1.0, &[], &[0.1, 0.2]),
        "pose angles",
    );
    fails_with(
        "pose: NaN",
        s.pose(1.0, 1.0, &[], &[0.1, f32::NAN, 0.2]),
        "pose angle",
    );
    fails_with(
        "pose: NaN goal",
        s.pose(f32::NAN, 1.0, &[], &[0.1, 0.1, 0.2]),
        "must be finite",
    );
    fails_with(
        "hypotheses: NaN goal",
        s.hypothesis_points(1.0, f32::INFINITY, &[]),
        "must be finite",
    );
}

/// The largest difference of `a` from the expected `b`, as `q` measures it.
/// `crossings` and `linkCollision` of `s` agree with the core's segment geometry as JS calls it.
fn check_crossings(s: &Solver, sol: &Solution, circles: &[f32]) {
    let points = sol.points();
    let link = |j: usize| -> [f32; 4] {
        let a = if j == 0 {
            [0.0, 0.0]
        } else {
            [points[2 * j - 2], points[2 * j - 1]]
        };
        [a[0], a[1], points[2 * j], points[2 * j + 1]]
    };
    let crossings = sol.crossings();
    assert_eq!(crossings.len(), circles.len(), "one row of 3 per circle");
    let mut any = [0u8; DOF];
    for (k, c) in circles.chunks_exact(3).enumerate() {
        for j in 0..DOF {
            let [ax, ay, bx, by] = link(j);
            let clear =
                segment_clearance_js(ax, ay, bx, by, s.link_radius(), c[0], c[1], c[2]).unwrap();
            assert_eq!(
                crossings[DOF * k + j],
                u8::from(clear < 0.0),
                "circle {k} link {j}"
            );
            any[j] |= crossings[DOF * k + j];
        }
    }
    assert_eq!(sol.link_collision(), any.to_vec());
    assert_eq!(sol.whole_arm_free(), any.iter().all(|&c| c == 0));
}

#[test]
fn whole_arm_api_names_the_link_and_the_obstacle() {
    // A joints-only model whose answer passes its own check with a link through an obstacle.
    let paper = solver(TaskId::PJl4d);
    assert_eq!(paper.collision_model(), "joints");
    assert_eq!(paper.link_radius(), 0.0);
    assert!(paper.scene().is_empty());
    let (case, _) = case_of(TaskId::PJl4d);
    let mut found = false;
    for row in case.rows.chunks_exact(INPUT_DIM).take(320) {
        let p = decode(row).unwrap();
        let obstacles: Vec<f32> = p
            .obstacles
            .iter()
            .flat_map(|o| [o.circle.center.x, o.circle.center.y, o.circle.radius])
            .collect();
        let sol = paper.solve(p.goal.x, p.goal.y, &obstacles).unwrap();
        check_crossings(&paper, &sol, &obstacles);
        if sol.feasible() && !sol.whole_arm_free() {
            assert!(sol.point_collision().iter().all(|&c| c == 0));
            found = true;
        }
    }
    assert!(
        found,
        "no joints-feasible answer with a link through an obstacle among 320"
    );

    // The whole-arm models: their own check is the links; the shelf is their scene.
    let arm = solver(TaskId::PJl4dArm);
    assert_eq!(arm.collision_model(), "arm");
    let shelf = solver(TaskId::PJlShelfArm);
    assert_eq!(shelf.collision_model(), "arm");
    assert!(shelf.link_radius() > 0.0);
    let scene = shelf.scene();
    assert_eq!(scene.len(), 3 * TaskId::PJlShelfArm.task().scene.len());
    for (x, y) in [(1.5, 0.0), (1.2, 0.3), (2.0, 1.0), (-1.0, 1.0)] {
        let sol = shelf.solve(x, y, &[]).unwrap();
        check_crossings(&shelf, &sol, &scene);
        assert_eq!(sol.collision(), sol.link_collision());
        let r = shelf.solve_refined(x, y, &[]).unwrap();
        check_crossings(&shelf, &r, &scene);
    }
    fails_with(
        "negative link radius",
        segment_clearance_js(0.0, 0.0, 1.0, 0.0, -0.1, 0.5, 0.5, 0.1),
        "link radius",
    );
    fails_with(
        "NaN end",
        segment_clearance_js(f32::NAN, 0.0, 1.0, 0.0, 0.0, 0.5, 0.5, 0.1),
        "finite",
    );
    fails_with(
        "zero radius",
        segment_clearance_js(0.0, 0.0, 1.0, 0.0, 0.0, 0.5, 0.5, 0.0),
        "positive",
    );
    let touching = segment_clearance_js(0.0, 0.0, 2.0, 0.0, 0.1, 1.0, 0.5, 0.4).unwrap();
    assert!(touching.abs() < 1e-6, "{touching}");
}

fn max_diff(a: &[f32], b: &[f32], q: Quantity) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            if x.is_nan() || y.is_nan() {
                f32::INFINITY
            } else {
                q.measure(*y, (x - y).abs())
            }
        })
        .fold(0.0, f32::max)
}

#[test]
fn wrong_js_types_are_errors_not_traps() {
    let (_, bytes) = case_of(TaskId::PJl);
    let good: JsValue = Uint8Array::from(bytes).into();
    let number = JsValue::from(123);
    let object: JsValue = Object::new().into();
    fails_with(
        "task 123",
        Solver::from_bytes(&good, &number),
        "task must be a task name string",
    );
    fails_with(
        "task {}",
        Solver::from_bytes(&good, &object),
        "task must be a task name string",
    );
    fails_with(
        "task true",
        Solver::from_bytes(&good, &JsValue::TRUE),
        "task must be",
    );
    fails_with(
        "bytes 123",
        Solver::from_bytes(&number, &JsValue::UNDEFINED),
        "bytes must be a Uint8Array",
    );
    fails_with(
        "bytes {}",
        Solver::from_bytes(&object, &JsValue::NULL),
        "bytes must be a Uint8Array",
    );
    fails_with(
        "bytes as a string",
        Solver::from_bytes(&JsValue::from("abc"), &JsValue::UNDEFINED),
        "bytes must be",
    );
    // null and undefined are "no task"; an ArrayBuffer works like its bytes.
    let buffer: JsValue = Uint8Array::from(bytes).buffer().into();
    let s = Solver::from_bytes(&buffer, &JsValue::NULL).unwrap();
    assert_eq!(s.task(), "p-jl");
    assert_eq!(s.integrity(), "verified");

    let row = committed().cases[0].rows[..INPUT_DIM].to_vec();
    fails_with(
        "rows 123",
        s.forward(&number),
        "must be a Float32Array or an array",
    );
    fails_with(
        "rows {}",
        s.forward(&object),
        "must be a Float32Array or an array",
    );
    fails_with(
        "rows undefined",
        s.forward(&JsValue::UNDEFINED),
        "must be a Float32Array",
    );
    // A plain array of numbers is accepted; a non-number in it is NaN, refused as such.
    let array: Array = row.iter().map(|&v| JsValue::from(v)).collect();
    assert_eq!(s.forward(&array.clone().into()).unwrap().len(), DOF);
    array.set(3, JsValue::from("x"));
    fails_with("a string in the rows", s.forward(&array.into()), "finite");
}

#[test]
fn row_limits_are_errors_before_anything_is_allocated() {
    let s = solver(TaskId::PJl4d);
    assert_eq!(max_rows(), MAX_ROWS);
    // 40 million rows: the call must refuse them before copying them in. A 3.2 GB
    // Float32Array is more than a test may take, so a sparse array of that length stands in.
    let sparse = Array::new_with_length((40_000_000 * INPUT_DIM) as u32);
    fails_with(
        "40 M rows as an array",
        s.forward(&sparse.into()),
        "at most",
    );
    let over = Float32Array::new_with_length(((MAX_ROWS + 1) * INPUT_DIM) as u32);
    fails_with("maxRows + 1 rows", s.forward(&over.into()), "at most");
    // Exactly the limit is fine (zero rows are a legal encoding of an origin goal).
    let ok = committed().cases[0].rows[..INPUT_DIM].repeat(MAX_ROWS);
    assert_eq!(s.forward(&rows(&ok)).unwrap().len(), MAX_ROWS * DOF);
    // The grids: each side and the number of cells.
    fails_with(
        "513 × 1 grid",
        s.error_grid(&[], -1.0, 1.0, -1.0, 1.0, 513, 1),
        "nx must lie in",
    );
    fails_with(
        "1 × 0 grid",
        s.solve_grid(&[], -1.0, 1.0, -1.0, 1.0, 1, 0),
        "ny must lie in",
    );
}

#[test]
fn a_model_that_overflows_is_an_error_in_every_js_call() {
    use candle_core::{DType, Device, Tensor};
    use candle_nn::{VarBuilder, VarMap};
    use ldl_ik::network::MULTIPLIERS;
    use ldl_ik::{Architecture, BaseAngle, Mlp, Model, ModelMeta};
    let arch = Architecture {
        depth: 2,
        width: 8,
        heads: 2,
        base_angle: BaseAngle::Absolute,
    };
    let map = VarMap::new();
    Mlp::new(
        VarBuilder::from_varmap(&map, DType::F32, &Device::Cpu),
        arch,
    )
    .unwrap();
    let task = TaskId::PJl4d.task();
    let mut tensors: Vec<(String, Tensor)> = map
        .data()
        .lock()
        .unwrap()
        .iter()
        .map(|(k, v)| {
            let ones = v.as_tensor().ones_like().unwrap();
            let t = if k == "out.weight" {
                ones.affine(3e38, 0.0).unwrap()
            } else {
                ones
            };
            (k.clone(), t)
        })
        .collect();
    tensors.push((
        MULTIPLIERS.into(),
        Tensor::ones(Constraints::of(&task).len(), DType::F32, &Device::Cpu).unwrap(),
    ));
    let mut meta = ModelMeta::for_task(&task, arch, "ours");
    meta.multipliers = vec![1.0; Constraints::of(&task).len()];
    let bytes = Model::to_bytes(&meta, &tensors).unwrap();
    let s = load(&bytes, None).unwrap();
    let o = [-1.0f32, 0.5, 0.2];
    let angle = "non-finite angle";
    fails_with("solve", s.solve(1.0, 1.0, &o), angle);
    fails_with("solveRefined", s.solve_refined(1.0, 1.0, &o), angle);
    fails_with(
        "errorGrid",
        s.error_grid(&o, -1.0, 1.0, -1.0, 1.0, 4, 4),
        angle,
    );
    fails_with(
        "solveGrid",
        s.solve_grid(&o, -1.0, 1.0, -1.0, 1.0, 4, 4),
        angle,
    );
    let row = committed().cases[0].rows[..INPUT_DIM].to_vec();
    fails_with("forward", s.forward(&rows(&row)), angle);
}

#[test]
fn base_angle_names_the_frame_of_the_networks_first_output() {
    // `p`'s committed model has both frames (its odd head's base angle relative to the goal's
    // direction, its even head's absolute); the constrained tasks' are absolute, like the paper's.
    let p = solver(TaskId::P);
    assert_eq!(p.base_angle(), "mixed");
    assert_eq!((p.heads(), p.goal_relative_heads()), (2, 1));
    for task in [TaskId::PJl, TaskId::PJl4d, TaskId::PJl4dArm] {
        assert_eq!(solver(task).base_angle(), "absolute", "{task}");
        assert_eq!(solver(task).goal_relative_heads(), 0, "{task}");
    }
    // No cut round the base: goals every 5° on two circles are all reached within 1 cm (the
    // absolute-frame `p` model missed by more on a sector of them).
    for radius in [1.0f32, 2.0] {
        for k in 0..72 {
            let a = (k as f32 * 5.0).to_radians();
            let sol = p.solve(radius * a.cos(), radius * a.sin(), &[]).unwrap();
            assert!(
                sol.error() < 0.01,
                "radius {radius}, {}°: {} m",
                k * 5,
                sol.error()
            );
        }
    }
}

/// A path's jump count and threshold are the core's: the page shows them without counting.
#[test]
fn a_path_counts_its_own_jumps() {
    let s = solver(TaskId::PJl);
    // Goals that alternate between two sides of the base: the arm must jump between them.
    let goals: Vec<f32> = (0..8)
        .flat_map(|t| if t % 2 == 0 { [1.5, 0.5] } else { [-1.5, -0.5] })
        .collect();
    let path = s.solve_path(&goals, &[], false).unwrap();
    assert_eq!(path.jump_rad(), jump_rad());
    let counted = path.change().iter().filter(|&&c| c > jump_rad()).count();
    assert!(
        counted > 0,
        "the alternating goals should make the arm jump"
    );
    assert_eq!(path.jumps(), counted);
}

/// A model of the committed files by its path (`www/models/<origin>/<task>.safetensors`).
fn committed_model(path: &str) -> Solver {
    let m = MODELS
        .iter()
        .find(|m| m.path == path)
        .expect("a committed model");
    load(m.bytes, None).unwrap()
}

/// Lesson 4's curves: the paper's bent line (a reward on the safe side) and our hinge with its
/// margin, each the core's penalty of the rule; `"model"` is the recipe the file records.
#[test]
fn a_rule_s_penalty_is_plotted_as_the_recipe_trains_it() {
    let ours = committed_model("www/models/ours/p-jl.safetensors");
    let paper = committed_model("www/models/paper-recipe/p-jl.safetensors");
    let task = TaskId::PJl.task();
    let v = [-0.1, -0.02, 0.0, 0.1];
    let bent = ours.penalty_curve("paper", 1, &v).unwrap();
    let s = task.joint_slopes;
    assert_eq!(bent, v.map(|x| s.apply(x)).to_vec());
    assert!(
        bent[0] < 0.0,
        "the paper's line rewards the safe side: {bent:?}"
    );
    let hinge = ours.penalty_curve("ours", 1, &v).unwrap();
    let margin = 0.02f32;
    assert_eq!(hinge, v.map(|x| (x + margin).max(0.0)).to_vec());
    assert_eq!(hinge[0], 0.0, "no reward for keeping clear");
    assert!(
        hinge[2] > 0.0,
        "the hinge pushes already at the limit, by its margin"
    );
    for (model, recipe) in [(&ours, "ours"), (&paper, "paper")] {
        assert_eq!(
            model.penalty_curve("model", 2, &v).unwrap(),
            model.penalty_curve(recipe, 2, &v).unwrap()
        );
    }
    fails_with(
        "the position term",
        ours.penalty_curve("ours", 0, &v),
        "rules are 1 to 3",
    );
    fails_with(
        "no such rule",
        ours.penalty_curve("ours", 4, &v),
        "rules are 1 to 3",
    );
    fails_with("a bad recipe", ours.penalty_curve("mine", 1, &v), "mine");
    fails_with(
        "NaN",
        ours.penalty_curve("ours", 1, &[f32::NAN]),
        "violation amount",
    );
}

/// The point lesson 4 puts on the curve: a pose's violation amounts, the core's.
#[test]
fn a_pose_s_violation_amounts_are_the_core_s() {
    let s = solver(TaskId::PJl);
    let max = s.joint_limit().unwrap();
    let v = s
        .violation_amounts(1.0, 1.0, &[], &[0.5, max + 0.25, -0.3])
        .unwrap();
    assert_eq!(v.len(), Constraints::of(&TaskId::PJl.task()).len());
    assert!((v[1] - (0.5 - max)).abs() < 1e-6, "{v:?}");
    assert!((v[2] - 0.25).abs() < 1e-6, "{v:?}");
    assert!((v[3] - (0.3 - max)).abs() < 1e-6, "{v:?}");
    fails_with(
        "two angles",
        s.violation_amounts(1.0, 1.0, &[], &[0.5, 0.1]),
        "pose angles",
    );
}

/// Lesson 8's path (the page's circle, www/ik/path.js, on p-jl), solved goal by goal and as
/// a path: each waypoint alone switches branch (jumps), the path as one does not.
#[test]
fn goal_by_goal_the_lesson_s_circle_jumps_as_a_path_it_does_not() {
    let s = solver(TaskId::PJl);
    let n = 121;
    let goals: Vec<f32> = (0..n)
        .flat_map(|k| {
            let a = std::f32::consts::TAU * k as f32 / (n - 1) as f32;
            [1.5 + 0.8 * a.cos(), 1.0 + 0.8 * a.sin()]
        })
        .collect();
    for refine in [false, true] {
        let each = s.solve_each(&goals, &[], refine).unwrap();
        let path = s.solve_path(&goals, &[], refine).unwrap();
        let counted = each.change().iter().filter(|&&c| c > jump_rad()).count();
        assert!(
            each.jumps() > 0 && each.jumps() == counted,
            "refine {refine}: {counted}"
        );
        assert_eq!(path.jumps(), 0, "refine {refine}");
        assert!(each.unavoidable().iter().all(|&u| u == 0));
        // Each waypoint's own answer is the solver's answer there.
        let one = s.solve(goals[2], goals[3], &[]).unwrap();
        assert!(refine || each.theta()[3..6] == one.theta()[..]);
    }
    fails_with(
        "odd goals",
        s.solve_each(&[1.0, 1.0, 2.0], &[], false),
        "path goals",
    );
    fails_with("no goals", s.solve_each(&[], &[], false), "path goals");
}
