//! Continuity and paths: the nearest feasible hypothesis, the dynamic programme over a path's
//! candidates, refinement along it, the seeded smooth paths, and bad input. The same bodies run
//! natively and in wasm (scripts/check.d/20-wasm-tests.sh).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use ldl_ik::geometry::{joint_change, Fold, DOF};
use ldl_ik::solve::{aimable, mirrored, reaim_head, MAX_WAYPOINTS};
use ldl_ik::{
    encode, nearest_pose, sample_path, solve_drag, solve_near, solve_path, Arm, Error, Outcome,
    Pick, RefineOptions, Solution, Solver, Start, TaskId, JUMP_RAD, REACH_M, SWING_RAD,
};

#[macro_use]
mod common;
use common::models::MODELS;

fn ours(task: TaskId) -> Solver {
    let path = format!("www/models/ours/{}.safetensors", task.name());
    let file = MODELS
        .iter()
        .find(|m| m.path == path)
        .unwrap_or_else(|| panic!("{path} is not among the embedded models"));
    Solver::from_bytes(file.bytes, None).unwrap()
}

/// Seeds of the paths here; the README's path table uses others (`trainer path-bench`).
const SEEDS: std::ops::Range<u64> = 1000..1006;
const WAYPOINTS: usize = 200;

#[test]
fn joint_change_takes_the_short_way_round() {
    let a = [0.0; DOF];
    assert!((joint_change(&a, &[0.1, -0.3, 0.2]) - 0.3).abs() < 1e-6);
    let turned = [std::f32::consts::TAU - 0.1, 0.0, 0.0];
    assert!((joint_change(&a, &turned) - 0.1).abs() < 1e-5);
    assert_eq!(joint_change(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0]), 0.0);
}

#[test]
fn sampled_paths_are_smooth_and_feasible() {
    let arm = Arm::default();
    for id in TaskId::ALL {
        let task = id.task();
        for seed in SEEDS {
            let path = sample_path(&task, &arm, WAYPOINTS, seed);
            assert_eq!(path.len(), WAYPOINTS);
            for i in &path {
                let o = Outcome::of(&task, &arm, &i.theta, &i.problem);
                // The outcome in full: this failed once in WebKit only (passing on every
                // re-run), so a recurrence must say which part of it was off.
                assert!(
                    o.success(1e-5),
                    "{id:?} seed {seed}: the drawn pose {:?} is not a solution: {o:?} for {:?}",
                    i.theta,
                    i.problem
                );
            }
            for w in path.windows(2) {
                let d = joint_change(&w[0].theta, &w[1].theta);
                assert!(
                    d < 0.05,
                    "{id:?} seed {seed}: the drawn motion moves {d} rad in a step"
                );
            }
            assert_eq!(
                path,
                sample_path(&task, &arm, WAYPOINTS, seed),
                "deterministic"
            );
        }
    }
}

fn problems(solver: &Solver, seed: u64) -> Vec<ldl_ik::Problem> {
    sample_path(solver.task(), solver.arm(), WAYPOINTS, seed)
        .into_iter()
        .map(|i| i.problem)
        .collect()
}

/// Steps with a jump, and waypoints reached within `tol` with no violation, over `SEEDS`.
fn score(solver: &Solver, refine: Option<&RefineOptions>, tol: f32) -> (usize, usize, usize) {
    let (mut flips, mut reached, mut total) = (0, 0, 0);
    for seed in SEEDS {
        let path = problems(solver, seed);
        let steps = solve_path(solver, &path, refine).unwrap();
        assert_eq!(steps.len(), path.len());
        assert_eq!(steps[0].change, 0.0);
        for (k, (s, p)) in steps.iter().zip(&path).enumerate() {
            let o = Outcome::of(solver.task(), solver.arm(), &s.solution.theta, p);
            assert_eq!(
                o, s.solution.outcome,
                "the step's outcome is its angles' outcome"
            );
            if k > 0 {
                let d = joint_change(&steps[k - 1].solution.theta, &s.solution.theta);
                assert_eq!(
                    d, s.change,
                    "change is the joint change from the previous step"
                );
            }
            assert_eq!(
                s.unavoidable,
                s.change > JUMP_RAD,
                "every jump left is marked"
            );
            total += 1;
            reached += usize::from(o.success(tol));
            flips += usize::from(s.change > JUMP_RAD);
        }
    }
    (flips, reached, total)
}

/// Jumps of the per-waypoint choice (`Solver::solve`, today's page) on the same paths.
fn independent_flips(solver: &Solver) -> usize {
    SEEDS
        .map(|seed| {
            let s = solver.solve_batch(&problems(solver, seed)).unwrap();
            s.windows(2)
                .filter(|w| joint_change(&w[0].theta, &w[1].theta) > JUMP_RAD)
                .count()
        })
        .sum()
}

#[test]
fn paths_jump_less_than_solving_each_waypoint() {
    for id in TaskId::ALL {
        let solver = ours(id);
        let each = independent_flips(&solver);
        let (flips, reached, total) = score(&solver, None, 0.01);
        let (flips_r, reached_r, total_r) = score(&solver, Some(&RefineOptions::NETWORK), 0.001);
        report!(
            "path {}: each waypoint alone {each} jumps; network + DP {flips} jumps, {:.2} % within 1 cm and feasible; + refine {flips_r} jumps, {:.2} % within 1 mm and feasible ({total} waypoints)",
            id.name(),
            100.0 * reached as f64 / total as f64,
            100.0 * reached_r as f64 / total_r as f64
        );
        assert!(
            flips <= each,
            "{id:?}: the programme jumps more ({flips}) than solving each waypoint ({each})"
        );
        // Refined: no jump and ≥ 99 % within 1 mm and feasible, on paths path-bench never sees.
        assert_eq!(flips_r, 0, "{id:?}: refined paths still jump");
        assert!(
            reached_r * 100 >= total_r * 99,
            "{id:?}: refined paths reach {reached_r} of {total_r}"
        );
        // The network alone: no jump, and one floor for every task on these six paths (the
        // 99 % target is path-bench's, over sets of 200 paths; the history is in
        // docs/book/src/lab-continuity.md).
        assert_eq!(flips, 0, "{id:?}: the network alone jumps on paths");
        assert!(
            reached * 100 >= total * 97,
            "{id:?}: the network alone reaches {reached} of {total}"
        );
    }
}

#[test]
fn solving_near_a_pose_stays_on_its_branch() {
    let arm = Arm::default();
    for id in TaskId::ALL {
        let solver = ours(id);
        let path = sample_path(solver.task(), &arm, WAYPOINTS, 2000);
        let (mut near_jumps, mut best_jumps) = (0, 0);
        let mut prev = solver.solve(&path[0].problem).unwrap().theta;
        let mut prev_best = prev;
        for i in &path[1..] {
            let s = solve_near(&solver, &i.problem, &prev, None).unwrap();
            let b = solver.solve(&i.problem).unwrap();
            near_jumps += usize::from(joint_change(&prev, &s.theta) > JUMP_RAD);
            best_jumps += usize::from(joint_change(&prev_best, &b.theta) > JUMP_RAD);
            if b.outcome.success(0.01) {
                assert!(
                    s.outcome.success(0.01),
                    "{id:?}: a feasible hypothesis existed"
                );
            }
            prev = s.theta;
            prev_best = b.theta;
        }
        let refined = solve_near(
            &solver,
            &path[5].problem,
            &path[5].theta,
            Some(&RefineOptions::NETWORK),
        )
        .unwrap();
        assert!(
            refined.outcome.success(1e-3),
            "{id:?}: refining from the true pose succeeds"
        );
        assert!(
            joint_change(&refined.theta, &path[5].theta) < 0.1,
            "{id:?}: and stays near it"
        );
        report!(
            "solve_near {}: {near_jumps} jumps over {} steps (best score alone: {best_jumps})",
            id.name(),
            WAYPOINTS - 1
        );
        assert!(near_jumps <= best_jumps);
    }
}

/// Step `k` of the browser test's 60-step circle drag on `p-jl-4d`, with its first obstacle
/// where that test had `moved` it.
fn drag_circle(task: &ldl_ik::Task, k: usize, moved: (f32, f32)) -> ldl_ik::Problem {
    let obstacles = [
        (moved.0, moved.1, 0.42),
        (-0.6, 1.45, 0.4),
        (-1.25, -0.7, 0.4),
        (0.35, -1.45, 0.4),
    ]
    .map(|(x, y, r)| ldl_ik::Circle::try_new(glam::Vec2::new(x, y), r).unwrap());
    let a = std::f32::consts::TAU * k as f32 / 60.0;
    task.problem(glam::Vec2::new(0.9 + a.cos(), 0.9 + a.sin()), &obstacles)
        .unwrap()
}

/// Why a drag can flip with any choice made frame by frame: a branch can end. The page's
/// 60-step circle drag on `p-jl-4d` (`tests/browser/demo.test.mjs`: centre (0.9, 0.9), radius
/// 1 m, its obstacles, the last one moved by the test before) flipped at step 23 twice:
/// - refined, with a `p-jl-4d` model trained longer (docs/training, "Every head a solver"),
///   started on a branch where joint 3 rides its limit while p2 nears obstacle 2;
/// - the network alone with today's model, started on the same branch, where the base joint
///   reaches its limit.
///
/// These are each drag's poses at steps 21 and 22: from step 21 the branch goes on, from step
/// 22 no feasible pose of the arm ([`nearest_pose`], the witness the page's row quotes) is
/// within a jump, so no choice made frame by frame could have avoided the flip.
#[test]
fn a_branch_can_end_where_a_drag_must_flip() {
    let task = TaskId::PJl4d.task();
    let arm = Arm::default();
    let on_circle = |k: usize, moved: (f32, f32)| drag_circle(&task, k, moved);
    for (drag, moved, step21, step22) in [
        (
            "refined, longer-trained model",
            (1.36, -1.35),
            [1.9108, 0.0057, -2.092],
            [2.0256, -0.1415, -2.0921],
        ),
        (
            "network alone, today's model",
            (-0.356, -1.706),
            [1.9531, -0.0745, -2.0473],
            [2.0542, -0.1871, -2.0623],
        ),
    ] {
        assert!(Outcome::of(&task, &arm, &step22, &on_circle(22, moved)).success(0.01));
        let (on, _) = nearest_pose(&task, &arm, &on_circle(22, moved), &step21).unwrap();
        let (ended, pose) = nearest_pose(&task, &arm, &on_circle(23, moved), &step22).unwrap();
        report!(
            "drag branch ({drag}): step 21 -> 22 the nearest feasible pose is {on:.3} rad away; step 22 -> 23, {ended:.3} rad ({pose:?})"
        );
        assert!(
            on < JUMP_RAD,
            "{drag}: the branch goes on to step 22 ({on} rad)"
        );
        assert!(
            ended > JUMP_RAD,
            "{drag}: the branch ends at step 23 ({ended} rad)"
        );
        let goal = on_circle(23, moved).goal;
        assert!(
            (arm.end_effector(&pose) - goal).length() < 1e-4,
            "{drag}: the witness is on the goal"
        );
    }
    // Beyond the arm's reach there is no pose at all.
    assert_eq!(
        nearest_pose(
            &task,
            &arm,
            &task.problem(glam::Vec2::new(2.9, 0.9), &[]).unwrap(),
            &[0.0; DOF]
        ),
        None
    );
}

/// The page's circle drag through the branch end above, the arm swinging to the other branch
/// ([`solve_drag`]) where [`solve_near`] would jump: no step above [`SWING_RAD`] while it swings,
/// every swing free of violations, and the hand back on the goal once it arrives.
#[test]
fn a_drag_swings_where_its_branch_ends() {
    let solver = ours(TaskId::PJl4d);
    let task = solver.task();
    let on_circle = |k: usize| drag_circle(task, k, (-0.356, -1.706));
    let refined = RefineOptions::default();
    for refine in [None, Some(&refined)] {
        // The network alone's pose at step 22 of the page's drag, on the branch that ends at
        // 23; two frames a step, as the browser test's drag runs.
        let mut pose = [2.0542, -0.1871, -2.0623];
        let (mut swung, mut largest, mut missed) = (0, 0.0f32, 0.0f32);
        let mut swinging = false;
        for k in 23..=60 {
            let problem = on_circle(k);
            for _ in 0..2 {
                let (s, to_go) = solve_drag(&solver, &problem, &pose, swinging, refine).unwrap();
                let change = joint_change(&pose, &s.theta);
                largest = largest.max(change);
                match to_go {
                    Some(left) => {
                        swung += 1;
                        missed = missed.max(s.outcome.error_m);
                        assert!(change <= SWING_RAD + 1e-5, "step {k}: swung {change} rad");
                        assert!(left > 0.0 && s.pick == Pick::Swing);
                        assert!(s.outcome.violations.none(), "step {k}: the swing violates");
                    }
                    None => {
                        // Arrived at the swing's pace, or on the branch within a jump.
                        let pace = if swinging { SWING_RAD } else { JUMP_RAD };
                        assert!(change <= pace + 1e-5, "step {k}: moved {change} rad");
                        assert_eq!(s, solve_near(&solver, &problem, &pose, refine).unwrap());
                    }
                }
                (pose, swinging) = (s.theta, to_go.is_some());
            }
        }
        report!(
            "drag swung (refine {}): steps 23-60, {swung} of 76 frames swinging, largest frame {largest:.3} rad, the hand up to {:.1} cm off the goal on the way",
            refine.is_some(),
            missed * 100.0
        );
        assert!(
            swung > 0,
            "the branch ends at step 23, so the drag swings there"
        );
        let end = solve_near(&solver, &on_circle(60), &pose, refine).unwrap();
        assert!(
            end.outcome.success(0.01),
            "the swing arrived: {:?}",
            end.outcome
        );
    }
}

/// Drags as a hand makes them, on the page's circle with its obstacles: each from a random pose
/// settled on the first goal, then round the circle with a few millimetres of jitter and one to
/// three frames a step. No frame moves a joint more than a jump ([`JUMP_RAD`]): where the answer
/// is further, the arm swings there ([`solve_drag`]), stepping round violations where it can.
#[test]
fn random_drags_never_jump() {
    let solver = ours(TaskId::PJl4d);
    let task = solver.task();
    let refined = RefineOptions::default();
    let mut seed = 7u64;
    let mut rnd = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 40) as f32 / (1u64 << 24) as f32
    };
    for moved in [(-0.356, -1.706), (1.36, -1.35)] {
        for refine in [None, Some(&refined)] {
            let (mut frames, mut largest, mut stepped_in) = (0, 0.0f32, 0);
            for _ in 0..100 {
                let first = drag_circle(task, 0, moved);
                let mut pose: [f32; DOF] = std::array::from_fn(|_| (rnd() - 0.5) * 4.0);
                let mut swinging = false;
                for _ in 0..60 {
                    let (s, to_go) = solve_drag(&solver, &first, &pose, swinging, refine).unwrap();
                    (pose, swinging) = (s.theta, to_go.is_some());
                }
                let jitter = 0.004 * rnd();
                for k in 0..=60 {
                    let mut problem = drag_circle(task, k, moved);
                    problem.goal += jitter * glam::Vec2::new(rnd() - 0.5, rnd() - 0.5);
                    for _ in 0..1 + (rnd() * 3.0) as usize {
                        let was = solver.solution(pose, &problem, 0).outcome.violations.none();
                        let (s, to_go) =
                            solve_drag(&solver, &problem, &pose, swinging, refine).unwrap();
                        let change = joint_change(&pose, &s.theta);
                        largest = largest.max(change);
                        assert!(
                            change <= JUMP_RAD + 1e-5,
                            "moved {moved:?}, refine {}: step {k} jumped {change} rad from {pose:?}",
                            refine.is_some()
                        );
                        if to_go.is_some() && was && !s.outcome.violations.none() {
                            stepped_in += 1;
                        }
                        (pose, swinging) = (s.theta, to_go.is_some());
                        frames += 1;
                    }
                }
            }
            report!(
                "random drags (obstacle at {moved:?}, refine {}): 100 drags, {frames} frames, largest frame {largest:.3} rad, {stepped_in} swing frames stepping into a violation",
                refine.is_some()
            );
        }
    }
}

/// Paths whose motion rides a joint limit, where a refined path can go into a dead end that
/// tracking from the neighbours' poses or the mirror cannot leave: each is solved without a
/// jump (which paths, and the jumps they had before, in docs/book/src/lab-paths.md).
#[test]
fn paths_that_ride_a_joint_limit_leave_no_jump() {
    for (id, seed, again) in [
        (TaskId::PJlShelfArm, 5005, false),
        (TaskId::PJlShelfArm, 5124, false),
        (TaskId::PJlShelfArm, 5182, false),
        (TaskId::PJl4s, 5146, true),
    ] {
        let solver = ours(id);
        let steps = solve_path(
            &solver,
            &problems(&solver, seed),
            Some(&RefineOptions::NETWORK),
        )
        .unwrap();
        let jumps = steps.iter().filter(|s| s.change > JUMP_RAD).count();
        assert_eq!(jumps, 0, "{id:?} seed {seed}: refined path jumps");
        assert!(
            steps.iter().all(|s| s.solution.outcome.success(1e-3)),
            "{id:?} seed {seed}"
        );
        let at_limit = steps
            .iter()
            .filter(|s| matches!(s.solution.start, Some(Start::JointLimit(_))))
            .count();
        if again {
            assert!(
                at_limit > 0,
                "{id:?} seed {seed}: solved again from the limit poses"
            );
        }
        report!("{id:?} seed {seed}: no jump; {at_limit} waypoints refined from a pose at a joint limit");
    }
}

/// A path (`trainer path-bench --paths 200 --seed 13000`, its 13004) whose goal rests on the
/// base twice (45 waypoints in all) while the arm, its outer links folded onto the first at
/// the joint limits, turns about the base (0.52 rad over waypoints 157–173). Refined, the
/// answer stood still there and turned 0.93 rad at once where the goal left the base (`p-jl`;
/// 1.12 rad on `p-jl-1s-arm`): no neighbour's pose, mirror or candidate tracked through.
/// Spread over the waypoints either side, the turn leaves no jump.
#[test]
fn a_turn_on_the_base_is_spread_over_the_waypoints() {
    for id in [TaskId::PJl, TaskId::PJl1sArm] {
        let solver = ours(id);
        let waypoints = problems(&solver, 13004);
        let on_base = waypoints.iter().filter(|p| p.goal.length() < 1e-4).count();
        assert!(
            on_base >= 10,
            "{id:?}: the goal rests on the base ({on_base} waypoints)"
        );
        let steps = solve_path(&solver, &waypoints, Some(&RefineOptions::NETWORK)).unwrap();
        let largest = steps.iter().map(|s| s.change).fold(0.0, f32::max);
        assert!(largest <= JUMP_RAD, "{id:?}: a step of {largest} rad");
        assert!(
            steps.iter().all(|s| s.solution.outcome.success(1e-3)),
            "{id:?}"
        );
        report!(
            "{id:?} seed 13004: {on_base} waypoints on the base, largest step {largest:.3} rad"
        );
    }
}

/// A path (`trainer path-bench --task p --paths 200 --seed 7000`, its 7093) whose goal passes
/// 4–10 cm from the base with the arm folded: the branch that goes on there without a jump is a
/// fold that runs past the 50 waypoints of the programme's window, so the window, held to the
/// choice's poses outside it, jumped 2.2 rad; solved again over the whole path it does not.
#[test]
fn a_branch_past_the_window_is_followed() {
    let solver = ours(TaskId::P);
    let steps = solve_path(&solver, &problems(&solver, 7093), None).unwrap();
    let largest = steps.iter().map(|s| s.change).fold(0.0, f32::max);
    assert!(largest <= JUMP_RAD, "a step of {largest} rad");
    let folded = steps.iter().filter(|s| s.solution.fold.is_some()).count();
    assert!(
        folded > 50,
        "the path goes on along a fold past a window's 50 waypoints ({folded})"
    );
    report!("p seed 7093: largest step {largest:.3} rad, {folded} folded waypoints");
}

/// A path (`trainer path-bench --task p --paths 200 --seed 41000`, its 41036) whose goal passes
/// 1–3 cm from the base with the arm folded onto itself: the goal's direction turns fast there,
/// and every head's base angle with it, so the network alone jumped 0.70 rad at waypoint 14 with
/// no candidate on the branch the true motion takes. Holding the base and re-closing the other
/// two joints on each goal moves under 0.04 rad a waypoint there, so a continuous branch exists:
/// the path spreads the base's turn over the waypoints either side, each pose re-closed on its
/// goal, and says so (`Pick::Spread`).
#[test]
fn a_turn_the_heads_make_at_once_is_spread() {
    let solver = ours(TaskId::P);
    let waypoints = problems(&solver, 41036);
    let nearest = waypoints
        .iter()
        .map(|p| p.goal.length())
        .fold(1.0, f32::min);
    assert!(nearest < 0.03, "the goal passes the base ({nearest} m)");
    let steps = solve_path(&solver, &waypoints, None).unwrap();
    let largest = steps.iter().map(|s| s.change).fold(0.0, f32::max);
    assert!(largest <= JUMP_RAD, "a step of {largest} rad");
    let spread: Vec<usize> = (0..steps.len())
        .filter(|&t| steps[t].solution.pick == Pick::Spread)
        .collect();
    assert!(
        spread.contains(&14),
        "the turn at waypoint 14 is spread: {spread:?}"
    );
    for &t in &spread {
        let s = &steps[t].solution;
        assert!(s.outcome.success(REACH_M), "waypoint {t}: {:?}", s.outcome);
        assert_eq!(
            (s.mirror, s.fold, s.aim, s.at_limit, s.cleared),
            (false, None, None, None, false),
            "waypoint {t}: a spread pose is no candidate's"
        );
    }
    report!(
        "p seed 41036: largest step {largest:.3} rad, waypoints {:?} spread",
        (spread[0], spread[spread.len() - 1])
    );
}

/// The network-alone candidate `s`'s labels name for `problem` (`Solution::candidate`, which
/// builds it from the raw hypothesis, apart from the programme's candidate rows): the network
/// asked at `s.aim` when its head was re-aimed there, else at the problem's goal.
fn candidate_of(solver: &Solver, problem: &ldl_ik::Problem, s: &Solution) -> [f32; DOF] {
    let asked = ldl_ik::Problem {
        goal: s.aim.unwrap_or(problem.goal),
        ..problem.clone()
    };
    let raw = solver
        .forward_raw(&encode(solver.task(), &asked).unwrap())
        .unwrap();
    s.candidate(solver.task(), solver.arm(), &raw, problem)
}

/// What the page's readout says (its "Hypothesis" row) comes from `pick` and `mirror`: they
/// must say how each answer was really chosen, and name the candidate whose angles it has.
#[test]
fn every_answer_says_how_it_was_picked() {
    let arm = Arm::default();
    let (mut all_aims, mut all_limited, mut all_cleared) = (0, 0, 0);
    for id in [TaskId::PJl, TaskId::PJl4d, TaskId::PJl4sArm] {
        let solver = ours(id);
        let path = sample_path(solver.task(), &arm, WAYPOINTS, 2001);
        let (mut nearest, mut not_best, mut mirrors, mut folded, mut aimed) = (0, 0, 0, 0, 0);
        let mut prev = solver.solve(&path[0].problem).unwrap().theta;
        for i in &path[1..] {
            let p = &i.problem;
            let best = solver.solve(p).unwrap();
            assert_eq!((best.pick, best.mirror), (Pick::Best, false), "{id:?}");
            assert_eq!(best.theta, candidate_of(&solver, p, &best), "{id:?}");
            let s = solve_near(&solver, p, &prev, None).unwrap();
            assert_eq!(
                s.theta,
                candidate_of(&solver, p, &s),
                "{id:?}: the named candidate"
            );
            if s.outcome.success(REACH_M) && s.pick == Pick::Nearest {
                nearest += 1;
                not_best += usize::from(s.theta != best.theta);
                mirrors += usize::from(s.mirror);
                folded += usize::from(s.fold.is_some());
                aimed += usize::from(s.aim.is_some());
            } else {
                assert_eq!(
                    s, best,
                    "{id:?}: nothing feasible falls back to the best score"
                );
            }
            let r = solve_near(&solver, p, &prev, Some(&RefineOptions::NETWORK)).unwrap();
            assert!(matches!(r.pick, Pick::Nearest | Pick::Best), "{id:?}");
            assert!(
                r.start.is_some() && !r.mirror,
                "{id:?}: refined, the start says"
            );
            prev = s.theta;
        }
        report!(
            "pick {}: {nearest} of {} drag steps nearest the last pose, {not_best} of them not the best-scoring hypothesis, {mirrors} mirrored, {folded} folded, {aimed} re-aimed",
            id.name(),
            WAYPOINTS - 1
        );
        assert!(
            nearest > WAYPOINTS / 2,
            "{id:?}: a drag mostly continues its branch"
        );
        let problems: Vec<_> = path.iter().map(|i| i.problem.clone()).collect();
        let (mut path_mirrors, mut path_folds, mut path_aims) = (0, 0, 0);
        for refine in [None, Some(&RefineOptions::NETWORK)] {
            for (step, p) in solve_path(&solver, &problems, refine)
                .unwrap()
                .iter()
                .zip(&problems)
            {
                if refine.is_none() && step.solution.pick == Pick::Spread {
                    // No candidate's (`a_turn_the_heads_make_at_once_is_spread`).
                    continue;
                }
                assert_eq!(step.solution.pick, Pick::Path, "{id:?}");
                if refine.is_none() {
                    let c = candidate_of(&solver, p, &step.solution);
                    assert_eq!(step.solution.theta, c, "{id:?}: the path's candidate");
                    path_mirrors += usize::from(step.solution.mirror);
                    path_folds += usize::from(step.solution.fold.is_some());
                    path_aims += usize::from(step.solution.aim.is_some());
                } else {
                    assert_eq!(step.solution.aim, None, "{id:?}: refined, nothing re-aimed");
                    assert_eq!(
                        (step.solution.at_limit, step.solution.cleared),
                        (None, false),
                        "{id:?}: refined, nothing put at a limit or turned clear"
                    );
                }
            }
        }
        report!(
            "pick {}: the path takes {path_mirrors} mirrored poses, {path_folds} folded ones and {path_aims} re-aimed heads",
            id.name()
        );
        all_aims += path_aims;
        let given = solver.solution([0.1, 0.2, 0.3], &problems[0], 0);
        assert_eq!(
            (
                given.pick,
                given.mirror,
                given.fold,
                given.aim,
                given.at_limit,
                given.cleared
            ),
            (Pick::Given, false, None, None, None, false)
        );
    }
    // Re-aimed heads are where a head misses: rare on the three tasks above, so every task's
    // path is checked for them too.
    for id in TaskId::ALL {
        let solver = ours(id);
        for seed in SEEDS {
            let problems: Vec<_> = sample_path(solver.task(), &arm, WAYPOINTS, seed)
                .into_iter()
                .map(|i| i.problem)
                .collect();
            for (step, p) in solve_path(&solver, &problems, None)
                .unwrap()
                .iter()
                .zip(&problems)
            {
                if step.solution.pick == Pick::Spread {
                    continue;
                }
                // To float rounding: the programme folds a mirrored pose from its reflected
                // points, `candidate` from its forward kinematics.
                let c = candidate_of(&solver, p, &step.solution);
                assert!(
                    joint_change(&step.solution.theta, &c) < 1e-5,
                    "{id:?}: the path's candidate {:?}, named {c:?}",
                    step.solution.theta
                );
                all_aims += usize::from(step.solution.aim.is_some());
                if let Some(max) = step.solution.at_limit {
                    assert_eq!(Some(max), solver.task().joint_limit(), "{id:?}");
                    assert!(
                        step.solution.theta.iter().any(|a| a.abs() == max),
                        "{id:?}: a joint at its limit"
                    );
                    all_limited += 1;
                }
                if step.solution.cleared {
                    // Turned clear: its first joint out of every obstacle it was in, by the
                    // margin, unless it was in two.
                    let p1 = solver.arm().joint_positions(&step.solution.theta)[0];
                    let inside = solver.task().circles(p).filter(|c| c.contains(p1)).count();
                    assert!(step.solution.at_limit.is_none() && inside <= 1, "{id:?}");
                    all_cleared += usize::from(inside == 0);
                }
            }
        }
    }
    report!(
        "pick: {all_aims} re-aimed heads, {all_limited} poses put at a joint limit and {all_cleared} turned out of an obstacle on the paths"
    );
    assert!(
        all_cleared > 0,
        "no path took a pose turned out of an obstacle: the checks above checked none"
    );
    assert!(
        all_aims > 0,
        "no path took a re-aimed head: the checks above checked none"
    );
    assert!(
        all_limited > 0,
        "no path took a pose put at a joint limit: the checks above checked none"
    );
    // On `p` (no limits, no obstacles) a reached hypothesis's mirror image reaches too: from a
    // pose on the mirrored branch, the nearest feasible candidate is that mirror.
    let solver = ours(TaskId::P);
    let mut mirrors = 0;
    for i in solver.task().sample_many(&arm, 50, 7) {
        let best = solver.solve(&i.problem).unwrap();
        if best.outcome.success(REACH_M / 2.0) {
            let previous = mirrored(&best.theta, i.problem.goal);
            let s = solve_near(&solver, &i.problem, &previous, None).unwrap();
            assert_eq!((s.pick, s.mirror, s.head), (Pick::Nearest, true, best.head));
            assert_eq!(s.theta, candidate_of(&solver, &i.problem, &s));
            mirrors += 1;
        }
    }
    assert!(mirrors > 40, "p reaches most goals: {mirrors} of 50");
    // From a pose with two links folded the other way, a reached hypothesis's fold, the drag
    // stays within a jump of it: the folds compete where no other candidate is that near.
    let mut folds = 0;
    for i in solver.task().sample_many(&arm, 50, 8) {
        let best = solver.solve(&i.problem).unwrap();
        if best.outcome.success(REACH_M / 2.0) {
            let previous = Fold::Outer.apply(&best.theta, &best.points).0;
            let s = solve_near(&solver, &i.problem, &previous, None).unwrap();
            assert_eq!(s.pick, Pick::Nearest);
            assert!(joint_change(&previous, &s.theta) <= JUMP_RAD, "{:?}", s);
            assert_eq!(s.theta, candidate_of(&solver, &i.problem, &s));
            folds += usize::from(s.fold.is_some());
        }
    }
    report!("pick p: from 50 outer-folded poses, {folds} answers folded");
    assert!(folds > 0, "no folded answer");
}

/// A head that misses, asked again at the goal moved against its miss, lands nearer: on fresh
/// goals the best head of most misses then reaches within 1 cm, and the answer is the network's
/// own output at the aim it names.
#[test]
fn reaiming_brings_a_missing_head_nearer() {
    let (mut all_misses, mut all_mended) = (0, 0);
    for id in [TaskId::PJl4d, TaskId::PJl4sArm, TaskId::PJl4dArm] {
        let solver = ours(id);
        let (task, arm) = (solver.task(), solver.arm());
        let (mut misses, mut mended) = (0, 0);
        for i in task.sample_many(arm, 2000, 11) {
            let p = &i.problem;
            let best = solver.solve(p).unwrap();
            if !aimable(best.outcome.error_m) {
                continue;
            }
            misses += 1;
            let hyps = solver.forward_raw(&encode(task, p).unwrap()).unwrap();
            let Some((theta, aim)) = reaim_head(&solver, p, &hyps, best.head).unwrap() else {
                continue;
            };
            let asked = ldl_ik::Problem {
                goal: aim,
                ..p.clone()
            };
            let again = solver.forward_raw(&encode(task, &asked).unwrap()).unwrap();
            assert_eq!(&again[best.head * DOF..][..DOF], &theta, "{id:?}");
            let o = Outcome::of(task, arm, &theta, p);
            assert!(
                o.error_m < best.outcome.error_m || o.violations.none(),
                "{id:?}"
            );
            mended += usize::from(o.success(REACH_M));
        }
        report!(
            "re-aim {}: of {misses} best heads that miss by 1–10 cm, {mended} reach within 1 cm re-aimed",
            id.name()
        );
        (all_misses, all_mended) = (all_misses + misses, all_mended + mended);
        let hyps = vec![0.0; solver.model().meta.architecture.heads * DOF];
        let goal = task.sample_many(arm, 1, 12).remove(0).problem;
        assert!(reaim_head(&solver, &goal, &hyps, hyps.len()).is_err());
        assert!(reaim_head(&solver, &goal, &hyps[1..], 0).is_err());
    }
    assert!(
        all_misses >= 20 && 2 * all_mended > all_misses,
        "{all_mended} of {all_misses} mended"
    );
}

#[test]
fn bad_paths_are_typed_errors() {
    let solver = ours(TaskId::PJl4d);
    assert!(matches!(
        solve_path(&solver, &[], None),
        Err(Error::BadLength { .. })
    ));
    let one = problems(&solver, 1)[0].clone();
    let long = vec![one.clone(); MAX_WAYPOINTS + 1];
    assert!(matches!(
        solve_path(&solver, &long, None),
        Err(Error::BadLength { .. })
    ));
    assert!(solve_near(&solver, &one, &[f32::NAN, 0.0, 0.0], None).is_err());
}

#[cfg(target_arch = "wasm32")]
#[test]
fn the_js_path_api_is_the_core_path() {
    use ldl_ik::web::Solver as JsSolver;
    let id = TaskId::PJl4d;
    let file = MODELS
        .iter()
        .find(|m| m.path == "www/models/ours/p-jl-4d.safetensors")
        .unwrap();
    let js = JsSolver::from_bytes(
        &js_sys::Uint8Array::from(file.bytes).into(),
        &wasm_bindgen::JsValue::UNDEFINED,
    )
    .unwrap();
    let solver = ours(id);
    let path = problems(&solver, 3);
    let goals: Vec<f32> = path.iter().flat_map(|p| [p.goal.x, p.goal.y]).collect();
    let obstacles: Vec<f32> = path
        .iter()
        .flat_map(|p| {
            p.obstacles
                .iter()
                .flat_map(|o| [o.circle.center.x, o.circle.center.y, o.circle.radius])
        })
        .collect();
    for refine in [false, true] {
        let options = refine.then(RefineOptions::default);
        let core = solve_path(&solver, &path, options.as_ref()).unwrap();
        let p = js.solve_path(&goals, &obstacles, refine).unwrap();
        let theta: Vec<f32> = core.iter().flat_map(|s| s.solution.theta).collect();
        assert_eq!(p.theta(), theta);
        assert_eq!(
            p.change(),
            core.iter().map(|s| s.change).collect::<Vec<_>>()
        );
        assert_eq!(
            p.unavoidable(),
            core.iter()
                .map(|s| u8::from(s.unavoidable))
                .collect::<Vec<_>>()
        );
    }
    let near = js
        .solve_near(
            goals[2],
            goals[3],
            &obstacles[12..24],
            &core_theta(&solver, &path),
            false,
        )
        .unwrap();
    assert_eq!(near.theta().len(), DOF);
    let mut out = vec![0.0f32; js.into_length()];
    for (previous, refine) in [
        (vec![], false),
        (vec![], true),
        (near.theta(), false),
        (near.theta(), true),
    ] {
        js.solve_into(
            goals[2],
            goals[3],
            &obstacles[12..24],
            &previous,
            refine,
            &mut out,
        )
        .unwrap();
        let s = match (previous.is_empty(), refine) {
            (true, false) => js.solve(goals[2], goals[3], &obstacles[12..24]).unwrap(),
            (true, true) => js
                .solve_refined(goals[2], goals[3], &obstacles[12..24])
                .unwrap(),
            (false, r) => js
                .solve_near(goals[2], goals[3], &obstacles[12..24], &previous, r)
                .unwrap(),
        };
        assert_eq!(&out[..3], &s.theta()[..]);
        assert_eq!(&out[3..9], &s.points()[..]);
        assert_eq!(out[9], s.error());
        assert_eq!(out[10], f32::from(u8::from(s.feasible())));
        assert_eq!(out[11], s.head() as f32);
    }
    assert!(
        js.solve_into(1.0, 1.0, &[], &[], false, &mut out[..5])
            .is_err(),
        "a short output"
    );
    assert!(js.solve_path(&[], &[], false).is_err(), "an empty path");
    assert!(
        js.solve_path(&goals[..3], &[], false).is_err(),
        "an odd goal count"
    );
    assert!(
        js.solve_path(&goals, &obstacles[..5], false).is_err(),
        "obstacles not per waypoint"
    );
    assert!(js.solve_path(&[f32::NAN, 0.0], &[], false).is_err(), "NaN");
    let too_long = vec![1.0f32; 2 * (MAX_WAYPOINTS + 1)];
    assert!(js.solve_path(&too_long, &[], false).is_err(), "too long");
    assert!(
        js.solve_near(1.0, 1.0, &[], &[0.0, 0.0], false).is_err(),
        "a short pose"
    );
}

#[cfg(target_arch = "wasm32")]
fn core_theta(solver: &Solver, path: &[ldl_ik::Problem]) -> Vec<f32> {
    solver.solve(&path[0]).unwrap().theta.to_vec()
}
