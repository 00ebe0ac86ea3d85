//! Property tests of the geometry, the penalties and the sampler (native: proptest).
#![cfg(not(target_arch = "wasm32"))]

use candle_core::Var;
use candle_core::{Device, Tensor};
use glam::Vec2;
use ldl_ik::geometry::{
    closest_fraction, link_segments, segment_clearance, segment_distance, segment_distance_tensor,
    DOF,
};
use ldl_ik::task::{
    constraint_values, constraint_values_tensor, decode, joint_limit_violation, obstacle_violation,
    score_of, selection_score, Slopes,
};
use ldl_ik::{encode, Arm, Circle, CollisionModel, Constraints, Outcome, TaskId};
use proptest::prelude::*;

fn angle() -> impl Strategy<Value = f32> {
    -10.0f32..10.0
}

fn theta() -> impl Strategy<Value = [f32; DOF]> {
    [angle(), angle(), angle()]
}

fn arm() -> impl Strategy<Value = Arm> {
    [0.1f32..2.0, 0.1f32..2.0, 0.1f32..2.0].prop_map(Arm::new)
}

fn point2() -> impl Strategy<Value = Vec2> {
    (-4.0f32..4.0, -4.0f32..4.0).prop_map(|(x, y)| Vec2::new(x, y))
}

fn slopes() -> impl Strategy<Value = Slopes> {
    (1e-4f32..2.0, 1e-4f32..2.0).prop_map(|(satisfied, violated)| Slopes {
        satisfied,
        violated,
    })
}

proptest! {
    #[test]
    fn reach_never_exceeds_summed_link_lengths(arm in arm(), theta in theta()) {
        let reach = arm.reach();
        for p in arm.joint_positions(&theta) {
            prop_assert!(p.length() <= reach * (1.0 + 1e-5));
        }
    }

    #[test]
    fn rotating_the_base_rotates_every_point(arm in arm(), theta in theta(), turn in angle()) {
        let turned = [theta[0] + turn, theta[1], theta[2]];
        let rot = Vec2::from_angle(turn);
        for (p, q) in arm.joint_positions(&theta).iter().zip(arm.joint_positions(&turned)) {
            prop_assert!((rot.rotate(*p) - q).length() < 1e-4);
        }
    }

    #[test]
    fn tensor_kinematics_equals_scalar(arm in arm(), thetas in prop::collection::vec(theta(), 1..16)) {
        let flat: Vec<f32> = thetas.iter().flatten().copied().collect();
        let t = Tensor::from_vec(flat, (thetas.len(), DOF), &Device::Cpu).unwrap();
        let (x, y) = arm.joint_positions_tensor(&t).unwrap();
        let (x, y) = (x.to_vec2::<f32>().unwrap(), y.to_vec2::<f32>().unwrap());
        for (i, th) in thetas.iter().enumerate() {
            for (j, p) in arm.joint_positions(th).iter().enumerate() {
                prop_assert!((x[i][j] - p.x).abs() < 1e-5 && (y[i][j] - p.y).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn joint_penalty_sign_matches_its_constraint(t in angle(), max in 0.1f32..3.0, s in slopes()) {
        let g = s.apply(joint_limit_violation(t, max));
        if t.abs() > max { prop_assert!(g > 0.0) }
        else if t.abs() < max { prop_assert!(g < 0.0) }
        else { prop_assert_eq!(g, 0.0) }
    }

    #[test]
    fn obstacle_penalty_sign_matches_its_constraint(p in point2(), c in point2(), r in 0.05f32..2.0, s in slopes()) {
        let circle = Circle::try_new(c, r).unwrap();
        let g = s.apply(obstacle_violation(p, &circle));
        let d = (p - c).length();
        if d < r { prop_assert!(g > 0.0) }
        else if d > r { prop_assert!(g < 0.0) }
        else { prop_assert_eq!(g, 0.0) }
    }

    #[test]
    fn penalty_is_zero_on_the_boundary(c in point2(), r in 0.05f32..2.0, dir in angle(), s in slopes()) {
        // A point placed on the circle up to rounding: |g| is within rounding of zero.
        let circle = Circle::try_new(c, r).unwrap();
        let p = c + r * Vec2::from_angle(dir);
        prop_assert!(s.apply(obstacle_violation(p, &circle)).abs() < 1e-5 * s.violated.max(1.0));
        prop_assert_eq!(s.apply(joint_limit_violation(r, r)), 0.0);
        prop_assert_eq!(s.apply(joint_limit_violation(-r, r)), 0.0);
    }

    #[test]
    fn tensor_constraints_equal_scalar(seed in 0u64..1000, thetas in prop::collection::vec(theta(), 4)) {
        for id in TaskId::ALL {
            let task = id.task();
            let arm = Arm::default();
            let instances = task.sample_many(&arm, thetas.len(), seed);
            let n = instances.len();
            let k = task.obstacle_count();
            let flat: Vec<f32> = thetas.iter().flatten().copied().collect();
            let goals: Vec<f32> = instances.iter().flat_map(|i| i.problem.goal.to_array()).collect();
            let obs: Vec<f32> = instances.iter().flat_map(|i| i.problem.obstacles.iter()
                .flat_map(|o| [o.circle.center.x, o.circle.center.y, o.circle.radius])).collect();
            let dev = Device::Cpu;
            let g = constraint_values_tensor(
                &task, &arm,
                &Tensor::from_vec(flat, (n, DOF), &dev).unwrap(),
                &Tensor::from_vec(goals, (n, 2), &dev).unwrap(),
                &Tensor::from_vec(obs, (n, k, 3), &dev).unwrap(),
                task.joint_slopes, task.obstacle_slopes,
            ).unwrap().to_vec2::<f32>().unwrap();
            for (i, inst) in instances.iter().enumerate() {
                let s = constraint_values(&task, &arm, &thetas[i], &inst.problem, task.joint_slopes, task.obstacle_slopes);
                prop_assert_eq!(s.len(), Constraints::of(&task).len());
                for (a, b) in s.iter().zip(&g[i]) {
                    prop_assert!((a - b).abs() < 1e-4 * (1.0 + a.abs()), "{id}: {a} vs {b}");
                }
            }
        }
    }
}

/// The slopes under which constraint values are the raw violation amounts.
const RAW: Slopes = Slopes {
    satisfied: 1.0,
    violated: 1.0,
};

proptest! {
    #[test]
    fn segment_distance_equals_a_dense_sampling_of_the_segment(a in point2(), b in point2(), p in point2()) {
        const SAMPLES: usize = 4000;
        let sampled = (0..=SAMPLES)
            .map(|k| (a + (k as f32 / SAMPLES as f32) * (b - a) - p).length())
            .fold(f32::INFINITY, f32::min);
        let d = segment_distance(a, b, p);
        // The true minimum lies within half a sample spacing of a sample.
        let slack = 0.5 * (b - a).length() / SAMPLES as f32 + 1e-4;
        prop_assert!(d <= sampled + 1e-4, "{d} > sampled {sampled}");
        prop_assert!(d >= sampled - slack, "{d} < sampled {sampled} - {slack}");
    }

    #[test]
    fn tensor_segment_distance_equals_scalar(segs in prop::collection::vec((point2(), point2(), point2()), 1..32)) {
        let col = |f: &dyn Fn(&(Vec2, Vec2, Vec2)) -> f32| {
            Tensor::from_vec(segs.iter().map(f).collect::<Vec<_>>(), segs.len(), &Device::Cpu).unwrap()
        };
        let d = segment_distance_tensor(
            (&col(&|s| s.0.x), &col(&|s| s.0.y)),
            (&col(&|s| s.1.x), &col(&|s| s.1.y)),
            (&col(&|s| s.2.x), &col(&|s| s.2.y)),
        ).unwrap().to_vec1::<f32>().unwrap();
        for (s, d) in segs.iter().zip(d) {
            let e = segment_distance(s.0, s.1, s.2);
            prop_assert!((d - e).abs() < 1e-4 * (1.0 + e), "{d} vs {e} for {s:?}");
        }
    }

    #[test]
    fn segment_distance_gradient_matches_finite_differences(a in point2(), b in point2(), p in point2()) {
        // Away from the kinks (the segment's ends, distance 0, a degenerate segment).
        let t = (p - a).dot(b - a) / (b - a).length_squared().max(1e-12);
        prop_assume!((b - a).length() > 0.1 && (t - 0.0).abs() > 0.02 && (t - 1.0).abs() > 0.02);
        prop_assume!(segment_distance(a, b, p) > 0.05);
        let vals = [a.x, a.y, b.x, b.y, p.x, p.y];
        let vars: Vec<Var> = vals.iter().map(|&v| Var::new(&[v], &Device::Cpu).unwrap()).collect();
        let d = segment_distance_tensor(
            (vars[0].as_tensor(), vars[1].as_tensor()),
            (vars[2].as_tensor(), vars[3].as_tensor()),
            (vars[4].as_tensor(), vars[5].as_tensor()),
        ).unwrap();
        let grads = d.sum_all().unwrap().backward().unwrap();
        let at = |v: [f32; 6]| f64::from(segment_distance(
            Vec2::new(v[0], v[1]), Vec2::new(v[2], v[3]), Vec2::new(v[4], v[5])));
        for (k, var) in vars.iter().enumerate() {
            let g = grads.get(var).unwrap().to_vec1::<f32>().unwrap()[0];
            let h = 1e-3f32;
            let (mut up, mut down) = (vals, vals);
            up[k] += h;
            down[k] -= h;
            let fd = (at(up) - at(down)) / (2.0 * f64::from(h));
            prop_assert!((f64::from(g) - fd).abs() < 2e-2, "d/dx{k}: {g} vs {fd}");
        }
    }

    #[test]
    fn segment_clearance_is_zero_on_the_boundary(a in point2(), b in point2(), t in 0.0f32..1.0,
                                                 r in 0.05f32..1.0, link in 0.0f32..0.2, side in prop::bool::ANY, cap in 0.0f32..1.0) {
        prop_assume!((b - a).length() > 0.05);
        let dir = (b - a).normalize();
        let normal = if side { dir.perp() } else { -dir.perp() };
        // A circle touching the capsule's flank, then one touching its round end beyond b.
        let flank = Circle::try_new(a + t * (b - a) + (r + link) * normal, r).unwrap();
        prop_assert!(segment_clearance(a, b, link, &flank).abs() < 1e-5 * (1.0 + a.length() + b.length()));
        let out = Vec2::from_angle((cap - 0.5) * std::f32::consts::PI).rotate(dir);
        let end = Circle::try_new(b + (r + link) * out, r).unwrap();
        prop_assert!(segment_clearance(a, b, link, &end).abs() < 1e-5 * (1.0 + a.length() + b.length()));
        // Just inside overlaps, just outside does not.
        let inside = Circle::try_new(flank.center - 1e-3 * normal, r).unwrap();
        prop_assert!(segment_clearance(a, b, link, &inside) < 0.0);
        let outside = Circle::try_new(flank.center + 1e-3 * normal, r).unwrap();
        prop_assert!(segment_clearance(a, b, link, &outside) > 0.0);
        prop_assert!((0.0..=1.0).contains(&closest_fraction(a, b, flank.center)));
    }

    #[test]
    fn whole_arm_constraints_gradient_matches_finite_differences(seed in 0u64..1000, theta in theta()) {
        let arm = Arm::default();
        for id in TaskId::ARM {
            let task = id.task();
            let inst = &task.sample_many(&arm, 1, seed)[0];
            let obs: Vec<f32> = inst.problem.obstacles.iter()
                .flat_map(|o| [o.circle.center.x, o.circle.center.y, o.circle.radius]).collect();
            let dev = Device::Cpu;
            let var = Var::from_vec(theta.to_vec(), (1, DOF), &dev).unwrap();
            let goal = Tensor::from_vec(inst.problem.goal.to_array().to_vec(), (1, 2), &dev).unwrap();
            let obs = Tensor::from_vec(obs, (1, task.obstacle_count(), 3), &dev).unwrap();
            let g = constraint_values_tensor(&task, &arm, var.as_tensor(), &goal, &obs, RAW, RAW).unwrap();
            let c = Constraints::of(&task).len();
            let first = 1 + DOF;
            // Each link's clearance: skip constraints near a kink of the segment distance.
            let points = arm.joint_positions(&theta);
            let links = link_segments(&points);
            for (k, circle) in task.circles(&inst.problem).enumerate() {
                for (j, &(a, b)) in links.iter().enumerate() {
                    let t = closest_fraction(a, b, circle.center);
                    if !(0.02..0.98).contains(&t) || segment_distance(a, b, circle.center) < 0.05 {
                        continue;
                    }
                    let col = first + DOF * k + j;
                    let grads = g.narrow(1, col, 1).unwrap().sum_all().unwrap().backward().unwrap();
                    let grad = grads.get(&var).unwrap().flatten_all().unwrap().to_vec1::<f32>().unwrap();
                    for q in 0..DOF {
                        let h = 1e-3f32;
                        let (mut up, mut down) = (theta, theta);
                        up[q] += h;
                        down[q] -= h;
                        let v = |th: &[f32; DOF]| f64::from(constraint_values(&task, &arm, th, &inst.problem, RAW, RAW)[col]);
                        let fd = (v(&up) - v(&down)) / (2.0 * f64::from(h));
                        prop_assert!((f64::from(grad[q]) - fd).abs() < 2e-2, "{id} c{col}/{c} dθ{q}: {} vs {fd}", grad[q]);
                    }
                }
            }
        }
    }
}

#[test]
fn whole_arm_tasks_check_links_and_paper_tasks_points() {
    // A straight arm along x through a circle at (0.5, 0.3) of radius 0.35: p1, p2 and the
    // end effector are outside, link 1 crosses it.
    let arm = Arm::default();
    let circle = Circle::try_new(Vec2::new(0.5, 0.3), 0.35).unwrap();
    let theta = [0.0; DOF];
    let points = arm.joint_positions(&theta);
    assert!(CollisionModel::Joints
        .clearances(&points, 0.0, &circle)
        .iter()
        .all(|&c| c > 0.0));
    let arm_c = CollisionModel::Arm.clearances(&points, 0.0, &circle);
    assert!(
        arm_c[0] < 0.0 && arm_c[1] > 0.0 && arm_c[2] > 0.0,
        "{arm_c:?}"
    );
    for (id, crosses) in [(TaskId::PJl4d, false), (TaskId::PJl4dArm, true)] {
        let task = id.task();
        let problem = task.problem(points[2], &[circle]).unwrap();
        let o = Outcome::of(&task, &arm, &theta, &problem);
        assert_eq!(o.violations.any_collision(), crosses, "{id}");
        assert_eq!(o.violations.link_collision, [true, false, false], "{id}");
        assert_eq!(o.violations.point_collision, [false; DOF], "{id}");
    }
    // A thick link reaches a circle a thin one misses.
    let near = Circle::try_new(Vec2::new(1.5, 0.2), 0.15).unwrap();
    assert!(CollisionModel::Arm.clearances(&points, 0.0, &near)[1] > 0.0);
    assert!(CollisionModel::Arm.clearances(&points, 0.1, &near)[1] < 0.0);
}

#[test]
fn the_shelf_is_non_convex_and_closed_between_its_circles() {
    let task = TaskId::PJlShelfArm.task();
    assert!(task.scene.len() >= 10 && task.static_obstacles.is_empty() && task.dynamic.is_none());
    assert_eq!(task.collision, CollisionModel::Arm);
    assert!(task.link_radius > 0.0);
    // Non-convex: the midpoint of two shelf points (one per side wall) lies in the open middle.
    let inside = |p: Vec2| task.scene.iter().any(|c| c.contains(p));
    let (top, bottom) = (Vec2::new(1.5, 0.6), Vec2::new(1.5, -0.6));
    assert!(inside(top) && inside(bottom) && !inside(0.5 * (top + bottom)));
    // No gap between neighbouring circles a zero-thickness link could pass through.
    for w in task.scene.windows(2) {
        let gap = (w[1].center - w[0].center).length();
        if gap < 0.5 {
            assert!(gap < w[0].radius + w[1].radius, "{w:?}");
        }
    }
    // The scene is not in the encoding: goal and limits only.
    let problem = task.problem(Vec2::new(1.5, 0.0), &[]).unwrap();
    let row = encode(&task, &problem).unwrap();
    assert!(row[4..].iter().all(|&v| v == 0.0));
}

#[test]
fn every_sampled_instance_is_feasible_and_reached_by_its_angles() {
    let arm = Arm::default();
    for id in TaskId::ALL {
        let task = id.task();
        for inst in task.sample_many(&arm, 4000, 7) {
            let o = Outcome::of(&task, &arm, &inst.theta, &inst.problem);
            assert!(o.error_m < 1e-6, "{id}: angles do not reach the goal");
            assert!(o.violations.none(), "{id}: infeasible instance {inst:?}");
            if task.collision == CollisionModel::Arm {
                // Every link of the drawn pose clears every circle, the scene included.
                assert!(!o.violations.any_link_collision(), "{id}: {inst:?}");
                let points = arm.joint_positions(&inst.theta);
                for circle in task.circles(&inst.problem) {
                    for (a, b) in link_segments(&points) {
                        assert!(segment_clearance(a, b, task.link_radius, circle) >= 0.0);
                    }
                }
            }
            assert!(inst.theta.iter().all(|t| t.abs() <= task.joint_range()));
            assert_eq!(inst.problem.obstacles.len(), task.obstacle_count());
            assert!(inst
                .problem
                .obstacles
                .iter()
                .all(|o| !o.circle.contains(Vec2::ZERO)));
        }
    }
}

#[test]
fn sampler_is_deterministic_per_seed_and_seeds_differ() {
    let arm = Arm::default();
    let task = TaskId::PJl4d.task();
    assert_eq!(task.sample_many(&arm, 50, 3), task.sample_many(&arm, 50, 3));
    assert_ne!(task.sample_many(&arm, 50, 3), task.sample_many(&arm, 50, 4));
}

#[test]
fn encoding_round_trips_and_marks_static_and_dynamic() {
    let arm = Arm::default();
    for id in TaskId::ALL {
        let task = id.task();
        for inst in task.sample_many(&arm, 20, 1) {
            let row = encode(&task, &inst.problem).unwrap();
            assert_eq!(decode(&row).unwrap(), inst.problem);
            assert_eq!(row[3], task.limit_input);
            for (slot, o) in row[4..].chunks(4).zip(&inst.problem.obstacles) {
                assert_eq!(slot[3], if o.dynamic { 0.0 } else { -1.0 });
            }
        }
    }
}

#[test]
fn paper_arch_has_the_papers_parameter_count() {
    assert_eq!(ldl_ik::Architecture::PAPER.parameters(), 73_103);
    assert_eq!(ldl_ik::Architecture::COMPACT.parameters(), 931);
}

/// The score and the outcome as they were before the bounding-circle prefilter: every part
/// against every circle.
fn unfiltered(
    task: &ldl_ik::Task,
    arm: &Arm,
    theta: &[f32; DOF],
    problem: &ldl_ik::Problem,
) -> (f32, [bool; DOF], [bool; DOF]) {
    let points = arm.joint_positions(theta);
    let joints = task
        .joint_limit()
        .into_iter()
        .flat_map(|max| theta.iter().map(move |&t| joint_limit_violation(t, max)));
    let mut violations: Vec<f32> = joints.collect();
    let (mut point_hit, mut link_hit) = ([false; DOF], [false; DOF]);
    for circle in task.circles(problem) {
        let by = |model: CollisionModel| model.clearances(&points, task.link_radius, circle);
        violations.extend(by(task.collision).map(|c| -c));
        for j in 0..DOF {
            point_hit[j] |= by(CollisionModel::Joints)[j] < 0.0;
            link_hit[j] |= by(CollisionModel::Arm)[j] < 0.0;
        }
    }
    let error_m = (points[DOF - 1] - problem.goal).length();
    (score_of(error_m, violations), point_hit, link_hit)
}

#[test]
fn the_bounding_circle_prefilter_changes_no_score_and_no_outcome() {
    let arm = Arm::default();
    let check = |task: &ldl_ik::Task, theta: &[f32; DOF], problem: &ldl_ik::Problem| {
        let (score, points, links) = unfiltered(task, &arm, theta, problem);
        let o = Outcome::of(task, &arm, theta, problem);
        assert_eq!(
            selection_score(task, &arm, theta, problem).to_bits(),
            score.to_bits(),
            "{}: {theta:?}",
            task.id
        );
        assert_eq!(
            o.violations.point_collision, points,
            "{}: {theta:?}",
            task.id
        );
        assert_eq!(o.violations.link_collision, links, "{}: {theta:?}", task.id);
    };
    // A grid of poses over the whole joint range on sampled problems of every task (the
    // shelf's runs are skipped, entered and crossed).
    let grid = 12;
    let step = std::f32::consts::TAU / grid as f32;
    for id in TaskId::ALL {
        let task = id.task();
        for inst in task.sample_many(&arm, 6, 11) {
            for i in 0..grid * grid * grid {
                let theta = [i % grid, i / grid % grid, i / grid / grid]
                    .map(|k| -std::f32::consts::PI + step * k as f32);
                check(&task, &theta, &inst.problem);
            }
        }
    }
    // Circles whose rim sits within ±2 mm of a link's capsule or of a joint point: where a
    // loose skip would drop a touch the full check sees.
    let mut seed = 0u32;
    let mut next = || {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (seed >> 8) as f32 / (1u32 << 24) as f32
    };
    for id in [TaskId::PJl4d, TaskId::PJl4dArm] {
        let task = id.task().with_link_radius(0.03).unwrap();
        for _ in 0..4000 {
            let theta: [f32; DOF] = std::array::from_fn(|_| (next() - 0.5) * 4.0);
            let points = arm.joint_positions(&theta);
            let (a, b) = link_segments(&points)[(next() * 2.999) as usize];
            let along = a + next() * (b - a);
            let normal = (b - a).perp().normalize_or(Vec2::Y);
            let radius = 0.05 + 0.3 * next();
            let gap = (next() - 0.5) * 4e-3;
            let reach = if next() < 0.5 { task.link_radius } else { 0.0 };
            let circle = Circle::try_new(along + normal * (radius + reach + gap), radius).unwrap();
            let problem = task.problem(points[DOF - 1], &[circle]).unwrap();
            check(&task, &theta, &problem);
            // The same circle as the first of a scene's run of three, its neighbours farther
            // out: the run's bound must not skip it.
            let out = normal * (radius + 0.1 + 0.2 * next());
            let run = [
                circle.center,
                circle.center + out,
                circle.center + 2.0 * out,
            ]
            .map(|c| Circle::try_new(c, radius).unwrap());
            let scene = ldl_ik::Task {
                scene: ldl_ik::task::Scene::new(run.to_vec()),
                ..task.clone()
            };
            let problem = scene.problem(points[DOF - 1], &[]).unwrap();
            check(&scene, &theta, &problem);
        }
    }
}
