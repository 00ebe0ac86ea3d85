//! Training, one test body natively and in wasm (Node and the browser engines,
//! scripts/check.d/20-wasm-tests.sh): the first 100 steps of the core's run give the losses and
//! multipliers native code recorded in `tests/fixtures/train.json` (regenerated natively with
//! `LDL_IK_BLESS=1 cargo test --release --test train`), the kernel engine's run follows
//! candle's, and the model file of a run on either engine loads and solves. In wasm also the
//! JS-facing `Trainer`: bad settings throw, `modelBytes()` loads.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::{console_log, wasm_bindgen_test as test};

#[cfg(not(target_arch = "wasm32"))]
macro_rules! console_log {
    ($($t:tt)*) => { println!($($t)*) };
}

use ldl_ik::train::{Preset, Settings, Training};
use ldl_ik::{Model, Solver, TaskId};
use serde::{Deserialize, Serialize};

const FIXTURE: &str = include_str!("fixtures/train.json");

/// Relative tolerance on each loss and multiplier: candle's matrix products sum in another
/// order in wasm (simd128) than natively (AVX2), and Adam carries the last bits along.
const TOLERANCE: f64 = 1e-3;

/// One recorded run.
#[derive(Debug, Serialize, Deserialize, PartialEq)]
struct Case {
    task: String,
    recipe: String,
    /// Loss of each of the first 100 steps.
    losses: Vec<f64>,
    /// Multipliers after the 100 steps (two dual updates, 50 steps per iteration).
    multipliers: Vec<f32>,
}

/// The cases: our recipe on p-jl, the paper's signed ascent on p-jl-4d (obstacles).
const CASES: [(TaskId, Preset); 2] = [(TaskId::PJl, Preset::Ours), (TaskId::PJl4d, Preset::Paper)];

/// The page's settings for `preset`, a smaller training set and two dual iterations in 100 steps,
/// the last step's weights shown (candle's engine keeps no average; the kernel's runs the same).
fn settings(task: TaskId, preset: Preset) -> Settings {
    Settings {
        average: 0.0,
        steps_per_iteration: 50,
        train_instances: 4096,
        validation_instances: 500,
        ..Settings::interactive(preset, task)
    }
}

fn run(task: TaskId, preset: Preset) -> (Case, Training) {
    run_on(task, preset, false)
}

/// [`run`] on candle's autograd or (`kernel`) on the packed kernel.
fn run_on(task: TaskId, preset: Preset, kernel: bool) -> (Case, Training) {
    let mut t = Training::new(task, settings(task, preset)).expect("valid settings");
    if kernel {
        t = t.on_kernel().expect("a fresh run");
    }
    let mut losses = Vec::new();
    for _ in 0..100 {
        losses.push(t.step().expect("a finite step").0);
        if t.at_iteration_end() {
            t.end_iteration().expect("finite weights");
        }
    }
    let case = Case {
        task: task.name().to_owned(),
        recipe: preset.name().to_owned(),
        losses,
        multipliers: t.lambda.clone(),
    };
    (case, t)
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-6)
}

/// The largest relative differences of `got`'s losses and of its multipliers from `want`'s.
fn differences(got: &Case, want: &Case) -> (f64, f64) {
    let loss = got
        .losses
        .iter()
        .zip(&want.losses)
        .map(|(&a, &b)| relative(a, b))
        .fold(0.0, f64::max);
    let lambda = got
        .multipliers
        .iter()
        .zip(&want.multipliers)
        .map(|(&a, &b)| relative(a as f64, b as f64))
        .fold(0.0, f64::max);
    (loss, lambda)
}

#[test]
fn the_first_100_steps_give_the_native_losses_and_multipliers() {
    let cases: Vec<Case> = CASES.iter().map(|&(t, p)| run(t, p).0).collect();
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os("LDL_IK_BLESS").is_some() {
        let text = serde_json::to_string_pretty(&cases).expect("invariant: serialisable");
        std::fs::write("tests/fixtures/train.json", text + "\n").expect("writing the fixture");
        return;
    }
    let fixture: Vec<Case> = serde_json::from_str(FIXTURE).expect("tests/fixtures/train.json");
    assert_eq!(fixture.len(), cases.len(), "regenerate: LDL_IK_BLESS=1");
    for (got, want) in cases.iter().zip(&fixture) {
        assert_eq!((&got.task, &got.recipe), (&want.task, &want.recipe));
        let (loss, lambda) = differences(got, want);
        console_log!(
            "train {} {}: max relative |diff| of 100 losses {loss:.2e}, of multipliers {lambda:.2e}",
            got.task, got.recipe
        );
        assert!(loss <= TOLERANCE, "{}: losses differ by {loss:e}", got.task);
        assert!(
            lambda <= TOLERANCE,
            "{}: multipliers differ by {lambda:e}",
            got.task
        );
        assert_eq!(got.losses.len(), 100);
        // Our recipe learns in 100 steps: the last losses well below the first (the paper's,
        // batch 8 at 5e-5, barely moves in so few).
        let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
        if got.recipe == "ours" {
            let (first, last) = (mean(&got.losses[..10]), mean(&got.losses[90..]));
            assert!(last < 0.8 * first, "{}: {first} → {last}", got.task);
        }
    }
}

/// Largest relative difference allowed between the kernel engine's losses and multipliers and
/// candle's over [`run`]'s 100 steps (two dual updates), and between their weights in units of
/// the learning rate (measured natively: 2.1e-7 and 0 relative, 8.6e-4 lr). The weight bound is
/// `src/train/fast_tests.rs`'s (Adam turns a gradient's rounding into up to a whole lr where
/// it nearly cancels); a run that steps on other batches, rates or multipliers is off by far
/// more.
const ENGINE_TOLERANCE: f64 = 1e-4;
/// See [`ENGINE_TOLERANCE`].
const ENGINE_WEIGHT_TOLERANCE: f32 = 0.1;

#[test]
fn the_kernel_engine_follows_candles_run() {
    for (task, preset) in CASES {
        let (want, candle) = run(task, preset);
        let (got, kernel) = run_on(task, preset, true);
        assert_eq!((candle.engine(), kernel.engine()), ("candle", "kernel"));
        let (loss, lambda) = differences(&got, &want);
        let lr = candle.settings().lr as f32;
        let (a, b) = (
            kernel.tensors().expect("tensors"),
            candle.tensors().expect("tensors"),
        );
        let mut weights = 0.0f32;
        for ((name, x), (other, y)) in a.iter().zip(&b) {
            assert_eq!(name, other);
            let (x, y): (Vec<f32>, Vec<f32>) = (
                x.flatten_all().unwrap().to_vec1().unwrap(),
                y.flatten_all().unwrap().to_vec1().unwrap(),
            );
            for (x, y) in x.iter().zip(&y) {
                weights = weights.max((x - y).abs() / lr);
            }
        }
        console_log!(
            "kernel vs candle {task} {}: 100 losses {loss:.2e}, multipliers {lambda:.2e}, \
             weights {weights:.2e} × lr",
            got.recipe
        );
        assert!(
            loss <= ENGINE_TOLERANCE,
            "{task}: losses differ by {loss:e}"
        );
        assert!(
            lambda <= ENGINE_TOLERANCE,
            "{task}: multipliers differ by {lambda:e}"
        );
        assert!(
            weights <= ENGINE_WEIGHT_TOLERANCE,
            "{task}: weights differ by {weights:e} × lr"
        );
        // The validation sees the kernel's weights, not the initial ones.
        let (v, w) = (kernel.validate().unwrap(), candle.validate().unwrap());
        assert!(
            relative(v.pos_err_cm_mean, w.pos_err_cm_mean) <= 1e-2,
            "{task}"
        );
    }
}

#[test]
fn a_runs_model_file_is_sealed_and_solves() {
    a_model_file_is_sealed_and_solves(false);
}

#[test]
fn a_kernel_runs_model_file_is_sealed_and_solves() {
    a_model_file_is_sealed_and_solves(true);
}

fn a_model_file_is_sealed_and_solves(kernel: bool) {
    let (_, t) = run_on(TaskId::PJl, Preset::Ours, kernel);
    let bytes = t.model_bytes(&t.meta("browser")).expect("model bytes");
    let model = Model::from_bytes(&bytes, None).expect("loads");
    assert_eq!(model.integrity(), ldl_ik::Integrity::Verified);
    assert_eq!(model.meta.multipliers, t.lambda);
    // The file holds the run's network: on the same row it gives the training network's angles.
    let task = t.task().clone();
    let problem = task
        .problem(glam::Vec2::new(0.6, 0.4), &[])
        .expect("a goal");
    let row = ldl_ik::encode(&task, &problem).expect("a row");
    let x = candle_core::Tensor::from_slice(&row, (1, row.len()), &candle_core::Device::Cpu)
        .expect("a tensor");
    let angles = |mlp: &ldl_ik::Mlp| -> Vec<f32> {
        let y = mlp.forward(&x).expect("forward");
        y.flatten_all().expect("flat").to_vec1().expect("values")
    };
    let (live, loaded) = (angles(t.mlp()), angles(&model.mlp));
    let gap = live
        .iter()
        .zip(&loaded)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f32::max);
    assert!(
        gap <= 1e-6,
        "the file's network differs from the run's by {gap} rad"
    );
    // And it solves: the answer's error is its hand's distance from the goal.
    let s = Solver::new(model).solve(&problem).expect("solves");
    let hand = ldl_ik::Arm::default().end_effector(&s.theta);
    assert!((hand.distance(problem.goal) - s.outcome.error_m).abs() < 1e-5);
}

#[test]
fn bad_settings_are_refused_with_the_setting_named() {
    let base = Settings::interactive(Preset::Ours, TaskId::PJl);
    for (what, s) in [
        (
            "lr",
            Settings {
                lr: 0.0,
                ..base.clone()
            },
        ),
        (
            "lr",
            Settings {
                lr: f64::NAN,
                ..base.clone()
            },
        ),
        (
            "dual_step",
            Settings {
                dual_step: -1.0,
                ..base.clone()
            },
        ),
        (
            "batch",
            Settings {
                batch: 0,
                ..base.clone()
            },
        ),
    ] {
        let e = Training::new(TaskId::PJl, s).expect_err(what).to_string();
        assert!(e.contains(what), "{e}");
    }
    assert!(Preset::from_name("nope").is_err());
}

#[cfg(all(target_arch = "wasm32", feature = "trainer"))]
mod js {
    use js_sys::{Float32Array, Object, Reflect, Uint8Array};
    use ldl_ik::web::{Solver, Trainer};
    use wasm_bindgen::{JsCast, JsError, JsValue};
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn message(e: JsError) -> String {
        JsValue::from(e)
            .unchecked_into::<js_sys::Error>()
            .message()
            .into()
    }

    fn object(pairs: &[(&str, JsValue)]) -> JsValue {
        let o = Object::new();
        for (k, v) in pairs {
            Reflect::set(&o, &JsValue::from_str(k), v).unwrap();
        }
        o.into()
    }

    fn get(o: &JsValue, k: &str) -> JsValue {
        Reflect::get(o, &JsValue::from_str(k)).unwrap()
    }

    #[test]
    fn bad_settings_throw_an_error_naming_them() {
        let task = JsValue::from_str("p-jl");
        let n = |x: f64| JsValue::from_f64(x);
        let s = |x: &str| JsValue::from_str(x);
        for (settings, needle) in [
            (object(&[("recipe", s("adam"))]), "unknown recipe"),
            (object(&[("lr", n(0.0))]), "lr must be positive"),
            (
                object(&[("learningRate", n(-1e-3))]),
                "learningRate must be positive",
            ),
            (
                object(&[("dualStep", n(f64::NAN))]),
                "dualStep must be finite",
            ),
            (object(&[("dualStep", n(0.0))]), "dualStep must be positive"),
            (object(&[("batch", n(2.5))]), "batch must be an integer"),
            (object(&[("lr", s("fast"))]), "lr must be a number"),
            (object(&[("speed", n(1.0))]), "unknown setting"),
            (
                object(&[("engine", s("gpu"))]),
                "engine must be 'kernel' or 'candle'",
            ),
            (
                object(&[("engine", n(1.0))]),
                "engine must be 'kernel' or 'candle'",
            ),
            (object(&[("average", n(1.0))]), "average must be 0 (none)"),
            (
                object(&[("engine", s("candle")), ("average", n(0.9))]),
                "kernel engine only",
            ),
            (JsValue::from_f64(3.0), "plain object"),
        ] {
            let e = Trainer::new(&task, &settings).map(|_| ()).map_err(message);
            let m = e.expect_err(needle);
            assert!(m.contains(needle), "{m:?} lacks {needle:?}");
        }
        let e = Trainer::new(&JsValue::from_str("p-jl-9"), &JsValue::UNDEFINED).map(|_| ());
        assert!(message(e.unwrap_err()).contains("unknown task"));
        let mut t = Trainer::new(&task, &object(&[("trainInstances", n(512.0))])).unwrap();
        // The whole-arm tasks are task names like the others.
        let arm = Trainer::new(&JsValue::from_str("p-jl-1s-arm"), &JsValue::UNDEFINED).unwrap();
        assert_eq!(arm.task(), "p-jl-1s-arm");
        for bad in [f64::NAN, -1.0, 1.5, 1e9] {
            assert!(message(t.step(bad).unwrap_err()).contains("step count"));
        }
    }

    #[test]
    fn step_reports_and_model_bytes_load_into_the_solver() {
        let settings = object(&[
            ("trainInstances", JsValue::from_f64(2048.0)),
            ("validationInstances", JsValue::from_f64(300.0)),
            ("stepsPerIteration", JsValue::from_f64(20.0)),
        ]);
        let mut t = Trainer::new(&JsValue::from_str("p-jl"), &settings).unwrap();
        // The page's Start trains on the kernel; candle's autograd on request.
        assert_eq!(t.engine(), "kernel");
        let candle = Trainer::new(
            &JsValue::from_str("p-jl"),
            &object(&[("engine", JsValue::from_str("candle"))]),
        )
        .unwrap();
        assert_eq!(candle.engine(), "candle");
        let m = t.step(40.0).unwrap();
        assert_eq!(get(&m, "steps").as_f64(), Some(40.0));
        assert!(get(&m, "loss").as_f64().unwrap().is_finite());
        assert!(get(&m, "errCm").as_f64().unwrap().is_finite());
        let lambda: Float32Array = get(&m, "multipliers").dyn_into().unwrap();
        assert_eq!(lambda.length(), 4);
        let rates: Float32Array = get(&m, "violationPct").dyn_into().unwrap();
        assert_eq!(rates.length(), 4);
        let bytes: Uint8Array = t.model_bytes().unwrap();
        let solver = Solver::from_bytes(&bytes.into(), &JsValue::UNDEFINED).unwrap();
        assert_eq!(solver.integrity(), "verified");
        assert_eq!(solver.multipliers(), lambda.to_vec());
        // The loaded network's answer, scored by the core: its error is the hand's distance to
        // the goal, and the hand is where the angles put it.
        let s = solver.solve(0.6, 0.4, &[]).unwrap();
        let p = s.points();
        let hand = (p[p.len() - 2], p[p.len() - 1]);
        let theta = s.theta();
        let turn = [
            theta[0],
            theta[0] + theta[1],
            theta[0] + theta[1] + theta[2],
        ];
        let fk = turn
            .iter()
            .fold((0.0f32, 0.0f32), |(x, y), &a| (x + a.cos(), y + a.sin()));
        assert!((hand.0 - fk.0).abs() < 1e-5 && (hand.1 - fk.1).abs() < 1e-5);
        let distance = ((hand.0 - 0.6).powi(2) + (hand.1 - 0.4).powi(2)).sqrt();
        assert!(
            (s.error() - distance).abs() < 1e-5,
            "{} vs {distance}",
            s.error()
        );
    }
}

#[test]
fn every_task_trains_validates_and_writes_a_model_file() {
    for (task, kernel) in TaskId::ALL
        .into_iter()
        .flat_map(|t| [(t, false), (t, true)])
    {
        let s = Settings {
            steps_per_iteration: 2,
            train_instances: 64,
            validation_instances: 32,
            batch: 16,
            ..Settings::interactive(Preset::Ours, task)
        };
        // The kernel shows the page's averaged weights; candle's engine keeps none.
        let s = Settings {
            average: if kernel { s.average } else { 0.0 },
            ..s
        };
        let mut t = Training::new(task, s).expect("valid settings");
        if kernel {
            t = t.on_kernel().expect("a fresh run");
        }
        let engine = t.engine();
        for _ in 0..4 {
            // `step` refuses a non-finite loss; ours (distance² plus λ times hinges, λ ≥ 0)
            // is never negative either.
            let (loss, _) = t.step().expect("a step");
            assert!(loss >= 0.0, "{task} {engine}: loss {loss}");
            if t.at_iteration_end() {
                let v = t.end_iteration().expect("finite weights");
                assert_eq!(v.violation_pct.len(), t.lambda.len(), "{task} {engine}");
            }
        }
        let bytes = t.model_bytes(&t.meta("browser")).expect("model bytes");
        Model::from_bytes(&bytes, None).unwrap_or_else(|e| panic!("{task} {engine}: {e}"));
    }
}
