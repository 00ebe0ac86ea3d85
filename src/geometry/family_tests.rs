//! The family's unit tests: closures exact on every free pair of 3-, 5- and 7-link chains,
//! the special poses as its points, folds as its other elbow, walks that stay on it.

use std::f32::consts::PI;

use glam::Vec2;

use super::{at_limits, Family, Fold, LIMIT_BAND_RAD};
use crate::geometry::arm::{joint_change, wrap_angle};
use crate::geometry::{Arm, Circle, DOF};

#[test]
fn a_joint_held_at_an_angle_leaves_two_poses_that_reach_the_goal() {
    let arm = Arm::new([1.0, 0.8, 0.6]);
    let mut found = 0;
    for i in 0..200 {
        let goal = 2.3 * Vec2::from_angle(i as f32 * 0.37) * ((i % 10) as f32 / 10.0 + 0.05);
        for joint in 0..DOF {
            for angle in [-2.0f32, -0.4, 0.9, 2.0] {
                let poses = arm.with_joint_at(joint, angle, goal);
                for pose in poses.into_iter().flatten() {
                    assert!(
                        (pose[joint] - angle).abs() < 1e-6,
                        "{joint} {angle}: {pose:?}"
                    );
                    let miss = (arm.end_effector(&pose) - goal).length();
                    assert!(
                        miss < 1e-4,
                        "{joint} {angle} {goal}: {pose:?} misses by {miss}"
                    );
                    assert!(pose.iter().all(|a| (-PI..=PI).contains(a)));
                    found += 1;
                }
                if let Some([a, b]) = poses {
                    assert!(a != b, "two bends, two poses");
                }
            }
        }
    }
    assert!(found > 2000, "most goals are in reach: {found} poses");
    // Beyond the reach of the links left free: none.
    assert_eq!(arm.with_joint_at(0, 0.0, Vec2::new(-3.0, 0.0)), None);
    assert_eq!(arm.with_joint_at(3, 0.0, Vec2::new(1.0, 0.0)), None);
}

#[test]
fn a_pose_put_at_a_limit_is_re_closed_on_its_goal() {
    let arm = Arm::new([1.0, 0.8, 0.6]);
    let max = 2.0;
    let mut reclosed = 0;
    for i in 0..300 {
        // A pose with joint `j` a little inside (or past) its limit; its own hand is the goal,
        // moved by up to 3 cm as a network's miss would be.
        let j = i % DOF;
        let mut pose = [
            0.7 * (i as f32 * 0.61).sin(),
            -1.1 * (i as f32 * 0.23).cos(),
            0.4,
        ];
        pose[j] =
            (max - LIMIT_BAND_RAD * ((i % 7) as f32 / 7.0 - 0.3)).copysign((i as f32 * 1.3).sin());
        let goal = arm.end_effector(&pose) + 0.03 * Vec2::from_angle(i as f32);
        let out = arm
            .family()
            .at_limits_on(&pose, max, goal)
            .expect("a joint is near its limit");
        assert_eq!(out[j], max.copysign(pose[j]), "{pose:?} -> {out:?}");
        let miss = (arm.end_effector(&out) - goal).length();
        if arm.with_joint_at(j, out[j], goal).is_some() {
            assert!(miss < 1e-4, "{pose:?} -> {out:?} misses {goal} by {miss}");
            assert!(
                joint_change(&out, &pose) < 0.5,
                "{pose:?} -> {out:?}: the nearer bend"
            );
            reclosed += 1;
        } else {
            assert_eq!(
                Some(out),
                at_limits(&pose, max),
                "beyond reach: only put at the limit"
            );
        }
    }
    assert!(reclosed > 250, "most are in reach: {reclosed}");
    // Two joints at a limit leave one free: no re-closing; none near one: None.
    let two = [1.99, -2.01, 0.3];
    let goal = arm.end_effector(&two);
    assert_eq!(
        arm.family().at_limits_on(&two, max, goal),
        at_limits(&two, max)
    );
    assert_eq!(arm.family().at_limits_on(&[0.1, 0.2, 0.3], max, goal), None);
}

#[test]
fn a_first_joint_in_an_obstacle_is_turned_out_the_least_way() {
    let arm = Arm::new([1.0, 0.8, 0.6]);
    let (clear, mut turned) = (0.001, 0);
    for i in 0..300 {
        let x = i as f32;
        let pose = [
            wrap_angle(2.9 * (0.37 * x).sin()),
            -1.2 * (0.53 * x).cos(),
            0.5 * (0.71 * x).sin(),
        ];
        let p1 = arm.joint_positions(&pose)[0];
        // A circle round p1 (the joint inside it), its centre off p1 by up to 0.2 m.
        let centre = p1 + 0.2 * (x * 0.13).sin() * Vec2::from_angle(x * 0.77);
        let circle = Circle::try_new(centre, 0.1 + 0.25 * ((i % 5) as f32 / 5.0)).unwrap();
        if !circle.contains(p1) {
            continue;
        }
        let goal = arm.end_effector(&pose);
        let Some(out) = arm.family().turned_clear(&pose, &circle, clear, goal) else {
            continue;
        };
        let q1 = arm.joint_positions(&out)[0];
        assert!(circle.clearance(q1) > clear - 1e-4, "{pose:?} -> {out:?}");
        assert!(
            (arm.end_effector(&out) - goal).length() < 1e-4,
            "{pose:?} -> {out:?}"
        );
        // The least turn: every base angle on the way from the pose's leaves p1 inside.
        let turn = wrap_angle(out[0] - pose[0]);
        for s in 1..20 {
            let a = pose[0] + turn * s as f32 / 20.0;
            let on_the_way = arm.lengths[0] * Vec2::from_angle(a);
            assert!(
                circle.clearance(on_the_way) < clear,
                "{pose:?}: {a} is out already"
            );
        }
        // and the same turn the other way is not yet out: that end of the arc is farther.
        let back = arm.lengths[0] * Vec2::from_angle(pose[0] - turn);
        assert!(
            circle.clearance(back) < clear + 1e-4,
            "{pose:?} -> {out:?}: the farther end"
        );
        turned += 1;
    }
    assert!(turned > 100, "most goals stay in reach: {turned}");
    // A circle that covers all of p1's circle leaves no way out.
    let all = Circle::try_new(Vec2::ZERO, 1.5).unwrap();
    let pose = [0.3, 0.2, 0.1];
    assert_eq!(
        arm.family()
            .turned_clear(&pose, &all, clear, arm.end_effector(&pose)),
        None
    );
}

#[test]
fn a_fold_keeps_the_end_effector_bends_the_other_way_and_undoes_itself() {
    let arm = Arm::new([1.0, 0.8, 0.6]);
    for i in 0..500 {
        let x = i as f32;
        let theta = [
            wrap_angle(2.9 * (0.37 * x).sin()),
            wrap_angle(3.1 * (0.53 * x + 1.0).sin()),
            wrap_angle(3.1 * (0.71 * x + 2.0).sin()),
        ];
        let points = arm.joint_positions(&theta);
        for fold in Fold::BOTH {
            let (folded, at) = fold.apply(&theta, &points);
            let fk = arm.joint_positions(&folded);
            for (a, b) in fk.iter().zip(&at) {
                assert!(
                    (*a - *b).length() < 1e-4,
                    "{fold:?} {theta:?}: {fk:?} vs {at:?}"
                );
            }
            assert!(
                (fk[2] - points[2]).length() < 1e-4,
                "{fold:?}: the end effector moved"
            );
            assert!(folded.iter().all(|a| (-PI..=PI).contains(a)));
            // The bend between the two folded links changes sign; the pose is another one
            // (unless those links are straight), and folding again gives it back.
            let bend = if fold == Fold::Inner { 1 } else { 2 };
            let sum = wrap_angle(folded[bend] + theta[bend]).abs();
            assert!(sum < 1e-4, "{fold:?}: {folded:?}");
            let (back, _) = fold.apply(&folded, &at);
            for (a, b) in back.iter().zip(&theta) {
                let d = wrap_angle(a - b).abs();
                assert!(d < 1e-3, "{fold:?} {theta:?}: back to {back:?}");
            }
        }
    }
    // Where the line's two ends meet (p2 on the base, the end effector on p1: equal links
    // folded back), the fold is across the x axis, and the points still match the angles.
    let arm = Arm::new([1.0, 1.0, 1.0]);
    for (fold, theta) in [(Fold::Inner, [0.7, PI, 0.4]), (Fold::Outer, [0.7, 0.4, PI])] {
        let (folded, at) = fold.apply(&theta, &arm.joint_positions(&theta));
        let fk = arm.joint_positions(&folded);
        for (a, b) in fk.iter().zip(&at) {
            assert!((*a - *b).length() < 1e-4, "{fold:?}: {fk:?} vs {at:?}");
        }
    }
}

/// Pseudo-random angles in [-π, π) from a counter: no RNG needed for a geometric check.
fn angles<const N: usize>(i: usize) -> [f32; N] {
    std::array::from_fn(|k| wrap_angle(2.9 * ((i * N + k) as f32 * 0.7371).sin() * 1.3))
}

#[test]
fn every_free_pair_of_a_long_chain_closes_exactly_on_the_goal() {
    fn check<const N: usize>(lengths: [f32; N]) -> usize {
        let family = Family::new(&lengths);
        let mut found = 0;
        for i in 0..200 {
            let theta: [f32; N] = angles(i);
            let goal = family.end_effector(&angles::<N>(i + 1000));
            for a in 0..N {
                for b in a + 1..N {
                    let Some(both) = family.closures(&theta, [a, b], goal) else {
                        continue;
                    };
                    for pose in both {
                        for k in (0..N).filter(|&k| k != a && k != b) {
                            assert!(wrap_angle(pose[k] - theta[k]).abs() < 1e-6);
                        }
                        let miss = (family.end_effector(&pose) - goal).length();
                        assert!(miss < 2e-4, "{a},{b}: {pose:?} misses by {miss}");
                        assert!(pose.iter().all(|x| (-PI..=PI).contains(x)));
                        found += 1;
                    }
                }
            }
        }
        found
    }
    assert!(check([0.6; 5]) > 1000);
    assert!(check([3.0 / 7.0; 7]) > 2000);
    // Not an ordered pair, or the wrong number of joints: none.
    let family = Family::new(&[1.0; 3]);
    assert_eq!(family.closures(&[0.0; 3], [2, 1], Vec2::X), None);
    assert_eq!(family.closures(&[0.0; 4], [2, 3], Vec2::X), None);
}

#[test]
fn the_three_link_arm_is_one_family_and_its_folds_are_its_other_elbow() {
    let arm = Arm::new([1.0, 0.8, 0.6]);
    for i in 0..300 {
        let theta: [f32; 3] = angles(i);
        let points = arm.joint_positions(&theta);
        // Projecting a pose onto the family of its own goal gives the pose back.
        let back = arm.family().project(&theta, [1, 2], points[2]).unwrap();
        assert!(joint_change(&back, &theta) < 1e-3, "{theta:?} -> {back:?}");
        // The outer fold is the other elbow of the last two links.
        let (folded, _) = Fold::Outer.apply(&theta, &points);
        let both = arm.family().closures(&theta, [1, 2], points[2]).unwrap();
        let other = both
            .iter()
            .map(|p| joint_change(p, &folded))
            .fold(9.0, f32::min);
        assert!(other < 1e-3, "{theta:?}: {folded:?} not in {both:?}");
    }
}

#[test]
fn a_walk_along_the_family_keeps_the_hand_on_the_goal_and_stops_where_it_must() {
    let lengths = [3.0 / 7.0; 7];
    let family = Family::new(&lengths);
    let mut walked = 0;
    for i in 0..100 {
        // A pose, its own hand as the goal, and another pose of that goal's family: the
        // held joints turned by up to 0.4 rad each, the last two re-closed.
        let from: [f32; 7] = angles(i);
        let goal = family.end_effector(&from);
        let turn: [f32; 7] = angles(i + 500);
        let mut to = from;
        for k in 0..5 {
            to[k] += 0.13 * turn[k];
        }
        let Some(to) = family.project(&to, [5, 6], goal) else {
            continue;
        };
        let small = |a: &[f32; 7], b: &[f32; 7]| joint_change(a, b) < 0.5;
        let Some(walk) = family.walk(&from, &to, [5, 6], goal, 50, small) else {
            continue;
        };
        let mut last = from;
        for pose in &walk {
            assert!((family.end_effector(pose) - goal).length() < 2e-4);
            assert!(joint_change(&last, pose) < 0.5, "{last:?} -> {pose:?}");
            last = *pose;
        }
        for k in 0..5 {
            assert!(
                wrap_angle(last[k] - to[k]).abs() < 1e-4,
                "ends on to's held angles"
            );
        }
        walked += 1;
    }
    assert!(walked > 30, "most walks stay in reach: {walked}");
    // A check that refuses a step stops the walk there.
    let from = [0.1; 7];
    let goal = family.end_effector(&from);
    let mut to = from;
    to[0] += 0.3;
    let mut seen = 0;
    let stopped = family.walk(&from, &to, [5, 6], goal, 10, |_, _| {
        seen += 1;
        seen < 4
    });
    assert_eq!((stopped, seen), (None, 4));
}
