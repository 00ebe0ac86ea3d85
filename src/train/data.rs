//! Instances as tensors: encoded rows, goals and obstacle circles, batched by index.

use candle_core::{DType, Device, Storage, Tensor};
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

/// One batch as flat values, what the kernel's training step reads: the same three arrays as
/// [`Batch`], row-major (`B × INPUT_DIM`, `B × 2`, `B × K × 3`). Reused across steps.
#[derive(Clone, Debug, Default)]
pub struct FlatBatch {
    /// `B × INPUT_DIM` encoded rows.
    pub rows: Vec<f32>,
    /// `B × 2` goals (metres).
    pub goal: Vec<f32>,
    /// `B × K × 3` obstacle circles (empty when the task has none).
    pub obstacles: Vec<f32>,
}

impl FlatBatch {
    /// `batch`'s values (candle copies them out).
    pub fn from_batch(batch: &Batch) -> Result<Self> {
        Ok(Self {
            rows: batch.rows.flatten_all()?.to_vec1()?,
            goal: batch.goal.flatten_all()?.to_vec1()?,
            obstacles: batch.obstacles.flatten_all()?.to_vec1()?,
        })
    }
}

impl Data {
    /// Overwrites `out` with the rows at `index`, read in place from this set's tensors (no
    /// candle op: the kernel's step gathers its batch with this).
    pub fn gather(&self, index: &[u32], out: &mut FlatBatch) -> Result<()> {
        if let Some(&i) = index.iter().find(|&&i| i as usize >= self.len) {
            return Err(crate::Error::OutOfRange {
                what: "batch index",
                value: i as f32,
                min: 0.0,
                max: self.len as f32 - 1.0,
            });
        }
        gather_rows(&self.rows, index, &mut out.rows)?;
        gather_rows(&self.goal, index, &mut out.goal)?;
        match &self.obstacles {
            Some(o) => gather_rows(o, index, &mut out.obstacles)?,
            None => out.obstacles.clear(),
        }
        Ok(())
    }
}

/// Overwrites `out` with the rows (first-dimension slices) of the f32 tensor `t` at `index`
/// (each below `t`'s first dimension): read in place when `t` is contiguous on the CPU, as
/// [`Data::new`] makes it, else through candle.
fn gather_rows(t: &Tensor, index: &[u32], out: &mut Vec<f32>) -> Result<()> {
    let n = t.dims().first().copied().unwrap_or(0);
    let width = t.elem_count().checked_div(n).unwrap_or(0);
    out.clear();
    {
        let (storage, layout) = t.storage_and_layout();
        if let (Storage::Cpu(cpu), Some((start, end))) = (&*storage, layout.contiguous_offsets()) {
            let values = &cpu.as_slice::<f32>()?[start..end];
            for &i in index {
                let i = i as usize;
                out.extend_from_slice(&values[i * width..(i + 1) * width]);
            }
            return Ok(());
        }
    }
    let idx = Tensor::from_slice(index, index.len(), &Device::Cpu)?;
    *out = t.index_select(&idx, 0)?.flatten_all()?.to_vec1()?;
    Ok(())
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
