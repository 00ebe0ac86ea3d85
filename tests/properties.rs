//! Property tests of the geometry, the penalties and the sampler (native: proptest).
#![cfg(not(target_arch = "wasm32"))]

use candle_core::{Device, Tensor};
use glam::Vec2;
use ldl_ik::{
    constraint_values, constraint_values_tensor, decode, encode, joint_limit_violation,
    obstacle_violation, Arm, Circle, Constraints, Outcome, Slopes, TaskId, DOF,
};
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

#[test]
fn every_sampled_instance_is_feasible_and_reached_by_its_angles() {
    let arm = Arm::default();
    for id in TaskId::ALL {
        let task = id.task();
        for inst in task.sample_many(&arm, 4000, 7) {
            let o = Outcome::of(&task, &arm, &inst.theta, &inst.problem);
            assert!(o.error_m < 1e-6, "{id}: angles do not reach the goal");
            assert!(o.violations.none(), "{id}: infeasible instance {inst:?}");
            assert!(inst.theta.iter().all(|t| t.abs() <= task.joint_range));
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
