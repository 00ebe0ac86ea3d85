//! The planar serial arm and its forward kinematics, scalar and batched.

use candle_core::{Device, Tensor};
use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::geometry::Circle;
use crate::Result;

/// Number of joints (and links) of the arm.
pub const DOF: usize = 3;

/// `a` (radians, finite) turned by whole turns into [-π, π]: one definition of "the same angle",
/// used by the short way round between two poses and by the mirrored pose.
///
/// Every angle the crate wraps is within a turn or two of the range (a difference of two
/// wrapped angles, a network's output), so that case is a comparison and a subtraction; any
/// other value falls back to the remainder.
pub(crate) fn wrap_angle(a: f32) -> f32 {
    use std::f32::consts::{PI, TAU};
    if (-PI..=PI).contains(&a) {
        a
    } else if (PI..=3.0 * PI).contains(&a) {
        a - TAU
    } else if (-3.0 * PI..-PI).contains(&a) {
        a + TAU
    } else {
        (a + PI).rem_euclid(TAU) - PI
    }
}

/// The largest change of any joint from `a` to `b` (radians), each joint's change taken the
/// short way round (a joint turned by 2π is where it was).
pub fn joint_change(a: &[f32; DOF], b: &[f32; DOF]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| wrap_angle(y - x).abs())
        .fold(0.0, f32::max)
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
pub fn at_limits(theta: &[f32; DOF], max: f32) -> Option<[f32; DOF]> {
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

/// Of the two bends [`Arm::with_joint_at`] gives, the one nearer `theta` ([`joint_change`]; the
/// first on a tie).
pub(crate) fn nearer(theta: &[f32; DOF], [a, b]: [[f32; DOF]; 2]) -> [f32; DOF] {
    if joint_change(&a, theta) <= joint_change(&b, theta) {
        a
    } else {
        b
    }
}

/// Whether joint angle `a` is within [`LIMIT_BAND_RAD`] of a limit `±max`.
fn near_limit(a: f32, max: f32) -> bool {
    (a.abs() - max).abs() < LIMIT_BAND_RAD
}

/// A planar serial arm with its base at the origin and relative joint angles.
///
/// Joint `j`'s absolute angle is `θ0 + … + θj`; link `j` has length `lengths[j]` metres.
/// The checked points are the ends of the links: p1, p2 and the end effector.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Arm {
    /// Link lengths in metres, base to tip.
    pub lengths: [f32; DOF],
}

impl Default for Arm {
    /// The paper's arm: three links of 1.0 m.
    fn default() -> Self {
        Self {
            lengths: [1.0; DOF],
        }
    }
}

impl Arm {
    /// An arm with the given link lengths (metres).
    pub fn new(lengths: [f32; DOF]) -> Self {
        Self { lengths }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        DOF
    }

    /// Total reach in metres: the sum of the link lengths.
    pub fn reach(&self) -> f32 {
        self.lengths.iter().sum()
    }

    /// The checked points p1, p2 and the end effector (metres) for relative angles `theta` (radians).
    ///
    /// ```
    /// let arm = ldl_ik::Arm::default();
    /// let [_, _, ee] = arm.joint_positions(&[0.0, 0.0, 0.0]);
    /// assert!((ee - glam::Vec2::new(3.0, 0.0)).length() < 1e-6);
    /// ```
    pub fn joint_positions(&self, theta: &[f32; DOF]) -> [Vec2; DOF] {
        let mut phi = 0.0f32;
        let mut p = Vec2::ZERO;
        std::array::from_fn(|j| {
            phi += theta[j];
            p += self.lengths[j] * Vec2::from_angle(phi);
            p
        })
    }

    /// The end effector position (metres).
    pub fn end_effector(&self, theta: &[f32; DOF]) -> Vec2 {
        self.joint_positions(theta)[DOF - 1]
    }

    /// The poses that put the end effector on `goal` with joint `joint` held at `angle`
    /// (radians): the other two joints by the closed-form two-link solution, one pose per bend
    /// of that two-link arm; `None` where the goal is beyond its reach (or `joint` is not one).
    /// Angles are wrapped into [-π, π]. A path that rides a joint limit moves on such poses.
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
        let [l0, l1, l2] = self.lengths;
        let (c, s) = (angle.cos(), angle.sin());
        // Two links in a row held rigid act as one, `v` from its start to its end.
        let rigid = |first: f32, second: f32| Vec2::new(first + second * c, second * s);
        let solve = |a: f32, b: f32, target: Vec2, pose: &dyn Fn(f32, f32) -> [f32; DOF]| {
            two_link(a, b, target).map(|o| o.map(|(first, bend)| pose(first, bend).map(wrap_angle)))
        };
        match joint {
            0 => {
                let local = Vec2::from_angle(-angle).rotate(goal - l0 * Vec2::from_angle(angle));
                solve(l1, l2, local, &|first, bend| [angle, first, bend])
            }
            1 => {
                let v = rigid(l0, l1);
                let offset = v.y.atan2(v.x);
                solve(v.length(), l2, goal, &|first, bend| {
                    [first - offset, angle, bend + offset - angle]
                })
            }
            2 => {
                let v = rigid(l1, l2);
                let offset = v.y.atan2(v.x);
                solve(l0, v.length(), goal, &|first, bend| {
                    [first, bend - offset, angle]
                })
            }
            _ => None,
        }
    }

    /// [`at_limits`] of `theta`, and where that puts one joint at its limit, the other two
    /// re-closed on `goal` by the closed-form two-link solution ([`Arm::with_joint_at`]), the
    /// bend nearer the pose: the pose the network meant there, without its margin. Putting the
    /// joint at the limit alone leaves the hand off the goal by the margin times the joint's
    /// lever (the other joints were set for the joint where the network held it); re-closed,
    /// the hand is on the goal. With two or three joints near a limit (no freedom left to
    /// re-close), or the goal beyond the other two links' reach, it is [`at_limits`] itself.
    /// `None` where no joint is near a limit.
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
    /// let pose = arm.at_limits_on(&network, max, goal).unwrap();
    /// assert_eq!(pose[0], max);
    /// assert!((arm.end_effector(&pose) - goal).length() < 1e-4);
    /// assert!(ldl_ik::geometry::joint_change(&pose, &network) < 0.5);
    /// assert_eq!(arm.at_limits_on(&[0.3, -1.9, 1.0], max, goal), None);
    /// ```
    pub fn at_limits_on(&self, theta: &[f32; DOF], max: f32, goal: Vec2) -> Option<[f32; DOF]> {
        let at = at_limits(theta, max)?;
        let mut near = (0..DOF).filter(|&j| near_limit(theta[j], max));
        let (Some(j), None) = (near.next(), near.next()) else {
            return Some(at);
        };
        let Some(bends) = self.with_joint_at(j, at[j], goal) else {
            return Some(at);
        };
        Some(nearer(theta, bends))
    }

    /// `theta` with its base joint turned the least way round that puts p1, the first joint,
    /// `clear` metres outside `circle`, and the other two joints re-closed on `goal` by the
    /// closed-form two-link solution ([`Arm::with_joint_at`]), the bend nearer `theta`: a pose
    /// the network meant on its branch, where its first joint ended up inside an obstacle. p1
    /// moves on a circle of radius `lengths[0]` about the base, so the base angles that put it
    /// inside are one arc, and turning to the nearer end of that arc is the least turn that
    /// gets it out. `None` where p1 is already `clear` outside, where no base angle gets it
    /// out (the circle covers all of p1's circle), or where the goal is beyond the other two
    /// links' reach from there.
    ///
    /// ```
    /// use glam::Vec2;
    /// let arm = ldl_ik::Arm::default();
    /// let circle = ldl_ik::Circle::try_new(Vec2::new(0.0, 1.1), 0.3).unwrap();
    /// let inside = [1.5, -0.6, -0.4]; // p1 at (0.07, 1.0), inside the circle
    /// let goal = arm.end_effector(&inside);
    /// let pose = arm.turned_clear(&inside, &circle, 0.001, goal).unwrap();
    /// assert!(circle.clearance(arm.joint_positions(&pose)[0]) >= 0.0009);
    /// assert!((arm.end_effector(&pose) - goal).length() < 1e-4);
    /// assert_eq!(arm.turned_clear(&pose, &circle, 0.0, goal), None); // out already
    /// ```
    pub fn turned_clear(
        &self,
        theta: &[f32; DOF],
        circle: &Circle,
        clear: f32,
        goal: Vec2,
    ) -> Option<[f32; DOF]> {
        let (l0, c, radius) = (self.lengths[0], circle.center, circle.radius + clear);
        if (self.joint_positions(theta)[0] - c).length() >= radius {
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
        let base = if turn(a) <= turn(b) { a } else { b };
        let bends = self.with_joint_at(0, wrap_angle(base), goal)?;
        Some(nearer(theta, bends))
    }

    /// The checked points of [`Arm::joint_positions`] and their Jacobians (metres per radian):
    /// `jacobians[i][j] = ∂p_i/∂θ_j`, zero for `j > i`.
    ///
    /// Joint `j` rotates everything beyond it about its own position, so the column is the
    /// perpendicular of `p_i − p_{j−1}` (with `p_{−1}` the base): no second forward kinematics.
    ///
    /// ```
    /// let arm = ldl_ik::Arm::default();
    /// let (points, jac) = arm.joint_jacobians(&[0.0, 0.0, 0.0]);
    /// assert!((points[2] - glam::Vec2::new(3.0, 0.0)).length() < 1e-6);
    /// assert!((jac[2][0] - glam::Vec2::new(0.0, 3.0)).length() < 1e-6);
    /// assert_eq!(jac[0][1], glam::Vec2::ZERO);
    /// ```
    pub fn joint_jacobians(&self, theta: &[f32; DOF]) -> ([Vec2; DOF], [[Vec2; DOF]; DOF]) {
        let points = self.joint_positions(theta);
        let jacobians = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                if j > i {
                    Vec2::ZERO
                } else {
                    let pivot = if j == 0 { Vec2::ZERO } else { points[j - 1] };
                    (points[i] - pivot).perp()
                }
            })
        });
        (points, jacobians)
    }

    /// The same forward kinematics as [`Arm::joint_positions`], batched and differentiable.
    ///
    /// `theta` is `[N, DOF]`; returns `(x, y)`, each `[N, DOF]`, column `j` the point at the end of link `j`.
    pub fn joint_positions_tensor(&self, theta: &Tensor) -> Result<(Tensor, Tensor)> {
        let dev = theta.device();
        let upper = upper_ones(dev)?;
        let lengths = Tensor::new(&self.lengths, dev)?.unsqueeze(0)?;
        let phi = theta.matmul(&upper)?;
        let x = phi.cos()?.broadcast_mul(&lengths)?.matmul(&upper)?;
        let y = phi.sin()?.broadcast_mul(&lengths)?.matmul(&upper)?;
        Ok((x, y))
    }
}

/// `U[i][j] = 1` for `i <= j`: `v · U` is the running sum of `v`.
fn upper_ones(dev: &Device) -> Result<Tensor> {
    let mut u = [[0f32; DOF]; DOF];
    for (i, row) in u.iter_mut().enumerate() {
        for v in row.iter_mut().skip(i) {
            *v = 1.0;
        }
    }
    Ok(Tensor::new(&u, dev)?)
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

#[cfg(test)]
mod tests {
    use std::f32::consts::{PI, TAU};

    use glam::Vec2;

    use super::{at_limits, joint_change, wrap_angle, Arm, Circle, Fold, DOF, LIMIT_BAND_RAD};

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
            pose[j] = (max - LIMIT_BAND_RAD * ((i % 7) as f32 / 7.0 - 0.3))
                .copysign((i as f32 * 1.3).sin());
            let goal = arm.end_effector(&pose) + 0.03 * Vec2::from_angle(i as f32);
            let out = arm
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
        assert_eq!(arm.at_limits_on(&two, max, goal), at_limits(&two, max));
        assert_eq!(arm.at_limits_on(&[0.1, 0.2, 0.3], max, goal), None);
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
            let Some(out) = arm.turned_clear(&pose, &circle, clear, goal) else {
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
            arm.turned_clear(&pose, &all, clear, arm.end_effector(&pose)),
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

    #[test]
    fn wrap_angle_turns_by_whole_turns_into_the_range() {
        assert_eq!(wrap_angle(0.25), 0.25);
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(PI + 0.5) - (0.5 - PI)).abs() < 1e-6);
        assert!((wrap_angle(-PI - 0.5) - (PI - 0.5)).abs() < 1e-6);
        // Far outside the range: the remainder, a whole number of turns away.
        for a in [10.0 * PI + 0.3, -7.5 * PI, 1e4] {
            let w = wrap_angle(a);
            assert!((-PI..=PI).contains(&w), "{a} wrapped to {w}");
            let turns = (a - w) / TAU;
            assert!((turns - turns.round()).abs() < 1e-3, "{a} wrapped to {w}");
        }
        // The quick branches agree with the remainder wherever both apply.
        for i in -3000..=3000 {
            let a = i as f32 * 3.0 * PI / 3000.0;
            let slow = (a + PI).rem_euclid(TAU) - PI;
            let d = (wrap_angle(a) - slow).abs();
            assert!(
                d < 1e-5 || (TAU - d).abs() < 1e-5,
                "{a}: {} vs {slow}",
                wrap_angle(a)
            );
        }
    }
}
