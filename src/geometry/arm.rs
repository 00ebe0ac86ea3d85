//! The planar serial arm and its forward kinematics, scalar and batched.

use candle_core::{Device, Tensor};
use glam::Vec2;
use serde::{Deserialize, Serialize};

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
pub fn joint_change(a: &[f32], b: &[f32]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| wrap_angle(y - x).abs())
        .fold(0.0, f32::max)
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

#[cfg(test)]
mod tests {
    use std::f32::consts::{PI, TAU};

    use super::wrap_angle;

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
