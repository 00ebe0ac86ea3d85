//! The network's forward pass at batch 1, 8, 64 and 512: candle (the reference and training
//! path) against the packed kernel that `Solver` uses, plus the measured multiply-add peak.
//! `scripts/bench.sh` runs this and prints the table beside the paper's Table 2.
//!
//! Timing depends on the network's shape only, so the bench uses a freshly initialised
//! paper-shaped network (8 × 100, one head) and needs no model file.

use std::hint::black_box;
use std::time::Duration;

use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};
use criterion::{BenchmarkId, Criterion, Throughput};
use ldl_ik::{Architecture, Kernel, Mlp, INPUT_DIM};

mod inputs;
mod peak;

use inputs::{rows, BATCHES};

fn forward(c: &mut Criterion) {
    let map = VarMap::new();
    let vb = VarBuilder::from_varmap(&map, DType::F32, &Device::Cpu);
    let mlp = Mlp::new(vb, Architecture::PAPER).expect("paper network builds");
    let kernel = Kernel::from_mlp(&mlp).expect("kernel packs");
    eprintln!("kernel simd: {}", kernel.simd());

    let mut group = c.benchmark_group("forward");
    for batch in BATCHES {
        let x = rows(batch);
        group.throughput(Throughput::Elements(batch as u64));
        group.bench_with_input(BenchmarkId::new("candle", batch), &x, |b, x| {
            b.iter(|| {
                // What Solver::forward_raw did before the kernel: tensor in, Vec out.
                let t = Tensor::from_slice(black_box(x), (batch, INPUT_DIM), &Device::Cpu).unwrap();
                mlp.forward(&t)
                    .unwrap()
                    .flatten_all()
                    .unwrap()
                    .to_vec1::<f32>()
                    .unwrap()
            })
        });
        let mut out = vec![0.0; batch * kernel.outputs()];
        group.bench_with_input(BenchmarkId::new("kernel", batch), &x, |b, x| {
            b.iter(|| kernel.forward_into(black_box(x), &mut out).unwrap())
        });
    }
    // The compact network that starts refinement (www/models/compact), at batch 1.
    let map = VarMap::new();
    let vb = VarBuilder::from_varmap(&map, DType::F32, &Device::Cpu);
    let compact = Mlp::new(vb, Architecture::COMPACT).expect("compact network builds");
    let compact = Kernel::from_mlp(&compact).expect("kernel packs");
    let (x, mut out) = (rows(1), vec![0.0; compact.outputs()]);
    group.throughput(Throughput::Elements(1));
    group.bench_with_input(BenchmarkId::new("compact", 1), &x, |b, x| {
        b.iter(|| compact.forward_into(black_box(x), &mut out).unwrap())
    });
    group.finish();

    let mut group = c.benchmark_group("peak");
    let (_, macs) = peak::run(1000);
    // scripts/bench.sh divides by this rather than guessing the SIMD width.
    eprintln!("peak multiply-adds per iteration: {macs}");
    group.throughput(Throughput::Elements(macs));
    group.bench_function("multiply-add", |b| b.iter(|| peak::run(black_box(1000))));
    group.finish();
}

fn main() {
    // One thread, as the targets are stated; must precede any candle work (edition 2021).
    std::env::set_var("RAYON_NUM_THREADS", "1");
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(50)
        .configure_from_args();
    forward(&mut c);
    c.final_summary();
}
