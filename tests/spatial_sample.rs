//! Instances drawn for the Panda (src/geometry/spatial/sample.rs) and its description: poses
//! within the limits, goals at their tip, spheres by the rule and clear of the pose.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use ldl_ik::geometry::spatial::{SpatialChain, SphereRule, PANDA_SPHERES};
use ldl_ik::Error;

#[test]
fn drawn_instances_follow_the_rule_and_are_feasible() {
    let chain = SpatialChain::panda();
    let instances = chain.sample_many(200, Some(&PANDA_SPHERES), 1).unwrap();
    assert_eq!(instances.len(), 200);
    for instance in &instances {
        assert!(chain.within_limits(&instance.theta).unwrap());
        assert_eq!(instance.goal, chain.tip_position(&instance.theta).unwrap());
        assert_eq!(instance.obstacles.len(), 4);
        for s in &instance.obstacles {
            let c = s.center;
            assert_eq!(s.radius, 0.1);
            assert!(
                c.x.abs() <= 0.8 && c.y.abs() <= 0.8 && (0.0..=1.2).contains(&c.z),
                "{c}"
            );
            assert!(c.truncate().length() >= 0.25, "{c}");
        }
        assert!(
            chain
                .clearance(&instance.theta, &instance.obstacles)
                .unwrap()
                > 0.0
        );
    }
    // The same seed draws the same instances; another seed, others.
    assert_eq!(
        chain.sample_many(200, Some(&PANDA_SPHERES), 1).unwrap(),
        instances
    );
    assert_ne!(
        chain.sample_many(200, Some(&PANDA_SPHERES), 2).unwrap(),
        instances
    );
}

#[test]
fn joint_angles_are_uniform_within_the_limits() {
    let chain = SpatialChain::panda();
    let instances = chain.sample_many(4000, None, 5).unwrap();
    assert!(instances.iter().all(|i| i.obstacles.is_empty()));
    for (j, joint) in chain.joints().iter().enumerate() {
        let range = joint.upper - joint.lower;
        let angles: Vec<f64> = instances.iter().map(|i| i.theta[j]).collect();
        let mean = angles.iter().sum::<f64>() / angles.len() as f64;
        // The mean's standard error is range / sqrt(12 * 4000), under 0.005 range.
        assert!(
            (mean - (joint.lower + joint.upper) / 2.0).abs() < 0.03 * range,
            "{j}: {mean}"
        );
        // Each quarter of the range holds about a quarter of the angles.
        for q in 0..4 {
            let lo = joint.lower + range * q as f64 / 4.0;
            let share = angles
                .iter()
                .filter(|&&a| a >= lo && a < lo + range / 4.0)
                .count();
            assert!(
                (800..1200).contains(&share),
                "joint {j} quarter {q}: {share}"
            );
        }
    }
}

#[test]
fn a_rule_that_cannot_be_drawn_from_is_an_error() {
    let chain = SpatialChain::panda();
    let reversed = SphereRule {
        x: [0.8, -0.8],
        ..PANDA_SPHERES
    };
    let nan = SphereRule {
        radius: f64::NAN,
        ..PANDA_SPHERES
    };
    // Every centre is within 1.2 m of the axis: none is 10 m from it.
    let unplaceable = SphereRule {
        min_axis_distance: 10.0,
        ..PANDA_SPHERES
    };
    for rule in [reversed, nan, unplaceable] {
        let result = chain.sample_many(1, Some(&rule), 0);
        assert!(
            matches!(result, Err(Error::BadSetting { .. })),
            "{rule:?}: {result:?}"
        );
    }
}

#[test]
fn the_description_lists_the_joints_limits_and_frames() {
    let chain = SpatialChain::panda();
    let d = chain.describe();
    assert_eq!(
        (d.robot.as_str(), d.base.as_str(), d.tip.as_str()),
        ("panda", "panda_link0", "panda_hand_tcp")
    );
    assert_eq!(d.joints.len(), 7);
    for (j, joint) in d.joints.iter().zip(chain.joints()) {
        assert_eq!(
            (&j.name, j.lower, j.upper),
            (&joint.name, joint.lower, joint.upper)
        );
        assert_eq!(j.axis, [0.0, 0.0, 1.0]);
        let q = glam::DQuat::from_array(j.origin_quat);
        let back = glam::DAffine3::from_rotation_translation(q, j.origin_xyz.into());
        assert!(back.abs_diff_eq(joint.origin, 1e-12), "{}", j.name);
    }
    assert_eq!(d.links.len(), chain.links().len());
    assert_eq!(d.collision_primitives, chain.shapes().len());
    let json = serde_json::to_value(&d).unwrap();
    assert_eq!(json["joints"][3]["name"], "panda_joint4");
    assert_eq!(json["joints"][3]["upper"], -0.0698);
    assert_eq!(json["links"][10]["name"], "panda_hand_tcp");
}
