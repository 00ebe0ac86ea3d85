//! The Panda read from its URDF (src/geometry/spatial/): its joints and limits, forward
//! kinematics against two independent implementations (Franka's published modified-DH table,
//! written here without the URDF, and pinocchio through the committed fixture
//! tests/fixtures/panda_fk.json, made by scripts/dev/panda_fk_check.py), the Jacobian against
//! finite differences, and the collision primitives and clearances.
//!
//! `cargo test --release --workspace --test spatial -- --nocapture` prints the largest errors.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glam::{DAffine3, DVec3};
use ldl_ik::geometry::spatial::{
    capsule_sphere_clearance, point_segment_distance, sphere_clearance, Capsule, Shape,
    SpatialChain, Sphere, PANDA_COLLISION_URDF, PANDA_URDF,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

/// The agreement the issue asks of FK: 1e-9 m (and 1e-9 for rotation-matrix entries).
const FK_TOL: f64 = 1e-9;

/// Franka's published joint limits (rad), lower then upper, from the robot's datasheet.
const LOWER: [f64; 7] = [
    -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973,
];
const UPPER: [f64; 7] = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973];

fn random_pose(chain: &SpatialChain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    (chain.lower().iter().zip(chain.upper()))
        .map(|(&lo, hi)| rng.random_range(lo..=hi))
        .collect()
}

type M4 = [[f64; 4]; 4];

fn mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// Craig's modified DH step: RotX(alpha) TransX(a) RotZ(theta) TransZ(d), as a 4x4 matrix.
fn mdh(a: f64, d: f64, alpha: f64, theta: f64) -> M4 {
    let (sa, ca) = alpha.sin_cos();
    let (st, ct) = theta.sin_cos();
    [
        [ct, -st, 0.0, a],
        [st * ca, ct * ca, -sa, -d * sa],
        [st * sa, ct * sa, ca, d * ca],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// The Panda's frames 1..=7, the flange (link8), the hand and the tcp, from Franka's
/// modified-DH table (a, d, alpha per joint), the hand's -45 degree turn about the flange's z
/// and the tcp's 0.1034 m along it: no URDF involved.
fn dh_frames(theta: &[f64]) -> Vec<M4> {
    use std::f64::consts::FRAC_PI_2 as H;
    let table = [
        (0.0, 0.333, 0.0),
        (0.0, 0.0, -H),
        (0.0, 0.316, H),
        (0.0825, 0.0, H),
        (-0.0825, 0.384, -H),
        (0.0, 0.0, H),
        (0.088, 0.0, H),
    ];
    let mut t: M4 = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let mut frames = Vec::new();
    for (&(a, d, alpha), &q) in table.iter().zip(theta) {
        t = mul(&t, &mdh(a, d, alpha, q));
        frames.push(t);
    }
    let flange = mul(&t, &mdh(0.0, 0.107, 0.0, 0.0));
    let hand = mul(&flange, &mdh(0.0, 0.0, 0.0, -std::f64::consts::FRAC_PI_4));
    let tcp = mul(&hand, &mdh(0.0, 0.1034, 0.0, 0.0));
    frames.extend([flange, hand, tcp]);
    frames
}

/// The largest differences in position (m) and in rotation-matrix entries between a pose and
/// a row-major 4x4 or (position, row-major 3x3 rotation).
fn pose_error(pose: &DAffine3, position: [f64; 3], rotation: [[f64; 3]; 3]) -> (f64, f64) {
    let dp = (pose.translation - DVec3::from_array(position))
        .abs()
        .max_element();
    let m = pose.matrix3;
    let cols = [m.x_axis, m.y_axis, m.z_axis];
    let mut dr = 0.0f64;
    for (i, row) in rotation.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            dr = dr.max((cols[j][i] - v).abs());
        }
    }
    (dp, dr)
}

fn chain_frames(chain: &SpatialChain, theta: &[f64]) -> Vec<(String, DAffine3)> {
    let poses = chain.link_poses(theta).unwrap();
    chain
        .links()
        .iter()
        .zip(poses)
        .map(|(l, p)| (l.name.clone(), p))
        .collect()
}

#[test]
fn the_panda_chain_has_its_seven_revolute_joints_with_the_urdf_limits() {
    let chain = SpatialChain::panda();
    assert_eq!(chain.robot(), "panda");
    assert_eq!(
        (chain.base(), chain.tip()),
        ("panda_link0", "panda_hand_tcp")
    );
    assert_eq!(chain.dof(), 7);
    let names: Vec<_> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    let expected: Vec<_> = (1..=7).map(|i| format!("panda_joint{i}")).collect();
    assert_eq!(names, expected);
    assert_eq!(chain.lower(), LOWER);
    assert_eq!(chain.upper(), UPPER);
    let links: Vec<_> = chain.links().iter().map(|l| l.name.as_str()).collect();
    let mut expected: Vec<_> = (0..=8).map(|i| format!("panda_link{i}")).collect();
    expected.extend(["panda_hand".into(), "panda_hand_tcp".into()]);
    assert_eq!(links, expected);
    // The fixed joints after joint 7 ride on its segment.
    assert!(chain.links()[8..].iter().all(|l| l.segment == 7));
}

/// The largest position (m) and rotation-entry differences between `chain`'s links from
/// panda_link1 on and the DH frames, over 500 random poses.
fn dh_disagreement(chain: &SpatialChain) -> (f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(38);
    let (mut max_dp, mut max_dr) = (0.0f64, 0.0f64);
    for _ in 0..500 {
        let theta = random_pose(chain, &mut rng);
        let ours = chain_frames(chain, &theta);
        let dh = dh_frames(&theta);
        // Our links from panda_link1 on are DH frames 1..=7, the flange, the hand, the tcp.
        assert_eq!(ours.len(), dh.len() + 1);
        for ((_, pose), m) in ours[1..].iter().zip(&dh) {
            let rotation = [0, 1, 2].map(|i| [m[i][0], m[i][1], m[i][2]]);
            let (dp, dr) = pose_error(pose, [m[0][3], m[1][3], m[2][3]], rotation);
            (max_dp, max_dr) = (max_dp.max(dp), max_dr.max(dr));
        }
        assert_eq!(chain.fk(&theta).unwrap(), ours[ours.len() - 1].1);
    }
    (max_dp, max_dr)
}

#[test]
fn fk_matches_the_published_modified_dh_table_to_1e_9_on_random_poses() {
    let (dp, dr) = dh_disagreement(&SpatialChain::panda());
    println!("modified DH, 500 poses x 10 frames: max |dp| {dp:.3e} m, max |dR| {dr:.3e}");
    assert!(dp <= FK_TOL && dr <= FK_TOL, "{dp} m, {dr}");
}

#[test]
fn the_dh_comparison_sees_a_10_nm_change_to_one_joint_origin() {
    // A negative control: joint 5's offset along y lengthened by 1e-8 m.
    let (from, to) = (r#"xyz="-0.0825 0.384 0""#, r#"xyz="-0.0825 0.38400001 0""#);
    assert!(PANDA_COLLISION_URDF.contains(from));
    let text = PANDA_COLLISION_URDF.replacen(from, to, 1);
    let chain = SpatialChain::from_urdf(&text, "panda_link0", "panda_hand_tcp").unwrap();
    let (dp, _) = dh_disagreement(&chain);
    assert!(dp > FK_TOL && dp < 2e-8, "{dp}");
}

#[derive(Deserialize)]
struct Fixture {
    pinocchio: String,
    lower: Vec<f64>,
    upper: Vec<f64>,
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    theta: Vec<f64>,
    frames: std::collections::BTreeMap<String, Frame>,
    tcp_jacobian: Vec<Vec<f64>>,
}

#[derive(Deserialize)]
struct Frame {
    position: [f64; 3],
    rotation: [f64; 9],
}

#[test]
fn fk_and_jacobian_match_pinocchio_to_1e_9_on_the_committed_poses() {
    let fixture: Fixture =
        serde_json::from_str(include_str!("fixtures/panda_fk.json")).expect("fixture parses");
    let chain = SpatialChain::panda();
    assert_eq!(
        (fixture.lower, fixture.upper),
        (chain.lower(), chain.upper())
    );
    assert!(fixture.cases.len() >= 32);
    let (mut max_dp, mut max_dr, mut max_dj, mut compared) = (0.0f64, 0.0f64, 0.0f64, 0);
    for case in &fixture.cases {
        let ours = chain_frames(&chain, &case.theta);
        assert_eq!(case.frames.len(), 10);
        for (name, frame) in &case.frames {
            let (_, pose) = ours
                .iter()
                .find(|(n, _)| n == name)
                .expect("frame on chain");
            let r = frame.rotation;
            let rotation = [[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]];
            let (dp, dr) = pose_error(pose, frame.position, rotation);
            assert!(
                dp <= FK_TOL && dr <= FK_TOL,
                "{name} at {:?}: {dp} m, {dr}",
                case.theta
            );
            (max_dp, max_dr, compared) = (max_dp.max(dp), max_dr.max(dr), compared + 1);
        }
        for (i, column) in chain.jacobian(&case.theta).unwrap().iter().enumerate() {
            for (row, &value) in case.tcp_jacobian.iter().zip(column.to_array().iter()) {
                let dj = (row[i] - value).abs();
                assert!(
                    dj <= FK_TOL,
                    "jacobian column {i} at {:?}: {dj}",
                    case.theta
                );
                max_dj = max_dj.max(dj);
            }
        }
    }
    println!(
        "pinocchio {}: {compared} frames, max |dp| {max_dp:.3e} m, max |dR| {max_dr:.3e}, \
         max |dJ| {max_dj:.3e} m/rad",
        fixture.pinocchio
    );
}

#[test]
fn the_mesh_urdf_and_the_collision_urdf_have_the_same_kinematics() {
    let meshes =
        SpatialChain::kinematics_from_urdf(PANDA_URDF, "panda_link0", "panda_hand_tcp").unwrap();
    let spheres = SpatialChain::panda();
    assert_eq!(meshes.joints(), spheres.joints());
    assert_eq!(meshes.links(), spheres.links());
    assert!(meshes.shapes().is_empty());
}

#[test]
fn the_jacobian_matches_central_differences() {
    let chain = SpatialChain::panda();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let h = 1e-6;
    let mut worst = 0.0f64;
    for _ in 0..100 {
        let theta = random_pose(&chain, &mut rng);
        let jacobian = chain.jacobian(&theta).unwrap();
        assert_eq!(jacobian.len(), 7);
        for (i, column) in jacobian.iter().enumerate() {
            let (mut plus, mut minus) = (theta.clone(), theta.clone());
            plus[i] += h;
            minus[i] -= h;
            let fd = (chain.tip_position(&plus).unwrap() - chain.tip_position(&minus).unwrap())
                / (2.0 * h);
            let err = (fd - *column).length();
            assert!(err < 1e-8, "column {i} at {theta:?}: {err}");
            worst = worst.max(err);
        }
    }
    println!("jacobian vs central differences (h = 1e-6): max error {worst:.3e} m/rad");
}

#[test]
fn every_collision_element_of_the_urdf_is_a_primitive_on_the_chain() {
    let chain = SpatialChain::panda();
    let elements = PANDA_COLLISION_URDF.matches("<collision>").count();
    assert_eq!(chain.shapes().len(), elements);
    let links: std::collections::BTreeSet<_> =
        chain.shapes().iter().map(|s| s.link.as_str()).collect();
    assert!(links.contains("panda_leftfinger") && links.contains("panda_rightfinger"));
    assert_eq!(
        chain
            .shapes()
            .iter()
            .filter(|s| matches!(s.shape, Shape::Capsule(_)))
            .count(),
        PANDA_COLLISION_URDF.matches("<cylinder").count()
    );
}

#[test]
fn collision_primitives_are_placed_where_the_urdf_puts_them() {
    let chain = SpatialChain::panda();
    // At the zero pose (joints 4 and 6 at their nearest limits), link1's cylinder (origin
    // z -0.1915 in link1, length 0.283, radius 0.09) spans z 0 to 0.283 above the base.
    let theta = [0.0, 0.0, 0.0, -0.0698, 0.0, 0.0, 0.0];
    let placed = chain.collision_shapes(&theta).unwrap();
    let index = chain
        .shapes()
        .iter()
        .position(|s| s.link == "panda_link1")
        .unwrap();
    let Shape::Capsule(c) = placed[index] else {
        panic!("link1's first element is a cylinder")
    };
    let (lo, hi) = (c.a.z.min(c.b.z), c.a.z.max(c.b.z));
    assert!(lo.abs() < 1e-12 && (hi - 0.283).abs() < 1e-12, "{c:?}");
    assert!(c.a.truncate().length() < 1e-12 && c.b.truncate().length() < 1e-12);
    assert_eq!(c.radius, 0.09);
    // Every primitive moves with its segment: the placed shape is the segment pose applied.
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let theta = random_pose(&chain, &mut rng);
    let segments = chain.segment_poses(&theta).unwrap();
    for (local, world) in chain
        .shapes()
        .iter()
        .zip(chain.collision_shapes(&theta).unwrap())
    {
        assert_eq!(local.shape.transformed(&segments[local.segment]), world);
    }
}

#[test]
fn clearances_are_signed_distances_between_surfaces() {
    let a = Sphere::new(DVec3::ZERO, 0.1);
    assert!(
        (sphere_clearance(&a, &Sphere::new(DVec3::new(0.0, 0.5, 0.0), 0.2)) - 0.2).abs() < 1e-15
    );
    assert!(
        (sphere_clearance(&a, &Sphere::new(DVec3::new(0.05, 0.0, 0.0), 0.1)) + 0.15).abs() < 1e-15
    );
    let capsule = Capsule {
        a: DVec3::ZERO,
        b: DVec3::new(1.0, 0.0, 0.0),
        radius: 0.1,
    };
    // Beside the core, beyond each end, and inside.
    let cases = [
        (DVec3::new(0.5, 0.3, 0.0), 0.3 - 0.2),
        (DVec3::new(1.4, 0.0, 0.3), 0.5 - 0.2),
        (DVec3::new(-0.3, 0.4, 0.0), 0.5 - 0.2),
        (DVec3::new(0.5, 0.0, 0.05), 0.05 - 0.2),
    ];
    for (center, expected) in cases {
        let got = capsule_sphere_clearance(&capsule, &Sphere::new(center, 0.1));
        assert!(
            (got - expected).abs() < 1e-12,
            "{center}: {got} != {expected}"
        );
        assert_eq!(
            Shape::Capsule(capsule).clearance_to(&Sphere::new(center, 0.1)),
            got
        );
    }
    // A capsule of zero length is a sphere.
    let p = DVec3::new(0.3, -0.2, 0.1);
    assert_eq!(
        point_segment_distance(p, DVec3::ONE, DVec3::ONE),
        p.distance(DVec3::ONE)
    );
}

#[test]
fn the_arm_clearance_is_negative_inside_and_positive_far_away() {
    let chain = SpatialChain::panda();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20 {
        let theta = random_pose(&chain, &mut rng);
        let link4 = chain.link_poses(&theta).unwrap()[4].translation;
        // link4's cylinder (radius 0.09) has its core through link4's origin.
        let inside = chain.clearance(&theta, &[Sphere::new(link4, 0.1)]).unwrap();
        assert!((inside + 0.19).abs() < 1e-12, "{inside}");
        let far = chain
            .clearance(&theta, &[Sphere::new(DVec3::new(10.0, 0.0, 0.0), 0.1)])
            .unwrap();
        assert!(far > 10.0 - 1.5 && far < 10.0, "{far}");
    }
    assert_eq!(chain.clearance(&[0.0; 7], &[]).unwrap(), f64::INFINITY);
}

#[test]
fn a_wrong_number_of_angles_is_an_error() {
    let chain = SpatialChain::panda();
    for theta in [&[0.0; 6][..], &[0.0; 8][..], &[][..]] {
        assert!(matches!(
            chain.fk(theta),
            Err(ldl_ik::Error::BadLength { .. })
        ));
        assert!(chain.jacobian(theta).is_err() && chain.collision_shapes(theta).is_err());
    }
    assert!(chain.within_limits(&LOWER).unwrap() && chain.within_limits(&UPPER).unwrap());
    assert!(!chain.within_limits(&[0.0; 7]).unwrap());
}
