//! The wasm half of `trainer compare`: the same five methods on the same fresh instances,
//! each solve timed alone inside wasm (release, simd128; Node's clock, no JS crossing).
//!
//! A benchmark, not a test: `#[ignore]`d so `cargo test` skips it; scripts/compare.sh runs it
//! with `--include-ignored` and feeds the `COMPARE {json}` lines to `trainer compare --wasm`.
#![cfg(target_arch = "wasm32")]

use ldl_ik::{quantile, Method, Solver, Split, TaskId};

/// Instances a method solves in a row before the next method's turn, and timed passes (a
/// method's time is the median of its passes' medians): `trainer compare`'s.
const TURN: usize = 50;
const ROUNDS: usize = 3;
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
    let setups: Vec<_> = MODELS
        .into_iter()
        .map(|(task, main, compact)| {
            let main = Solver::from_bytes(main, Some(task)).expect("committed model loads");
            let compact = Solver::from_bytes(compact, Some(task)).expect("committed model loads");
            let instances = main
                .task()
                .sample_many(main.arm(), n, Split::Test.seed(seed));
            (task, main, compact, instances)
        })
        .collect();
    let solver = |main, compact, method: Method| {
        if method.uses_compact_model() {
            compact
        } else {
            main
        }
    };
    // One untimed pass over every task first, so that V8 has tiered every function up to
    // optimised code (on two cores its background compiles would otherwise compete with the
    // first task's timing); then the methods take turns of TURN instances, as natively.
    for (_, main, compact, instances) in &setups {
        for i in instances {
            for method in Method::ALL {
                method
                    .solve(solver(main, compact, method), &i.problem)
                    .expect("solves");
            }
        }
    }
    for (task, main, compact, instances) in &setups {
        let mut medians = vec![Vec::with_capacity(ROUNDS); Method::ALL.len()];
        for _ in 0..ROUNDS {
            let mut times = vec![Vec::with_capacity(n); Method::ALL.len()];
            for block in instances.chunks(TURN) {
                for (k, method) in Method::ALL.into_iter().enumerate() {
                    for i in block {
                        let t = Instant::now();
                        method
                            .solve(solver(main, compact, method), &i.problem)
                            .expect("solves");
                        times[k].push(t.elapsed().as_secs_f64() * 1e6);
                    }
                }
            }
            for (m, mut t) in medians.iter_mut().zip(times) {
                t.sort_by(f64::total_cmp);
                m.push(quantile(&t, 0.5));
            }
        }
        let mut fields = vec![format!("\"task\":\"{task}\"")];
        for (method, m) in Method::ALL.into_iter().zip(&mut medians) {
            m.sort_by(f64::total_cmp);
            fields.push(format!("\"{}\":{:.3}", method.name(), quantile(m, 0.5)));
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
