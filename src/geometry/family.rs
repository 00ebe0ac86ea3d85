//! The poses that put a planar chain's end effector on a goal, as one family.
//!
//! For a planar chain of `N ≥ 2` links reaching a point, hold all joints but two (the *free*
//! pair) at any angles: what is left is a two-link arm (the links between and after the free
//! joints held rigid) whose two closed-form poses, one per elbow sign, are exact. The poses of
//! every goal in reach are these, for all angles of the held joints: an `N − 2`-dimensional
//! family. [`Family`] builds its points ([`Family::closures`]), projects a pose onto it
//! ([`Family::project`]: the held joints kept, the free pair re-closed, the nearer elbow), and
//! walks along it ([`Family::walk`]); the special poses the solvers try (a joint put at its
//! limit and re-closed, [`Family::at_limits_on`]; the base turned out of an obstacle,
//! [`Family::turned_clear`]; the witness's scan, [`crate::nearest_pose`]; a jump spread along a
//! path) are projections onto it. [`Fold`] is the elbow flip of two links in a row, done by
//! reflection rather than re-closing.

use glam::Vec2;

use crate::geometry::arm::{joint_change, wrap_angle};
use crate::geometry::Arm;
use crate::geometry::{Circle, DOF};

/// A planar chain's link lengths (metres, base to tip), seen as the family of poses that reach
/// a goal. Poses are relative joint angles (radians), as [`crate::Arm`] takes them; every pose
/// it gives is wrapped into [-π, π].
#[derive(Clone, Copy, Debug)]
pub struct Family<'a> {
    lengths: &'a [f32],
}

impl<'a> Family<'a> {
    /// The family of the chain with these link lengths.
    pub fn new(lengths: &'a [f32]) -> Self {
        Self { lengths }
    }

    /// The two poses that put the end effector exactly on `goal` with every joint but the
    /// `free` pair (`free[0] < free[1] < N`) held as in `theta`: the free pair by the closed-form
    /// two-link solution, elbow `+` first. `None` where the goal is beyond the reach that holding
    /// leaves, where `free` is not an ordered pair of joints, or where `N` is not the chain's
    /// number of links.
    ///
    /// ```
    /// use glam::Vec2;
    /// use ldl_ik::geometry::Family;
    /// let lengths = [0.6; 5];
    /// let (family, goal) = (Family::new(&lengths), Vec2::new(1.1, 1.4));
    /// let theta = [0.3, -0.5, 0.8, 0.0, 0.0];
    /// for pose in family.closures(&theta, [3, 4], goal).unwrap() {
    ///     assert_eq!(pose[..3], theta[..3]);
    ///     assert!((family.end_effector(&pose) - goal).length() < 1e-5);
    /// }
    /// ```
    pub fn closures<const N: usize>(
        &self,
        theta: &[f32; N],
        [i, j]: [usize; 2],
        goal: Vec2,
    ) -> Option<[[f32; N]; 2]> {
        let l = self.lengths;
        if l.len() != N || !(i < j && j < N) {
            return None;
        }
        // Joint i's position and the absolute angle before it, from the held joints before it.
        let (mut base, mut before) = (Vec2::ZERO, 0.0f32);
        for k in 0..i {
            before += theta[k];
            base += l[k] * Vec2::from_angle(before);
        }
        let local = if i == 0 {
            goal
        } else {
            Vec2::from_angle(-before).rotate(goal - base)
        };
        // A run of links with the held joints between them is rigid: its length and the angle
        // of its chord in the frame of its first link (one link: its length, 0).
        let rigid = |from: usize, to: usize| {
            if to - from == 1 {
                return (l[from], 0.0);
            }
            let (mut v, mut phi) = (Vec2::ZERO, 0.0f32);
            for k in from..to {
                if k > from {
                    phi += theta[k];
                }
                v += l[k] * Vec2::from_angle(phi);
            }
            (v.length(), v.y.atan2(v.x))
        };
        let ((a, o1), (b, o2)) = (rigid(i, j), rigid(j, N));
        let held_between: f32 = theta[i + 1..j].iter().sum();
        two_link(a, b, local).map(|bends| {
            bends.map(|(first, bend)| {
                let mut pose = *theta;
                pose[i] = first - o1;
                pose[j] = bend + (o1 - o2) - held_between;
                pose.map(wrap_angle)
            })
        })
    }

    /// `theta` projected onto the family of `goal`: the joints but the `free` pair kept, the
    /// pair re-closed ([`Family::closures`]), the elbow nearer `theta` ([`joint_change`]; `+` on
    /// a tie). `None` where [`Family::closures`] is.
    pub fn project<const N: usize>(
        &self,
        theta: &[f32; N],
        free: [usize; 2],
        goal: Vec2,
    ) -> Option<[f32; N]> {
        self.closures(theta, free, goal)
            .map(|both| nearer(theta, both))
    }

    /// A walk along the family of `goal` from `from` to `to` in `steps` equal steps: the held
    /// joints (all but `free`) turn the short way round from `from`'s angles to `to`'s, and each
    /// step's pose is the projection of the last ([`Family::project`]), so the elbow stays on
    /// its side unless the other is nearer. Every step, the last included, must pass
    /// `feasible(last, pose)` (the caller's check: limits, collisions, how far the step moved:
    /// where the free pair passes through a fold, the two elbows meet and the pose there can
    /// swing); `None` where one does not or where a step is beyond reach. The walk ends on
    /// `to`'s held angles; it reaches `to` itself where `to` is on the walk's elbow.
    ///
    /// ```
    /// use glam::Vec2;
    /// use ldl_ik::geometry::Family;
    /// let lengths = [3.0 / 7.0; 7];
    /// let family = Family::new(&lengths);
    /// let from = [0.2, 0.3, -0.4, 0.5, 0.1, 0.6, -1.4];
    /// let goal = family.end_effector(&from);
    /// // Another pose of the same goal: joints 3 and 4 turned, the last two re-closed.
    /// let mut to = from;
    /// (to[3], to[4]) = (to[3] + 0.3, to[4] - 0.3);
    /// let to = family.project(&to, [5, 6], goal).unwrap();
    /// let small = |a: &[f32; 7], b: &[f32; 7]| ldl_ik::geometry::joint_change(a, b) < 0.5;
    /// let walk = family.walk(&from, &to, [5, 6], goal, 20, small).unwrap();
    /// assert_eq!(walk.len(), 20);
    /// assert!(walk.iter().all(|p| (family.end_effector(p) - goal).length() < 1e-4));
    /// ```
    pub fn walk<const N: usize>(
        &self,
        from: &[f32; N],
        to: &[f32; N],
        free: [usize; 2],
        goal: Vec2,
        steps: usize,
        mut feasible: impl FnMut(&[f32; N], &[f32; N]) -> bool,
    ) -> Option<Vec<[f32; N]>> {
        let mut pose = *from;
        (1..=steps)
            .map(|s| {
                let share = s as f32 / steps as f32;
                let mut held = pose;
                for k in (0..N).filter(|k| !free.contains(k)) {
                    held[k] = from[k] + wrap_angle(to[k] - from[k]) * share;
                }
                let next = self.project(&held, free, goal)?;
                feasible(&pose, &next).then(|| {
                    pose = next;
                    next
                })
            })
            .collect()
    }

    /// [`at_limits`] of `theta`, and where that leaves two joints away from a limit, those two
    /// (the last such pair) re-closed on `goal` ([`Family::project`]): the pose the network
    /// meant there, without its margin. Putting a joint at its limit alone leaves the hand off
    /// the goal by the margin times the joint's lever; re-closed, the hand is on the goal. With
    /// fewer than two joints left free, or the goal beyond their reach, it is [`at_limits`]
    /// itself. `None` where no joint is near a limit.
    ///
    /// ```
    /// use glam::Vec2;
    /// let arm = ldl_ik::Arm::default();
    /// let max = 2.0;
    /// // A goal that needs the base joint at its limit, and a pose the network might give
    /// // for it: the base joint held 0.02 rad inside, the hand centimetres off.
    /// let goal = arm.end_effector(&[max, -0.35, -0.2]);
    /// let network = [1.98, -0.34, -0.2];
    /// assert!((arm.end_effector(&network) - goal).length() > 0.02);
    /// let pose = arm.family().at_limits_on(&network, max, goal).unwrap();
    /// assert_eq!(pose[0], max);
    /// assert!((arm.end_effector(&pose) - goal).length() < 1e-4);
    /// assert!(ldl_ik::geometry::joint_change(&pose, &network) < 0.5);
    /// assert_eq!(arm.family().at_limits_on(&[0.3, -1.9, 1.0], max, goal), None);
    /// ```
    pub fn at_limits_on<const N: usize>(
        &self,
        theta: &[f32; N],
        max: f32,
        goal: Vec2,
    ) -> Option<[f32; N]> {
        let at = at_limits(theta, max)?;
        let mut away = (0..N).rev().filter(|&j| !near_limit(theta[j], max));
        let (Some(second), Some(first)) = (away.next(), away.next()) else {
            return Some(at);
        };
        let both = self.closures(&at, [first, second], goal);
        Some(both.map_or(at, |both| nearer(theta, both)))
    }

    /// `theta` with its base joint turned the least way round that puts p1, the first joint,
    /// `clear` metres outside `circle`, and the last two joints re-closed on `goal`
    /// ([`Family::project`]): a pose the network meant on its branch, where its first joint
    /// ended up inside an obstacle. p1 moves on a circle of radius `lengths[0]` about the base,
    /// so the base angles that put it inside are one arc, and turning to the nearer end of that
    /// arc is the least turn that gets it out. `None` where p1 is already `clear` outside, where
    /// no base angle gets it out (the circle covers all of p1's circle), or where the goal is
    /// beyond the last two links' reach from there.
    ///
    /// ```
    /// use glam::Vec2;
    /// let arm = ldl_ik::Arm::default();
    /// let circle = ldl_ik::Circle::try_new(Vec2::new(0.0, 1.1), 0.3).unwrap();
    /// let inside = [1.5, -0.6, -0.4]; // p1 at (0.07, 1.0), inside the circle
    /// let goal = arm.end_effector(&inside);
    /// let pose = arm.family().turned_clear(&inside, &circle, 0.001, goal).unwrap();
    /// assert!(circle.clearance(arm.joint_positions(&pose)[0]) >= 0.0009);
    /// assert!((arm.end_effector(&pose) - goal).length() < 1e-4);
    /// assert_eq!(arm.family().turned_clear(&pose, &circle, 0.0, goal), None); // out already
    /// ```
    pub fn turned_clear<const N: usize>(
        &self,
        theta: &[f32; N],
        circle: &Circle,
        clear: f32,
        goal: Vec2,
    ) -> Option<[f32; N]> {
        if N < 3 || self.lengths.len() != N {
            return None;
        }
        let (l0, c, radius) = (self.lengths[0], circle.center, circle.radius + clear);
        if (l0 * Vec2::from_angle(theta[0]) - c).length() >= radius {
            return None;
        }
        // |l0·u(a) − c| = radius where cos(a − α) = κ (α: the centre's direction).
        let d = c.length();
        let kappa = (l0 * l0 + d * d - radius * radius) / (2.0 * l0 * d);
        if !(-1.0..1.0).contains(&kappa) {
            return None;
        }
        let (alpha, beta) = (c.y.atan2(c.x), kappa.acos());
        let turn = |a: f32| wrap_angle(a - theta[0]).abs();
        let (a, b) = (alpha - beta, alpha + beta);
        let mut turned = *theta;
        turned[0] = wrap_angle(if turn(a) <= turn(b) { a } else { b });
        let both = self.closures(&turned, [N - 2, N - 1], goal)?;
        Some(nearer(theta, both))
    }

    /// The end effector (metres) of pose `theta`; the origin where `N` is not the chain's
    /// number of links.
    pub fn end_effector<const N: usize>(&self, theta: &[f32; N]) -> Vec2 {
        if self.lengths.len() != N {
            return Vec2::ZERO;
        }
        let mut phi = 0.0f32;
        self.lengths
            .iter()
            .zip(theta)
            .fold(Vec2::ZERO, |p, (l, a)| {
                phi += a;
                p + *l * Vec2::from_angle(phi)
            })
    }
}

impl Arm {
    /// The family of poses that reach a goal ([`Family`]), for this arm's links.
    pub fn family(&self) -> Family<'_> {
        Family::new(&self.lengths)
    }

    /// The poses that put the end effector on `goal` with joint `joint` held at `angle`
    /// (radians): the other two joints re-closed ([`Family::closures`]), one pose per bend;
    /// `None` where the goal is beyond their reach (or `joint` is not one). A path that rides a
    /// joint limit moves on such poses.
    ///
    /// ```
    /// let arm = ldl_ik::Arm::default();
    /// let goal = glam::Vec2::new(1.2, 1.5);
    /// for pose in arm.with_joint_at(2, -2.0, goal).unwrap() {
    ///     assert_eq!(pose[2], -2.0);
    ///     assert!((arm.end_effector(&pose) - goal).length() < 1e-5);
    /// }
    /// ```
    pub fn with_joint_at(&self, joint: usize, angle: f32, goal: Vec2) -> Option<[[f32; DOF]; 2]> {
        let free = match joint {
            0 => [1, 2],
            1 => [0, 2],
            2 => [0, 1],
            _ => return None,
        };
        let mut theta = [0.0; DOF];
        theta[joint] = angle;
        self.family().closures(&theta, free, goal)
    }
}

/// Of two poses, the one nearer `theta` ([`joint_change`]; the first on a tie).
pub(crate) fn nearer<const N: usize>(theta: &[f32; N], [a, b]: [[f32; N]; 2]) -> [f32; N] {
    if joint_change(&a, theta) <= joint_change(&b, theta) {
        a
    } else {
        b
    }
}

/// A two-link arm (lengths `a`, `b`, base at the origin) reaching `target`: per bend, the
/// first link's angle and the relative bend, both bends; `None` beyond its reach.
fn two_link(a: f32, b: f32, target: Vec2) -> Option<[(f32, f32); 2]> {
    let cos = (target.length_squared() - a * a - b * b) / (2.0 * a * b);
    if !(a > 0.0 && b > 0.0 && (-1.0..=1.0).contains(&cos)) {
        return None;
    }
    let direction = target.y.atan2(target.x);
    Some([1.0f32, -1.0].map(|side| {
        let bend = side * cos.acos();
        (direction - (b * bend.sin()).atan2(a + b * bend.cos()), bend)
    }))
}

/// How near a limit (radians, either side of it) a joint must be for [`at_limits`] to put it
/// there: twice the margin (0.02 rad) by which the `ours` recipe's hinge penalty holds joints
/// inside their limits.
pub const LIMIT_BAND_RAD: f32 = 0.04;

/// `theta` with every joint within [`LIMIT_BAND_RAD`] of a limit `±max` put at it; `None` if no
/// joint is that near one. The network learnt to keep its joints a margin inside their limits,
/// so where a goal needs a joint at its limit (the edge of the workspace the limits leave) its
/// hypotheses miss by that margin times the joint's lever, up to a few cm: this is the
/// hypothesis without the margin, another candidate for the path programme and
/// [`solve_near`](crate::solve_near) where the others miss or jump.
///
/// ```
/// use ldl_ik::geometry::{at_limits, LIMIT_BAND_RAD};
/// let max = 2.0;
/// assert_eq!(at_limits(&[0.3, -1.98, 2.01], max), Some([0.3, -2.0, 2.0]));
/// assert_eq!(at_limits(&[0.3, -1.9, 1.0], max), None);
/// assert!(at_limits(&[max - LIMIT_BAND_RAD - 1e-3, 0.0, 0.0], max).is_none());
/// ```
pub fn at_limits<const N: usize>(theta: &[f32; N], max: f32) -> Option<[f32; N]> {
    let mut out = *theta;
    let mut any = false;
    for a in &mut out {
        if near_limit(*a, max) {
            *a = max.copysign(*a);
            any = true;
        }
    }
    any.then_some(out)
}

/// Whether joint angle `a` is within [`LIMIT_BAND_RAD`] of a limit `±max`.
fn near_limit(a: f32, max: f32) -> bool {
    (a.abs() - max).abs() < LIMIT_BAND_RAD
}

/// One of the two reflections of a pose that keep its end effector where it is: two links in a
/// row folded the other way across the line between their ends. With the mirror image across
/// the base–goal line these give up to six poses per hypothesis at its end effector, on other
/// solution branches (the path programme's extra candidates, `solve_path`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Fold {
    /// Links 1 and 2 folded across the line from the base to p2: joint 2 bent the other way,
    /// link 3 kept.
    Inner,
    /// Links 2 and 3 folded across the line from p1 to the end effector: joint 3 bent the
    /// other way, link 1 kept.
    Outer,
}

impl Fold {
    /// Both folds, in candidate order.
    pub const BOTH: [Fold; 2] = [Fold::Inner, Fold::Outer];

    /// One word: `inner` or `outer`.
    pub fn name(self) -> &'static str {
        match self {
            Fold::Inner => "inner",
            Fold::Outer => "outer",
        }
    }

    /// `theta` (radians) folded, with its points (p1, p2, end effector) reflected from
    /// `points`, `theta`'s own: no forward kinematics. Angles are wrapped into [-π, π]; the
    /// end effector is `points[2]` unchanged.
    ///
    /// ```
    /// use ldl_ik::geometry::Fold;
    /// use ldl_ik::Arm;
    /// let arm = Arm::default();
    /// let theta = [0.4, 0.9, -1.3];
    /// for fold in Fold::BOTH {
    ///     let (folded, points) = fold.apply(&theta, &arm.joint_positions(&theta));
    ///     let fk = arm.joint_positions(&folded);
    ///     assert!(fk.iter().zip(&points).all(|(a, b)| (*a - *b).length() < 1e-5));
    ///     assert!((fk[2] - arm.end_effector(&theta)).length() < 1e-5);
    /// }
    /// ```
    pub fn apply(self, theta: &[f32; DOF], points: &[Vec2; DOF]) -> ([f32; DOF], [Vec2; DOF]) {
        let [p1, p2, end] = *points;
        let [t0, t1, t2] = *theta;
        // `q` reflected across the line through `a` at `angle` radians: the same line the
        // angles are reflected across, also where its two ends coincide (`atan2(0, 0)` is 0).
        let reflect = |q: Vec2, a: Vec2, angle: f32| {
            let d = Vec2::from_angle(angle);
            let v = q - a;
            a + 2.0 * v.dot(d) * d - v
        };
        match self {
            Fold::Inner => {
                // Links 1 and 2 reflected across the base–p2 line at angle ψ: each absolute
                // angle a becomes 2ψ − a; link 3's absolute angle is kept.
                let psi = p2.y.atan2(p2.x);
                let (a1, a2) = (2.0 * psi - t0, 2.0 * psi - (t0 + t1));
                let theta = [a1, a2 - a1, t0 + t1 + t2 - a2].map(wrap_angle);
                (theta, [reflect(p1, Vec2::ZERO, psi), p2, end])
            }
            Fold::Outer => {
                let d = end - p1;
                let phi = d.y.atan2(d.x);
                let a2 = 2.0 * phi - (t0 + t1);
                let theta = [t0, a2 - t0, -t2].map(wrap_angle);
                (theta, [p1, reflect(p2, p1, phi), end])
            }
        }
    }
}

#[cfg(test)]
#[path = "family_tests.rs"]
mod tests;
