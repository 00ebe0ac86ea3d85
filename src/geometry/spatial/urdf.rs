//! Reading a URDF into a [`SpatialChain`], checking everything the chain relies on.
//!
//! The XML is parsed by `urdf-rs`; this file turns its tree into a chain and refuses, with
//! [`Error::Urdf`] naming the element at fault, whatever would make the chain wrong: duplicate
//! or dangling names, a link with two parents or a loop, a base or tip that is missing or not
//! above/below the other, a chain joint that is neither revolute nor fixed, non-finite numbers,
//! limits with `lower >= upper`, a zero axis, and collision shapes other than spheres, cylinders
//! and capsules. Texts over [`MAX_URDF_BYTES`] or nesting deeper than [`MAX_URDF_DEPTH`] are
//! refused before parsing. Nothing in it panics on any input.

use std::collections::{HashMap, HashSet, VecDeque};

use glam::{DAffine3, DQuat, DVec3};
use urdf_rs::{Geometry, Joint, JointType, Link, Pose};

use super::chain::{LinkFrame, SpatialChain, SpatialJoint};
use super::nesting::max_depth;
use super::shape::{Capsule, LinkShape, Shape, Sphere};
use crate::error::{Error, Result};

/// The largest URDF text read (bytes); a larger one is refused before it is parsed.
pub const MAX_URDF_BYTES: usize = 4 << 20;

/// The deepest element nesting read (a URDF needs 5: robot, link, collision, geometry, shape);
/// a deeper text is refused before it is parsed.
pub const MAX_URDF_DEPTH: usize = 32;

impl SpatialChain {
    /// The chain from link `base` to link `tip` of the URDF `text`, with the collision
    /// primitives of every link the chain carries (the chain's links and the links hanging off
    /// them, whose joints are held at their rest position: 0 clamped into their limits).
    /// Fixed joints are folded into the next revolute joint's origin. Errors with
    /// [`Error::Urdf`] on anything it cannot represent exactly, never panics.
    pub fn from_urdf(text: &str, base: &str, tip: &str) -> Result<SpatialChain> {
        read(text, base, tip, true)
    }

    /// The same chain without collision primitives: the `<collision>` elements are not read
    /// (for URDFs whose collision geometry is meshes).
    pub fn kinematics_from_urdf(text: &str, base: &str, tip: &str) -> Result<SpatialChain> {
        read(text, base, tip, false)
    }
}

fn fault(element: impl Into<String>, reason: impl Into<String>) -> Error {
    Error::Urdf {
        element: element.into(),
        reason: reason.into(),
    }
}

fn link_el(name: &str) -> String {
    format!("link {name:?}")
}

fn joint_el(name: &str) -> String {
    format!("joint {name:?}")
}

/// The URDF's links and joints by name, checked to form a forest (each link one parent).
struct Tree<'a> {
    links: HashMap<&'a str, &'a Link>,
    parent: HashMap<&'a str, &'a Joint>,
    children: HashMap<&'a str, Vec<&'a Joint>>,
}

fn read(text: &str, base: &str, tip: &str, collision: bool) -> Result<SpatialChain> {
    if text.len() > MAX_URDF_BYTES {
        return Err(Error::TooLarge {
            what: "URDF text (bytes)",
            limit: MAX_URDF_BYTES,
            found: text.len(),
        });
    }
    let depth = max_depth(text);
    if depth > MAX_URDF_DEPTH {
        return Err(Error::TooLarge {
            what: "URDF element nesting depth",
            limit: MAX_URDF_DEPTH,
            found: depth,
        });
    }
    let robot = urdf_rs::read_from_string(text)
        .map_err(|e| fault("robot", format!("not a readable URDF: {e}")))?;
    let tree = Tree::new(&robot.links, &robot.joints)?;
    for name in [base, tip] {
        if !tree.links.contains_key(name) {
            return Err(fault(link_el(name), "is not defined in the URDF"));
        }
    }
    let path = tree.path(base, tip)?;

    let mut joints = Vec::new();
    let mut links = vec![LinkFrame {
        name: base.to_owned(),
        segment: 0,
        offset: DAffine3::IDENTITY,
    }];
    // The pose of the current link in the frame of the last segment.
    let mut offset = DAffine3::IDENTITY;
    for joint in &path {
        let origin = offset * pose(&joint.origin, &joint_el(&joint.name))?;
        match joint.joint_type {
            JointType::Fixed => offset = origin,
            JointType::Revolute => {
                let (lower, upper) = limits(joint)?;
                joints.push(SpatialJoint {
                    name: joint.name.clone(),
                    axis: axis(joint)?,
                    lower,
                    upper,
                    origin,
                });
                offset = DAffine3::IDENTITY;
            }
            ref other => {
                return Err(fault(
                    joint_el(&joint.name),
                    format!(
                        "is {other:?} on the chain from {base:?} to {tip:?}; \
                         a chain joint must be revolute or fixed"
                    ),
                ))
            }
        }
        links.push(LinkFrame {
            name: joint.child.link.clone(),
            segment: joints.len(),
            offset,
        });
    }
    if joints.is_empty() {
        return Err(fault(
            format!("chain {base:?} -> {tip:?}"),
            "has no revolute joint (an empty chain)",
        ));
    }
    let shapes = if collision {
        tree.shapes(&links)?
    } else {
        Vec::new()
    };
    Ok(SpatialChain::new(robot.name.clone(), joints, links, shapes))
}

impl<'a> Tree<'a> {
    fn new(links: &'a [Link], joints: &'a [Joint]) -> Result<Tree<'a>> {
        let mut by_name = HashMap::new();
        for link in links {
            if by_name.insert(link.name.as_str(), link).is_some() {
                return Err(fault(link_el(&link.name), "is defined twice"));
            }
        }
        let mut names = HashSet::new();
        let mut parent: HashMap<&str, &Joint> = HashMap::new();
        let mut children: HashMap<&str, Vec<&Joint>> = HashMap::new();
        for joint in joints {
            let el = joint_el(&joint.name);
            if !names.insert(joint.name.as_str()) {
                return Err(fault(el, "is defined twice"));
            }
            for end in [&joint.parent.link, &joint.child.link] {
                if !by_name.contains_key(end.as_str()) {
                    return Err(fault(
                        el,
                        format!("names link {end:?}, which is not defined"),
                    ));
                }
            }
            if joint.parent.link == joint.child.link {
                return Err(fault(el, "joins a link to itself (a loop)"));
            }
            if let Some(first) = parent.insert(joint.child.link.as_str(), joint) {
                return Err(fault(
                    link_el(&joint.child.link),
                    format!(
                        "is the child of two joints ({:?} and {:?}): the links form a loop, \
                         not a tree",
                        first.name, joint.name
                    ),
                ));
            }
            children
                .entry(joint.parent.link.as_str())
                .or_default()
                .push(joint);
        }
        Ok(Tree {
            links: by_name,
            parent,
            children,
        })
    }

    /// The joints from `base` down to `tip`, in that order.
    fn path(&self, base: &str, tip: &str) -> Result<Vec<&'a Joint>> {
        let mut path = Vec::new();
        let mut seen = HashSet::new();
        let mut link = tip;
        while link != base {
            if !seen.insert(link) {
                return Err(fault(link_el(link), "lies on a loop of joints"));
            }
            let Some(&joint) = self.parent.get(link) else {
                return Err(fault(
                    link_el(tip),
                    format!("is not below the base link {base:?}"),
                ));
            };
            path.push(joint);
            link = joint.parent.link.as_str();
        }
        path.reverse();
        Ok(path)
    }

    /// The collision primitives of the chain's links and of every link hanging off them.
    fn shapes(&self, chain: &[LinkFrame]) -> Result<Vec<LinkShape>> {
        let on_chain: HashSet<&str> = chain.iter().map(|l| l.name.as_str()).collect();
        let mut queue: VecDeque<(&str, usize, DAffine3)> = chain
            .iter()
            .map(|l| (l.name.as_str(), l.segment, l.offset))
            .collect();
        let mut placed = HashSet::new();
        let mut shapes = Vec::new();
        while let Some((name, segment, offset)) = queue.pop_front() {
            if !placed.insert(name) {
                continue;
            }
            let link = self.links[name];
            for (index, element) in link.collision.iter().enumerate() {
                let el = format!("link {name:?} collision {index}");
                let local = offset * pose(&element.origin, &el)?;
                shapes.push(LinkShape {
                    link: name.to_owned(),
                    segment,
                    shape: primitive(&element.geometry, &el)?.transformed(&local),
                });
            }
            for &joint in self.children.get(name).into_iter().flatten() {
                let child = joint.child.link.as_str();
                if !on_chain.contains(child) {
                    let el = joint_el(&joint.name);
                    let at_rest = offset * pose(&joint.origin, &el)? * rest(joint)?;
                    queue.push_back((child, segment, at_rest));
                }
            }
        }
        Ok(shapes)
    }
}

/// A joint off the chain held still: fixed, or revolute/prismatic at 0 clamped to its limits.
fn rest(joint: &Joint) -> Result<DAffine3> {
    let el = joint_el(&joint.name);
    match joint.joint_type {
        JointType::Fixed => Ok(DAffine3::IDENTITY),
        JointType::Revolute | JointType::Prismatic => {
            let (lower, upper) = limits(joint)?;
            let q = 0.0f64.clamp(lower, upper);
            let axis = axis(joint)?;
            Ok(if joint.joint_type == JointType::Revolute {
                DAffine3::from_axis_angle(axis, q)
            } else {
                DAffine3::from_translation(axis * q)
            })
        }
        ref other => Err(fault(
            el,
            format!("is {other:?}; only fixed, revolute and prismatic joints can carry links"),
        )),
    }
}

/// A URDF `<origin>` as a pose: translation `xyz`, then the fixed-axis roll, pitch, yaw
/// (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
fn pose(origin: &Pose, element: &str) -> Result<DAffine3> {
    let [x, y, z] = origin.xyz.0;
    let [roll, pitch, yaw] = origin.rpy.0;
    if ![x, y, z, roll, pitch, yaw].iter().all(|v| v.is_finite()) {
        return Err(fault(
            element,
            format!(
                "has a non-finite origin (xyz {:?}, rpy {:?})",
                origin.xyz.0, origin.rpy.0
            ),
        ));
    }
    let rotation =
        DQuat::from_rotation_z(yaw) * DQuat::from_rotation_y(pitch) * DQuat::from_rotation_x(roll);
    Ok(DAffine3::from_rotation_translation(
        rotation,
        DVec3::new(x, y, z),
    ))
}

fn limits(joint: &Joint) -> Result<(f64, f64)> {
    let (lower, upper) = (joint.limit.lower, joint.limit.upper);
    if !(lower.is_finite() && upper.is_finite()) {
        return Err(fault(
            joint_el(&joint.name),
            format!("limits must be finite, found lower {lower}, upper {upper}"),
        ));
    }
    if lower >= upper {
        return Err(fault(
            joint_el(&joint.name),
            format!("limits must have lower < upper, found lower {lower}, upper {upper}"),
        ));
    }
    Ok((lower, upper))
}

fn axis(joint: &Joint) -> Result<DVec3> {
    let axis = DVec3::from_array(joint.axis.xyz.0);
    let length = axis.length();
    if !length.is_finite() || length < 1e-12 {
        return Err(fault(
            joint_el(&joint.name),
            format!(
                "axis must be finite and non-zero, found {:?}",
                joint.axis.xyz.0
            ),
        ));
    }
    Ok(axis / length)
}

/// A `<geometry>` as a primitive in its own frame: cylinders and capsules along their z axis.
fn primitive(geometry: &Geometry, element: &str) -> Result<Shape> {
    let positive = |what: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(fault(
                element,
                format!("{what} must be finite and positive, found {v}"),
            ))
        }
    };
    match *geometry {
        Geometry::Sphere { radius } => Ok(Shape::Sphere(Sphere::new(
            DVec3::ZERO,
            positive("sphere radius", radius)?,
        ))),
        Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
            let half = DVec3::Z * positive("length", length)? / 2.0;
            Ok(Shape::Capsule(Capsule {
                a: -half,
                b: half,
                radius: positive("radius", radius)?,
            }))
        }
        Geometry::Box { .. } => Err(fault(
            element,
            "is a box; only spheres, cylinders and capsules are supported",
        )),
        Geometry::Mesh { .. } => Err(fault(
            element,
            "is a mesh; only spheres, cylinders and capsules are supported",
        )),
    }
}
