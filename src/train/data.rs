//! Instances as tensors: encoded rows, goals and obstacle circles, batched by index.

use candle_core::{DType, Device, Tensor};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::geometry::Arm;
use crate::task::{encode_batch, INPUT_DIM};
use crate::task::{Instance, Split, Task};
use crate::Result;

/// A set of instances laid out for the network and the constraint functions.
#[derive(Debug)]
pub struct Data {
    /// `[N, INPUT_DIM]` encoded rows.
    pub rows: Tensor,
    /// `[N, 2]` goals (metres).
    pub goal: Tensor,
    /// `[N, K, 3]` obstacle circles (x, y, r); `None` when the task has none.
    pub obstacles: Option<Tensor>,
    /// Instances.
    pub len: usize,
}

/// One batch (or the whole set): the same three tensors for the rows selected.
#[derive(Debug)]
pub struct Batch {
    /// `[B, INPUT_DIM]`.
    pub rows: Tensor,
    /// `[B, 2]`.
    pub goal: Tensor,
    /// `[B, K, 3]` (K may be 0).
    pub obstacles: Tensor,
}

impl Data {
    /// Lays out `instances` of `task`.
    pub fn new(task: &Task, instances: &[Instance]) -> Result<Self> {
        let dev = Device::Cpu;
        let n = instances.len();
        let rows = encode_batch(task, instances.iter().map(|i| &i.problem))?;
        let goal: Vec<f32> = instances
            .iter()
            .flat_map(|i| [i.problem.goal.x, i.problem.goal.y])
            .collect();
        let k = task.obstacle_count();
        let obstacles = if k == 0 {
            None
        } else {
            let values: Vec<f32> = instances
                .iter()
                .flat_map(|i| {
                    i.problem
                        .obstacles
                        .iter()
                        .flat_map(|o| [o.circle.center.x, o.circle.center.y, o.circle.radius])
                })
                .collect();
            if values.len() != n * k * 3 {
                return Err(crate::Error::BadLength {
                    what: "obstacles of the instances",
                    expected: format!("{k} per instance × 3 ({} values)", n * k * 3),
                    found: values.len(),
                });
            }
            Some(Tensor::from_vec(values, (n, k, 3), &dev)?)
        };
        Ok(Self {
            rows: Tensor::from_vec(rows, (n, INPUT_DIM), &dev)?,
            goal: Tensor::from_vec(goal, (n, 2), &dev)?,
            obstacles,
            len: n,
        })
    }

    /// The whole set as one batch.
    pub fn all(&self) -> Result<Batch> {
        Ok(Batch {
            rows: self.rows.clone(),
            goal: self.goal.clone(),
            obstacles: match &self.obstacles {
                Some(o) => o.clone(),
                None => Tensor::zeros((self.len, 0, 3), DType::F32, &Device::Cpu)?,
            },
        })
    }

    /// The rows at `index`.
    pub fn batch(&self, index: &[u32]) -> Result<Batch> {
        let idx = Tensor::from_slice(index, index.len(), &Device::Cpu)?;
        Ok(Batch {
            rows: self.rows.index_select(&idx, 0)?,
            goal: self.goal.index_select(&idx, 0)?,
            obstacles: match &self.obstacles {
                Some(o) => o.index_select(&idx, 0)?,
                None => Tensor::zeros((index.len(), 0, 3), DType::F32, &Device::Cpu)?,
            },
        })
    }
}

/// Sampler seed of epoch `epoch`'s training instances: epoch 0 is the run's training split;
/// with fresh instances every later epoch shifts the run seed by `epoch·2³²` (still a training seed).
pub fn train_seed(run_seed: u64, epoch: u64) -> u64 {
    Split::Train.seed(run_seed.wrapping_add(epoch << 32))
}

/// The training instances of `epoch`.
pub fn train_instances(
    task: &Task,
    arm: &Arm,
    n: usize,
    run_seed: u64,
    epoch: u64,
    fresh: bool,
) -> Vec<Instance> {
    let epoch = if fresh { epoch } else { 0 };
    task.sample_many(arm, n, train_seed(run_seed, epoch))
}

/// The batch order of `epoch`: a seeded permutation of `0..n`.
pub fn epoch_order(n: usize, run_seed: u64, epoch: u64) -> Vec<u32> {
    let mut order: Vec<u32> = (0..n as u32).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(run_seed ^ 0x5eed_0000_0000 ^ epoch.rotate_left(17));
    order.shuffle(&mut rng);
    order
}
