//! The kernel held to candle's outputs within 1e-5 on every shape, base frame and batch
//! remainder, and its two-thread pass to the one-thread answer bit for bit.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::Kernel;
use crate::network::{Architecture, BaseAngle, Mlp};
use crate::task::INPUT_DIM;

/// Agreement with candle required of every output (radians).
const TOLERANCE: f32 = 1e-5;

fn fresh(arch: Architecture, seed: u64) -> Mlp {
    let map = VarMap::new();
    let vb = VarBuilder::from_varmap(&map, DType::F32, &Device::Cpu);
    let mlp = Mlp::new(vb, arch).unwrap();
    // Non-zero biases, so a bias dropped or misplaced shows.
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for var in map.all_vars() {
        if var.dims().len() == 1 {
            let v: Vec<f32> = (0..var.elem_count())
                .map(|_| rng.random_range(-0.5..0.5))
                .collect();
            var.set(&Tensor::new(v, &Device::Cpu).unwrap()).unwrap();
        }
    }
    mlp
}

fn random_rows(n: usize, seed: u64) -> Vec<f32> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n * INPUT_DIM)
        .map(|_| rng.random_range(-1.5..1.5))
        .collect()
}

/// Largest |kernel − candle| over `rows`.
fn max_gap(mlp: &Mlp, rows: &[f32]) -> f32 {
    let n = rows.len() / INPUT_DIM;
    let x = Tensor::from_slice(rows, (n, INPUT_DIM), &Device::Cpu).unwrap();
    let want: Vec<f32> = mlp
        .forward(&x)
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1()
        .unwrap();
    let got = Kernel::from_mlp(mlp).unwrap().forward(rows).unwrap();
    assert_eq!(got.len(), want.len());
    got.iter()
        .zip(&want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f32::max)
}

#[test]
fn matches_candle_on_the_paper_network_at_every_batch_size() {
    let mlp = fresh(Architecture::PAPER, 1);
    // Every remainder of the 4-row tiles and of the 64-row chunks.
    for n in [1, 2, 3, 4, 5, 7, 8, 63, 64, 65, 130] {
        let gap = max_gap(&mlp, &random_rows(n, n as u64));
        assert!(gap <= TOLERANCE, "batch {n}: max gap {gap}");
    }
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn threads_give_the_one_thread_answer_bit_for_bit() {
    let mlp = fresh(Architecture::PAPER, 2);
    let kernel = Kernel::from_mlp(&mlp).unwrap();
    // Fewer chunks than threads, an uneven last part, and a bad buffer (the same error).
    for (n, threads) in [(1, 2), (64, 2), (65, 2), (300, 2), (512, 3), (700, 8)] {
        let rows = random_rows(n, n as u64);
        let one = kernel.forward(&rows).unwrap();
        let mut many = vec![f32::NAN; one.len()];
        kernel.forward_threads(&rows, &mut many, threads).unwrap();
        assert!(
            one.iter()
                .zip(&many)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{n} rows, {threads} threads"
        );
    }
    let mut short = vec![0.0; 3];
    assert!(kernel
        .forward_threads(&random_rows(200, 1), &mut short, 2)
        .is_err());
}

#[test]
fn matches_candle_on_odd_shapes_several_heads_and_every_base_frame() {
    for (i, (depth, width, heads)) in [
        (1, 1, 1),
        (2, 37, 4),
        (3, 32, 4),
        (2, 48, 1),
        (3, 100, 2),
        (4, 129, 3),
    ]
    .into_iter()
    .enumerate()
    {
        let arch = Architecture {
            depth,
            width,
            heads,
            base_angle: [BaseAngle::Absolute, BaseAngle::Goal, BaseAngle::Mixed][i % 3],
        };
        let mlp = fresh(arch, 10 + i as u64);
        let gap = max_gap(&mlp, &random_rows(9, 3));
        assert!(gap <= TOLERANCE, "{arch:?}: max gap {gap}");
    }
}

#[test]
fn the_goal_frame_adds_the_goals_direction_to_its_heads_base_angles() {
    let map = VarMap::new();
    let vb = VarBuilder::from_varmap(&map, DType::F32, &Device::Cpu);
    let arch = Architecture {
        heads: 3,
        ..Architecture::COMPACT
    };
    let absolute = Mlp::new(vb.clone(), arch).unwrap();
    let mut rows = random_rows(5, 7);
    // A goal on each side of the atan2 cut and one at the base.
    rows[..2].copy_from_slice(&[-1.0, 1e-6]);
    rows[INPUT_DIM..INPUT_DIM + 2].copy_from_slice(&[-1.0, -1e-6]);
    rows[2 * INPUT_DIM..2 * INPUT_DIM + 2].copy_from_slice(&[0.0, 0.0]);
    let a = Kernel::from_mlp(&absolute).unwrap().forward(&rows).unwrap();
    // Every head in the goal frame, and the odd heads only.
    for (frame, relative) in [
        (BaseAngle::Goal, [true, true, true]),
        (BaseAngle::Mixed, [false, true, false]),
    ] {
        // The same variables under the other frame.
        let framed = Mlp::new(
            vb.clone(),
            Architecture {
                base_angle: frame,
                ..arch
            },
        )
        .unwrap();
        let g = Kernel::from_mlp(&framed).unwrap().forward(&rows).unwrap();
        for (i, (row, (a, g))) in rows
            .chunks_exact(INPUT_DIM)
            .zip(a.chunks_exact(9).zip(g.chunks_exact(9)))
            .enumerate()
        {
            let direction = row[1].atan2(row[0]);
            for j in 0..9 {
                let turned = j % 3 == 0 && relative[j / 3];
                let want = if turned { a[j] + direction } else { a[j] };
                assert!(
                    (g[j] - want).abs() <= 1e-6,
                    "{frame:?} row {i} output {j}: {} vs {want}",
                    g[j]
                );
            }
        }
        assert!(max_gap(&framed, &rows) <= TOLERANCE, "{frame:?}");
    }
}

#[test]
fn reuses_its_buffers_across_batch_sizes() {
    // The paper's shape (wide hidden layers, narrow output) and the compact one (narrow
    // throughout): a row's outputs are bit-identical alone and inside a batch.
    for arch in [Architecture::PAPER, Architecture::COMPACT] {
        let mlp = fresh(arch, 2);
        let kernel = Kernel::from_mlp(&mlp).unwrap();
        let big = random_rows(70, 5);
        let small = &big[..INPUT_DIM];
        let once = kernel.forward(small).unwrap();
        kernel.forward(&big).unwrap();
        assert_eq!(kernel.forward(small).unwrap(), once, "{arch:?}");
        let batched = kernel.forward(&big).unwrap();
        assert_eq!(&batched[..once.len()], &once[..], "{arch:?}");
        let last = &big[69 * INPUT_DIM..];
        assert_eq!(
            kernel.forward(last).unwrap(),
            &batched[69 * once.len()..],
            "{arch:?}"
        );
    }
}

#[test]
fn rejects_ragged_rows_and_wrong_output_buffers() {
    let kernel = Kernel::from_mlp(&fresh(Architecture::PAPER, 3)).unwrap();
    assert!(matches!(
        kernel.forward(&[0.0; INPUT_DIM + 1]),
        Err(crate::Error::BadLength { .. })
    ));
    let mut out = vec![0.0; 2];
    assert!(matches!(
        kernel.forward_into(&[0.0; INPUT_DIM], &mut out),
        Err(crate::Error::BadLength { .. })
    ));
    assert!(kernel.forward(&[]).unwrap().is_empty());
}

/// The shipped models: every file of each folder, failing if a folder is missing or holds
/// no model. (The paper's checkpoints, outside the repository, are checked in
/// `tests/model_file.rs`.)
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn matches_candle_on_the_committed_models() {
    use crate::network::Model;
    use crate::task::TaskId;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dirs = [
        "www/models/ours",
        "www/models/compact",
        "www/models/paper-recipe",
    ];
    for dir in dirs {
        let entries = std::fs::read_dir(root.join(dir)).unwrap_or_else(|e| {
            panic!("model folder {} is missing: {e}", root.join(dir).display())
        });
        let mut checked = 0;
        for entry in entries {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "safetensors") {
                let bytes = std::fs::read(&path).unwrap();
                // The paper's checkpoints carry no task: their file names say it.
                let task = path
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .and_then(|s| s.parse::<TaskId>().ok());
                let model = Model::from_bytes(&bytes, task)
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                let gap = max_gap(&model.mlp, &random_rows(33, 7));
                assert!(gap <= TOLERANCE, "{}: max gap {gap}", path.display());
                checked += 1;
            }
        }
        // Ours and compact cover every task; the paper's recipe its five.
        let expected = if dir.ends_with("ours") || dir.ends_with("compact") {
            TaskId::ALL.len()
        } else {
            TaskId::PAPER.len()
        };
        assert_eq!(checked, expected, "{dir}: expected one model file per task");
    }
}
