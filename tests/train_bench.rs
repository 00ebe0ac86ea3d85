//! Training throughput natively and in wasm (release, simd128), one harness for every target:
//! gradient steps per second of the page's run (`Settings::interactive`, our recipe: 4 × 64,
//! 4 heads, batch 256) on p-jl and p-jl-4d, one thread.
//!
//! A benchmark, not a test: `#[ignore]`d so `cargo test` skips it; scripts/train-bench.sh runs
//! it natively and in Node with `--include-ignored` and prints the ratio. Each result is one
//! `BENCH train TASK steps/s` line on stdout.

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

/// Steps per second over `time` after 50 warm-up steps (the first epoch's instances drawn).
fn steps_per_second(task: TaskId, time: Duration) -> f64 {
    let mut t = Training::new(task, Settings::interactive(Preset::Ours, task)).expect("settings");
    for _ in 0..50 {
        t.step().expect("a step");
    }
    let start = Instant::now();
    let mut n = 0;
    while start.elapsed() < time {
        t.step().expect("a step");
        n += 1;
    }
    let rate = n as f64 / start.elapsed().as_secs_f64();
    // The steps timed were real ones: the weights they left are finite.
    t.check_weights()
        .expect("finite weights after the timed steps");
    rate
}

fn bench(time: Duration) {
    let target = if cfg!(target_arch = "wasm32") {
        "wasm"
    } else {
        "native"
    };
    for task in [TaskId::PJl, TaskId::PJl4d] {
        let r = steps_per_second(task, time);
        console_log!("BENCH train {target} {task} {r:.1} steps/s (4x64, 4 heads, batch 256)");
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
