//! Bad robot files: each a tampered copy of the vendored Panda URDF (or a call naming links it
//! lacks) that must come back as a typed error naming the element at fault, never a panic and
//! never a chain. Each tampering asserts that the text it replaces is there, so no case tests
//! the unchanged file by accident.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use ldl_ik::geometry::spatial::{
    SpatialChain, MAX_URDF_BYTES, MAX_URDF_DEPTH, PANDA_BASE, PANDA_COLLISION_URDF, PANDA_TIP,
    PANDA_URDF,
};
use ldl_ik::Error;

/// The vendored collision URDF with the first `from` replaced by `to`.
fn tampered(from: &str, to: &str) -> String {
    assert!(
        PANDA_COLLISION_URDF.contains(from),
        "tampering target {from:?} absent"
    );
    PANDA_COLLISION_URDF.replacen(from, to, 1)
}

/// The element and reason of the `Error::Urdf` that reading the Panda chain from `text` gives.
fn fault(text: &str, base: &str, tip: &str) -> (String, String) {
    match SpatialChain::from_urdf(text, base, tip) {
        Err(Error::Urdf { element, reason }) => (element, reason),
        Err(other) => panic!("expected Error::Urdf, got {other:?}"),
        Ok(_) => panic!("a bad URDF read as a chain"),
    }
}

fn panda_fault(text: &str) -> (String, String) {
    fault(text, PANDA_BASE, PANDA_TIP)
}

fn assert_fault(text: &str, element: &str, reason_has: &str) {
    let (el, reason) = panda_fault(text);
    assert_eq!(el, element, "reason: {reason}");
    assert!(
        reason.contains(reason_has),
        "{el}: {reason:?} lacks {reason_has:?}"
    );
}

#[test]
fn the_untampered_file_reads() {
    assert_eq!(
        SpatialChain::from_urdf(PANDA_COLLISION_URDF, PANDA_BASE, PANDA_TIP)
            .unwrap()
            .dof(),
        7
    );
}

#[test]
fn malformed_xml_is_refused() {
    let half = &PANDA_COLLISION_URDF[..PANDA_COLLISION_URDF.len() / 2];
    for text in [
        half,
        "",
        "<<<>>>",
        "not xml at all",
        "<robot name=\"x\"><link name=\"a\"></robot>",
    ] {
        let (element, reason) = panda_fault(text);
        assert_eq!(element, "robot", "{text:?}: {reason}");
        assert!(reason.contains("not a readable URDF"), "{reason}");
    }
}

#[test]
fn a_missing_base_or_tip_link_is_named() {
    let (el, reason) = fault(PANDA_COLLISION_URDF, "panda_link_nope", PANDA_TIP);
    assert_eq!(
        (el.as_str(), reason.as_str()),
        ("link \"panda_link_nope\"", "is not defined in the URDF")
    );
    let (el, _) = fault(PANDA_COLLISION_URDF, PANDA_BASE, "tcp_nope");
    assert_eq!(el, "link \"tcp_nope\"");
}

#[test]
fn a_tip_not_below_the_base_is_refused() {
    // Upside down, and a sibling branch (a finger is not below the tcp).
    let (el, reason) = fault(PANDA_COLLISION_URDF, "panda_link3", "panda_link1");
    assert_eq!(el, "link \"panda_link1\"");
    assert!(
        reason.contains("not below the base link \"panda_link3\""),
        "{reason}"
    );
    let (el, _) = fault(PANDA_COLLISION_URDF, PANDA_TIP, "panda_leftfinger");
    assert_eq!(el, "link \"panda_leftfinger\"");
}

#[test]
fn an_empty_chain_is_refused() {
    for (base, tip) in [(PANDA_BASE, PANDA_BASE), ("panda_link7", PANDA_TIP)] {
        let (el, reason) = fault(PANDA_COLLISION_URDF, base, tip);
        assert_eq!(el, format!("chain {base:?} -> {tip:?}"));
        assert!(reason.contains("no revolute joint"), "{reason}");
    }
}

#[test]
fn a_chain_joint_that_is_not_revolute_is_named() {
    for kind in ["prismatic", "continuous", "floating", "planar"] {
        let text = tampered(
            r#"<joint name="panda_joint4" type="revolute">"#,
            &format!(r#"<joint name="panda_joint4" type="{kind}">"#),
        );
        assert_fault(&text, "joint \"panda_joint4\"", "must be revolute or fixed");
    }
    // Off the chain, a floating joint cannot hold a link still either.
    let text = tampered(
        r#"<joint name="panda_finger_joint1" type="prismatic">"#,
        r#"<joint name="panda_finger_joint1" type="floating">"#,
    );
    assert_fault(
        &text,
        "joint \"panda_finger_joint1\"",
        "only fixed, revolute and prismatic",
    );
    // An unknown type is not a URDF.
    let text = tampered(
        r#"name="panda_joint2" type="revolute""#,
        r#"name="panda_joint2" type="ball""#,
    );
    assert_eq!(panda_fault(&text).0, "robot");
}

#[test]
fn non_finite_or_empty_limits_are_refused() {
    let limits = r#"lower="-3.0718" upper="-0.0698""#;
    for bad in [
        r#"lower="nan" upper="-0.0698""#,
        r#"lower="-3.0718" upper="inf""#,
        r#"lower="-inf" upper="-0.0698""#,
    ] {
        assert_fault(
            &tampered(limits, bad),
            "joint \"panda_joint4\"",
            "limits must be finite",
        );
    }
    for bad in [
        r#"lower="-0.0698" upper="-3.0718""#,
        r#"lower="-1" upper="-1""#,
    ] {
        assert_fault(
            &tampered(limits, bad),
            "joint \"panda_joint4\"",
            "lower < upper",
        );
    }
    // A revolute joint without a <limit> has no range.
    let text = tampered(
        r#"<limit effort="87.0" lower="-3.0718" upper="-0.0698" velocity="2.175"/>"#,
        "",
    );
    assert_eq!(panda_fault(&text).0, "joint \"panda_joint4\"");
}

#[test]
fn non_finite_origins_and_zero_axes_are_refused() {
    let text = tampered(r#"xyz="0 0 0.333""#, r#"xyz="0 0 nan""#);
    assert_fault(&text, "joint \"panda_joint1\"", "non-finite origin");
    let text = tampered(
        r#"rpy="1.5707963267948966 0 0" xyz="0 -0.316 0""#,
        r#"rpy="inf 0 0" xyz="0 -0.316 0""#,
    );
    assert_fault(&text, "joint \"panda_joint3\"", "non-finite origin");
    let text = tampered(
        r#"<origin xyz="0 0 0.06"/>"#,
        r#"<origin xyz="0 nan 0.06"/>"#,
    );
    assert_fault(
        &text,
        "link \"panda_link2\" collision 1",
        "non-finite origin",
    );
    let text = tampered(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 0"/>"#);
    assert_fault(
        &text,
        "joint \"panda_joint1\"",
        "axis must be finite and non-zero",
    );
    let text = tampered(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 nan 1"/>"#);
    assert_fault(
        &text,
        "joint \"panda_joint1\"",
        "axis must be finite and non-zero",
    );
}

#[test]
fn loops_and_links_with_two_parents_are_refused() {
    // panda_joint1 hung from link3: link1 -> link2 -> link3 -> link1, each with one parent.
    let text = tampered(
        r#"<parent link="panda_link0"/>
        <child link="panda_link1"/>"#,
        r#"<parent link="panda_link3"/>
        <child link="panda_link1"/>"#,
    );
    assert_fault(&text, "link \"panda_link3\"", "loop");
    // A second joint into link2.
    let extra = r#"<joint name="extra" type="fixed"><parent link="panda_link0"/><child link="panda_link2"/></joint></robot>"#;
    let text = tampered("</robot>", extra);
    assert_fault(&text, "link \"panda_link2\"", "child of two joints");
    // A joint from a link to itself.
    let extra = r#"<joint name="self" type="fixed"><parent link="panda_hand"/><child link="panda_hand"/></joint></robot>"#;
    assert_fault(
        &tampered("</robot>", extra),
        "joint \"self\"",
        "joins a link to itself",
    );
}

#[test]
fn duplicate_and_dangling_names_are_refused() {
    let text = tampered("</robot>", r#"<link name="panda_link3"/></robot>"#);
    assert_fault(&text, "link \"panda_link3\"", "defined twice");
    let text = tampered(
        r#"<joint name="panda_joint8" type="fixed">"#,
        r#"<joint name="panda_joint7" type="fixed">"#,
    );
    assert_fault(&text, "joint \"panda_joint7\"", "defined twice");
    let text = tampered(
        r#"<child link="panda_link8"/>"#,
        r#"<child link="panda_link99"/>"#,
    );
    assert_fault(
        &text,
        "joint \"panda_joint8\"",
        "\"panda_link99\", which is not defined",
    );
}

#[test]
fn unsupported_or_degenerate_collision_shapes_are_named() {
    // The mesh URDF: its collision geometry is meshes (its kinematics read, tests/spatial.rs).
    let (el, reason) = fault(PANDA_URDF, PANDA_BASE, PANDA_TIP);
    assert_eq!(el, "link \"panda_link0\" collision 0");
    assert!(reason.contains("is a mesh"), "{reason}");
    let text = tampered(r#"<sphere radius="0.09"/>"#, r#"<box size="0.1 0.1 0.1"/>"#);
    assert_fault(&text, "link \"panda_link0\" collision 1", "is a box");
    for bad in [
        r#"<sphere radius="-0.09"/>"#,
        r#"<sphere radius="0"/>"#,
        r#"<sphere radius="nan"/>"#,
    ] {
        let text = tampered(r#"<sphere radius="0.09"/>"#, bad);
        assert_fault(
            &text,
            "link \"panda_link0\" collision 1",
            "must be finite and positive",
        );
    }
    let text = tampered(
        r#"<cylinder length="0.283" radius="0.09"/>"#,
        r#"<cylinder length="inf" radius="0.09"/>"#,
    );
    assert_fault(
        &text,
        "link \"panda_link1\" collision 0",
        "length must be finite and positive",
    );
    // The kinematics alone do not read the shapes.
    assert!(SpatialChain::kinematics_from_urdf(&text, PANDA_BASE, PANDA_TIP).is_ok());
}

#[test]
fn an_oversized_file_is_refused_before_it_is_parsed() {
    let huge = format!("{PANDA_COLLISION_URDF}{}", " ".repeat(MAX_URDF_BYTES));
    match SpatialChain::from_urdf(&huge, PANDA_BASE, PANDA_TIP) {
        Err(Error::TooLarge { limit, found, .. }) => {
            assert_eq!((limit, found), (MAX_URDF_BYTES, huge.len()))
        }
        other => panic!("expected TooLarge, got {other:?}"),
    }
}

#[test]
fn deeply_nested_xml_is_refused_before_it_is_parsed() {
    // Links inside links: urdf-rs's recursion overflowed the stack at 150,000 levels.
    for depth in [MAX_URDF_DEPTH, 150_000] {
        let text = format!(
            "<robot name=\"deep\">{}{}</robot>",
            "<link name=\"a\">".repeat(depth),
            "</link>".repeat(depth)
        );
        assert!(text.len() < MAX_URDF_BYTES);
        match SpatialChain::from_urdf(&text, PANDA_BASE, PANDA_TIP) {
            Err(Error::TooLarge { limit, found, .. }) => {
                assert_eq!((limit, found), (MAX_URDF_DEPTH, depth + 1))
            }
            other => panic!("expected TooLarge, got {other:?}"),
        }
    }
    // Below the cap the parser reads it, and finds no Panda in it.
    let shallow = r#"<robot name="x"><link name="a"></link></robot>"#;
    assert_eq!(panda_fault(shallow).0, "link \"panda_link0\"");
}
