//! The network's forward pass specialised for inference: weights packed once, buffers reused.
//!
//! candle stays the reference and the training path ([`Mlp::forward`]); this kernel computes
//! the same function without candle's per-op overhead, which dominates at small batches (a
//! candle forward pass is ~18 tensor ops, each allocating). The parity tests
//! (`kernel_tests.rs`) hold it to candle's outputs within 1e-5.
//!
//! Layout: every layer's weights are transposed into panels of one SIMD vector of outputs
//! (`lanes` wide, zero-padded), each panel holding the `k` input rows of that vector. A tile of
//! `MR` batch rows × `NP` panels keeps its `MR × NP` accumulators in registers, starts them at
//! the bias and applies ReLU on the way out (fused bias + ReLU). SIMD comes from `pulp`, which
//! picks AVX-512 / AVX2+FMA at run time natively and simd128 in wasm, with no `unsafe` here.

use std::sync::Mutex;

use candle_core::{DType, Device};
use pulp::{Arch, Simd, WithSimd};

use crate::error::{Error, Result};
use crate::network::{BaseAngle, Mlp};
use crate::task::INPUT_DIM;

/// Batch rows pushed through all layers together; keeps both activation buffers in L2.
const CHUNK: usize = 64;
/// Fewest rows worth a thread of their own in [`Kernel::forward_threads`]: handing work to
/// the kept pool costs a few microseconds, and 32 rows (about 24 µs here) pay for it.
#[cfg(not(target_arch = "wasm32"))]
const THREAD_ROWS: usize = 32;

/// The threads [`Kernel::forward_threads`] runs on, one a core, started at the first call and
/// kept (apart from candle's rayon pool, which `RAYON_NUM_THREADS` sizes); `None` where the
/// system would not start them (the caller then runs on its own thread).
#[cfg(not(target_arch = "wasm32"))]
fn pool() -> Option<&'static rayon::ThreadPool> {
    static POOL: std::sync::OnceLock<Option<rayon::ThreadPool>> = std::sync::OnceLock::new();
    POOL.get_or_init(|| {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        rayon::ThreadPoolBuilder::new()
            .num_threads(cores)
            .thread_name(|i| format!("ldl-ik-forward-{i}"))
            .build()
            .ok()
    })
    .as_ref()
}

/// One dense layer, packed for [`tile`].
#[derive(Clone, Debug)]
struct Layer {
    /// Inputs.
    k: usize,
    /// Real outputs.
    n: usize,
    /// Panels of `lanes` outputs (`n` rounded up).
    panels: usize,
    /// `panels × k × lanes` weights: panel `p`, input `i`, lane `l` is `W[p·lanes + l][i]`.
    weights: Vec<f32>,
    /// `panels × lanes` biases, zero-padded.
    bias: Vec<f32>,
    relu: bool,
}

/// Reusable activation buffers.
#[derive(Debug, Default)]
struct Scratch {
    a: Vec<f32>,
    b: Vec<f32>,
}

/// A loaded network's forward pass, built once from its [`Mlp`] (see the module docs).
#[derive(Debug)]
pub struct Kernel {
    arch: Arch,
    lanes: usize,
    layers: Vec<Layer>,
    /// Widest padded layer output, the activation buffers' row stride.
    stride: usize,
    /// The network's base-angle frame and hypotheses per row, applied to the last layer's
    /// outputs as [`Mlp::forward`] does.
    base_angle: BaseAngle,
    heads: usize,
    scratch: Mutex<Scratch>,
}

impl Clone for Kernel {
    fn clone(&self) -> Self {
        Self {
            arch: self.arch,
            lanes: self.lanes,
            layers: self.layers.clone(),
            stride: self.stride,
            base_angle: self.base_angle,
            heads: self.heads,
            scratch: Mutex::default(),
        }
    }
}

struct Lanes;

impl WithSimd for Lanes {
    type Output = usize;
    #[inline(always)]
    fn with_simd<S: Simd>(self, _: S) -> usize {
        S::F32_LANES
    }
}

impl Kernel {
    /// Packs `mlp`'s weights for the best SIMD this machine (or wasm build) has.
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
                Some(b) => b
                    .to_device(&Device::Cpu)?
                    .to_dtype(DType::F32)?
                    .flatten_all()?
                    .to_vec1::<f32>()?,
                None => vec![0.0; n],
            };
            if b.len() != n {
                return Err(Error::ShapeMismatch {
                    tensor: format!("layer {i} bias"),
                    expected: vec![n],
                    found: vec![b.len()],
                });
            }
            let panels = n.div_ceil(lanes);
            let mut weights = vec![0.0; panels * k * lanes];
            let mut bias = vec![0.0; panels * lanes];
            for (o, (row, &bo)) in w.chunks_exact(k).zip(&b).enumerate() {
                let (p, l) = (o / lanes, o % lanes);
                for (input, &v) in row.iter().enumerate() {
                    weights[(p * k + input) * lanes + l] = v;
                }
                bias[o] = bo;
            }
            layers.push(Layer {
                k,
                n,
                panels,
                weights,
                bias,
                relu: i + 1 < count,
            });
            inputs = n;
        }
        let stride = layers
            .iter()
            .map(|l| l.panels * lanes)
            .max()
            .expect("invariant: an Mlp has an output layer");
        let architecture = mlp.architecture();
        Ok(Self {
            arch,
            lanes,
            layers,
            stride,
            base_angle: architecture.base_angle,
            heads: architecture.heads,
            scratch: Mutex::default(),
        })
    }

    /// Outputs per row (`heads × DOF`).
    pub fn outputs(&self) -> usize {
        self.layers.last().map_or(0, |l| l.n)
    }

    /// The instruction set in use: `avx512`, `avx2+fma`, `simd128`, … or `scalar`.
    pub fn simd(&self) -> &'static str {
        match self.lanes {
            16 => "avx512",
            8 => "avx2+fma",
            4 if cfg!(target_arch = "wasm32") => "simd128",
            4 => "128-bit",
            _ => "scalar",
        }
    }

    /// `N × INPUT_DIM` rows to `N × outputs` values, like [`Mlp::forward`].
    pub fn forward(&self, rows: &[f32]) -> Result<Vec<f32>> {
        let mut out = vec![0.0; rows.len() / INPUT_DIM * self.outputs()];
        self.forward_into(rows, &mut out)?;
        Ok(out)
    }

    /// [`Kernel::forward`] into a caller's buffer of `N × outputs` values; allocates nothing
    /// once warm.
    pub fn forward_into(&self, rows: &[f32], out: &mut [f32]) -> Result<()> {
        if !rows.len().is_multiple_of(INPUT_DIM) {
            return Err(Error::BadLength {
                what: "encoded rows",
                expected: format!("a multiple of {INPUT_DIM}"),
                found: rows.len(),
            });
        }
        let n = rows.len() / INPUT_DIM;
        if out.len() != n * self.outputs() {
            return Err(Error::BadLength {
                what: "forward output buffer",
                expected: format!("{n} rows × {} outputs", self.outputs()),
                found: out.len(),
            });
        }
        // A second thread in here at once gets its own buffers rather than waiting.
        let mut own = Scratch::default();
        let mut guard = self.scratch.try_lock().ok();
        let scratch = guard.as_deref_mut().unwrap_or(&mut own);
        let need = CHUNK.min(n) * self.stride;
        for buf in [&mut scratch.a, &mut scratch.b] {
            if buf.len() < need {
                buf.resize(need, 0.0);
            }
        }
        self.arch.dispatch(Run {
            kernel: self,
            rows,
            out: &mut *out,
            scratch,
        });
        self.base_angle.apply(rows, out, self.heads);
        Ok(())
    }

    /// [`Kernel::forward_into`] on up to `threads` threads (natively; opt-in, for large
    /// batches; at most one a core): the rows split into contiguous parts of at least
    /// [`THREAD_ROWS`], one a thread, each with its own buffers. Rows are computed
    /// independently, so the answer is the one-thread answer bit for bit. `threads` 0 or 1 is
    /// `forward_into`.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn forward_threads(&self, rows: &[f32], out: &mut [f32], threads: usize) -> Result<()> {
        let n = rows.len() / INPUT_DIM;
        let Some(pool) = pool() else {
            return self.forward_into(rows, out);
        };
        let parts = threads
            .min(pool.current_num_threads())
            .min(n / THREAD_ROWS)
            .max(1);
        if parts == 1 || !rows.len().is_multiple_of(INPUT_DIM) || out.len() != n * self.outputs() {
            return self.forward_into(rows, out);
        }
        let per = n.div_ceil(parts).next_multiple_of(8);
        let mut results: Vec<Result<()>> = (0..parts).map(|_| Ok(())).collect();
        pool.scope(|scope| {
            for ((rows, out), result) in rows
                .chunks(per * INPUT_DIM)
                .zip(out.chunks_mut(per * self.outputs()))
                .zip(&mut results)
            {
                scope.spawn(move |_| *result = self.forward_into(rows, out));
            }
        });
        results.into_iter().collect()
    }
}

struct Run<'a> {
    kernel: &'a Kernel,
    rows: &'a [f32],
    out: &'a mut [f32],
    scratch: &'a mut Scratch,
}

impl WithSimd for Run<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let Run {
            kernel,
            rows,
            out,
            scratch,
        } = self;
        assert_eq!(
            S::F32_LANES,
            kernel.lanes,
            "invariant: packed for the dispatched arch"
        );
        let stride = kernel.stride;
        let outputs = kernel.outputs();
        let last = kernel.layers.len() - 1;
        for (rows, out) in rows
            .chunks(CHUNK * INPUT_DIM)
            .zip(out.chunks_mut(CHUNK * outputs))
        {
            let m = rows.len() / INPUT_DIM;
            let (mut src, mut dst) = (&mut scratch.a, &mut scratch.b);
            for (i, layer) in kernel.layers.iter().enumerate() {
                if i == 0 {
                    layer_forward(simd, layer, rows, INPUT_DIM, m, dst, stride);
                } else {
                    layer_forward(simd, layer, src, stride, m, dst, stride);
                }
                if i == last {
                    for (o, y) in out.chunks_exact_mut(outputs).zip(dst.chunks_exact(stride)) {
                        o.copy_from_slice(&y[..outputs]);
                    }
                }
                std::mem::swap(&mut src, &mut dst);
            }
        }
    }
}

/// Panels per tile for one batch row: enough independent accumulators to hide FMA latency.
const NP1: usize = 8;
/// The same with 4-lane vectors (simd128), whose engines have 16 vector registers: 6
/// accumulators, 6 weight vectors and a broadcast fit; 8 spilled (see docs/training).
const NP1_4_LANES: usize = 6;

/// Outputs up to which a layer counts as narrow (see `layer_forward`).
const NARROW: usize = 48;

/// `m` rows of `x` (stride `xs`) through `layer` into `y` (stride `ys`).
#[inline(always)]
fn layer_forward<S: Simd>(
    simd: S,
    layer: &Layer,
    x: &[f32],
    xs: usize,
    m: usize,
    y: &mut [f32],
    ys: usize,
) {
    // With 8- or 16-lane vectors a narrow layer (a compact network's, or an output layer)
    // has too few panels to fill the FMA pipeline, so its tiles split each row's inputs over
    // several accumulator chains, in the same order whatever the batch: a row's outputs never
    // depend on the batch it came in. (With 4 lanes the same layer has enough panels, and
    // chains measured slower there.) Pairs of rows with 32 vector registers, single rows
    // with 16.
    if S::F32_LANES >= 8 && layer.panels * S::F32_LANES <= NARROW {
        let full = if S::F32_LANES >= 16 { m / 2 * 2 } else { 0 };
        for (p, np) in groups(layer.panels, 3) {
            for r in (0..full).step_by(2) {
                go::<S, 2, true>(simd, layer, &x[r * xs..], xs, &mut y[r * ys..], ys, p, np);
            }
            for r in full..m {
                go::<S, 1, true>(simd, layer, &x[r * xs..], xs, &mut y[r * ys..], ys, p, np);
            }
        }
        return;
    }
    // Tiles sized to the register file: 32 vector registers with AVX-512 hold 8 rows × 3
    // panels of accumulators; 16 (AVX2, and V8's simd128 on x86) hold 4 rows × 2 panels.
    let full = if S::F32_LANES >= 16 {
        blocks::<S, 8>(simd, layer, x, xs, m, y, ys, 3)
    } else {
        blocks::<S, 4>(simd, layer, x, xs, m, y, ys, 2)
    };
    // Leftover rows one at a time, with wide groups for enough independent accumulators.
    for r in full..m {
        for (p, np) in groups(
            layer.panels,
            if S::F32_LANES >= 8 { NP1 } else { NP1_4_LANES },
        ) {
            go::<S, 1, false>(simd, layer, &x[r * xs..], xs, &mut y[r * ys..], ys, p, np);
        }
    }
}

/// Whole blocks of `MR` rows, panel group by panel group (a group's weights stay in L1 while
/// the chunk's rows stream past); returns the rows done.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn blocks<S: Simd, const MR: usize>(
    simd: S,
    layer: &Layer,
    x: &[f32],
    xs: usize,
    m: usize,
    y: &mut [f32],
    ys: usize,
    max: usize,
) -> usize {
    let full = m / MR * MR;
    for (p, np) in groups(layer.panels, max) {
        for r in (0..full).step_by(MR) {
            go::<S, MR, false>(simd, layer, &x[r * xs..], xs, &mut y[r * ys..], ys, p, np);
        }
    }
    full
}

/// One `MR`-row tile over panels `p0..p0 + np`, `np` made a constant; `CHAINED` for a
/// narrow layer (see `layer_forward`), whose chains per panel are fixed by `np` alone, so by
/// the layer and never by the batch.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn go<S: Simd, const MR: usize, const CHAINED: bool>(
    simd: S,
    layer: &Layer,
    x: &[f32],
    xs: usize,
    y: &mut [f32],
    ys: usize,
    p0: usize,
    np: usize,
) {
    // No closures on this path: pulp's target features reach only code inlined into
    // `with_simd`.
    let (w, _) = S::as_simd_f32s(&layer.weights);
    let (b, _) = S::as_simd_f32s(&layer.bias);
    let (k, relu) = (layer.k, layer.relu);
    macro_rules! arms {
        ($($n:literal)*) => {
            match np {
                $($n => tile::<S, MR, $n, 1>(simd, x, xs, k, w, b, p0, relu, y, ys),)*
                _ => unreachable!("invariant: groups fit the tiles instantiated here"),
            }
        };
    }
    if CHAINED {
        match np {
            1 => tile::<S, MR, 1, 4>(simd, x, xs, k, w, b, p0, relu, y, ys),
            2 => tile::<S, MR, 2, 4>(simd, x, xs, k, w, b, p0, relu, y, ys),
            3 => tile::<S, MR, 3, 2>(simd, x, xs, k, w, b, p0, relu, y, ys),
            _ => unreachable!("invariant: narrow groups have at most 3 panels"),
        }
    } else if MR == 1 {
        arms!(1 2 3 4 5 6 7 8)
    } else {
        // Multi-row tiles take at most 3 panels (see `layer_forward`); only those are compiled.
        arms!(1 2 3)
    }
}

/// `(first panel, panels)` of as few groups of at most `max` as possible, sized evenly
/// (13 → 7 + 6, not 8 + 4 + 1, so no group is left latency-bound).
#[inline(always)]
fn groups(panels: usize, max: usize) -> impl Iterator<Item = (usize, usize)> {
    let count = panels.div_ceil(max);
    (0..count).scan(0, move |p0, g| {
        let np = (panels - *p0).div_ceil(count - g);
        let group = (*p0, np);
        *p0 += np;
        Some(group)
    })
}

/// `MR` rows × `NP` panels: `y = relu?(x · W + b)` with the accumulators in registers. Each
/// row's `k` inputs are dealt round-robin to `CH` independent accumulator chains (1: one
/// sequential sum from the bias), summed at the end in a fixed order.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn tile<S: Simd, const MR: usize, const NP: usize, const CH: usize>(
    simd: S,
    x: &[f32],
    xs: usize,
    k: usize,
    w: &[S::f32s],
    b: &[S::f32s],
    p0: usize,
    relu: bool,
    y: &mut [f32],
    ys: usize,
) {
    let xr: [&[f32]; MR] = std::array::from_fn(|r| &x[r * xs..][..k]);
    let wp: [&[S::f32s]; NP] = std::array::from_fn(|j| &w[(p0 + j) * k..][..k]);
    let zero = simd.splat_f32s(0.0);
    let bias: [S::f32s; NP] = std::array::from_fn(|j| b[p0 + j]);
    let mut acc = [[[zero; NP]; CH]; MR];
    for row in acc.iter_mut() {
        row[0] = bias;
    }
    // Input `i` goes to chain `i % CH` (the chain index a constant of the unrolled inner
    // loop, so the accumulators stay in registers), the last `k % CH` inputs to chain 0.
    let whole = k / CH * CH;
    for i in (0..whole).step_by(CH) {
        for c in 0..CH {
            let wv: [S::f32s; NP] = std::array::from_fn(|j| wp[j][i + c]);
            for r in 0..MR {
                let xv = simd.splat_f32s(xr[r][i + c]);
                for j in 0..NP {
                    acc[r][c][j] = simd.mul_add_e_f32s(xv, wv[j], acc[r][c][j]);
                }
            }
        }
    }
    for i in whole..k {
        let wv: [S::f32s; NP] = std::array::from_fn(|j| wp[j][i]);
        for r in 0..MR {
            let xv = simd.splat_f32s(xr[r][i]);
            for j in 0..NP {
                acc[r][0][j] = simd.mul_add_e_f32s(xv, wv[j], acc[r][0][j]);
            }
        }
    }
    for (r, chains) in acc.iter().enumerate() {
        let (row, _) = S::as_mut_simd_f32s(&mut y[r * ys..][..ys]);
        for j in 0..NP {
            let mut a = chains[0][j];
            for chain in &chains[1..] {
                a = simd.add_f32s(a, chain[j]);
            }
            row[p0 + j] = if relu { simd.max_f32s(a, zero) } else { a };
        }
    }
}

#[cfg(test)]
#[path = "kernel_tests.rs"]
mod tests;
