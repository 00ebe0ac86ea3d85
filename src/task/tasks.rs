//! The tasks as data (the paper's five and our whole-arm ones), their problems, and the seeded
//! instance sampler (Sec. 3.4).

use std::f32::consts::PI;
use std::fmt;
use std::str::FromStr;

use glam::Vec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::{finite, Error, Result};
use crate::geometry::{Arm, Chain, DOF};
use crate::geometry::{Circle, Obstacle};
use crate::geometry::{CollisionModel, LinkBounds};
use crate::task::Slopes;
use crate::task::{shelf, Scene};

/// How far (metres) [`Task::turned_clear`] puts the first joint outside the circle it was in,
/// beyond what the check needs: a pose exactly on the boundary could round either way.
pub const CLEAR_MARGIN_M: f32 = 1e-3;

/// Largest |coordinate| (metres) accepted for a goal or an obstacle centre, and the largest radius.
pub const COORD_LIMIT: f32 = 10.0;

/// A task: one of the paper's five, or one of ours under the whole-arm collision model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum TaskId {
    /// Position only.
    #[serde(rename = "p")]
    P,
    /// Position and joint limits.
    #[serde(rename = "p-jl")]
    PJl,
    /// Position, joint limits, one static obstacle.
    #[serde(rename = "p-jl-1s")]
    PJl1s,
    /// Position, joint limits, four static obstacles.
    #[serde(rename = "p-jl-4s")]
    PJl4s,
    /// Position, joint limits, four dynamic obstacles.
    #[serde(rename = "p-jl-4d")]
    PJl4d,
    /// `p-jl-1s` with every link kept out of the obstacle.
    #[serde(rename = "p-jl-1s-arm")]
    PJl1sArm,
    /// `p-jl-4s` with every link kept out of the obstacles.
    #[serde(rename = "p-jl-4s-arm")]
    PJl4sArm,
    /// `p-jl-4d` with every link kept out of the obstacles.
    #[serde(rename = "p-jl-4d-arm")]
    PJl4dArm,
    /// Position, joint limits and a fixed U-shaped shelf (non-convex) that the arm reaches
    /// into, every link a 5 cm capsule.
    #[serde(rename = "p-jl-shelf-arm")]
    PJlShelfArm,
}

impl TaskId {
    /// The paper's five, in its order (collision model `joints`).
    pub const PAPER: [TaskId; 5] = [
        TaskId::P,
        TaskId::PJl,
        TaskId::PJl1s,
        TaskId::PJl4s,
        TaskId::PJl4d,
    ];

    /// Ours under the whole-arm collision model (`arm`).
    pub const ARM: [TaskId; 4] = [
        TaskId::PJl1sArm,
        TaskId::PJl4sArm,
        TaskId::PJl4dArm,
        TaskId::PJlShelfArm,
    ];

    /// Every task: the paper's five, then ours.
    pub const ALL: [TaskId; 9] = [
        TaskId::P,
        TaskId::PJl,
        TaskId::PJl1s,
        TaskId::PJl4s,
        TaskId::PJl4d,
        TaskId::PJl1sArm,
        TaskId::PJl4sArm,
        TaskId::PJl4dArm,
        TaskId::PJlShelfArm,
    ];

    /// Every task name, comma-separated (for messages).
    pub fn names() -> String {
        TaskId::ALL.map(TaskId::name).join(", ")
    }

    /// The short name used in file names, flags and the page (`p-jl-4d`).
    pub fn name(self) -> &'static str {
        match self {
            TaskId::P => "p",
            TaskId::PJl => "p-jl",
            TaskId::PJl1s => "p-jl-1s",
            TaskId::PJl4s => "p-jl-4s",
            TaskId::PJl4d => "p-jl-4d",
            TaskId::PJl1sArm => "p-jl-1s-arm",
            TaskId::PJl4sArm => "p-jl-4s-arm",
            TaskId::PJl4dArm => "p-jl-4d-arm",
            TaskId::PJlShelfArm => "p-jl-shelf-arm",
        }
    }

    /// The paper's label (`P + JL + 4D`).
    pub fn label(self) -> &'static str {
        match self {
            TaskId::P => "P",
            TaskId::PJl => "P + JL",
            TaskId::PJl1s => "P + JL + 1S",
            TaskId::PJl4s => "P + JL + 4S",
            TaskId::PJl4d => "P + JL + 4D",
            TaskId::PJl1sArm => "P + JL + 1S + arm",
            TaskId::PJl4sArm => "P + JL + 4S + arm",
            TaskId::PJl4dArm => "P + JL + 4D + arm",
            TaskId::PJlShelfArm => "P + JL + shelf + arm",
        }
    }

    /// What the task asks, in a few words, for menus beside [`TaskId::label`] ("4 moving
    /// obstacles"; the whole-arm tasks say that no link may cross).
    pub fn summary(self) -> &'static str {
        match self {
            TaskId::P => "reach only",
            TaskId::PJl => "joint limits",
            TaskId::PJl1s => "1 fixed obstacle",
            TaskId::PJl4s => "4 fixed obstacles",
            TaskId::PJl4d => "4 moving obstacles",
            TaskId::PJl1sArm => "whole arm, 1 fixed obstacle",
            TaskId::PJl4sArm => "whole arm, 4 fixed obstacles",
            TaskId::PJl4dArm => "whole arm, 4 moving obstacles",
            TaskId::PJlShelfArm => "whole arm, a U-shaped shelf",
        }
    }

    /// The paper's task with the same scene, for ours (`p-jl-4d` for `p-jl-4d-arm`).
    pub fn scene_of(self) -> TaskId {
        match self {
            TaskId::PJl1sArm => TaskId::PJl1s,
            TaskId::PJl4sArm => TaskId::PJl4s,
            TaskId::PJl4dArm => TaskId::PJl4d,
            TaskId::PJlShelfArm => TaskId::PJl,
            other => other,
        }
    }

    /// The task's full definition.
    pub fn task(self) -> Task {
        Task::new(self)
    }
}

impl fmt::Display for TaskId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for TaskId {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        TaskId::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| Error::UnknownTask {
                found: s.to_owned(),
                expected: TaskId::names(),
            })
    }
}

/// How dynamic obstacles are drawn for each instance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DynamicObstacles {
    /// How many per instance.
    pub count: usize,
    /// Centres are uniform in `[-half_box, half_box]²` (metres).
    pub half_box: f32,
    /// Radius of each (metres).
    pub radius: f32,
}

/// A task: its joint limits, its obstacles, its collision model, and the paper's penalty slopes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Task {
    /// Which task.
    pub id: TaskId,
    /// The arm: its links and each joint's limits. Instances draw each angle uniformly within
    /// its limits.
    pub chain: Chain,
    /// Whether the chain's joint limits are a constraint (false only for `p`, whose chain
    /// turns freely within ±π).
    pub limits_enforced: bool,
    /// The value of the encoding's limit inputs (`±limit_input`, radians).
    pub limit_input: f32,
    /// The task's fixed obstacles that the encoding carries (pad −1).
    pub static_obstacles: Vec<Circle>,
    /// Obstacles drawn per instance, if any.
    pub dynamic: Option<DynamicObstacles>,
    /// The task's fixed scene that the encoding does not carry (the shelf of `p-jl-shelf-arm`):
    /// circles checked like every obstacle, after the problem's own, in constraint order.
    #[serde(default)]
    pub scene: Scene,
    /// Which parts of the arm must stay out of the obstacles.
    #[serde(default)]
    pub collision: CollisionModel,
    /// Capsule radius of every link (metres, ≥ 0) under [`CollisionModel::Arm`].
    #[serde(default)]
    pub link_radius: f32,
    /// The paper's slopes for the joint-limit penalty.
    pub joint_slopes: Slopes,
    /// The paper's slopes for the obstacle penalty.
    pub obstacle_slopes: Slopes,
}

impl Task {
    /// The task: the paper's exactly as the original implementation defined them; ours are the
    /// same scenes under the whole-arm model (and the shelf).
    pub fn new(id: TaskId) -> Self {
        let base = Self::paper(id.scene_of());
        match id {
            TaskId::PJl1sArm | TaskId::PJl4sArm | TaskId::PJl4dArm => Self {
                id,
                collision: CollisionModel::Arm,
                ..base
            },
            TaskId::PJlShelfArm => Self {
                id,
                collision: CollisionModel::Arm,
                link_radius: SHELF_LINK_RADIUS,
                scene: Scene::new(shelf()),
                ..base
            },
            _ => base,
        }
    }

    /// The same task with links of capsule radius `link_radius` (metres, finite, ≥ 0 and at
    /// most [`COORD_LIMIT`]).
    pub fn with_link_radius(self, link_radius: f32) -> Result<Self> {
        check_link_radius(link_radius)?;
        Ok(Self {
            link_radius,
            ..self
        })
    }

    /// One of the paper's tasks as the original implementation defined it.
    fn paper(id: TaskId) -> Self {
        let two_thirds_pi = 2.0 * PI / 3.0;
        let static_at = |centres: &[(f32, f32)]| {
            centres
                .iter()
                .map(|&(x, y)| Circle {
                    center: Vec2::new(x, y),
                    radius: 0.4,
                })
                .collect()
        };
        // The original fed the literal 3.14159 (not π) as task p's limit inputs.
        #[allow(clippy::approx_constant)]
        let (joint_range, limits_enforced, limit_input) = match id {
            TaskId::P => (PI, false, 3.14159),
            _ => (two_thirds_pi, true, 2.094395),
        };
        let static_obstacles = match id {
            TaskId::PJl1s => static_at(&[(0.6, 0.6)]),
            // The original code's slot order; the checkpoint is sensitive to it (44 cm error otherwise).
            TaskId::PJl4s => static_at(&[(0.7, 0.7), (-0.7, 0.7), (0.7, -0.7), (-0.7, -0.7)]),
            _ => Vec::new(),
        };
        let dynamic = (id == TaskId::PJl4d).then_some(DynamicObstacles {
            count: 4,
            half_box: 1.2,
            radius: 0.4,
        });
        let joint_satisfied = if id == TaskId::PJl { 0.001 } else { 0.005 };
        Self {
            id,
            chain: Chain::paper(joint_range),
            limits_enforced,
            limit_input,
            static_obstacles,
            dynamic,
            scene: Scene::default(),
            collision: CollisionModel::Joints,
            link_radius: 0.0,
            joint_slopes: Slopes {
                satisfied: joint_satisfied,
                violated: 1.0,
            },
            obstacle_slopes: Slopes {
                satisfied: 0.005,
                violated: 1.0,
            },
        }
    }

    /// Obstacles per instance (static plus dynamic).
    pub fn obstacle_count(&self) -> usize {
        self.static_obstacles.len() + self.dynamic.map_or(0, |d| d.count)
    }

    /// Circles checked per instance: the problem's obstacles and the task's scene.
    pub fn circle_count(&self) -> usize {
        self.obstacle_count() + self.scene.len()
    }

    /// Every circle a solution of `problem` must avoid, in constraint order: the problem's
    /// obstacles (static, then dynamic), then the task's scene.
    pub fn circles<'a>(&'a self, problem: &'a Problem) -> impl Iterator<Item = &'a Circle> + 'a {
        problem
            .obstacles
            .iter()
            .map(|o| &o.circle)
            .chain(&self.scene)
    }

    /// `theta` with its base joint turned until p1, the first joint, is out of the first of
    /// `problem`'s circles ([`Task::circles`]) it is in, by [`CLEAR_MARGIN_M`] more than this
    /// task's check needs (the link's capsule radius under [`CollisionModel::Arm`]), and the
    /// other two joints re-closed on the goal ([`Family::turned_clear`](crate::geometry::Family::turned_clear)); `None` where p1 is in
    /// none, or that turn finds no pose. A candidate the path programme and
    /// [`solve_near`](crate::solve_near) try, without refinement, where the others miss or jump.
    pub fn turned_clear(
        &self,
        arm: &Arm,
        theta: &[f32; DOF],
        problem: &Problem,
    ) -> Option<[f32; DOF]> {
        let capsule = match self.collision {
            CollisionModel::Joints => 0.0,
            CollisionModel::Arm => self.link_radius,
        };
        let p1 = arm.joint_positions(theta)[0];
        let circle = self.circles(problem).find(|c| c.clearance(p1) < capsule)?;
        arm.family()
            .turned_clear(theta, circle, capsule + CLEAR_MARGIN_M, problem.goal)
    }

    /// The circles of [`Task::circles`] that a pose with link bounds `bounds` may overlap, in
    /// the same order: the problem's obstacles, then the scene's runs that `bounds` does not
    /// clear at once ([`Scene`]). A circle left out is clear of every part by more than the
    /// bounds' margin, so no violation test or violation sum changes.
    pub(crate) fn near_circles<'a>(
        &'a self,
        bounds: &'a LinkBounds,
        problem: &'a Problem,
    ) -> impl Iterator<Item = &'a Circle> + 'a {
        let runs = self
            .scene
            .runs()
            .filter(|(bound, _)| !bounds.clear_all(bound))
            .flat_map(|(_, run)| run);
        problem.obstacles.iter().map(|o| &o.circle).chain(runs)
    }

    /// Calls `f` with the clearance (metres, negative inside) of every checked part that may
    /// overlap a circle of `problem` or the scene under the task's model, circle-major in
    /// constraint order; what it leaves out is clear ([`Task::near_circles`],
    /// [`CollisionModel`]'s prefilter), so any test for a negative clearance or sum of
    /// `max(0, −c)` is the same as over every clearance.
    pub(crate) fn for_each_close_clearance(
        &self,
        points: &[Vec2; DOF],
        problem: &Problem,
        mut f: impl FnMut(f32),
    ) {
        let bounds = LinkBounds::of(points, self.link_radius);
        for circle in self.near_circles(&bounds, problem) {
            self.collision
                .close_clearances(points, &bounds, self.link_radius, circle, &mut f);
        }
    }

    /// Whether the pose with checked points `points` overlaps `circle` under the task's model.
    pub fn pose_hits(&self, points: &[Vec2; DOF], circle: &Circle) -> bool {
        self.collision
            .clearances(points, self.link_radius, circle)
            .iter()
            .any(|&c| c < 0.0)
    }

    /// The joint limit θmax (radians) if the task enforces one, every joint within `±θmax`
    /// (the chain's [`Chain::symmetric_limit`], which every task's chain has).
    pub fn joint_limit(&self) -> Option<f32> {
        self.limits_enforced
            .then(|| self.chain.symmetric_limit())
            .flatten()
    }

    /// The largest |angle| (radians) any joint reaches within its limits.
    pub fn joint_range(&self) -> f32 {
        let (lower, upper) = (self.chain.lower(), self.chain.upper());
        lower.iter().chain(upper).fold(0.0, |m, a| m.max(a.abs()))
    }

    /// A checked problem of this task: the goal and the instance's dynamic obstacles
    /// (the static ones are the task's own).
    pub fn problem(&self, goal: Vec2, dynamic: &[Circle]) -> Result<Problem> {
        let expected = self.dynamic.map_or(0, |d| d.count);
        if dynamic.len() > expected {
            return Err(Error::TooManyObstacles {
                max: expected,
                found: dynamic.len(),
            });
        }
        let obstacles = self
            .static_obstacles
            .iter()
            .map(|&circle| (circle, false))
            .chain(dynamic.iter().map(|&circle| (circle, true)))
            .map(|(circle, dynamic)| {
                check_coord("obstacle x", circle.center.x)?;
                check_coord("obstacle y", circle.center.y)?;
                let circle = Circle::try_new(circle.center, circle.radius)?;
                check_coord("obstacle radius", circle.radius)?;
                Ok(Obstacle { circle, dynamic })
            })
            .collect::<Result<Vec<_>>>()?;
        check_coord("goal x", goal.x)?;
        check_coord("goal y", goal.y)?;
        Ok(Problem { goal, obstacles })
    }

    /// One instance per Sec. 3.4, with every obstacle re-checked on every draw.
    pub fn sample(&self, arm: &Arm, rng: &mut impl Rng) -> Instance {
        let (lower, upper) = (self.chain.lower(), self.chain.upper());
        let statics: Vec<Obstacle> = self
            .static_obstacles
            .iter()
            .map(|&circle| Obstacle {
                circle,
                dynamic: false,
            })
            .collect();
        let fixed: Vec<&Circle> = self.static_obstacles.iter().chain(&self.scene).collect();
        let (theta, points) = loop {
            let theta: [f32; DOF] = std::array::from_fn(|j| rng.random_range(lower[j]..=upper[j]));
            let points = arm.joint_positions(&theta);
            if !fixed.iter().any(|c| self.pose_hits(&points, c)) {
                break (theta, points);
            }
        };
        let mut obstacles = statics;
        if let Some(d) = self.dynamic {
            for _ in 0..d.count {
                let circle = loop {
                    let c = Vec2::new(
                        rng.random_range(-d.half_box..=d.half_box),
                        rng.random_range(-d.half_box..=d.half_box),
                    );
                    let circle = Circle {
                        center: c,
                        radius: d.radius,
                    };
                    if !circle.contains(Vec2::ZERO) && !self.pose_hits(&points, &circle) {
                        break circle;
                    }
                };
                obstacles.push(Obstacle {
                    circle,
                    dynamic: true,
                });
            }
        }
        Instance {
            problem: Problem {
                goal: points[DOF - 1],
                obstacles,
            },
            theta,
        }
    }

    /// `n` instances drawn from `seed` (ChaCha8): the same seed gives the same instances everywhere.
    pub fn sample_many(&self, arm: &Arm, n: usize, seed: u64) -> Vec<Instance> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n).map(|_| self.sample(arm, &mut rng)).collect()
    }
}

/// Capsule radius of the shelf task's links (metres).
const SHELF_LINK_RADIUS: f32 = 0.05;
/// Checks a link radius: finite, non-negative, at most [`COORD_LIMIT`] metres.
pub(crate) fn check_link_radius(value: f32) -> Result<f32> {
    finite("link radius", value)?;
    if !(0.0..=COORD_LIMIT).contains(&value) {
        return Err(Error::OutOfRange {
            what: "link radius",
            min: 0.0,
            max: COORD_LIMIT,
            value,
        });
    }
    Ok(value)
}

fn check_coord(what: &'static str, value: f32) -> Result<()> {
    finite(what, value)?;
    if value.abs() > COORD_LIMIT {
        return Err(Error::OutOfRange {
            what,
            min: -COORD_LIMIT,
            max: COORD_LIMIT,
            value,
        });
    }
    Ok(())
}

/// What the network is asked: reach `goal` (metres) avoiding `obstacles`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    /// Desired end-effector position (metres).
    pub goal: Vec2,
    /// Static obstacles first, then dynamic ones; at most four in all.
    pub obstacles: Vec<Obstacle>,
}

/// A sampled problem with the angles that generated it (proof that it is feasible).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Instance {
    /// The problem.
    pub problem: Problem,
    /// Angles (radians) that solve it within the limits and without collision under the task's
    /// collision model.
    pub theta: [f32; DOF],
}

/// Which stream of instances a seed is for. The three never share a sampler seed, whatever
/// the run seeds: training, validation (multiplier updates) and test (`eval`) stay disjoint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Split {
    /// Training instances.
    Train,
    /// Validation instances, used for the multiplier updates.
    Validation,
    /// Fresh instances for evaluation.
    Test,
}

impl Split {
    /// The sampler seed of this split for a run seed.
    pub fn seed(self, run_seed: u64) -> u64 {
        let base = run_seed.wrapping_mul(3);
        match self {
            Split::Train => base,
            Split::Validation => base.wrapping_add(1),
            Split::Test => base.wrapping_add(2),
        }
    }
}
