//! The kernel's training step against candle's: gradients on every task, Adam bit for bit, and
//! a few steps of both trainers from the same weights on the same batches.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use candle_core::Tensor;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::data::{train_instances, Batch, Data};
use super::fast::{adam, KernelStep};
use super::settings::{Preset, Settings};
use super::Training;
use crate::geometry::Arm;
use crate::network::BaseAngle;
use crate::task::TaskId;

/// Relative agreement required of every gradient element with candle's.
const GRADIENT_TOLERANCE: f32 = 1e-5;
/// The floor of the relative error's denominator, as a fraction of the largest |gradient| of
/// the same tensor: every element is held to 1e-5 of its tensor's scale. A hidden layer's
/// gradient is a sum (over the batch and over the next layer's units) whose f32 rounding
/// error is a few ulps of its largest terms, not of the result, so an element that cancels
/// to a small value carries that absolute error: with a floor of 0.1 × the largest the
/// worst element measured 1.7e-5 (p-jl) and candle against itself on the batch reversed
/// 3e-6 (docs/book/src/lab-speed.md). The test prints both figures per task.
const GRADIENT_FLOOR: f32 = 1.0;

/// The settings the tests cover for `task`: the page's (hinge, distance, rate, mean, heads
/// winner-takes-all), the paper's recipe (signed penalties, squared distance, sum; its 8 × 100
/// network), and ours with the squared hinge, three heads in the mixed frame.
fn variants(task: TaskId) -> Vec<(&'static str, Settings)> {
    // The last step's weights: the average shown is tested on its own below.
    let page = Settings {
        average: 0.0,
        ..Settings::interactive(Preset::Ours, task)
    };
    let mut quadratic = page.clone();
    quadratic.quadratic = 0.5;
    quadratic.architecture.heads = 3;
    quadratic.architecture.base_angle = BaseAngle::Mixed;
    vec![
        ("page", page),
        ("paper", Settings::preset(Preset::Paper, task)),
        ("quadratic", quadratic),
    ]
}

/// A run of `task` whose output layer is scaled up (angles of a few radians, so limits and
/// hinges are active) and a batch of `n` of its training instances.
fn setup(task: TaskId, settings: Settings, n: usize, seed: u64) -> (Training, Data) {
    let s = Settings {
        seed,
        train_instances: 512,
        validation_instances: 1,
        ..settings
    };
    let run = Training::new(task, s).unwrap();
    let out = run.vars.get("out.weight").unwrap();
    out.set(&(out.as_tensor() * 12.0).unwrap()).unwrap();
    let instances = train_instances(run.task(), &Arm::default(), n, seed, 0, false);
    let data = Data::new(run.task(), &instances).unwrap();
    (run, data)
}

fn random_lambda(c: usize, seed: u64) -> Vec<f32> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..c).map(|_| rng.random_range(0.2..2.0)).collect()
}

fn values(t: &Tensor) -> Vec<f32> {
    t.flatten_all().unwrap().to_vec1().unwrap()
}

/// Candle's loss and gradients of `run`'s network on `batch`, by tensor name.
fn candle_gradients(
    run: &Training,
    batch: &Batch,
    lambda: &[f32],
) -> (f64, Vec<(String, Vec<f32>)>) {
    let loss = run.objective().loss(run.mlp(), batch, lambda).unwrap();
    let grads = loss.backward().unwrap();
    let named = run
        .vars
        .iter()
        .map(|(name, var)| (name.clone(), values(grads.get(var.as_tensor()).unwrap())))
        .collect();
    (loss.to_scalar::<f32>().unwrap() as f64, named)
}

/// Largest relative error of `got` against `want` over every element of every tensor, each
/// denominator at least [`GRADIENT_FLOOR`] × the tensor's largest |want|.
fn max_relative_error(got: &[(String, Vec<f32>)], want: &[(String, Vec<f32>)]) -> (f32, String) {
    max_relative_error_floor(got, want, GRADIENT_FLOOR)
}

fn max_relative_error_floor(
    got: &[(String, Vec<f32>)],
    want: &[(String, Vec<f32>)],
    fraction: f32,
) -> (f32, String) {
    let mut worst = (0.0f32, String::new());
    for (name, w) in want {
        let (_, g) = got
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("no gradient {name}"));
        assert_eq!(g.len(), w.len(), "{name}");
        let floor = fraction * w.iter().fold(0.0f32, |m, x| m.max(x.abs()));
        for (i, (a, b)) in g.iter().zip(w).enumerate() {
            let rel = (a - b).abs() / b.abs().max(floor).max(f32::MIN_POSITIVE);
            if rel > worst.0 || rel.is_nan() {
                worst = (rel, format!("{name}[{i}]: {a} vs {b}"));
            }
        }
    }
    worst
}

#[test]
fn gradients_match_candle_on_every_task_and_recipe() {
    let mut report = Vec::new();
    for (t, task) in TaskId::ALL.into_iter().enumerate() {
        let (mut task_worst, mut task_elementwise) = (0.0f32, 0.0f32);
        for (v, (name, settings)) in variants(task).into_iter().enumerate() {
            let seed = (10 * t + v) as u64;
            // 37 rows: every remainder of the tiles.
            let (run, data) = setup(task, settings.clone(), 37, seed);
            let batch = data.all().unwrap();
            let lambda = random_lambda(run.objective().constraints(), seed);
            let (want_loss, want) = candle_gradients(&run, &batch, &lambda);
            let mut fast = KernelStep::new(run.mlp(), run.task(), run.settings()).unwrap();
            let loss = fast.loss(&batch, &lambda).unwrap();
            let got = fast.gradients();
            let (worst, at) = max_relative_error(&got, &want);
            let (elementwise, _) = max_relative_error_floor(&got, &want, 0.1);
            assert!(
                (loss - want_loss).abs() <= 1e-5 * want_loss.abs().max(1e-3),
                "{task} {name}: loss {loss} vs candle {want_loss}"
            );
            assert!(
                worst <= GRADIENT_TOLERANCE,
                "{task} {name}: relative error {worst:e} at {at}"
            );
            task_worst = task_worst.max(worst);
            task_elementwise = task_elementwise.max(elementwise);
        }
        report.push(format!("{task}: {task_worst:.2e} ({task_elementwise:.2e})"));
    }
    // The figures the lab log quotes (`--nocapture`).
    println!(
        "max relative gradient error per task, floor 1 (floor 0.1): {}",
        report.join(", ")
    );
}

/// One tensor's weights, gradient and Adam moments, flat.
type Moments = (Vec<f32>, Vec<f32>, Vec<f32>, Vec<f32>);

#[test]
fn adam_matches_candles_adam_bit_for_bit() {
    let task = TaskId::PJl4d;
    let (mut run, data) = setup(task, Settings::interactive(Preset::Ours, task), 16, 3);
    let lambda = random_lambda(run.objective().constraints(), 3);
    let batch = data.all().unwrap();
    let loss = run.objective().loss(run.mlp(), &batch, &lambda).unwrap();
    let grads = loss.backward().unwrap();
    let mut mine: Vec<Moments> = run
        .vars
        .values()
        .map(|var| {
            let w = values(var.as_tensor());
            let g = values(grads.get(var.as_tensor()).unwrap());
            let n = w.len();
            (w, g, vec![0.0; n], vec![0.0; n])
        })
        .collect();
    // Two steps on the same gradients: the bias corrections of t = 1 and t = 2.
    for (t, lr) in [(1, 1e-3), (2, 7e-4)] {
        run.adam.step(&grads, lr).unwrap();
        for (w, g, m, v) in &mut mine {
            adam(w, g, m, v, t, lr);
        }
    }
    let mut checked = 0;
    for ((name, var), (w, ..)) in run.vars.iter().zip(&mine) {
        let want = values(var.as_tensor());
        for (i, (a, b)) in w.iter().zip(&want).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "{name}[{i}]: {a} vs candle {b}");
            checked += 1;
        }
    }
    assert_eq!(checked, run.settings().architecture.parameters());
}

/// Steps both trainers take from the same weights on the same batches (batch 64, the
/// page's network and recipe, cosine schedule from 1e-3).
const STEPS: usize = 20;
/// Largest difference allowed between their weights after [`STEPS`], in units of the
/// learning rate (measured: 1.0e-2 on p-jl-4d, 4.9e-4 on p-jl). Adam divides each gradient
/// by its own running size, so an element whose gradient nearly cancels moves by up to a
/// whole learning rate on the sign of its rounding error; the weights cannot agree much
/// closer than a small fraction of lr.
const STEP_TOLERANCE: f32 = 0.1;

#[test]
fn steps_of_both_trainers_agree() {
    for task in [TaskId::PJl, TaskId::PJl4d] {
        let settings = Settings::interactive(Preset::Ours, task);
        let batch_size = 64;
        let s = Settings {
            average: 0.0,
            seed: 5,
            train_instances: 512,
            validation_instances: 1,
            ..settings
        };
        let mut run = Training::new(task, s).unwrap();
        let instances =
            train_instances(run.task(), &Arm::default(), batch_size * STEPS, 5, 0, false);
        let data = Data::new(run.task(), &instances).unwrap();
        let lambda = random_lambda(run.objective().constraints(), 5);
        let mut fast = KernelStep::new(run.mlp(), run.task(), run.settings()).unwrap();
        for step in 0..STEPS {
            let index: Vec<u32> = (step * batch_size..(step + 1) * batch_size)
                .map(|i| i as u32)
                .collect();
            let batch = data.batch(&index).unwrap();
            let lr = run.settings().lr_at(step);
            let loss = run.objective().loss(run.mlp(), &batch, &lambda).unwrap();
            let grads = loss.backward().unwrap();
            run.adam.step(&grads, lr).unwrap();
            let fast_loss = fast.step(&batch, &lambda, lr).unwrap();
            let want = loss.to_scalar::<f32>().unwrap() as f64;
            assert!(
                (fast_loss - want).abs() <= 1e-5 * want.abs(),
                "{task} step {step}: loss {fast_loss} vs candle {want}"
            );
        }
        let lr = run.settings().lr;
        let mut worst = (0.0f32, String::new());
        for (name, got) in fast.weights() {
            let want = values(run.vars.get(&name).unwrap().as_tensor());
            for (i, (a, b)) in got.iter().zip(&want).enumerate() {
                let d = (a - b).abs() / lr as f32;
                if d > worst.0 || d.is_nan() {
                    worst = (d, format!("{name}[{i}]: {a} vs candle {b}"));
                }
            }
        }
        println!(
            "{task}: after {STEPS} steps max |Δw| = {:.2e} × lr",
            worst.0
        );
        assert!(
            worst.0 <= STEP_TOLERANCE,
            "{task}: {:e} × lr at {}",
            worst.0,
            worst.1
        );
    }
}

/// With an average asked for, the step's weights go on as without one (the average only
/// shows), and [`KernelStep::weights`] is the bias-corrected running average of the steps'
/// weights; before the first step, the network as it started.
#[test]
fn the_average_shown_is_the_corrected_running_average() {
    let task = TaskId::PJl4d;
    let beta = 0.9;
    let s = Settings {
        seed: 3,
        train_instances: 512,
        validation_instances: 1,
        ..Settings::interactive(Preset::Ours, task)
    };
    let run = Training::new(
        task,
        Settings {
            average: 0.0,
            ..s.clone()
        },
    )
    .unwrap();
    let instances = train_instances(run.task(), &Arm::default(), 32 * 8, 3, 0, false);
    let data = Data::new(run.task(), &instances).unwrap();
    let lambda = random_lambda(run.objective().constraints(), 3);
    let mut last = KernelStep::new(run.mlp(), run.task(), run.settings()).unwrap();
    let averaged = Settings { average: beta, ..s };
    let mut shown = KernelStep::new(run.mlp(), run.task(), &averaged).unwrap();
    assert_eq!(
        shown.weights(),
        last.weights(),
        "before a step, the starting network"
    );
    let mut sums: Vec<Vec<f64>> = Vec::new();
    for step in 0..8usize {
        let index: Vec<u32> = (step * 32..(step + 1) * 32).map(|i| i as u32).collect();
        let batch = data.batch(&index).unwrap();
        let a = last.step(&batch, &lambda, 1e-2).unwrap();
        let b = shown.step(&batch, &lambda, 1e-2).unwrap();
        assert_eq!(a, b, "step {step}: the average does not change the steps");
        let now = last.weights();
        if sums.is_empty() {
            sums = now.iter().map(|(_, w)| vec![0.0; w.len()]).collect();
        }
        for (sum, (_, w)) in sums.iter_mut().zip(&now) {
            for (s, &w) in sum.iter_mut().zip(w) {
                *s = *s * beta + w as f64 * (1.0 - beta);
            }
        }
        let scale = 1.0 / (1.0 - beta.powi(step as i32 + 1));
        let mut worst = 0.0f64;
        for ((name, got), sum) in shown.weights().iter().zip(&sums) {
            for (g, s) in got.iter().zip(sum) {
                let d = (*g as f64 - s * scale).abs();
                assert!(d.is_finite(), "{name}: {g}");
                worst = worst.max(d);
            }
        }
        assert!(
            worst < 1e-5,
            "step {step}: the shown weights are {worst:e} off the average"
        );
        if step > 0 {
            assert_ne!(
                shown.weights(),
                last.weights(),
                "step {step}: the average lags the last weights"
            );
        }
    }
}

/// candle's engine keeps no average, so a run that asks for one there is refused, typed.
#[test]
fn candle_refuses_an_average() {
    let s = Settings {
        train_instances: 512,
        validation_instances: 1,
        ..Settings::interactive(Preset::Ours, TaskId::PJl)
    };
    assert!(s.average > 0.0);
    let mut run = Training::new(TaskId::PJl, s).unwrap();
    assert!(matches!(
        run.step(),
        Err(crate::Error::BadSetting {
            setting: "average",
            ..
        })
    ));
    let mut bad = Settings::interactive(Preset::Ours, TaskId::PJl);
    for x in [1.0, -0.1, f64::NAN] {
        bad.average = x;
        assert!(bad.validate().is_err(), "average {x}");
    }
}
