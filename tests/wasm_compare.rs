//! The wasm half of `trainer compare`: the same four methods on the same fresh instances,
//! each solve timed alone inside wasm (release, simd128; Node's clock, no JS crossing).
//!
//! A benchmark, not a test: `#[ignore]`d so `cargo test` skips it; scripts/compare.sh runs it
//! with `--include-ignored` and feeds the `COMPARE {json}` lines to `trainer compare --wasm`.
#![cfg(target_arch = "wasm32")]

use ldl_ik::{quantile, Method, Solver, Split, TaskId};
use wasm_bindgen_test::{console_log, wasm_bindgen_test, Instant};

/// The committed models (wasm has no filesystem).
const MODELS: [(TaskId, &[u8]); 5] = [
    (
        TaskId::P,
        include_bytes!("../www/models/ours/p.safetensors"),
    ),
    (
        TaskId::PJl,
        include_bytes!("../www/models/ours/p-jl.safetensors"),
    ),
    (
        TaskId::PJl1s,
        include_bytes!("../www/models/ours/p-jl-1s.safetensors"),
    ),
    (
        TaskId::PJl4s,
        include_bytes!("../www/models/ours/p-jl-4s.safetensors"),
    ),
    (
        TaskId::PJl4d,
        include_bytes!("../www/models/ours/p-jl-4d.safetensors"),
    ),
];

/// Median µs per solve of every method on `n` instances of each task, one JSON line per task.
fn run(n: usize, seed: u64) {
    for (task, bytes) in MODELS {
        let solver = Solver::from_bytes(bytes, Some(task)).expect("committed model loads");
        let instances = solver
            .task()
            .sample_many(solver.arm(), n, Split::Test.seed(seed));
        let mut fields = vec![format!("\"task\":\"{task}\"")];
        for method in Method::ALL {
            for i in instances.iter().take(300) {
                method.solve(&solver, &i.problem).expect("solves");
            }
            let mut times: Vec<f64> = instances
                .iter()
                .map(|i| {
                    let t = Instant::now();
                    method.solve(&solver, &i.problem).expect("solves");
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
