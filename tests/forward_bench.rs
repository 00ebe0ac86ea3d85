//! The forward pass natively and in wasm (release, simd128; Node and the browser engines of
//! `scripts/engines.sh`), one harness for every target: candle against the packed kernel at
//! batch 1, 8, 64 and 512, natively also the kernel on two threads at 64 and 512, the compact
//! network, and the measured multiply-add peak.
//!
//! Benchmarks, not tests: both are `#[ignore]`d so `cargo test` skips them, and
//! `scripts/bench.sh` runs them with `--include-ignored`. Each result is one `BENCH …` /
//! `PEAK …` line on stdout, the one format the table script reads for every target.

use std::hint::black_box;
use std::time::Duration;

use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};
use ldl_ik::{Architecture, Kernel, Mlp, INPUT_DIM};
#[cfg(not(target_arch = "wasm32"))]
use std::time::Instant;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::{console_log, wasm_bindgen_test as test, Instant};

#[cfg(not(target_arch = "wasm32"))]
macro_rules! console_log {
    ($($t:tt)*) => { println!($($t)*) };
}

#[path = "../benches/inputs.rs"]
mod inputs;
#[path = "../benches/peak.rs"]
mod peak;

use inputs::{rows, BATCHES};

/// How long to run: warm-up, then `samples` timed runs of about `sample` each.
#[derive(Clone, Copy)]
struct Plan {
    warm_up: Duration,
    sample: Duration,
    samples: usize,
}

const FULL: Plan = Plan {
    warm_up: Duration::from_millis(300),
    sample: Duration::from_millis(10),
    samples: 31,
};

/// CI's smoke run: every path once or a few times, numbers not meant to be read.
const QUICK: Plan = Plan {
    warm_up: Duration::from_millis(5),
    sample: Duration::from_millis(1),
    samples: 3,
};

/// Per-call seconds: median, 25th and 75th percentile over the samples.
fn measure(plan: Plan, mut f: impl FnMut()) -> [f64; 3] {
    let start = Instant::now();
    let mut calls = 0u32;
    while calls == 0 || start.elapsed() < plan.warm_up {
        f();
        calls += 1;
    }
    let per_call = start.elapsed().as_secs_f64() / f64::from(calls);
    let iters = ((plan.sample.as_secs_f64() / per_call).ceil() as u32).max(1);
    let mut times: Vec<f64> = (0..plan.samples)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..iters {
                f();
            }
            t.elapsed().as_secs_f64() / f64::from(iters)
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let q = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize];
    [q(0.5), q(0.25), q(0.75)]
}

fn run(plan: Plan) {
    let map = VarMap::new();
    let vb = VarBuilder::from_varmap(&map, DType::F32, &Device::Cpu);
    let mlp = Mlp::new(vb, Architecture::PAPER).expect("paper network builds");
    let kernel = Kernel::from_mlp(&mlp).expect("kernel packs");
    console_log!("SIMD {}", kernel.simd());
    // The counts scripts/bench.sh divides by: multiply-adds per example of each network.
    console_log!(
        "MACS {} {}",
        Architecture::PAPER.multiply_adds(),
        Architecture::COMPACT.multiply_adds()
    );
    let us = |s: f64| s * 1e6;
    for batch in BATCHES {
        let x = rows(batch);
        let [m, lo, hi] = measure(plan, || {
            let t = Tensor::from_slice(black_box(&x), (batch, INPUT_DIM), &Device::Cpu).unwrap();
            let y: Vec<f32> = mlp
                .forward(&t)
                .unwrap()
                .flatten_all()
                .unwrap()
                .to_vec1()
                .unwrap();
            black_box(y);
        });
        console_log!(
            "BENCH candle {batch} {:.3} {:.3} {:.3} {}",
            us(m),
            us(lo),
            us(hi),
            plan.samples
        );
        let mut out = vec![0.0; batch * kernel.outputs()];
        let [m, lo, hi] = measure(plan, || {
            kernel.forward_into(black_box(&x), &mut out).unwrap()
        });
        console_log!(
            "BENCH kernel {batch} {:.3} {:.3} {:.3} {}",
            us(m),
            us(lo),
            us(hi),
            plan.samples
        );
    }
    // Natively, the same batches on two threads (`Kernel::forward_threads`), in this run.
    #[cfg(not(target_arch = "wasm32"))]
    for batch in [64, 512] {
        let x = rows(batch);
        let mut out = vec![0.0; batch * kernel.outputs()];
        let [m, lo, hi] = measure(plan, || {
            kernel.forward_threads(black_box(&x), &mut out, 2).unwrap()
        });
        console_log!(
            "BENCH kernel2 {batch} {:.3} {:.3} {:.3} {}",
            us(m),
            us(lo),
            us(hi),
            plan.samples
        );
    }
    // The compact network that starts refinement (www/models/compact), at batch 1.
    let compact = {
        let map = VarMap::new();
        let vb = VarBuilder::from_varmap(&map, DType::F32, &Device::Cpu);
        let mlp = Mlp::new(vb, Architecture::COMPACT).expect("compact network builds");
        Kernel::from_mlp(&mlp).expect("kernel packs")
    };
    let (x, mut out) = (rows(1), vec![0.0; compact.outputs()]);
    let [m, lo, hi] = measure(plan, || {
        compact.forward_into(black_box(&x), &mut out).unwrap()
    });
    console_log!(
        "BENCH compact 1 {:.3} {:.3} {:.3} {}",
        us(m),
        us(lo),
        us(hi),
        plan.samples
    );
    let (_, macs) = peak::run(1000);
    let [m, lo, hi] = measure(plan, || {
        black_box(peak::run(black_box(1000)));
    });
    // Giga multiply-adds per second: median, and from the 75th / 25th percentile times.
    let g = |s: f64| macs as f64 / s / 1e9;
    console_log!(
        "PEAK {:.3} {:.3} {:.3} {}",
        g(m),
        g(hi),
        g(lo),
        plan.samples
    );
}

#[test]
#[ignore = "benchmark: scripts/bench.sh runs it"]
fn bench_forward_full() {
    run(FULL);
}

#[test]
#[ignore = "benchmark smoke run: scripts/check.d/40-bench-smoke.sh runs it"]
fn bench_forward_quick() {
    run(QUICK);
}
