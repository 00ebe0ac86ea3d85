//! Adam (weight decay 0, as candle's `AdamW` with `weight_decay: 0`) with its moments exposed,
//! so a checkpoint can save them and a resumed run continues bit for bit.

use std::collections::BTreeMap;

use candle_core::backprop::GradStore;
use candle_core::{Tensor, Var};

use crate::Result;

/// Adam's β1, β2 and ε (PyTorch's defaults, the paper's optimiser).
pub const BETA1: f64 = 0.9;
/// See [`BETA1`].
pub const BETA2: f64 = 0.999;
/// See [`BETA1`].
pub const EPS: f64 = 1e-8;

/// Adam over named variables.
#[derive(Debug)]
pub struct Adam {
    vars: BTreeMap<String, Var>,
    /// First moments, by variable name.
    pub m: BTreeMap<String, Tensor>,
    /// Second moments, by variable name.
    pub v: BTreeMap<String, Tensor>,
    /// Steps taken.
    pub t: u64,
}

impl Adam {
    /// Zero moments for `vars`.
    pub fn new(vars: BTreeMap<String, Var>) -> Result<Self> {
        let zeros = |t: &Var| t.as_tensor().zeros_like();
        let m = vars
            .iter()
            .map(|(k, v)| Ok((k.clone(), zeros(v)?)))
            .collect::<Result<_>>()?;
        let v = vars
            .iter()
            .map(|(k, v)| Ok((k.clone(), zeros(v)?)))
            .collect::<Result<_>>()?;
        Ok(Self { vars, m, v, t: 0 })
    }

    /// One step at learning rate `lr`.
    pub fn step(&mut self, grads: &GradStore, lr: f64) -> Result<()> {
        self.t += 1;
        let c1 = 1.0 - BETA1.powi(self.t as i32);
        let c2 = 1.0 - BETA2.powi(self.t as i32);
        for (name, var) in &self.vars {
            let Some(g) = grads.get(var.as_tensor()) else {
                continue;
            };
            let m = self
                .m
                .get_mut(name)
                .expect("invariant: a moment per variable");
            let v = self
                .v
                .get_mut(name)
                .expect("invariant: a moment per variable");
            let new_m = ((&*m * BETA1)? + (g * (1.0 - BETA1))?)?;
            let new_v = ((&*v * BETA2)? + (g.sqr()? * (1.0 - BETA2))?)?;
            let update = ((&new_m / c1)? / ((&new_v / c2)?.sqrt()? + EPS)?)?;
            var.set(&(var.as_tensor() - (update * lr)?)?)?;
            *m = new_m;
            *v = new_v;
        }
        Ok(())
    }
}
