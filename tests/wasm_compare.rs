//! The wasm half of `trainer compare`: the same five methods on the same fresh instances,
//! each solve timed alone inside wasm (release, simd128; Node's clock, no JS crossing).
//!
//! A benchmark, not a test: `#[ignore]`d so `cargo test` skips it; scripts/compare.sh runs it
//! with `--include-ignored` and feeds the `COMPARE {json}` lines to `trainer compare --wasm`.
#![cfg(target_arch = "wasm32")]

use ldl_ik::{quantile, Method, Solver, Split, TaskId};
use wasm_bindgen_test::{console_log, wasm_bindgen_test, Instant};

/// The committed models (wasm has no filesystem): each task's main and compact model.
macro_rules! models {
    ($($task:expr => $name:literal),* $(,)?) => {
        [$((
            $task,
            include_bytes!(concat!("../www/models/ours/", $name, ".safetensors")).as_slice(),
            include_bytes!(concat!("../www/models/compact/", $name, ".safetensors")).as_slice(),
        )),*]
    };
}

const MODELS: [(TaskId, &[u8], &[u8]); 5] = models![
    TaskId::P => "p",
    TaskId::PJl => "p-jl",
    TaskId::PJl1s => "p-jl-1s",
    TaskId::PJl4s => "p-jl-4s",
    TaskId::PJl4d => "p-jl-4d",
];

/// Median µs per solve of every method on `n` instances of each task, one JSON line per task.
fn run(n: usize, seed: u64) {
    for (task, main, compact) in MODELS {
        let main = Solver::from_bytes(main, Some(task)).expect("committed model loads");
        let compact = Solver::from_bytes(compact, Some(task)).expect("committed model loads");
        let instances = main
            .task()
            .sample_many(main.arm(), n, Split::Test.seed(seed));
        let mut fields = vec![format!("\"task\":\"{task}\"")];
        for method in Method::ALL {
            let solver = if method.uses_compact_model() {
                &compact
            } else {
                &main
            };
            for i in instances.iter().take(300) {
                method.solve(solver, &i.problem).expect("solves");
            }
            let mut times: Vec<f64> = instances
                .iter()
                .map(|i| {
                    let t = Instant::now();
                    method.solve(solver, &i.problem).expect("solves");
                    t.elapsed().as_secs_f64() * 1e6
                })
                .collect();
            times.sort_by(f64::total_cmp);
            fields.push(format!(
                "\"{}\":{:.3}",
                method.name(),
                quantile(&times, 0.5)
            ));
        }
        console_log!("COMPARE {{{}}}", fields.join(","));
    }
}

#[wasm_bindgen_test]
#[ignore = "benchmark: scripts/compare.sh runs it"]
fn compare_full() {
    run(4000, 0);
}

#[wasm_bindgen_test]
#[ignore = "benchmark smoke run: every method once per task"]
fn compare_quick() {
    run(20, 0);
}
