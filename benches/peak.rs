//! The machine's single-thread multiply-add peak, measured: a tight loop of independent
//! vector multiply-adds in the same SIMD the kernel uses (fused FMA natively; in wasm simd128
//! has no FMA, so one multiply and one add make one multiply-add). Shared by the native bench
//! and the wasm bench.

use std::hint::black_box;

use pulp::{Arch, Simd, WithSimd};

/// Independent accumulators: more than FMA latency × issue width, so the loop is
/// throughput-bound, and few enough to stay in registers.
const CHAINS: usize = 12;

struct Loop {
    iters: usize,
}

impl WithSimd for Loop {
    type Output = (f32, usize);

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> (f32, usize) {
        // Opaque constants: 1 is a fixed point of x·a + b, which LLVM would otherwise fold.
        let a = simd.splat_f32s(black_box(0.999_9));
        let b = simd.splat_f32s(black_box(1e-4));
        let mut acc: [S::f32s; CHAINS] =
            std::array::from_fn(|i| simd.splat_f32s(black_box(1.0 + i as f32)));
        for _ in 0..self.iters {
            for x in acc.iter_mut() {
                *x = simd.mul_add_e_f32s(*x, a, b);
            }
        }
        let sum = acc.iter().map(|&x| simd.reduce_sum_f32s(x)).sum();
        (sum, S::F32_LANES)
    }
}

/// Runs `iters` rounds; returns a value to keep alive and the multiply-adds done.
pub fn run(iters: usize) -> (f32, u64) {
    let (sum, lanes) = Arch::new().dispatch(Loop { iters });
    (sum, (iters * CHAINS * lanes) as u64)
}
