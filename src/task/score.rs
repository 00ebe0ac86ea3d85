//! How a pose is scored against a problem: one number that ranks hypotheses (error plus
//! weighted violations), one pose at a time or many at once in SIMD lanes, bit for bit alike.

use glam::Vec2;

use crate::geometry::{Arm, CollisionModel, DOF};
use crate::task::joint_limit_violation;
use crate::task::{Problem, Task};

/// Weight of a unit of violation (radian or metre) against a metre of end-effector error.
pub const VIOLATION_WEIGHT: f32 = 10.0;

/// How bad a hypothesis is: end-effector error (m) plus weighted violation amounts, the
/// score that picks a head ([`Solver`](crate::Solver)) and the best failed refinement start.
pub fn selection_score(task: &Task, arm: &Arm, theta: &[f32; DOF], problem: &Problem) -> f32 {
    scored(task, arm, theta, problem).score
}

/// A pose scored once: its [`selection_score`], its end-effector error, and whether it violates
/// any constraint. The path solver scores every candidate of every waypoint this way.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Scored {
    /// The selection score.
    pub score: f32,
    /// End-effector error (metres).
    pub error_m: f32,
    /// Whether some constraint is violated.
    pub violated: bool,
}

impl Scored {
    /// Whether the pose succeeds within `reach_m`: error below it, no constraint violated (what
    /// [`crate::Outcome::success`] says).
    pub fn success(self, reach_m: f32) -> bool {
        self.error_m < reach_m && !self.violated
    }
}

/// `theta` [`Scored`] on `problem`, from one evaluation of its points and constraints.
pub(crate) fn scored(task: &Task, arm: &Arm, theta: &[f32; DOF], problem: &Problem) -> Scored {
    scored_at(task, theta, &arm.joint_positions(theta), problem)
}

/// [`scored`] of `theta` whose joint positions `points` the caller already has (the path solver
/// reflects a hypothesis's points for its mirrored pose).
pub(crate) fn scored_at(
    task: &Task,
    theta: &[f32; DOF],
    points: &[Vec2; DOF],
    problem: &Problem,
) -> Scored {
    // Only positive amounts count (`score_of`), and adding one keeps `score_of`'s order, so
    // leaving out the parts `Task::for_each_close_clearance` skips changes neither result.
    let mut violation = 0.0f32;
    let mut violated = false;
    let mut add = |v: f32| {
        if v > 0.0 {
            violation += v;
            violated = true;
        }
    };
    if let Some(max) = task.joint_limit() {
        theta
            .iter()
            .for_each(|&t| add(joint_limit_violation(t, max)));
    }
    task.for_each_close_clearance(points, problem, |c| add(-c));
    let error_m = (points[DOF - 1] - problem.goal).length();
    Scored {
        score: score_of(error_m, [violation]),
        error_m,
        violated,
    }
}

/// Candidates [`scored_many`] scores at once: lanes of the SIMD its loops compile to (AVX-512
/// holds them in one register, AVX2 in two).
const LANES: usize = 16;

/// [`scored_at`] of many poses of one problem (angles and joint positions), into `out` (one
/// slot each), with the same results bit for bit: the same operations in the same order, lane
/// by lane, on the poses gathered sixteen at a time into one array per coordinate, so the
/// loops over them vectorise (`pulp` compiles them for the widest SIMD the CPU has). Where
/// `scored_at` skips a part its bounds clear, this computes its clearance and adds nothing: the
/// bounds clear it by a margin (`geometry::collision`), so the clearance is positive there. A
/// task with a scene (the shelf) keeps `scored_at`, whose bounds skip whole runs of circles.
/// The path solver scores every candidate of every waypoint this way.
pub(crate) fn scored_many(
    task: &Task,
    poses: &[([f32; DOF], [Vec2; DOF])],
    problem: &Problem,
    out: &mut [Scored],
) {
    debug_assert_eq!(poses.len(), out.len());
    if !task.scene.is_empty() {
        for ((theta, points), o) in poses.iter().zip(out.iter_mut()) {
            *o = scored_at(task, theta, points, problem);
        }
        return;
    }
    pulp::Arch::new().dispatch(ScoreMany {
        task,
        poses,
        problem,
        out,
    });
}

/// [`scored_many`]'s loops, dispatched by `pulp`.
struct ScoreMany<'a> {
    task: &'a Task,
    poses: &'a [([f32; DOF], [Vec2; DOF])],
    problem: &'a Problem,
    out: &'a mut [Scored],
}

impl pulp::WithSimd for ScoreMany<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        let ScoreMany {
            task,
            poses,
            problem,
            out,
        } = self;
        let (goal, link_radius) = (problem.goal, task.link_radius);
        for (chunk, out) in poses.chunks(LANES).zip(out.chunks_mut(LANES)) {
            // One array per angle and coordinate; unused lanes hold zeros and are dropped.
            let mut th = [[0.0f32; LANES]; DOF];
            let (mut px, mut py) = ([[0.0f32; LANES]; DOF], [[0.0f32; LANES]; DOF]);
            for (l, (theta, points)) in chunk.iter().enumerate() {
                for j in 0..DOF {
                    th[j][l] = theta[j];
                    px[j][l] = points[j].x;
                    py[j][l] = points[j].y;
                }
            }
            let mut violation = [0.0f32; LANES];
            let mut violated = [false; LANES];
            // `scored_at`'s `add`: only positive amounts count; adding zero elsewhere changes
            // nothing.
            let add =
                |violation: &mut [f32; LANES], violated: &mut [bool; LANES], v: &[f32; LANES]| {
                    for l in 0..LANES {
                        let positive = v[l] > 0.0;
                        violation[l] += if positive { v[l] } else { 0.0 };
                        violated[l] |= positive;
                    }
                };
            if let Some(max) = task.joint_limit() {
                for t in &th {
                    let v: [f32; LANES] = std::array::from_fn(|l| joint_limit_violation(t[l], max));
                    add(&mut violation, &mut violated, &v);
                }
            }
            for circle in problem.obstacles.iter().map(|o| &o.circle) {
                let (cx, cy, r) = (circle.center.x, circle.center.y, circle.radius);
                for j in 0..DOF {
                    // The clearance of part j, negated (`add`'s amount), lane by lane.
                    let minus: [f32; LANES] = match task.collision {
                        CollisionModel::Joints => std::array::from_fn(|l| {
                            let (dx, dy) = (px[j][l] - cx, py[j][l] - cy);
                            -((dx * dx + dy * dy).sqrt() - r)
                        }),
                        // `segment_clearance` of link j, from a (the joint before it) to b.
                        CollisionModel::Arm => std::array::from_fn(|l| {
                            let (ax, ay) = if j == 0 {
                                (0.0, 0.0)
                            } else {
                                (px[j - 1][l], py[j - 1][l])
                            };
                            let (abx, aby) = (px[j][l] - ax, py[j][l] - ay);
                            let len2 = abx * abx + aby * aby;
                            let t = ((cx - ax) * abx + (cy - ay) * aby) / len2;
                            let t = t.clamp(0.0, 1.0);
                            let t = if len2 > 0.0 { t } else { 0.0 };
                            let (qx, qy) = (ax + t * abx - cx, ay + t * aby - cy);
                            -((qx * qx + qy * qy).sqrt() - r - link_radius)
                        }),
                    };
                    add(&mut violation, &mut violated, &minus);
                }
            }
            for (l, o) in out.iter_mut().enumerate() {
                let (ex, ey) = (px[DOF - 1][l] - goal.x, py[DOF - 1][l] - goal.y);
                let error_m = (ex * ex + ey * ey).sqrt();
                *o = Scored {
                    score: score_of(error_m, [violation[l]]),
                    error_m,
                    violated: violated[l],
                };
            }
        }
    }
}

/// The selection score from its parts: `error_m + VIOLATION_WEIGHT · Σ max(0, v)` over the
/// violation amounts `v` (radians or metres, positive where violated). Training's validation
/// picks heads with it too, from the raw constraint values.
pub fn score_of(error_m: f32, violations: impl IntoIterator<Item = f32>) -> f32 {
    error_m + VIOLATION_WEIGHT * violations.into_iter().map(|v| v.max(0.0)).sum::<f32>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::TaskId;

    #[test]
    fn many_poses_score_as_one_at_a_time_bit_for_bit() {
        use rand::{Rng, SeedableRng};
        let arm = Arm::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut violated = 0;
        for id in TaskId::ALL {
            let task = id.task();
            for instance in task.sample_many(&arm, 20, 11) {
                // 37 poses: two full chunks of sixteen and a part one; near the true pose and
                // anywhere, so some collide and some break a limit.
                let poses: Vec<([f32; DOF], [Vec2; DOF])> = (0..37)
                    .map(|i| {
                        let spread = if i % 2 == 0 {
                            0.3
                        } else {
                            std::f32::consts::PI
                        };
                        let theta: [f32; DOF] = std::array::from_fn(|j| {
                            instance.theta[j] + rng.random_range(-spread..spread)
                        });
                        (theta, arm.joint_positions(&theta))
                    })
                    .collect();
                let mut many = vec![Scored::default(); poses.len()];
                scored_many(&task, &poses, &instance.problem, &mut many);
                for ((theta, points), got) in poses.iter().zip(&many) {
                    let one = scored_at(&task, theta, points, &instance.problem);
                    assert_eq!(
                        (got.score.to_bits(), got.error_m.to_bits(), got.violated),
                        (one.score.to_bits(), one.error_m.to_bits(), one.violated),
                        "{id}: {theta:?}"
                    );
                    violated += usize::from(one.violated);
                }
            }
        }
        assert!(
            violated > 100,
            "only {violated} poses violated a constraint"
        );
    }
}
