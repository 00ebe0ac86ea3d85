//! The wasm `Trainer`: the core's training run ([`crate::train::Training`]) stepped from JS,
//! for the page's worker, on the packed kernel's training step unless the settings ask for
//! candle's autograd (`engine: 'candle'`). Settings come as a plain object and are checked here
//! and in the core; every failure is a thrown `Error`.

use js_sys::{Array, Float32Array, Object, Reflect, Uint8Array};
use wasm_bindgen::prelude::*;

use super::js;
use crate::task::Constraints;
use crate::task::TaskId;
use crate::train::{Preset, Settings, Training, Validation};

/// Most gradient steps one `step` call takes (about a minute at the default size).
const MAX_STEPS_PER_CALL: f64 = 100_000.0;

/// The `origin` recorded in the model files the page trains.
pub const BROWSER_ORIGIN: &str = "browser";

/// A training run in the page: `new Trainer('p-jl', { recipe: 'ours' })`, `step(100)`,
/// `modelBytes()`.
#[wasm_bindgen]
#[derive(Debug)]
pub struct Trainer {
    run: Training,
    names: Vec<String>,
    /// The latest validation and the step count it was taken at.
    last: Option<(usize, Validation)>,
    /// The loss of the latest step, reported when a call takes no steps.
    last_loss: f64,
}

#[wasm_bindgen]
impl Trainer {
    /// A fresh run of `task` (a task name such as `'p-jl'`). `settings` (optional object):
    /// `recipe` (`'ours'`, default, or `'paper'`: the paper's signed ascent), `depth`, `width`,
    /// `heads`, `batch`, `learningRate` (or `lr`), `learningRateFinal`, `dualStep`, `lambda0`,
    /// `seed`, `iterations` (length of the schedule), `stepsPerIteration`, `trainInstances`,
    /// `validationInstances`, `engine` (`'kernel'`, default: the packed SIMD step, or
    /// `'candle'`: candle's autograd, the reference), `average` (the decay of the weights'
    /// running average the run shows, kernel only; our recipe's default
    /// `INTERACTIVE_AVERAGE`, 0 for none). An unknown key, a wrong type, a non-positive rate
    /// or a NaN throws.
    #[wasm_bindgen(constructor)]
    pub fn new(task: &JsValue, settings: &JsValue) -> Result<Trainer, JsError> {
        let name = task.as_string().ok_or_else(|| {
            JsError::new("Trainer: the task must be a task name string such as 'p-jl'")
        })?;
        let id: TaskId = name.parse().map_err(js)?;
        let (settings, kernel) = parse_settings(id, settings)?;
        let mut run = Training::new(id, settings).map_err(js)?;
        if kernel {
            run = run.on_kernel().map_err(js)?;
        }
        Ok(Trainer {
            names: Constraints::of(run.task()).names(),
            run,
            last: None,
            last_loss: f64::NAN,
        })
    }

    /// Runs `n` gradient steps (0 ≤ n ≤ 100,000; the multipliers are updated at the end of
    /// every dual iteration) and returns a plain object: `steps`, `iteration`, `loss` (mean
    /// over this call's steps), `lr`, `errCm` and `errCmMedian` (validation, cm), `jlPct`,
    /// `collisionPct` (or `null`), `violationPct` and `multipliers` (`Float32Array`s, one per
    /// constraint), `names` (the constraints'), `validatedAt` (the step of that validation).
    pub fn step(&mut self, n: f64) -> Result<JsValue, JsError> {
        if !(n.is_finite() && n >= 0.0 && n.fract() == 0.0 && n <= MAX_STEPS_PER_CALL) {
            return Err(JsError::new(&format!(
                "Trainer.step: the step count must be an integer in 0..={MAX_STEPS_PER_CALL}, \
                 found {n}"
            )));
        }
        let (mut sum, mut lr) = (0.0, self.run.settings().lr_at(self.run.steps));
        for _ in 0..n as usize {
            let (loss, step_lr) = self.run.step().map_err(js)?;
            sum += loss;
            lr = step_lr;
            self.last_loss = loss;
            if self.run.at_iteration_end() {
                let v = self.run.end_iteration().map_err(js)?;
                self.last = Some((self.run.steps, v));
            }
        }
        if self
            .last
            .as_ref()
            .is_none_or(|(at, _)| *at != self.run.steps)
        {
            let v = self.run.validate().map_err(js)?;
            self.last = Some((self.run.steps, v));
        }
        let loss = if n > 0.0 { sum / n } else { self.last_loss };
        self.report(loss, lr)
    }

    /// The network as it is now as a sealed model file (`ldl-ik/2` with its checksum), which
    /// `Solver.fromBytes`, `trainer eval --model` and `trainer solve --model` load.
    #[wasm_bindgen(js_name = modelBytes)]
    pub fn model_bytes(&self) -> Result<Uint8Array, JsError> {
        let mut meta = self.run.meta(BROWSER_ORIGIN);
        meta.training = serde_json::json!({
            "command": "wasm Trainer",
            "engine": self.run.engine(),
            "settings": self.run.settings(),
            "steps": self.run.steps,
        });
        let bytes = self.run.model_bytes(&meta).map_err(js)?;
        Ok(Uint8Array::from(bytes.as_slice()))
    }

    /// Gradient steps taken.
    #[wasm_bindgen(getter)]
    pub fn steps(&self) -> usize {
        self.run.steps
    }

    /// The task's name.
    #[wasm_bindgen(getter)]
    pub fn task(&self) -> String {
        self.run.task().id.name().to_owned()
    }

    /// The recipe (`ours` or `paper`).
    #[wasm_bindgen(getter)]
    pub fn recipe(&self) -> String {
        self.run.settings().preset.name().to_owned()
    }

    /// The engine that takes the steps: `'kernel'` or `'candle'`.
    #[wasm_bindgen(getter)]
    pub fn engine(&self) -> String {
        self.run.engine().to_owned()
    }

    /// The constraints in multiplier order.
    #[wasm_bindgen(getter, js_name = constraintNames)]
    pub fn constraint_names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The multipliers, in constraint order.
    #[wasm_bindgen(getter)]
    pub fn multipliers(&self) -> Vec<f32> {
        self.run.lambda.clone()
    }

    /// Every setting of the run, as the model file records them (a plain object).
    #[wasm_bindgen(getter)]
    pub fn settings(&self) -> Result<JsValue, JsError> {
        let text = serde_json::to_string(self.run.settings())
            .map_err(|e| JsError::new(&format!("Trainer.settings: {e}")))?;
        js_sys::JSON::parse(&text).map_err(|_| JsError::new("Trainer.settings: not JSON"))
    }
}

impl Trainer {
    fn report(&self, loss: f64, lr: f64) -> Result<JsValue, JsError> {
        let (at, v) = self
            .last
            .as_ref()
            .expect("invariant: validated before reporting");
        let o = Object::new();
        let set = |k: &str, v: JsValue| {
            Reflect::set(&o, &JsValue::from_str(k), &v)
                .map(|_| ())
                .map_err(|_| JsError::new("Trainer.step: building the result"))
        };
        let opt = |x: Option<f64>| x.map_or(JsValue::NULL, JsValue::from_f64);
        let s = self.run.settings();
        set("steps", JsValue::from_f64(self.run.steps as f64))?;
        set(
            "iteration",
            JsValue::from_f64((self.run.steps / s.steps_per_iteration) as f64),
        )?;
        set("loss", JsValue::from_f64(loss))?;
        set("lr", JsValue::from_f64(lr))?;
        set("errCm", JsValue::from_f64(v.pos_err_cm_mean))?;
        set("errCmMedian", JsValue::from_f64(v.pos_err_cm_median))?;
        set("jlPct", opt(v.jl_violation_pct))?;
        set("collisionPct", opt(v.collision_pct))?;
        let rates: Vec<f32> = v.violation_pct.iter().map(|&p| p as f32).collect();
        set("violationPct", Float32Array::from(rates.as_slice()).into())?;
        set(
            "multipliers",
            Float32Array::from(self.run.lambda.as_slice()).into(),
        )?;
        let names: Array = self.names.iter().map(|n| JsValue::from_str(n)).collect();
        set("names", names.into())?;
        set("validatedAt", JsValue::from_f64(*at as f64))?;
        Ok(o.into())
    }
}

/// The settings of a run from the JS object (or `undefined`/`null` for the defaults), and
/// whether it steps on the kernel.
fn parse_settings(task: TaskId, value: &JsValue) -> Result<(Settings, bool), JsError> {
    if value.is_undefined() || value.is_null() {
        return Ok((Settings::interactive(Preset::Ours, task), true));
    }
    if !value.is_object() || Array::is_array(value) {
        return Err(JsError::new(
            "Trainer: settings must be a plain object such as { recipe: 'ours', lr: 1e-3 }",
        ));
    }
    let recipe = Reflect::get(value, &JsValue::from_str("recipe"))
        .map_err(|_| JsError::new("Trainer: reading settings.recipe"))?;
    let preset = if recipe.is_undefined() {
        Preset::Ours
    } else {
        let name = recipe
            .as_string()
            .ok_or_else(|| JsError::new("Trainer: settings.recipe must be 'ours' or 'paper'"))?;
        Preset::IN_PAGE
            .into_iter()
            .find(|p| p.name() == name)
            .ok_or_else(|| {
                JsError::new(&format!(
                    "Trainer: unknown recipe {name:?}; expected 'ours' or 'paper'"
                ))
            })?
    };
    let engine = Reflect::get(value, &JsValue::from_str("engine"))
        .map_err(|_| JsError::new("Trainer: reading settings.engine"))?;
    let kernel = if engine.is_undefined() {
        true
    } else {
        match engine.as_string().as_deref() {
            Some("kernel") => true,
            Some("candle") => false,
            _ => {
                return Err(JsError::new(&format!(
                    "Trainer: settings.engine must be 'kernel' or 'candle', found {}",
                    engine.as_string().map_or_else(
                        || engine.js_typeof().as_string().unwrap_or_default(),
                        |n| format!("{n:?}")
                    )
                )))
            }
        }
    };
    let mut s = Settings::interactive(preset, task);
    if !kernel {
        s.average = 0.0; // candle's engine, the reference, shows its last weights
    }
    let keys = Object::keys(value.unchecked_ref::<Object>());
    for key in keys.iter() {
        let key = key.as_string().expect("invariant: object keys are strings");
        if key == "recipe" || key == "engine" {
            continue;
        }
        let raw = Reflect::get(value, &JsValue::from_str(&key))
            .map_err(|_| JsError::new(&format!("Trainer: reading settings.{key}")))?;
        if raw.is_undefined() {
            continue;
        }
        let x = raw.as_f64().ok_or_else(|| {
            JsError::new(&format!(
                "Trainer: settings.{key} must be a number, found {}",
                raw.js_typeof().as_string().unwrap_or_default()
            ))
        })?;
        if !x.is_finite() {
            return Err(JsError::new(&format!(
                "Trainer: settings.{key} must be finite, found {x}"
            )));
        }
        let positive = |what: &str| {
            if x > 0.0 {
                Ok(x)
            } else {
                Err(JsError::new(&format!(
                    "Trainer: settings.{what} must be positive, found {x}"
                )))
            }
        };
        let count = |what: &str, max: f64| {
            if x >= 1.0 && x <= max && x.fract() == 0.0 {
                Ok(x as usize)
            } else {
                Err(JsError::new(&format!(
                    "Trainer: settings.{what} must be an integer in 1..={max}, found {x}"
                )))
            }
        };
        match key.as_str() {
            "depth" => s.architecture.depth = count("depth", crate::train::MAX_DEPTH as f64)?,
            "width" => s.architecture.width = count("width", crate::train::MAX_WIDTH as f64)?,
            "heads" => s.architecture.heads = count("heads", crate::train::MAX_HEADS as f64)?,
            "batch" => s.batch = count("batch", 65_536.0)?,
            "learningRate" | "lr" => s.lr = positive(&key)?,
            "learningRateFinal" | "lrFinal" => s.lr_final = positive(&key)?,
            "dualStep" => s.dual_step = positive("dualStep")?,
            "lambda0" => {
                if x < 0.0 {
                    return Err(JsError::new(&format!(
                        "Trainer: settings.lambda0 must not be negative, found {x}"
                    )));
                }
                s.lambda0 = x;
            }
            "seed" => {
                if !(x >= 0.0 && x.fract() == 0.0 && x <= 9_007_199_254_740_991.0) {
                    return Err(JsError::new(&format!(
                        "Trainer: settings.seed must be an integer in 0..=2^53-1, found {x}"
                    )));
                }
                s.seed = x as u64;
            }
            "average" => {
                if !(0.0..1.0).contains(&x) || (x > 0.0 && !kernel) {
                    return Err(JsError::new(&format!(
                        "Trainer: settings.average must be 0 (none) or a decay below 1, on the \
                         kernel engine only; found {x}"
                    )));
                }
                s.average = x;
            }
            "iterations" => s.iterations = count("iterations", 1e6)?,
            "stepsPerIteration" => s.steps_per_iteration = count("stepsPerIteration", 1e6)?,
            "trainInstances" => {
                s.train_instances = count("trainInstances", crate::train::MAX_INSTANCES as f64)?
            }
            "validationInstances" => {
                s.validation_instances =
                    count("validationInstances", crate::train::MAX_INSTANCES as f64)?
            }
            _ => {
                return Err(JsError::new(&format!(
                    "Trainer: unknown setting {key:?}; expected recipe, engine, depth, width, \
                     heads, batch, learningRate, learningRateFinal, dualStep, lambda0, seed, \
                     average, iterations, stepsPerIteration, trainInstances, validationInstances"
                )))
            }
        }
    }
    s.validate().map_err(js)?;
    Ok((s, kernel))
}
