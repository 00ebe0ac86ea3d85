//! A training run that steps: the network's variables, Adam, the multipliers, the epochs'
//! instances and the validation set, advanced one gradient step at a time.

use std::cell::Cell;
use std::collections::BTreeMap;

use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{VarBuilder, VarMap};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::adam::Adam;
use super::data::{epoch_order, train_instances, Data};
use super::fast::KernelStep;
use super::objective::{Objective, Validation};
use super::settings::Settings;
use crate::geometry::Arm;
use crate::network::{Architecture, Kernel, Mlp};
use crate::network::{Model, ModelMeta, MULTIPLIERS};
use crate::task::{Split, Task, TaskId};
use crate::{Error, Result};

/// PyTorch's `nn.Linear` initialisation, U(±1/√fan_in) for weights and biases, from the run seed.
pub fn initial_weights(arch: Architecture, seed: u64) -> Result<BTreeMap<String, Tensor>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x1417_0000);
    let mut out = BTreeMap::new();
    for (name, [rows, cols]) in arch.layer_shapes() {
        let bound = 1.0 / (cols as f32).sqrt();
        let mut draw =
            |n: usize| -> Vec<f32> { (0..n).map(|_| rng.random_range(-bound..bound)).collect() };
        let w = draw(rows * cols);
        let b = draw(rows);
        out.insert(
            format!("{name}.weight"),
            Tensor::from_vec(w, (rows, cols), &Device::Cpu)?,
        );
        out.insert(
            format!("{name}.bias"),
            Tensor::from_vec(b, rows, &Device::Cpu)?,
        );
    }
    Ok(out)
}

/// The training instances of each epoch, drawn (or reshuffled) when the epoch starts.
#[derive(Debug)]
struct Epochs {
    order: Option<(u64, Vec<u32>)>,
    data: Option<Data>,
}

impl Epochs {
    /// The instances of gradient step `step` (0-based over the whole run): the epoch's data
    /// and the batch's indices into it.
    fn batch(
        &mut self,
        task: &Task,
        arm: &Arm,
        s: &Settings,
        step: usize,
    ) -> Result<(&Data, &[u32])> {
        let spe = s.steps_per_epoch();
        let epoch = (step / spe) as u64;
        if self.order.as_ref().is_none_or(|(e, _)| *e != epoch) {
            if s.fresh || self.data.is_none() {
                let instances =
                    train_instances(task, arm, s.train_instances, s.seed, epoch, s.fresh);
                self.data = Some(Data::new(task, &instances)?);
            }
            self.order = Some((epoch, epoch_order(s.train_instances, s.seed, epoch)));
        }
        let (_, order) = self.order.as_ref().expect("invariant: epoch order set");
        let data = self.data.as_ref().expect("invariant: epoch data set");
        let pos = (step % spe) * s.batch;
        Ok((data, &order[pos..pos + s.batch]))
    }
}

/// What takes a run's gradient steps.
#[derive(Debug)]
enum Engine {
    /// candle's autograd and [`Adam`] on [`Training::vars`].
    Candle,
    /// The packed kernel ([`KernelStep`]), which owns the current weights and moments;
    /// `stale` while [`Training::vars`] lag behind them.
    Kernel {
        step: Box<KernelStep>,
        stale: Cell<bool>,
        /// The validation instances' encoded rows, flat, for the forward kernel.
        validation_rows: Vec<f32>,
    },
}

/// One run: fresh from the seeded initial weights ([`Training::new`]), or with its weights,
/// moments, multipliers and step count set from a checkpoint by the caller.
///
/// Two engines take the same steps (the same batches, learning rates and multipliers):
/// candle's autograd (the default, the committed recipes' reference) and the packed kernel
/// ([`Training::on_kernel`], several times faster, equal to candle's only statistically:
/// `fast.rs`). On the kernel, the weights live in the [`KernelStep`] and are copied into
/// [`Training::vars`] when read through this type ([`Training::sync_vars`]: validation,
/// [`Training::check_weights`], [`Training::tensors`], [`Training::mlp`]), not every step.
#[derive(Debug)]
pub struct Training {
    task: Task,
    arm: Arm,
    settings: Settings,
    objective: Objective,
    mlp: Mlp,
    /// The network's variables by name (`fc1.weight`, …); on the kernel engine as of the last
    /// [`Training::sync_vars`] (call it before reading them directly).
    pub vars: BTreeMap<String, Var>,
    /// The optimiser and its moments (the candle engine's; the kernel keeps its own).
    pub adam: Adam,
    /// The multipliers, in constraint order.
    pub lambda: Vec<f32>,
    /// Gradient steps taken.
    pub steps: usize,
    epochs: Epochs,
    validation: Data,
    engine: Engine,
}

impl Training {
    /// A fresh run of `task` under `settings` (checked first).
    pub fn new(task: TaskId, settings: Settings) -> Result<Self> {
        settings.validate()?;
        let task = Task::new(task);
        let arm = Arm::default();
        let map = VarMap::new();
        let mlp = Mlp::new(
            VarBuilder::from_varmap(&map, DType::F32, &Device::Cpu),
            settings.architecture,
        )?;
        let vars: BTreeMap<String, Var> = map
            .data()
            .lock()
            .expect("invariant: varmap lock")
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        for (name, w) in initial_weights(settings.architecture, settings.seed)? {
            vars.get(&name)
                .expect("invariant: the network has every initial weight")
                .set(&w)?;
        }
        let objective = Objective::new(task.clone(), settings.clone());
        let validation = Data::new(
            &task,
            &task.sample_many(
                &arm,
                settings.validation_instances,
                Split::Validation.seed(settings.seed),
            ),
        )?;
        Ok(Self {
            adam: Adam::new(vars.clone())?,
            lambda: vec![settings.lambda0 as f32; objective.constraints()],
            vars,
            mlp,
            objective,
            steps: 0,
            epochs: Epochs {
                order: None,
                data: None,
            },
            validation,
            task,
            arm,
            settings,
            engine: Engine::Candle,
        })
    }

    /// The same run stepped on the packed kernel from now on: its current weights, zero Adam
    /// moments. Only a run that has not stepped (Adam's moments are not carried over; a
    /// checkpoint resumes on candle) — else [`Error::BadSetting`].
    pub fn on_kernel(mut self) -> Result<Self> {
        if self.adam.t != 0 {
            return Err(Error::BadSetting {
                setting: "engine",
                expected: "the kernel engine chosen before the first step",
                found: format!("a run at Adam step {}", self.adam.t),
            });
        }
        if matches!(self.engine, Engine::Kernel { .. }) {
            return Ok(self);
        }
        let step = KernelStep::new(&self.mlp, &self.task, &self.settings)?;
        self.engine = Engine::Kernel {
            step: Box::new(step),
            stale: Cell::new(false),
            validation_rows: self.validation.rows.flatten_all()?.to_vec1()?,
        };
        Ok(self)
    }

    /// The engine's name: `"candle"` or `"kernel"`.
    pub fn engine(&self) -> &'static str {
        match self.engine {
            Engine::Candle => "candle",
            Engine::Kernel { .. } => "kernel",
        }
    }

    /// Copies the kernel's current weights into [`Training::vars`] (and so [`Training::mlp`])
    /// if they lag behind; nothing on the candle engine, whose steps write them.
    pub fn sync_vars(&self) {
        let Engine::Kernel { step, stale, .. } = &self.engine else {
            return;
        };
        if !stale.replace(false) {
            return;
        }
        for (name, w) in step.weights() {
            let var = self
                .vars
                .get(&name)
                .expect("invariant: the kernel has the network's tensors");
            let t = Tensor::from_vec(w, var.dims(), &Device::Cpu)
                .expect("invariant: the kernel's tensors have the network's shapes");
            var.set(&t)
                .expect("invariant: the kernel's tensors have the network's shapes");
        }
    }

    /// The run's settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The task trained.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The network being trained, with its current weights.
    pub fn mlp(&self) -> &Mlp {
        self.sync_vars();
        &self.mlp
    }

    /// The objective (loss, validation, multiplier rule).
    pub fn objective(&self) -> &Objective {
        &self.objective
    }

    /// Whether the steps taken end a dual iteration (the multipliers are updated after it).
    pub fn at_iteration_end(&self) -> bool {
        self.steps > 0 && self.steps.is_multiple_of(self.settings.steps_per_iteration)
    }

    /// One gradient step of the Lagrangian at the current multipliers; returns the batch loss
    /// and the learning rate used. A non-finite loss is [`Error::Diverged`].
    pub fn step(&mut self) -> Result<(f64, f64)> {
        let step = self.steps;
        let lr = self.settings.lr_at(step);
        let (data, index) = self
            .epochs
            .batch(&self.task, &self.arm, &self.settings, step)?;
        let l = match &mut self.engine {
            Engine::Candle if self.settings.average > 0.0 => {
                return Err(Error::BadSetting {
                    setting: "average",
                    expected: "0 on candle's engine (the kernel's keeps the average)",
                    found: self.settings.average.to_string(),
                });
            }
            Engine::Candle => {
                let batch = data.batch(index)?;
                let loss = self.objective.loss(&self.mlp, &batch, &self.lambda)?;
                let grads = loss.backward()?;
                self.adam.step(&grads, lr)?;
                loss.to_scalar::<f32>()? as f64
            }
            Engine::Kernel { step, stale, .. } => {
                stale.set(true);
                step.step_on(data, index, &self.lambda, lr)?
            }
        };
        if !l.is_finite() {
            return Err(Error::Diverged { step, loss: l });
        }
        self.steps += 1;
        Ok((l, lr))
    }

    /// Every weight finite, or [`Error::NonFiniteWeight`] naming the first that is not.
    pub fn check_weights(&self) -> Result<()> {
        self.sync_vars();
        for (name, var) in &self.vars {
            let values = var.as_tensor().flatten_all()?.to_vec1::<f32>()?;
            if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                return Err(Error::NonFiniteWeight {
                    tensor: name.clone(),
                    index,
                });
            }
        }
        Ok(())
    }

    /// Scores the current network on the validation instances (nothing changes); on the
    /// kernel engine through the forward kernel.
    pub fn validate(&self) -> Result<Validation> {
        match &self.engine {
            Engine::Candle => self.objective.validate(&self.mlp, &self.validation),
            Engine::Kernel {
                validation_rows, ..
            } => {
                let kernel = Kernel::from_mlp(self.mlp())?;
                let out = kernel.forward(validation_rows)?;
                let out =
                    Tensor::from_vec(out, (self.validation.len, kernel.outputs()), &Device::Cpu)?;
                self.objective.validate_outputs(&out, &self.validation)
            }
        }
    }

    /// The end of a dual iteration: weights checked finite, a validation pass, and the
    /// multiplier update (Eq. 13 or our rule) from it; returns the validation.
    pub fn end_iteration(&mut self) -> Result<Validation> {
        self.check_weights()?;
        let val = self.validate()?;
        self.objective.update_multipliers(&mut self.lambda, &val);
        Ok(val)
    }

    /// The model file's tensors: every layer's weight and bias, then the multipliers.
    pub fn tensors(&self) -> Result<Vec<(String, Tensor)>> {
        self.sync_vars();
        let mut tensors = Vec::new();
        for (name, _) in self.settings.architecture.layer_shapes() {
            for part in ["weight", "bias"] {
                let key = format!("{name}.{part}");
                let var = self
                    .vars
                    .get(&key)
                    .expect("invariant: the network has every layer");
                tensors.push((key, var.as_tensor().clone()));
            }
        }
        tensors.push((
            MULTIPLIERS.to_owned(),
            Tensor::from_slice(&self.lambda, self.lambda.len(), &Device::Cpu)?,
        ));
        Ok(tensors)
    }

    /// The model file's metadata (multipliers, seed; no training record, no metrics).
    pub fn meta(&self, origin: &str) -> ModelMeta {
        let mut meta = ModelMeta::for_task(&self.task, self.settings.architecture, origin);
        meta.multipliers = self.lambda.clone();
        meta.seed = Some(self.settings.seed);
        meta
    }

    /// A sealed model file (`ldl-ik/2` with its checksum) of the network as it is now.
    pub fn model_bytes(&self, meta: &ModelMeta) -> Result<Vec<u8>> {
        Model::to_bytes(meta, &self.tensors()?)
    }
}
