//! The wasm half of `trainer compare`: the same five methods on the same fresh instances,
//! each solve timed alone inside wasm (release, simd128; Node's clock, no JS crossing).
//!
//! A benchmark, not a test: `#[ignore]`d so `cargo test` skips it; scripts/compare.sh runs it
//! with `--include-ignored` and feeds the `COMPARE {json}` lines to `trainer compare --wasm`.
#![cfg(target_arch = "wasm32")]

use ldl_ik::{Problem, Solver, Split, TaskId};
use measure::{timed_turns, warm_up};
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

const MODELS: [(TaskId, &[u8], &[u8]); 9] = models![
    TaskId::P => "p",
    TaskId::PJl => "p-jl",
    TaskId::PJl1s => "p-jl-1s",
    TaskId::PJl4s => "p-jl-4s",
    TaskId::PJl4d => "p-jl-4d",
    TaskId::PJl1sArm => "p-jl-1s-arm",
    TaskId::PJl4sArm => "p-jl-4s-arm",
    TaskId::PJl4dArm => "p-jl-4d-arm",
    TaskId::PJlShelfArm => "p-jl-shelf-arm",
];

/// Median µs per solve of every method on `n` instances of each task, one JSON line per task.
fn run(n: usize, seed: u64) {
    let setups: Vec<_> = MODELS
        .into_iter()
        .map(|(task, main, compact)| {
            let main = Solver::from_bytes(main, Some(task)).expect("committed model loads");
            let compact = Solver::from_bytes(compact, Some(task)).expect("committed model loads");
            let problems: Vec<Problem> = main
                .task()
                .sample_many(main.arm(), n, Split::Test.seed(seed))
                .into_iter()
                .map(|i| i.problem)
                .collect();
            (task, main, compact, problems)
        })
        .collect();
    // One untimed pass over every task first, so that V8 has tiered every function up to
    // optimised code (on two cores its background compiles would otherwise compete with the
    // first task's timing); then the methods take timed turns, as natively.
    for (_, main, compact, problems) in &setups {
        warm_up(main, compact, problems).expect("solves");
    }
    let origin = Instant::now();
    let now_us = || origin.elapsed().as_secs_f64() * 1e6;
    for (task, main, compact, problems) in &setups {
        let timings = timed_turns(main, compact, problems, now_us).expect("solves");
        let mut fields = vec![format!("\"task\":\"{task}\"")];
        for t in &timings {
            fields.push(format!("\"{}\":{:.3}", t.method.name(), t.median_us));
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
