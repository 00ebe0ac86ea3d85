//! The kernel's training step against candle's, in one run: gradient steps per second of both
//! on the same weights and batches, one thread, natively and in wasm (release, simd128), on
//! p-jl and p-jl-4d with the page's network (`Settings::interactive`: 4 × 64, 4 heads, batch
//! 256) and our preset's (8 × 100, 4 heads, batch 256).
//!
//! A benchmark, not a test: `#[ignore]`d so `cargo test` skips it. Run it with
//! `RAYON_NUM_THREADS=1 cargo test --release --test train_step_bench -- --include-ignored
//! --nocapture`; each result is one `BENCH train-step TARGET TASK NET candle C kernel K
//! ratio R` line, the two rates timed in alternating rounds so the ratio shares the run's
//! machine state.

use std::time::Duration;

use ldl_ik::geometry::Arm;
use ldl_ik::train::{train_instances, Batch, Data, KernelStep, Preset, Settings, Training};
use ldl_ik::TaskId;
#[cfg(not(target_arch = "wasm32"))]
use std::time::Instant;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::{console_log, wasm_bindgen_test as test, Instant};

#[cfg(not(target_arch = "wasm32"))]
macro_rules! console_log {
    ($($t:tt)*) => { println!($($t)*) };
}

/// Distinct batches the timed steps cycle through.
const BATCHES: usize = 16;
/// Alternating rounds per trainer.
const ROUNDS: usize = 3;

/// Steps per second of `step` over `time`, cycling through the batches.
fn rate(batches: &[Batch], time: Duration, mut step: impl FnMut(&Batch)) -> f64 {
    let start = Instant::now();
    let mut n = 0;
    while start.elapsed() < time {
        step(&batches[n % batches.len()]);
        n += 1;
    }
    n as f64 / start.elapsed().as_secs_f64()
}

fn bench(time: Duration) {
    let target = if cfg!(target_arch = "wasm32") {
        "wasm"
    } else {
        "native"
    };
    for task in [TaskId::PJl, TaskId::PJl4d] {
        for (net, settings) in [
            ("4x64", Settings::interactive(Preset::Ours, task)),
            ("8x100", Settings::preset(Preset::Ours, task)),
        ] {
            let b = settings.batch;
            let mut run = Training::new(task, settings).expect("settings");
            let instances = train_instances(run.task(), &Arm::default(), b * BATCHES, 1, 0, false);
            let data = Data::new(run.task(), &instances).expect("data");
            let batches: Vec<Batch> = (0..BATCHES)
                .map(|i| {
                    let index: Vec<u32> = (i * b..(i + 1) * b).map(|j| j as u32).collect();
                    data.batch(&index).expect("a batch")
                })
                .collect();
            let lambda = run.lambda.clone();
            let lr = run.settings().lr;
            let mut fast = KernelStep::new(run.mlp(), run.task(), run.settings()).expect("kernel");
            let (mut candle, mut kernel) = (0.0, 0.0);
            for _ in 0..ROUNDS {
                candle += rate(&batches, time, |batch| {
                    let loss = run
                        .objective()
                        .loss(run.mlp(), batch, &lambda)
                        .expect("loss");
                    let grads = loss.backward().expect("backward");
                    run.adam.step(&grads, lr).expect("adam");
                });
                kernel += rate(&batches, time, |batch| {
                    fast.step(batch, &lambda, lr).expect("a kernel step");
                });
            }
            let (candle, kernel) = (candle / ROUNDS as f64, kernel / ROUNDS as f64);
            // The steps timed were real ones: both left finite weights.
            run.check_weights().expect("finite candle weights");
            assert!(fast
                .weights()
                .iter()
                .all(|(_, w)| w.iter().all(|x| x.is_finite())));
            console_log!(
                "BENCH train-step {target} {task} {net} candle {candle:.1} kernel {kernel:.1} \
                 steps/s ratio {:.2} (batch {b})",
                kernel / candle
            );
        }
    }
}

#[test]
#[ignore = "benchmark: see the module docs"]
fn bench_train_step_full() {
    bench(Duration::from_secs(1));
}

#[test]
#[ignore = "benchmark: a smoke run of every path"]
fn bench_train_step_quick() {
    bench(Duration::from_millis(200));
}
