//! Training throughput natively and in wasm (release, simd128), one harness for every target:
//! gradient steps per second of the page's run (`Settings::interactive`, our recipe: 4 × 64,
//! 4 heads, batch 256) on p-jl and p-jl-4d, one thread, on both engines (candle's autograd and
//! the packed kernel, `Training::on_kernel`), timed in alternating halves so both share the
//! run's machine state. A step here is the whole of `Training::step`: the batch drawn from the
//! epoch's instances, the loss, its gradient and Adam.
//!
//! A benchmark, not a test: `#[ignore]`d so `cargo test` skips it; scripts/train-bench.sh runs
//! it natively and in Node with `--include-ignored` and prints the ratios. Each result is one
//! `BENCH train TARGET TASK STEPS/S steps/s …` line (candle) and one `BENCH train-kernel TARGET
//! TASK STEPS/S steps/s …` line on stdout.

use std::time::Duration;

use ldl_ik::train::{Preset, Settings, Training};
use ldl_ik::TaskId;
#[cfg(not(target_arch = "wasm32"))]
use std::time::Instant;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::{console_log, wasm_bindgen_test as test, Instant};

#[cfg(not(target_arch = "wasm32"))]
macro_rules! console_log {
    ($($t:tt)*) => { println!($($t)*) };
}

/// A run of the page's settings on `task` after 50 warm-up steps (the first epoch's instances
/// drawn), on the kernel (with the page's average of the weights) or on candle (which keeps
/// none).
fn warm_run(task: TaskId, kernel: bool) -> Training {
    let page = Settings::interactive(Preset::Ours, task);
    let average = if kernel { page.average } else { 0.0 };
    let mut t = Training::new(task, Settings { average, ..page }).expect("settings");
    if kernel {
        t = t.on_kernel().expect("a fresh run");
    }
    for _ in 0..50 {
        t.step().expect("a step");
    }
    t
}

/// Steps of `t` taken over `time`.
fn steps_in(t: &mut Training, time: Duration) -> (usize, f64) {
    let start = Instant::now();
    let mut n = 0;
    while start.elapsed() < time {
        t.step().expect("a step");
        n += 1;
    }
    (n, start.elapsed().as_secs_f64())
}

/// Halves of the time per engine, alternating.
const ROUNDS: u32 = 2;

fn bench(time: Duration) {
    let target = if cfg!(target_arch = "wasm32") {
        "wasm"
    } else {
        "native"
    };
    for task in [TaskId::PJl, TaskId::PJl4d] {
        let mut runs = [warm_run(task, false), warm_run(task, true)];
        let mut totals = [(0, 0.0); 2];
        for _ in 0..ROUNDS {
            for (run, total) in runs.iter_mut().zip(&mut totals) {
                let (n, secs) = steps_in(run, time / ROUNDS);
                total.0 += n;
                total.1 += secs;
            }
        }
        let [candle, kernel] = totals.map(|(n, secs)| n as f64 / secs);
        // The steps timed were real ones: the weights they left are finite.
        for run in &runs {
            run.check_weights()
                .expect("finite weights after the timed steps");
        }
        console_log!(
            "BENCH train {target} {task} {candle:.1} steps/s (candle; 4x64, 4 heads, batch 256)"
        );
        console_log!(
            "BENCH train-kernel {target} {task} {kernel:.1} steps/s (kernel ÷ candle {:.2})",
            kernel / candle
        );
    }
}

#[test]
#[ignore = "benchmark: scripts/train-bench.sh"]
fn bench_train_full() {
    bench(Duration::from_secs(10));
}

#[test]
#[ignore = "benchmark: CI's smoke run"]
fn bench_train_quick() {
    bench(Duration::from_millis(300));
}
