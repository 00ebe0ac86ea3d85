//! The timed-turns protocol: every method on the same problems, each solve timed alone.

use ldl_ik::task::quantile;
use ldl_ik::{Outcome, Problem, Result, Solver};

use crate::Method;

/// Instances a method solves in a row before the next method's turn (see [`timed_turns`]).
pub const TURN: usize = 50;
/// Timed passes over the instances; a method's median time is the median of its passes'
/// medians, so a burst of load during one pass does not decide the table.
pub const ROUNDS: usize = 3;

/// What the timed turns measured of one method.
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    /// The method.
    pub method: Method,
    /// Its outcome on every problem (from the first pass), in order.
    pub outcomes: Vec<Outcome>,
    /// The median over the [`ROUNDS`] passes of each pass's median µs per solve.
    pub median_us: f64,
    /// The mean µs per solve over all passes.
    pub mean_us: f64,
}

/// Solves every problem once with every method, untimed: warms caches, the allocator and (in
/// wasm) the engine's optimising tiers before [`timed_turns`].
pub fn warm_up(main: &Solver, compact: &Solver, problems: &[Problem]) -> Result<()> {
    for p in problems {
        for method in Method::ALL {
            method.solve(method.solver(main, compact), p)?;
        }
    }
    Ok(())
}

/// Every [`Method`] on the same `problems`, each solve timed alone by `now_us` (a monotonic
/// clock in µs: std's natively, the JS performance clock in wasm), one [`Timing`] per method in
/// [`Method::ALL`] order. The methods take turns of [`TURN`] problems: short enough that a
/// burst of load on a shared machine hits them alike, long enough that each runs with its own
/// code and weights in cache, as it would alone (one solve at a time from each would time the
/// large network's evictions instead). The whole set is timed [`ROUNDS`] times.
pub fn timed_turns(
    main: &Solver,
    compact: &Solver,
    problems: &[Problem],
    now_us: impl Fn() -> f64,
) -> Result<Vec<Timing>> {
    let n = problems.len();
    let mut rounds: Vec<Vec<Vec<f64>>> = Vec::with_capacity(ROUNDS);
    let mut outcomes = vec![Vec::with_capacity(n); Method::ALL.len()];
    for round in 0..ROUNDS {
        let mut times = vec![Vec::with_capacity(n); Method::ALL.len()];
        for block in problems.chunks(TURN) {
            for (k, method) in Method::ALL.into_iter().enumerate() {
                let solver = method.solver(main, compact);
                for p in block {
                    let t = now_us();
                    let outcome = method.solve(solver, p)?;
                    times[k].push(now_us() - t);
                    if round == 0 {
                        outcomes[k].push(outcome);
                    }
                }
            }
        }
        rounds.push(times);
    }
    Ok(Method::ALL
        .into_iter()
        .zip(outcomes)
        .enumerate()
        .map(|(k, (method, outcomes))| {
            let mut medians: Vec<f64> = rounds
                .iter()
                .map(|r| {
                    let mut t = r[k].clone();
                    t.sort_by(f64::total_cmp);
                    quantile(&t, 0.5)
                })
                .collect();
            medians.sort_by(f64::total_cmp);
            let all = rounds.iter().map(|r| r[k].len()).sum::<usize>().max(1);
            Timing {
                method,
                outcomes,
                median_us: quantile(&medians, 0.5),
                mean_us: rounds.iter().flat_map(|r| &r[k]).sum::<f64>() / all as f64,
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use std::cell::Cell;

    use ldl_ik::{Split, TaskId};

    use super::*;

    #[test]
    fn every_method_solves_every_problem_and_each_solve_is_timed_alone() {
        let load = |bytes: &[u8]| Solver::from_bytes(bytes, Some(TaskId::PJl)).unwrap();
        let main = load(include_bytes!("../../www/models/ours/p-jl.safetensors"));
        let compact = load(include_bytes!("../../www/models/compact/p-jl.safetensors"));
        let n = TURN + 7;
        let problems: Vec<Problem> = main
            .task()
            .sample_many(main.arm(), n, Split::Test.seed(5))
            .into_iter()
            .map(|i| i.problem)
            .collect();
        // A clock that advances 1 µs per reading: every solve takes exactly 1 µs.
        let ticks = Cell::new(0.0);
        let clock = || {
            ticks.set(ticks.get() + 1.0);
            ticks.get()
        };
        let timings = timed_turns(&main, &compact, &problems, clock).unwrap();
        assert_eq!(ticks.get() as usize, 2 * ROUNDS * n * Method::ALL.len());
        let methods: Vec<Method> = timings.iter().map(|t| t.method).collect();
        assert_eq!(methods, Method::ALL);
        for t in &timings {
            assert_eq!(t.outcomes.len(), n, "{:?}", t.method);
            assert_eq!((t.median_us, t.mean_us), (1.0, 1.0), "{:?}", t.method);
            let first = t
                .method
                .solve(t.method.solver(&main, &compact), &problems[0]);
            assert_eq!(t.outcomes[0], first.unwrap(), "{:?}", t.method);
        }
        let names: std::collections::BTreeSet<_> = Method::ALL.iter().map(|m| m.name()).collect();
        assert_eq!(names.len(), Method::ALL.len());
    }
}
