//! The constraints of a task, in multiplier order: their one definition, names and values.
//!
//! Every list of per-constraint numbers (multipliers in model files and checkpoints, the
//! training margins, the validation violation rates, the plots' legends, the page's panel)
//! follows [`Constraints::of`]: the position term, then each limited joint, then each
//! obstacle's checked parts (obstacle-major, obstacles in problem order: static ones first,
//! then the dynamic ones, then the task's fixed scene). The parts are the points p1, p2 and
//! the hand under the paper's collision model, the three links under the whole-arm one.

use std::fmt;

use candle_core::{Tensor, D};
use glam::Vec2;

use crate::error::{Error, Result};
use crate::geometry::Circle;
use crate::geometry::{link_segments, segment_clearance, segment_distance_tensor, CollisionModel};
use crate::geometry::{Arm, DOF};
use crate::task::{joint_limit_violation, position_term, Slopes};
use crate::task::{Problem, Task};

/// A part of the arm that a collision constraint keeps out of an obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Part {
    /// Joint point `j`: 0 is p1, 1 is p2, 2 the hand (end effector), as the paper checks
    /// them (Sec. 3.3.2).
    Point(usize),
    /// Link `j` as a capsule: 0 is base→p1, 1 is p1→p2, 2 is p2→hand (the whole-arm model).
    Link(usize),
}

impl Part {
    /// The parts a collision model checks against each obstacle, in order.
    fn checked(model: CollisionModel) -> impl Iterator<Item = Part> {
        (0..DOF).map(move |j| match model {
            CollisionModel::Joints => Part::Point(j),
            CollisionModel::Arm => Part::Link(j),
        })
    }

    /// Signed clearance (metres) of this part of the pose with joint points `points` from
    /// `circle`, negative inside; a link is thickened by `link_radius`.
    pub fn clearance(self, points: &[Vec2; DOF], link_radius: f32, circle: &Circle) -> f32 {
        match self {
            Part::Point(j) => circle.clearance(points[j]),
            Part::Link(j) => {
                let (a, b) = link_segments(points)[j];
                segment_clearance(a, b, link_radius, circle)
            }
        }
    }
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Part::Point(j) if j + 1 == DOF => f.write_str("hand"),
            Part::Point(j) => write!(f, "p{}", j + 1),
            Part::Link(j) => write!(f, "link {}", j + 1),
        }
    }
}

/// One constraint of a task instance, with one multiplier.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Constraint {
    /// The distal position term `0.5·‖FK(θ) − goal‖²` (m²), weighted by its own multiplier.
    Position,
    /// `|θj| ≤ θmax` for joint `joint` (0-based).
    JointLimit {
        /// The joint, 0-based.
        joint: usize,
    },
    /// `part` stays out of obstacle `obstacle` (0-based, in problem order, then the scene).
    Collision {
        /// The obstacle, 0-based: static obstacles first, then the dynamic ones, then the
        /// circles of the task's scene.
        obstacle: usize,
        /// The part of the arm checked.
        part: Part,
    },
}

impl Constraint {
    /// Whether this is a joint limit.
    pub fn is_joint_limit(&self) -> bool {
        matches!(self, Constraint::JointLimit { .. })
    }

    /// Whether this keeps a part of the arm out of an obstacle.
    pub fn is_collision(&self) -> bool {
        matches!(self, Constraint::Collision { .. })
    }
}

/// Readable and 1-based: `position`, `joint 1 limit`, `p1 in obstacle 2`, `hand in obstacle 2`,
/// `link 2 in obstacle 1`.
impl fmt::Display for Constraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Constraint::Position => f.write_str("position"),
            Constraint::JointLimit { joint } => write!(f, "joint {} limit", joint + 1),
            Constraint::Collision { obstacle, part } => {
                write!(f, "{part} in obstacle {}", obstacle + 1)
            }
        }
    }
}

/// The constraints of a task in multiplier order.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraints {
    list: Vec<Constraint>,
    /// The joint limit θmax (radians) the joint constraints use, if the task has any.
    joint_limit: Option<f32>,
    /// Obstacle slots of a problem: collision indices past them are the scene's circles.
    obstacles: usize,
    /// The task's fixed scene.
    scene: Vec<Circle>,
    /// Capsule radius of the links (metres).
    link_radius: f32,
}

impl Constraints {
    /// The constraints of `task`: position, each limited joint, then per obstacle (static
    /// first, then the dynamic slots, then the scene's circles) each part its collision model
    /// checks.
    pub fn of(task: &Task) -> Self {
        let joint_limit = task.joint_limit();
        let mut list = vec![Constraint::Position];
        if joint_limit.is_some() {
            list.extend((0..DOF).map(|joint| Constraint::JointLimit { joint }));
        }
        for obstacle in 0..task.circle_count() {
            list.extend(
                Part::checked(task.collision).map(|part| Constraint::Collision { obstacle, part }),
            );
        }
        Self {
            list,
            joint_limit,
            obstacles: task.obstacle_count(),
            scene: task.scene.to_vec(),
            link_radius: task.link_radius,
        }
    }

    /// How many (the length of every multiplier vector of the task).
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Never true: the position term is always there.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The constraints in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = Constraint> + '_ {
        self.list.iter().copied()
    }

    /// The constraint at multiplier index `index`.
    pub fn get(&self, index: usize) -> Option<Constraint> {
        self.list.get(index).copied()
    }

    /// The multiplier index of `constraint`, if the task has it.
    pub fn index_of(&self, constraint: Constraint) -> Option<usize> {
        self.list.iter().position(|&c| c == constraint)
    }

    /// The multiplier index of the constraint named `name` (its [`Display`](fmt::Display) form).
    pub fn index_of_name(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|c| c.to_string() == name)
    }

    /// Every constraint's name, in order.
    pub fn names(&self) -> Vec<String> {
        self.list.iter().map(Constraint::to_string).collect()
    }

    /// Checks that `values` (multipliers, rates, …) has one entry per constraint.
    pub fn check_len(&self, what: &'static str, found: usize) -> Result<()> {
        if found == self.len() {
            Ok(())
        } else {
            Err(Error::BadLength {
                what,
                expected: format!("one per constraint ({})", self.len()),
                found,
            })
        }
    }

    /// The value g of each constraint for `theta` (radians) on `problem`, in order; a dynamic
    /// slot the problem leaves empty has no values (its constraints hold trivially).
    pub fn values(
        &self,
        arm: &Arm,
        theta: &[f32; DOF],
        problem: &Problem,
        joint: Slopes,
        obstacle: Slopes,
    ) -> Vec<f32> {
        let points = arm.joint_positions(theta);
        self.list
            .iter()
            .filter_map(|&c| match c {
                Constraint::Position => Some(position_term(points[DOF - 1], problem.goal)),
                Constraint::JointLimit { joint: j } => {
                    let max = self
                        .joint_limit
                        .expect("invariant: joint constraints exist only with a limit");
                    Some(joint.apply(joint_limit_violation(theta[j], max)))
                }
                Constraint::Collision { obstacle: k, part } => {
                    let circle = match k.checked_sub(self.obstacles) {
                        None => problem.obstacles.get(k).map(|o| &o.circle),
                        Some(s) => self.scene.get(s),
                    };
                    circle.map(|c| obstacle.apply(-part.clearance(&points, self.link_radius, c)))
                }
            })
            .collect()
    }
}

/// Constraint values g for one instance, in multiplier order ([`Constraints::of`]).
pub fn constraint_values(
    task: &Task,
    arm: &Arm,
    theta: &[f32; DOF],
    problem: &Problem,
    joint: Slopes,
    obstacle: Slopes,
) -> Vec<f32> {
    Constraints::of(task).values(arm, theta, problem, joint, obstacle)
}

/// The same values as [`constraint_values`] for a batch, differentiable in `theta`.
///
/// `theta` `[N, DOF]`, `goal` `[N, 2]`, `obstacles` `[N, K, 3]` (x, y, r; K is 0 or the task's
/// obstacle count: the problems' own, the task's scene is appended here); returns `[N, C]`
/// with the columns of [`Constraints::of`]. Computed by
/// blocks (position, joints, obstacles × parts) rather than per constraint, for speed; the
/// blocks follow the same order, which a property test holds against [`constraint_values`].
pub fn constraint_values_tensor(
    task: &Task,
    arm: &Arm,
    theta: &Tensor,
    goal: &Tensor,
    obstacles: &Tensor,
    joint: Slopes,
    obstacle: Slopes,
) -> Result<Tensor> {
    let (x, y) = arm.joint_positions_tensor(theta)?;
    let ee_x = x.narrow(1, DOF - 1, 1)?;
    let ee_y = y.narrow(1, DOF - 1, 1)?;
    let dx = (ee_x - goal.narrow(1, 0, 1)?)?;
    let dy = (ee_y - goal.narrow(1, 1, 1)?)?;
    let mut columns = vec![((dx.sqr()? + dy.sqr()?)? * 0.5)?];
    if let Some(max) = task.joint_limit() {
        let v = (theta.abs()? - max as f64)?;
        columns.push(joint.apply_tensor(&v)?);
    }
    let obstacles = with_scene(task, obstacles)?;
    let k = obstacles.dim(1)?;
    if k > 0 {
        // [N, K, 1] centre and radius against [N, 1, DOF] points or links -> [N, K, DOF]:
        // obstacle-major, the parts `Part::checked` within each obstacle.
        let cx = obstacles.narrow(2, 0, 1)?;
        let cy = obstacles.narrow(2, 1, 1)?;
        let r = obstacles.narrow(2, 2, 1)?;
        let px = x.unsqueeze(1)?;
        let py = y.unsqueeze(1)?;
        let dist = match task.collision {
            CollisionModel::Joints => {
                let ddx = px.broadcast_sub(&cx)?;
                let ddy = py.broadcast_sub(&cy)?;
                // A tiny epsilon keeps the gradient of the norm finite when a point sits on a centre.
                ((ddx.sqr()? + ddy.sqr()?)? + 1e-12)?.sqrt()?
            }
            CollisionModel::Arm => {
                // Link j runs from point j − 1 (the base for j = 0) to point j.
                let start = |p: &Tensor| -> Result<Tensor> {
                    let base = p.narrow(2, 0, 1)?.zeros_like()?;
                    Ok(Tensor::cat(&[&base, &p.narrow(2, 0, DOF - 1)?], 2)?)
                };
                let (ax, ay) = (start(&px)?, start(&py)?);
                let d = segment_distance_tensor((&ax, &ay), (&px, &py), (&cx, &cy))?;
                (d - f64::from(task.link_radius))?
            }
        };
        let v = r.broadcast_sub(&dist)?;
        columns.push(obstacle.apply_tensor(&v)?.flatten_from(1)?);
    }
    Ok(Tensor::cat(&columns, D::Minus1)?)
}

/// `obstacles` `[N, K, 3]` with the task's scene appended: `[N, K + S, 3]`.
fn with_scene(task: &Task, obstacles: &Tensor) -> Result<Tensor> {
    if task.scene.is_empty() {
        return Ok(obstacles.clone());
    }
    let n = obstacles.dim(0)?;
    let values: Vec<f32> = task
        .scene
        .iter()
        .flat_map(|c| [c.center.x, c.center.y, c.radius])
        .collect();
    let scene = Tensor::from_vec(values, (1, task.scene.len(), 3), obstacles.device())?
        .broadcast_as((n, task.scene.len(), 3))?
        .contiguous()?;
    Ok(Tensor::cat(&[obstacles, &scene], 1)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::TaskId;

    #[test]
    fn order_and_names_of_every_task() {
        let names = |id: TaskId| Constraints::of(&id.task()).names();
        assert_eq!(names(TaskId::P), ["position"]);
        assert_eq!(
            names(TaskId::PJl),
            [
                "position",
                "joint 1 limit",
                "joint 2 limit",
                "joint 3 limit"
            ]
        );
        assert_eq!(
            names(TaskId::PJl1s)[4..],
            ["p1 in obstacle 1", "p2 in obstacle 1", "hand in obstacle 1"]
        );
        for id in TaskId::ALL {
            let task = id.task();
            let c = Constraints::of(&task);
            let limits = if task.limits_enforced { DOF } else { 0 };
            assert_eq!(c.len(), 1 + limits + DOF * task.circle_count(), "{id}");
            assert_eq!(c.iter().filter(Constraint::is_joint_limit).count(), limits);
            for (i, name) in c.names().iter().enumerate() {
                assert_eq!(c.index_of_name(name), Some(i), "{id}: {name}");
                assert_eq!(c.index_of(c.get(i).unwrap()), Some(i), "{id}: {name}");
            }
        }
        assert_eq!(
            names(TaskId::PJl4dArm)[4..7],
            [
                "link 1 in obstacle 1",
                "link 2 in obstacle 1",
                "link 3 in obstacle 1"
            ]
        );
        let shelf = TaskId::PJlShelfArm.task();
        assert_eq!(
            names(TaskId::PJlShelfArm).last().unwrap(),
            &format!("link 3 in obstacle {}", shelf.scene.len())
        );
        let four = Constraints::of(&TaskId::PJl4d.task());
        assert_eq!(four.get(15).unwrap().to_string(), "hand in obstacle 4");
        assert_eq!(four.get(16), None);
        assert!(four.check_len("multipliers", 16).is_ok());
        assert!(four.check_len("multipliers", 15).is_err());
    }
}
