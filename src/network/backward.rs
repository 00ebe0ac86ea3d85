//! The network's training pass without candle: a forward pass that keeps its activations and
//! the backward pass through the ReLU layers, on the same SIMD dispatch as [`Kernel`].
//!
//! candle stays the reference ([`Mlp::forward`] and its autograd); the tests in
//! `src/train/fast_tests.rs` hold every parameter's gradient to candle's.
//!
//! Layout: layer `l` keeps its weights transposed, `Wᵀ` as `k × np` (the `n` outputs padded
//! with zeros to `np`, a multiple of the SIMD lanes), which is what the forward pass and the
//! weight gradient stream, and a copy `W` as `n × kp` (inputs padded to `kp`), which is what
//! the input gradient streams; [`Backprop::sync`] rebuilds the copy after an update. All three
//! products are one operation (`gemm.rs`).
//!
//! [`Kernel`]: crate::network::Kernel

use candle_core::{DType, Device};
use pulp::{Arch, Simd, WithSimd};

use crate::error::{Error, Result};
use crate::network::{Architecture, BaseAngle, Mlp};
use crate::task::INPUT_DIM;

use super::gemm::gemm;

/// One dense layer's parameters, their gradients and its activations of the last forward pass.
#[derive(Clone, Debug)]
struct Layer {
    /// Inputs and outputs.
    k: usize,
    n: usize,
    /// Padded inputs and outputs (multiples of the lanes).
    kp: usize,
    np: usize,
    /// `k × np`: `wt[i·np + o] = W[o][i]`, pads zero.
    wt: Vec<f32>,
    /// `n × kp`: the copy of `W` the input gradient reads.
    w: Vec<f32>,
    /// `np` biases, pads zero.
    b: Vec<f32>,
    /// Gradients of `wt` and `b`, same layouts.
    dwt: Vec<f32>,
    db: Vec<f32>,
    /// `m × np` pre-activations and (hidden layers) post-ReLU activations of the last forward.
    z: Vec<f32>,
    h: Vec<f32>,
    relu: bool,
}

/// A network being trained: parameters in the packed layout (see the module docs), the
/// activations of the last [`Backprop::forward`] and the gradients of the last
/// [`Backprop::backward`].
#[derive(Clone, Debug)]
pub struct Backprop {
    arch: Arch,
    lanes: usize,
    layers: Vec<Layer>,
    architecture: Architecture,
    /// Rows of the last forward pass.
    m: usize,
    /// `m × outputs` angles of the last forward pass (base-angle frame applied).
    out: Vec<f32>,
    /// Gradient buffers: `m × widest padded layer`, the output side and the input side.
    g: Vec<f32>,
    dh: Vec<f32>,
}

struct Lanes;

impl WithSimd for Lanes {
    type Output = usize;
    #[inline(always)]
    fn with_simd<S: Simd>(self, _: S) -> usize {
        S::F32_LANES
    }
}

impl Backprop {
    /// `mlp`'s current weights, packed for the best SIMD this machine (or wasm build) has.
    pub fn from_mlp(mlp: &Mlp) -> Result<Self> {
        let arch = Arch::new();
        let lanes = arch.dispatch(Lanes);
        let count = mlp.layers().count();
        let mut layers = Vec::with_capacity(count);
        let mut inputs = INPUT_DIM;
        for (i, linear) in mlp.layers().enumerate() {
            let w = linear
                .weight()
                .to_device(&Device::Cpu)?
                .to_dtype(DType::F32)?;
            let (n, k) = w.dims2()?;
            if k != inputs {
                return Err(Error::ShapeMismatch {
                    tensor: format!("layer {i} weight"),
                    expected: vec![n, inputs],
                    found: vec![n, k],
                });
            }
            let w = w.flatten_all()?.to_vec1::<f32>()?;
            let b = match linear.bias() {
                Some(b) => b.to_dtype(DType::F32)?.flatten_all()?.to_vec1::<f32>()?,
                None => vec![0.0; n],
            };
            let (kp, np) = (k.div_ceil(lanes) * lanes, n.div_ceil(lanes) * lanes);
            let mut layer = Layer {
                k,
                n,
                kp,
                np,
                wt: vec![0.0; k * np],
                w: vec![0.0; n * kp],
                b: vec![0.0; np],
                dwt: vec![0.0; k * np],
                db: vec![0.0; np],
                z: Vec::new(),
                h: Vec::new(),
                relu: i + 1 < count,
            };
            layer.set(&w, &b)?;
            layers.push(layer);
            inputs = n;
        }
        Ok(Self {
            arch,
            lanes,
            layers,
            architecture: mlp.architecture(),
            m: 0,
            out: Vec::new(),
            g: Vec::new(),
            dh: Vec::new(),
        })
    }

    /// Outputs per row (`heads × DOF`).
    pub fn outputs(&self) -> usize {
        self.architecture.outputs()
    }

    /// `N × INPUT_DIM` rows to `N × outputs` angles, as [`Mlp::forward`]; keeps the
    /// activations for [`Backprop::backward`].
    pub fn forward(&mut self, rows: &[f32]) -> Result<&[f32]> {
        if !rows.len().is_multiple_of(INPUT_DIM) {
            return Err(Error::BadLength {
                what: "encoded rows",
                expected: format!("a multiple of {INPUT_DIM}"),
                found: rows.len(),
            });
        }
        let m = rows.len() / INPUT_DIM;
        self.m = m;
        let arch = self.arch;
        arch.dispatch(Forward { net: self, rows });
        let outputs = self.outputs();
        let last = self.layers.last().expect("invariant: an output layer");
        self.out.clear();
        for z in last.z.chunks_exact(last.np) {
            self.out.extend_from_slice(&z[..outputs]);
        }
        let (base, heads) = (self.architecture.base_angle, self.architecture.heads);
        BaseAngle::apply(base, rows, &mut self.out, heads);
        Ok(&self.out)
    }

    /// The gradients of a loss in every parameter from `d_out`, its gradient in the last
    /// forward pass's `N × outputs` angles (the goal frame's offset is a constant of the
    /// input); `rows` are that pass's rows. Overwrites the previous gradients.
    pub fn backward(&mut self, rows: &[f32], d_out: &[f32]) -> Result<()> {
        let (m, outputs) = (self.m, self.outputs());
        if rows.len() != m * INPUT_DIM || d_out.len() != m * outputs {
            return Err(Error::BadLength {
                what: "backward rows and output gradient",
                expected: format!("{m} rows of {INPUT_DIM} and of {outputs}"),
                found: d_out.len(),
            });
        }
        let arch = self.arch;
        arch.dispatch(Backward {
            net: self,
            rows,
            d_out,
        });
        Ok(())
    }

    /// Every parameter with its gradient, in a fixed order (per layer: weight, bias), in the
    /// packed layout (pads have zero gradients); call [`Backprop::sync`] after changing them.
    pub fn parameters_mut(&mut self) -> impl Iterator<Item = (&mut [f32], &[f32])> {
        self.layers.iter_mut().flat_map(|l| {
            [
                (l.wt.as_mut_slice(), l.dwt.as_slice()),
                (l.b.as_mut_slice(), l.db.as_slice()),
            ]
        })
    }

    /// Rebuilds the input-gradient copy of every weight after [`Backprop::parameters_mut`].
    pub fn sync(&mut self) {
        for l in &mut self.layers {
            for o in 0..l.n {
                for i in 0..l.k {
                    l.w[o * l.kp + i] = l.wt[i * l.np + o];
                }
            }
        }
    }

    /// `(name, values)` of every tensor in candle's layout (`fc1.weight` `[n, k]` row-major,
    /// `fc1.bias` `[n]`, …, `out.*`), from the parameters or (`gradients`) their gradients.
    pub fn tensors(&self, gradients: bool) -> Vec<(String, Vec<f32>)> {
        let names = self.architecture.layer_shapes();
        let mut v = Vec::with_capacity(2 * names.len());
        for (l, (name, _)) in self.layers.iter().zip(names) {
            let (wt, b) = if gradients {
                (&l.dwt, &l.db)
            } else {
                (&l.wt, &l.b)
            };
            let w = (0..l.n * l.k)
                .map(|j| wt[(j % l.k) * l.np + j / l.k])
                .collect();
            v.push((format!("{name}.weight"), w));
            v.push((format!("{name}.bias"), b[..l.n].to_vec()));
        }
        v
    }
}

impl Layer {
    /// Sets the weights from candle's `[n, k]` row-major `w` and `[n]` `b`.
    fn set(&mut self, w: &[f32], b: &[f32]) -> Result<()> {
        if w.len() != self.n * self.k || b.len() != self.n {
            return Err(Error::ShapeMismatch {
                tensor: "layer weights".into(),
                expected: vec![self.n, self.k],
                found: vec![w.len(), b.len()],
            });
        }
        for (o, row) in w.chunks_exact(self.k).enumerate() {
            for (i, &x) in row.iter().enumerate() {
                self.wt[i * self.np + o] = x;
                self.w[o * self.kp + i] = x;
            }
        }
        self.b[..self.n].copy_from_slice(b);
        Ok(())
    }
}

struct Forward<'a> {
    net: &'a mut Backprop,
    rows: &'a [f32],
}

impl WithSimd for Forward<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let Forward { net, rows } = self;
        assert_eq!(S::F32_LANES, net.lanes, "invariant: packed for this arch");
        let m = net.m;
        for i in 0..net.layers.len() {
            let (done, rest) = net.layers.split_at_mut(i);
            let layer = &mut rest[0];
            let (x, xs) = match done.last() {
                None => (rows, INPUT_DIM),
                Some(prev) => (prev.h.as_slice(), prev.np),
            };
            layer.z.clear();
            for _ in 0..m {
                layer.z.extend_from_slice(&layer.b);
            }
            let np = layer.np;
            gemm(simd, m, layer.k, x, xs, 1, &layer.wt, np, &mut layer.z, np);
            if layer.relu {
                layer.h.clear();
                // A comparison, not `f32::max`, which wasm calls out to `fmaxf` for.
                layer
                    .h
                    .extend(layer.z.iter().map(|&z| if z > 0.0 { z } else { 0.0 }));
            }
        }
    }
}

struct Backward<'a> {
    net: &'a mut Backprop,
    rows: &'a [f32],
    d_out: &'a [f32],
}

impl WithSimd for Backward<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let Backward { net, rows, d_out } = self;
        assert_eq!(S::F32_LANES, net.lanes, "invariant: packed for this arch");
        let m = net.m;
        let wide = net.layers.iter().map(|l| l.np.max(l.kp)).max().unwrap_or(0);
        for buf in [&mut net.g, &mut net.dh] {
            buf.clear();
            buf.resize(m * wide, 0.0);
        }
        let outputs = net.architecture.outputs();
        let np = net.layers.last().expect("invariant: an output layer").np;
        // g: the gradient in the current layer's pre-activations, `m × np`.
        for (g, d) in net.g.chunks_exact_mut(np).zip(d_out.chunks_exact(outputs)) {
            g[..outputs].copy_from_slice(d);
        }
        for i in (0..net.layers.len()).rev() {
            let (before, rest) = net.layers.split_at_mut(i);
            let layer = &mut rest[0];
            let np = layer.np;
            let g = &net.g[..m * np];
            let (x, xs) = match before.last() {
                None => (rows, INPUT_DIM),
                Some(prev) => (prev.h.as_slice(), prev.np),
            };
            // dWᵀ = Xᵀ · G and db = Σ rows of G.
            layer.dwt.fill(0.0);
            gemm(simd, layer.k, m, x, 1, xs, g, np, &mut layer.dwt, np);
            layer.db.fill(0.0);
            {
                let (db, _) = S::as_mut_simd_f32s(&mut layer.db);
                for row in g.chunks_exact(np) {
                    let (row, _) = S::as_simd_f32s(row);
                    for (d, &r) in db.iter_mut().zip(row) {
                        *d = simd.add_f32s(*d, r);
                    }
                }
            }
            let Some(prev) = before.last() else {
                break;
            };
            // dX = G · W, then through the previous layer's ReLU (candle's: z ≥ 0 passes).
            let kp = layer.kp;
            let dh = &mut net.dh[..m * kp];
            dh.fill(0.0);
            gemm(simd, m, layer.n, g, np, 1, &layer.w, kp, dh, kp);
            debug_assert_eq!(
                kp, prev.np,
                "invariant: a layer's inputs are the last's outputs"
            );
            for (d, &z) in dh.iter_mut().zip(&prev.z) {
                if z < 0.0 {
                    *d = 0.0;
                }
            }
            std::mem::swap(&mut net.g, &mut net.dh);
        }
    }
}
