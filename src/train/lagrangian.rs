//! The training loss of [`Objective::loss`](super::Objective::loss) in plain loops, with its
//! gradient in the network's angles: the same Lagrangian per (instance, head) (distal term,
//! the paper's signed penalties or our hinges with their multipliers and optional squared
//! term), the same winner-takes-all over heads and the same batch reduction, for the kernel's
//! training step ([`super::fast`]). Where candle's autograd picks a side (ReLU and |·| at 0
//! pass the gradient, as `x ≥ 0`), this does too; the tests hold both to each other.

use crate::geometry::{Arm, CollisionModel, DOF};
use crate::task::{Constraints, Slopes, Task};

use super::settings::{Penalty, PositionLoss, Reduce, Settings};

/// Keeps the gradient of ‖Δ‖ = √(2·0.5‖Δ‖²) finite at the goal (m², as `objective.rs`).
const DISTANCE_EPS: f32 = 1e-10;
/// Keeps the gradient of a norm finite at zero (m², as the constraint tensors).
const NORM_EPS: f32 = 1e-12;

/// One task's loss under one set of settings.
#[derive(Clone, Debug)]
pub(crate) struct Lagrangian {
    task: Task,
    arm: Arm,
    settings: Settings,
    /// Margin of each constraint in multiplier order (0 for the position term).
    margins: Vec<f32>,
}

/// The gradient of a loss in one hypothesis's joint points and angles.
#[derive(Default)]
struct Grad {
    px: [f32; DOF],
    py: [f32; DOF],
    theta: [f32; DOF],
}

impl Lagrangian {
    /// The loss of `task` under `settings`.
    pub fn new(task: &Task, settings: &Settings) -> Self {
        let margins = Constraints::of(task)
            .iter()
            .map(|c| settings.margin(c))
            .collect();
        Self {
            task: task.clone(),
            arm: Arm::default(),
            settings: settings.clone(),
            margins,
        }
    }

    /// Multipliers the loss takes (one per constraint).
    pub fn constraints(&self) -> usize {
        self.margins.len()
    }

    /// The batch loss of angles `theta` (`B × heads × DOF`) for `goal` (`B × 2`) and
    /// `obstacles` (`B × K × 3`, the problems' own circles), at multipliers `lambda`; writes
    /// its gradient in `theta` into `d_theta` (same shape).
    pub fn loss(
        &self,
        theta: &[f32],
        goal: &[f32],
        obstacles: &[f32],
        lambda: &[f32],
        d_theta: &mut [f32],
    ) -> f64 {
        let s = &self.settings;
        let b = goal.len() / 2;
        let heads = theta.len() / (b * DOF).max(1);
        let k = self.task.obstacle_count();
        let scale = match s.reduce {
            Reduce::Sum => 1.0,
            Reduce::Mean => 1.0 / b as f32,
        };
        let mut total = 0.0f64;
        let mut per = vec![0f32; heads];
        let mut grads: Vec<Grad> = (0..heads).map(|_| Grad::default()).collect();
        for i in 0..b {
            let g = [goal[2 * i], goal[2 * i + 1]];
            let circles = &obstacles[i * k * 3..][..k * 3];
            for h in 0..heads {
                let t: [f32; DOF] = std::array::from_fn(|j| theta[(i * heads + h) * DOF + j]);
                grads[h] = Grad::default();
                per[h] = self.head(&t, g, circles, lambda, &mut grads[h]);
            }
            // Winner-takes-all: the gradient of the best heads (ties share it), plus a little
            // of every head's.
            let mut weights = vec![1.0f32; heads];
            if heads > 1 {
                let min = per.iter().copied().fold(f32::INFINITY, f32::min);
                let count = per.iter().filter(|&&p| p == min).count() as f32;
                let mut value = 0.0f32;
                for (w, &p) in weights.iter_mut().zip(&per) {
                    *w = if p == min { 1.0 / count } else { 0.0 };
                    value += *w * p;
                }
                if s.wta_others > 0.0 {
                    let others = s.wta_others as f32 / heads as f32;
                    value += others * per.iter().sum::<f32>();
                    weights.iter_mut().for_each(|w| *w += others);
                }
                total += value as f64;
            } else {
                total += per[0] as f64;
            }
            for (h, grad) in grads.iter().enumerate() {
                let d = &mut d_theta[(i * heads + h) * DOF..][..DOF];
                self.to_angles(grad, &theta[(i * heads + h) * DOF..][..DOF], d);
                d.iter_mut().for_each(|x| *x *= weights[h] * scale);
            }
        }
        total * scale as f64
    }

    /// One hypothesis's Lagrangian; adds its gradient in the points and angles to `grad`.
    fn head(
        &self,
        theta: &[f32; DOF],
        goal: [f32; 2],
        own: &[f32],
        lam: &[f32],
        grad: &mut Grad,
    ) -> f32 {
        let s = &self.settings;
        let (px, py) = self.points(theta);
        let (dx, dy) = (px[DOF - 1] - goal[0], py[DOF - 1] - goal[1]);
        let half = (dx * dx + dy * dy) * 0.5;
        // d(position term)/d(half), then onto the hand.
        let (mut per, d_half) = match (s.penalty, s.position_loss) {
            (Penalty::Paper, _) | (Penalty::Hinge, PositionLoss::Squared) => {
                (lam[0] * half, lam[0])
            }
            (Penalty::Hinge, PositionLoss::Distance) => {
                let pos = (half * 2.0 + DISTANCE_EPS).sqrt();
                (pos * lam[0], lam[0] / pos)
            }
        };
        grad.px[DOF - 1] += d_half * dx;
        grad.py[DOF - 1] += d_half * dy;
        let mut c = 1;
        let mut quadratic = 0.0f32;
        // Adds constraint `c`'s penalty at violation amount `v`; returns d(per)/dv.
        let mut penalty = |c: usize, v: f32, slopes: Slopes| -> f32 {
            match s.penalty {
                Penalty::Paper => {
                    per += lam[c] * slopes.apply(v);
                    let up = if v >= 0.0 { slopes.violated } else { 0.0 };
                    let down = if v <= 0.0 { slopes.satisfied } else { 0.0 };
                    lam[c] * (up + down)
                }
                Penalty::Hinge => {
                    let hv = v + self.margins[c];
                    let hinge = hv.max(0.0);
                    per += lam[c] * hinge;
                    let rho = s.quadratic as f32;
                    if rho > 0.0 {
                        quadratic += hinge * hinge;
                    }
                    if hv >= 0.0 {
                        lam[c] + rho * hinge
                    } else {
                        0.0
                    }
                }
            }
        };
        if let Some(max) = self.task.joint_limit() {
            for (&t, g) in theta.iter().zip(&mut grad.theta) {
                let d = penalty(c, t.abs() - max, self.task.joint_slopes);
                *g += if t >= 0.0 { d } else { -d };
                c += 1;
            }
        }
        let scene = self
            .task
            .scene
            .iter()
            .map(|c| [c.center.x, c.center.y, c.radius]);
        let circles = own.chunks_exact(3).map(|o| [o[0], o[1], o[2]]).chain(scene);
        let slopes = self.task.obstacle_slopes;
        for [cx, cy, r] in circles {
            for j in 0..DOF {
                match self.task.collision {
                    CollisionModel::Joints => {
                        let (ex, ey) = (px[j] - cx, py[j] - cy);
                        let dist = (ex * ex + ey * ey + NORM_EPS).sqrt();
                        let d = penalty(c, r - dist, slopes);
                        grad.px[j] -= d * ex / dist;
                        grad.py[j] -= d * ey / dist;
                    }
                    CollisionModel::Arm => {
                        let a = if j == 0 {
                            [0.0; 2]
                        } else {
                            [px[j - 1], py[j - 1]]
                        };
                        let (dist, ga, gb) = segment_distance(a, [px[j], py[j]], [cx, cy]);
                        let v = r - (dist - self.task.link_radius);
                        let d = -penalty(c, v, slopes);
                        if j > 0 {
                            grad.px[j - 1] += d * ga[0];
                            grad.py[j - 1] += d * ga[1];
                        }
                        grad.px[j] += d * gb[0];
                        grad.py[j] += d * gb[1];
                    }
                }
                c += 1;
            }
        }
        debug_assert_eq!(c, self.constraints(), "invariant: one value per constraint");
        if s.quadratic > 0.0 && c > 1 {
            per += quadratic * (0.5 * s.quadratic) as f32;
        }
        per
    }

    /// Joint points of `theta`: `x_j = Σ_{i≤j} l_i cos φ_i`, `φ_i = θ_0 + … + θ_i`.
    fn points(&self, theta: &[f32; DOF]) -> ([f32; DOF], [f32; DOF]) {
        let (mut x, mut y) = ([0f32; DOF], [0f32; DOF]);
        let (mut phi, mut sx, mut sy) = (0f32, 0f32, 0f32);
        for j in 0..DOF {
            phi += theta[j];
            sx += phi.cos() * self.arm.lengths[j];
            sy += phi.sin() * self.arm.lengths[j];
            x[j] = sx;
            y[j] = sy;
        }
        (x, y)
    }

    /// `grad` (in points and angles) onto the angles `theta`, into `out`.
    fn to_angles(&self, grad: &Grad, theta: &[f32], out: &mut [f32]) {
        let mut phi = [0f32; DOF];
        let mut acc = 0f32;
        for j in 0..DOF {
            acc += theta[j];
            phi[j] = acc;
        }
        // Point j depends on link i ≤ j: dφ_i = l_i (−sin φ_i Σ_{j≥i} gx_j + cos φ_i Σ_{j≥i} gy_j),
        // and θ_i moves every φ_j with j ≥ i.
        let (mut cx, mut cy, mut dphi) = (0f32, 0f32, 0f32);
        for i in (0..DOF).rev() {
            cx += grad.px[i];
            cy += grad.py[i];
            let l = self.arm.lengths[i];
            dphi += l * (phi[i].cos() * cy - phi[i].sin() * cx);
            out[i] = dphi + grad.theta[i];
        }
    }
}

/// Distance from the segment `a`–`b` to `p` as `segment_distance_tensor` computes it (its
/// projection clamped by two ReLUs, both norms with their epsilon), and its gradients in `a`
/// and `b`.
fn segment_distance(a: [f32; 2], b: [f32; 2], p: [f32; 2]) -> (f32, [f32; 2], [f32; 2]) {
    let (abx, aby) = (b[0] - a[0], b[1] - a[1]);
    let (apx, apy) = (p[0] - a[0], p[1] - a[1]);
    let len2 = abx * abx + aby * aby + NORM_EPS;
    let t0 = (apx * abx + apy * aby) / len2;
    let t = t0.max(0.0) - (t0 - 1.0).max(0.0);
    let (dx, dy) = (t * abx - apx, t * aby - apy);
    let dist = (dx * dx + dy * dy + NORM_EPS).sqrt();
    // Backward, from d(dist) = 1.
    let (gdx, gdy) = (dx / dist, dy / dist);
    let gt = gdx * abx + gdy * aby;
    let step = |x: f32| if x >= 0.0 { 1.0 } else { 0.0 };
    let gt0 = gt * (step(t0) - step(t0 - 1.0));
    let gdot = gt0 / len2;
    let glen2 = -gt0 * t0 / len2;
    let gapx = -gdx + gdot * abx;
    let gapy = -gdy + gdot * aby;
    let gabx = gdx * t + gdot * apx + glen2 * 2.0 * abx;
    let gaby = gdy * t + gdot * apy + glen2 * 2.0 * aby;
    (dist, [-gabx - gapx, -gaby - gapy], [gabx, gaby])
}
