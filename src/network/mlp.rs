//! The network: an MLP from the 20-value row to `heads` hypotheses of three joint angles.

use candle_core::{Module, Tensor};
use candle_nn::{linear, Linear, VarBuilder};
use serde::{Deserialize, Serialize};

use crate::geometry::DOF;
use crate::task::INPUT_DIM;
use crate::Result;

/// What the network's first output of each hypothesis means.
///
/// Rotating the goal about the base rotates every solution's base angle by the same amount
/// (task `p`, with no limits and no obstacles, is symmetric under it). In the absolute frame a
/// network must turn θ0 a whole turn as the goal goes once round the base, which a continuous
/// function of the goal cannot do: it has a cut where it misses, and the arm flips there. In
/// the goal frame it outputs θ0 relative to the goal's direction, which has no such cut.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum BaseAngle {
    /// The output is θ0 itself (the paper's network).
    #[default]
    Absolute,
    /// The output is θ0 − atan2(gy, gx): θ0 = output + the goal's direction.
    Goal,
    /// Both, head by head: even heads (0, 2, …) absolute, odd heads in the goal frame. Their
    /// cuts lie in different places: the absolute frame's on a curve going round the base,
    /// the goal frame's at the base itself, where the goal's direction turns fast. A path
    /// through either can go on along a head of the other frame.
    Mixed,
}

impl BaseAngle {
    /// Its name in model files and on the command line: `absolute` or `goal`.
    pub fn name(self) -> &'static str {
        match self {
            BaseAngle::Absolute => "absolute",
            BaseAngle::Goal => "goal",
            BaseAngle::Mixed => "mixed",
        }
    }

    /// Whether this is the paper's frame (left out of model files, which then read as before).
    pub fn is_absolute(&self) -> bool {
        *self == BaseAngle::Absolute
    }

    /// Whether hypothesis `head`'s θ0 is relative to the goal's direction.
    pub fn goal_relative(self, head: usize) -> bool {
        match self {
            BaseAngle::Absolute => false,
            BaseAngle::Goal => true,
            BaseAngle::Mixed => head % 2 == 1,
        }
    }

    /// What is added to hypothesis `head`'s θ0 for the goal `(gx, gy)` (radians, finite for
    /// finite input; atan2(0, 0) = 0).
    pub fn offset(self, head: usize, gx: f32, gy: f32) -> f32 {
        if self.goal_relative(head) {
            gy.atan2(gx)
        } else {
            0.0
        }
    }

    /// Turns raw outputs (`N × heads × DOF` values for `N` encoded rows) into joint angles,
    /// in place: the one definition of the frame, used by the training network and the kernel.
    pub fn apply(self, rows: &[f32], out: &mut [f32], heads: usize) {
        if self.is_absolute() {
            return;
        }
        for (row, hyps) in rows
            .chunks_exact(INPUT_DIM)
            .zip(out.chunks_exact_mut(heads * DOF))
        {
            for (head, theta) in hyps.chunks_exact_mut(DOF).enumerate() {
                theta[0] += self.offset(head, row[0], row[1]);
            }
        }
    }
}

/// The shape of the network; read from the model file, never assumed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Architecture {
    /// Hidden layers, each `width` units followed by ReLU (the paper: 8).
    pub depth: usize,
    /// Units per hidden layer (the paper: 100).
    pub width: usize,
    /// Hypotheses per input, `DOF` outputs each (the paper: 1).
    pub heads: usize,
    /// The frame of each hypothesis's base angle (the paper: absolute; files without the
    /// field are absolute).
    #[serde(default, skip_serializing_if = "BaseAngle::is_absolute")]
    pub base_angle: BaseAngle,
}

impl Architecture {
    /// The paper's network: 8 × 100, one head, 73,103 parameters.
    pub const PAPER: Architecture = Architecture {
        depth: 8,
        width: 100,
        heads: 1,
        base_angle: BaseAngle::Absolute,
    };

    /// The compact network that starts refinement (`www/models/compact`): 3 × 16, one head
    /// (931 parameters); the trainer's `compact` preset gives `p-jl-4s` two.
    pub const COMPACT: Architecture = Architecture {
        depth: 3,
        width: 16,
        heads: 1,
        base_angle: BaseAngle::Absolute,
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

    /// `[N, INPUT_DIM]` rows to `[N, heads × DOF]` angles (radians), in the frame of
    /// [`BaseAngle`] resolved (the goal frame's offset is a constant of the input, so its
    /// gradient is the raw output's).
    pub fn forward(&self, rows: &Tensor) -> Result<Tensor> {
        let mut h = rows.clone();
        for layer in &self.hidden {
            h = layer.forward(&h)?.relu()?;
        }
        let out = self.out.forward(&h)?;
        if self.arch.base_angle.is_absolute() {
            return Ok(out);
        }
        let values = rows.flatten_all()?.to_vec1::<f32>()?;
        let mut offsets = vec![0f32; out.elem_count()];
        self.arch
            .base_angle
            .apply(&values, &mut offsets, self.arch.heads);
        let offsets = Tensor::from_vec(offsets, out.shape(), out.device())?;
        Ok((out + offsets)?)
    }

    /// The layers, input to output, for code that lays the weights out differently.
    pub fn layers(&self) -> impl Iterator<Item = &Linear> {
        self.hidden.iter().chain(std::iter::once(&self.out))
    }
}
