//! The benchmark's inputs, shared by the native bench (benches/forward.rs) and the wasm bench
//! (tests/forward_bench.rs) so that both time the same batches of the same rows.

use ldl_ik::INPUT_DIM;

/// The batch sizes timed, as in the paper's Table 2.
pub const BATCHES: [usize; 4] = [1, 8, 64, 512];

/// `n` deterministic rows in the encoding's range; timing does not depend on their values.
pub fn rows(n: usize) -> Vec<f32> {
    (0..n * INPUT_DIM)
        .map(|i| ((i * 7919 % 2001) as f32 / 1000.0) - 1.0)
        .collect()
}
