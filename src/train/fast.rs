//! The training step on the packed kernel: [`Backprop`]'s forward and backward passes, the
//! Lagrangian in plain loops ([`super::lagrangian`]) and Adam as [`super::Adam`] computes it,
//! one implementation for native and wasm with the forward kernel's SIMD dispatch.
//!
//! candle stays the reference: `fast_tests.rs` holds every gradient to candle's autograd on
//! every task, Adam bit for bit to [`super::Adam`] on the same gradients, and a few steps of
//! both trainers to each other. The gradients are not candle's bit for bit (sums run in
//! another order), so a run on this step reproduces a candle run only statistically.

use crate::network::{Backprop, Mlp};
use crate::task::Task;
use crate::Result;

use super::adam::{BETA1, BETA2, EPS};
use super::data::{Batch, Data, FlatBatch};
use super::lagrangian::Lagrangian;
use super::settings::Settings;

/// A network's weights and Adam moments, stepped on the kernel.
#[derive(Clone, Debug)]
pub struct KernelStep {
    net: Backprop,
    loss: Lagrangian,
    /// Adam's moments, one pair per parameter tensor in [`Backprop::parameters_mut`] order.
    m: Vec<Vec<f32>>,
    v: Vec<Vec<f32>>,
    /// Adam steps taken.
    t: u64,
    /// The running average the step shows, where [`Settings::average`] asks for one.
    average: Option<Average>,
    /// The batch as flat values, and the loss's gradient in the angles.
    batch: FlatBatch,
    d_out: Vec<f32>,
}

impl KernelStep {
    /// Steps `mlp`'s current weights (zero moments) on `task`'s loss under `settings`.
    pub fn new(mlp: &Mlp, task: &Task, settings: &Settings) -> Result<Self> {
        let mut net = Backprop::from_mlp(mlp)?;
        let (m, v): (Vec<_>, Vec<_>) = net
            .parameters_mut()
            .map(|(p, _)| (vec![0.0; p.len()], vec![0.0; p.len()]))
            .unzip();
        let average = (settings.average > 0.0).then(|| Average {
            beta: settings.average as f32,
            sums: m.clone(),
        });
        Ok(Self {
            net,
            loss: Lagrangian::new(task, settings),
            m,
            v,
            t: 0,
            average,
            batch: FlatBatch::default(),
            d_out: Vec::new(),
        })
    }

    /// The batch loss at multipliers `lambda` (one per constraint) and its gradient in every
    /// parameter (left in the network for [`KernelStep::gradients`] or a step).
    pub fn loss(&mut self, batch: &Batch, lambda: &[f32]) -> Result<f64> {
        self.batch = FlatBatch::from_batch(batch)?;
        self.flat_loss(lambda)
    }

    /// One gradient step of the Lagrangian at `lambda` and learning rate `lr`: returns the
    /// batch loss (before the step), as [`super::Training::step`] does.
    pub fn step(&mut self, batch: &Batch, lambda: &[f32], lr: f64) -> Result<f64> {
        self.batch = FlatBatch::from_batch(batch)?;
        self.flat_step(lambda, lr)
    }

    /// [`KernelStep::step`] on the instances of `data` at `index`, gathered without a candle
    /// op into the step's own buffers (what [`super::Training`] steps with).
    pub fn step_on(&mut self, data: &Data, index: &[u32], lambda: &[f32], lr: f64) -> Result<f64> {
        data.gather(index, &mut self.batch)?;
        self.flat_step(lambda, lr)
    }

    fn flat_loss(&mut self, lambda: &[f32]) -> Result<f64> {
        if lambda.len() != self.loss.constraints() {
            return Err(crate::Error::BadLength {
                what: "multipliers",
                expected: format!("one per constraint ({})", self.loss.constraints()),
                found: lambda.len(),
            });
        }
        let b = &self.batch;
        let theta = self.net.forward(&b.rows)?;
        self.d_out.resize(theta.len(), 0.0);
        let loss = self
            .loss
            .loss(theta, &b.goal, &b.obstacles, lambda, &mut self.d_out);
        self.net.backward(&b.rows, &self.d_out)?;
        Ok(loss)
    }

    fn flat_step(&mut self, lambda: &[f32], lr: f64) -> Result<f64> {
        let loss = self.flat_loss(lambda)?;
        self.t += 1;
        for ((p, g), (m, v)) in self
            .net
            .parameters_mut()
            .zip(self.m.iter_mut().zip(&mut self.v))
        {
            adam(p, g, m, v, self.t, lr);
        }
        if let Some(a) = &mut self.average {
            for ((p, _), sum) in self.net.parameters_mut().zip(&mut a.sums) {
                for (s, &p) in sum.iter_mut().zip(p.iter()) {
                    *s = *s * a.beta + p * (1.0 - a.beta);
                }
            }
        }
        self.net.sync();
        Ok(loss)
    }

    /// `(name, values)` of every weight and bias in candle's layout (`fc1.weight` `[n, k]`, …):
    /// the network the run shows. That is the last step's weights, or where the settings ask
    /// for an average ([`Settings::average`], β) and a step was taken, the weights averaged
    /// with weight (1 − β) β^(t − s) on step s's, divided by the weights' sum 1 − β^t.
    pub fn weights(&self) -> Vec<(String, Vec<f32>)> {
        let Some(a) = self.average.as_ref().filter(|_| self.t > 0) else {
            return self.net.tensors(false);
        };
        let scale = 1.0 / (1.0 - (a.beta as f64).powi(self.t.min(i32::MAX as u64) as i32)) as f32;
        let mut shown = self.net.clone();
        for ((p, _), sum) in shown.parameters_mut().zip(&a.sums) {
            for (p, &s) in p.iter_mut().zip(sum) {
                *p = s * scale;
            }
        }
        shown.sync();
        shown.tensors(false)
    }

    /// The gradients of the last [`KernelStep::loss`] or step, named and laid out as
    /// [`KernelStep::weights`].
    pub fn gradients(&self) -> Vec<(String, Vec<f32>)> {
        self.net.tensors(true)
    }
}

/// A running average of the parameters: `sums` in [`Backprop::parameters_mut`] order, each
/// step's weights added with weight 1 − `beta` after the sums decay by `beta`.
#[derive(Clone, Debug)]
struct Average {
    beta: f32,
    sums: Vec<Vec<f32>>,
}

/// One Adam step of `w` with gradient `g` and moments `m`, `v` at step `t` (1-based), the same
/// f32 operations in the same order as [`super::Adam::step`] (candle's affine ops round their
/// f64 constants to f32), so the same gradients give the same weights bit for bit.
pub(crate) fn adam(w: &mut [f32], g: &[f32], m: &mut [f32], v: &mut [f32], t: u64, lr: f64) {
    let c1 = 1.0 - BETA1.powi(t as i32);
    let c2 = 1.0 - BETA2.powi(t as i32);
    let (b1, a1) = (BETA1 as f32, (1.0 - BETA1) as f32);
    let (b2, a2) = (BETA2 as f32, (1.0 - BETA2) as f32);
    let (s1, s2) = ((1.0 / c1) as f32, (1.0 / c2) as f32);
    let (eps, lr) = (EPS as f32, lr as f32);
    for (((w, &g), m), v) in w.iter_mut().zip(g).zip(m.iter_mut()).zip(v.iter_mut()) {
        *m = *m * b1 + g * a1;
        *v = *v * b2 + g * g * a2;
        let update = (*m * s1) / ((*v * s2).sqrt() + eps);
        *w -= update * lr;
    }
}
