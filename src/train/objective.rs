//! The Lagrangian of Eq. 11 (and our variants) over a batch, and the validation pass that
//! drives the multiplier updates of Eq. 13.

use candle_core::{DType, Tensor, D};

use crate::geometry::{Arm, DOF};
use crate::network::Mlp;
use crate::task::quantile;
use crate::task::Slopes;
use crate::task::Task;
use crate::task::{constraint_values_tensor, score_of, Constraint, Constraints};
use crate::Result;

use super::data::{Batch, Data};
use super::settings::{DualRule, Penalty, PositionLoss, Reduce, Settings};

/// Unit slopes: the core's constraint values then are the raw violation amounts `v`.
const RAW: Slopes = Slopes::RAW;

/// Keeps the gradient of ‖Δ‖ = √(2·0.5‖Δ‖²) finite at the goal (m²).
const DISTANCE_EPS: f64 = 1e-10;

/// The loss and the validation statistics of one task under one set of settings.
#[derive(Debug)]
pub struct Objective {
    task: Task,
    arm: Arm,
    settings: Settings,
    /// The task's constraints, in multiplier order.
    constraints: Constraints,
    /// Margin of each constraint in multiplier order (0 for the position term).
    margins: Vec<f32>,
}

/// What the validation pass measured (network alone, head chosen as the solver chooses it);
/// flattened into each record of the trainer's metrics log.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Validation {
    /// Mean Euclidean end-effector error (cm); `err_cm_mean` in logs written before the name
    /// was shared with `Summary`.
    #[serde(alias = "err_cm_mean")]
    pub pos_err_cm_mean: f64,
    /// Median error (cm).
    #[serde(alias = "err_cm_median")]
    pub pos_err_cm_median: f64,
    /// Instances with any joint past its limit (%), if the task has limits.
    #[serde(alias = "jl_pct")]
    pub jl_violation_pct: Option<f64>,
    /// Instances with any checked point inside an obstacle (%), if the task has obstacles.
    pub collision_pct: Option<f64>,
    /// Per constraint (multiplier order, position first: error > 1 cm) the violation rate (%).
    pub violation_pct: Vec<f64>,
    /// Per constraint the signal the dual rule ascends on.
    #[serde(skip)]
    pub dual_signal: Vec<f64>,
}

impl Objective {
    /// The objective of `task` under `settings`.
    pub fn new(task: Task, settings: Settings) -> Self {
        let constraints = Constraints::of(&task);
        let margins = constraints.iter().map(|c| settings.margin(c)).collect();
        Self {
            task,
            arm: Arm::default(),
            settings,
            constraints,
            margins,
        }
    }

    /// Constraints per instance.
    pub fn constraints(&self) -> usize {
        self.constraints.len()
    }

    /// Constraint values of every (instance, head): `[B·H, C]`, raw amounts (`slopes` = RAW) or g.
    fn values(
        &self,
        out: &Tensor,
        batch: &Batch,
        slopes: Option<(Slopes, Slopes)>,
    ) -> Result<Tensor> {
        let (b, hd) = out.dims2()?;
        let heads = hd / DOF;
        let theta = out.reshape((b * heads, DOF))?;
        let expand = |t: &Tensor| -> Result<Tensor> {
            if heads == 1 {
                return Ok(t.clone());
            }
            let mut dims = t.dims().to_vec();
            dims.insert(1, heads);
            let e = t
                .unsqueeze(1)?
                .broadcast_as(dims.as_slice())?
                .contiguous()?;
            dims.remove(1);
            dims[0] = b * heads;
            Ok(e.reshape(dims.as_slice())?)
        };
        let goal = expand(&batch.goal)?;
        let obstacles = if self.task.obstacle_count() == 0 {
            Tensor::zeros((b * heads, 0, 3), DType::F32, out.device())?
        } else {
            expand(&batch.obstacles)?
        };
        let (joint, obstacle) = slopes.unwrap_or((RAW, RAW));
        constraint_values_tensor(
            &self.task, &self.arm, &theta, &goal, &obstacles, joint, obstacle,
        )
    }

    /// The training loss of a batch: per (instance, head) Lagrangian, winner-takes-all over heads.
    pub fn loss(&self, mlp: &Mlp, batch: &Batch, lambda: &[f32]) -> Result<Tensor> {
        let s = &self.settings;
        let out = mlp.forward(&batch.rows)?;
        let (b, hd) = out.dims2()?;
        let heads = hd / DOF;
        let c = self.constraints();
        let dev = out.device();
        let per = match s.penalty {
            Penalty::Paper => {
                let g = self.values(
                    &out,
                    batch,
                    Some((self.task.joint_slopes, self.task.obstacle_slopes)),
                )?;
                let lam = Tensor::from_slice(lambda, (1, c), dev)?;
                g.broadcast_mul(&lam)?.sum(1)?
            }
            Penalty::Hinge => {
                let v = self.values(&out, batch, None)?;
                let half_sq = v.narrow(1, 0, 1)?.squeeze(1)?;
                let pos = match s.position_loss {
                    PositionLoss::Squared => half_sq,
                    PositionLoss::Distance => ((half_sq * 2.0)? + DISTANCE_EPS)?.sqrt()?,
                };
                let mut per = (pos * lambda[0] as f64)?;
                if c > 1 {
                    let margins = Tensor::from_slice(&self.margins[1..], (1, c - 1), dev)?;
                    let lam = Tensor::from_slice(&lambda[1..], (1, c - 1), dev)?;
                    let hinge = v.narrow(1, 1, c - 1)?.broadcast_add(&margins)?.relu()?;
                    per = (per + hinge.broadcast_mul(&lam)?.sum(1)?)?;
                    if s.quadratic > 0.0 {
                        per = (per + (hinge.sqr()?.sum(1)? * (0.5 * s.quadratic))?)?;
                    }
                }
                per
            }
        };
        let per = per.reshape((b, heads))?;
        let per_instance = if heads == 1 {
            per.squeeze(1)?
        } else {
            // The winner's gradient only (mask from detached values), plus a little of every head's.
            let d = per.detach();
            let min = d.min_keepdim(1)?;
            let mask = d.broadcast_eq(&min)?.to_dtype(DType::F32)?;
            let win = ((&per * &mask)?.sum(1)? / mask.sum(1)?)?;
            if s.wta_others > 0.0 {
                (win + (per.mean(1)? * s.wta_others)?)?
            } else {
                win
            }
        };
        Ok(match s.reduce {
            Reduce::Sum => per_instance.sum_all()?,
            Reduce::Mean => per_instance.mean_all()?,
        })
    }

    /// Scores the current network on `data` and computes the dual rule's signal.
    pub fn validate(&self, mlp: &Mlp, data: &Data) -> Result<Validation> {
        self.validate_outputs(&mlp.forward(&data.rows)?, data)
    }

    /// [`Objective::validate`] from the network's `[N, heads × DOF]` angles `out` on `data`
    /// (computed by any forward pass: candle's or the kernel's).
    pub fn validate_outputs(&self, out: &Tensor, data: &Data) -> Result<Validation> {
        let batch = data.all()?;
        let heads = out.dim(D::Minus1)? / DOF;
        let c = self.constraints();
        let raw: Vec<f32> = self.values(out, &batch, None)?.flatten_all()?.to_vec1()?;
        let signed: Vec<f32> = self
            .values(
                out,
                &batch,
                Some((self.task.joint_slopes, self.task.obstacle_slopes)),
            )?
            .flatten_all()?
            .to_vec1()?;
        let n = data.len;
        let kinds: Vec<Constraint> = self.constraints.iter().collect();
        let mut errors = Vec::with_capacity(n);
        let mut violated = vec![0usize; c];
        let (mut jl, mut col) = (0usize, 0usize);
        let mut signal = vec![0f64; c];
        for i in 0..n {
            // The head the solver would pick (crate::selection_score, from the raw values).
            let score = |h: usize| {
                let row = &raw[(i * heads + h) * c..][..c];
                score_of((2.0 * row[0]).max(0.0).sqrt(), row[1..].iter().copied())
            };
            let best = (0..heads)
                .min_by(|&a, &b| score(a).total_cmp(&score(b)))
                .expect("invariant: at least one head");
            let row = &raw[(i * heads + best) * c..][..c];
            let g = &signed[(i * heads + best) * c..][..c];
            let err = (2.0 * row[0] as f64).max(0.0).sqrt();
            errors.push(err * 100.0);
            if err > 0.01 {
                violated[0] += 1;
            }
            for j in 1..c {
                if row[j] > 0.0 {
                    violated[j] += 1;
                }
            }
            let violated_where = |kind: fn(&Constraint) -> bool| {
                kinds.iter().zip(row).any(|(c, &v)| kind(c) && v > 0.0)
            };
            if violated_where(Constraint::is_joint_limit) {
                jl += 1;
            }
            if violated_where(Constraint::is_collision) {
                col += 1;
            }
            for j in 0..c {
                signal[j] += match self.settings.dual {
                    DualRule::Signed => g[j] as f64,
                    DualRule::Violation if j == 0 => row[0] as f64 / n as f64,
                    DualRule::Violation => (row[j] + self.margins[j]).max(0.0) as f64 / n as f64,
                    DualRule::Rate | DualRule::Fixed => 0.0,
                };
            }
        }
        if self.settings.dual == DualRule::Rate {
            signal = violated.iter().map(|&v| v as f64 / n as f64).collect();
        }
        let pct = |k: usize| 100.0 * k as f64 / n as f64;
        let mean = errors.iter().sum::<f64>() / n as f64;
        errors.sort_by(f64::total_cmp);
        Ok(Validation {
            pos_err_cm_mean: mean,
            pos_err_cm_median: quantile(&errors, 0.5),
            jl_violation_pct: kinds
                .iter()
                .any(Constraint::is_joint_limit)
                .then(|| pct(jl)),
            collision_pct: kinds.iter().any(Constraint::is_collision).then(|| pct(col)),
            violation_pct: violated.into_iter().map(pct).collect(),
            dual_signal: signal,
        })
    }

    /// Eq. 13 (or our rule): one multiplier update from a validation pass.
    pub fn update_multipliers(&self, lambda: &mut [f32], validation: &Validation) {
        let s = &self.settings;
        if s.dual == DualRule::Fixed {
            return;
        }
        for (j, l) in lambda.iter_mut().enumerate() {
            if j == 0 && !s.learn_position_multiplier {
                continue;
            }
            *l = (*l as f64 + s.dual_step * validation.dual_signal[j]).max(0.0) as f32;
        }
    }
}
