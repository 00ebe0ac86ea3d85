//! The network: an MLP from the 20-value row to `heads` hypotheses of three joint angles.

use candle_core::{Module, Tensor};
use candle_nn::{linear, Linear, VarBuilder};
use serde::{Deserialize, Serialize};

use crate::arm::DOF;
use crate::encoding::INPUT_DIM;
use crate::Result;

/// The shape of the network; read from the model file, never assumed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Architecture {
    /// Hidden layers, each `width` units followed by ReLU (the paper: 8).
    pub depth: usize,
    /// Units per hidden layer (the paper: 100).
    pub width: usize,
    /// Hypotheses per input, `DOF` outputs each (the paper: 1).
    pub heads: usize,
}

impl Architecture {
    /// The paper's network: 8 × 100, one head, 73,103 parameters.
    pub const PAPER: Architecture = Architecture {
        depth: 8,
        width: 100,
        heads: 1,
    };

    /// The compact network that starts refinement (`www/models/compact`): 3 × 16, one head
    /// (931 parameters); the trainer's `compact` preset gives `p-jl-4s` two.
    pub const COMPACT: Architecture = Architecture {
        depth: 3,
        width: 16,
        heads: 1,
    };

    /// Outputs per row: `heads × DOF`.
    pub fn outputs(&self) -> usize {
        self.heads * DOF
    }

    /// Trainable parameters.
    pub fn parameters(&self) -> usize {
        let (w, o) = (self.width, self.outputs());
        (INPUT_DIM + 1) * w + (self.depth - 1) * (w + 1) * w + (w + 1) * o
    }

    /// Name of hidden layer `i` (0-based) in the model file: `fc1`, `fc2`, …
    pub fn hidden_name(i: usize) -> String {
        format!("fc{}", i + 1)
    }

    /// Name of the output layer in the model file.
    pub const OUTPUT_NAME: &'static str = "out";

    /// `(name, [rows, cols])` of every weight matrix, input to output (PyTorch layout `[out, in]`).
    pub fn layer_shapes(&self) -> Vec<(String, [usize; 2])> {
        let mut v: Vec<_> = (0..self.depth)
            .map(|i| {
                let cols = if i == 0 { INPUT_DIM } else { self.width };
                (Self::hidden_name(i), [self.width, cols])
            })
            .collect();
        v.push((Self::OUTPUT_NAME.to_owned(), [self.outputs(), self.width]));
        v
    }

    /// Multiply-adds of one example's forward pass: every layer's rows × columns.
    pub fn multiply_adds(&self) -> usize {
        self.layer_shapes().iter().map(|(_, [r, c])| r * c).sum()
    }
}

/// The network, built once from a `VarBuilder`: over a `VarMap` to train, from bytes to infer.
#[derive(Clone, Debug)]
pub struct Mlp {
    hidden: Vec<Linear>,
    out: Linear,
    arch: Architecture,
}

impl Mlp {
    /// Builds (or loads) the layers named `fc1…fcD`, `out` under `vb`.
    pub fn new(vb: VarBuilder, arch: Architecture) -> Result<Self> {
        let hidden = (0..arch.depth)
            .map(|i| {
                let input = if i == 0 { INPUT_DIM } else { arch.width };
                linear(input, arch.width, vb.pp(Architecture::hidden_name(i)))
            })
            .collect::<candle_core::Result<Vec<_>>>()?;
        let out = linear(arch.width, arch.outputs(), vb.pp(Architecture::OUTPUT_NAME))?;
        Ok(Self { hidden, out, arch })
    }

    /// Its architecture.
    pub fn architecture(&self) -> Architecture {
        self.arch
    }

    /// `[N, INPUT_DIM]` rows to `[N, heads × DOF]` angles (radians).
    pub fn forward(&self, rows: &Tensor) -> Result<Tensor> {
        let mut h = rows.clone();
        for layer in &self.hidden {
            h = layer.forward(&h)?.relu()?;
        }
        Ok(self.out.forward(&h)?)
    }

    /// The layers, input to output, for code that lays the weights out differently.
    pub fn layers(&self) -> impl Iterator<Item = &Linear> {
        self.hidden.iter().chain(std::iter::once(&self.out))
    }
}
