//! Model files: round trip, the paper's checkpoints, and every kind of malformed file.
#![cfg(not(target_arch = "wasm32"))]

use std::path::PathBuf;

use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};
use ldl_ik::network::{CHECKSUM_KEY, LEGACY_FORMAT, MULTIPLIERS};
use ldl_ik::{
    encode, Architecture, BaseAngle, CollisionModel, Constraints, Error, Integrity, Mlp, Model,
    ModelMeta, Precision, Solver, TaskId,
};

type Named = Vec<(String, Tensor)>;

fn tiny() -> Architecture {
    Architecture {
        depth: 2,
        width: 8,
        heads: 2,
        base_angle: BaseAngle::Absolute,
    }
}

/// A freshly initialised model file of `task` and its named tensors.
fn fresh(task: TaskId) -> (ModelMeta, Vec<(String, Tensor)>) {
    let map = VarMap::new();
    let vb = VarBuilder::from_varmap(&map, DType::F32, &Device::Cpu);
    Mlp::new(vb, tiny()).unwrap();
    let mut tensors: Vec<(String, Tensor)> = map
        .data()
        .lock()
        .unwrap()
        .iter()
        .map(|(k, v)| (k.clone(), v.as_tensor().clone()))
        .collect();
    let t = task.task();
    tensors.push((
        MULTIPLIERS.into(),
        Tensor::ones(Constraints::of(&t).len(), DType::F32, &Device::Cpu).unwrap(),
    ));
    let mut meta = ModelMeta::for_task(&t, tiny(), "ours");
    meta.multipliers = vec![1.0; Constraints::of(&t).len()];
    (meta, tensors)
}

fn bytes_of(meta: &ModelMeta, tensors: &[(String, Tensor)]) -> Vec<u8> {
    Model::to_bytes(meta, tensors).unwrap()
}

#[test]
fn our_files_round_trip_without_a_task() {
    let (meta, tensors) = fresh(TaskId::PJl4d);
    let model = Model::from_bytes(&bytes_of(&meta, &tensors), None).unwrap();
    assert_eq!(model.meta, meta);
    assert_eq!(model.mlp.architecture(), tiny());
}

#[test]
fn a_contradicting_task_is_refused() {
    let (meta, tensors) = fresh(TaskId::PJl4d);
    let err = Model::from_bytes(&bytes_of(&meta, &tensors), Some(TaskId::P)).unwrap_err();
    assert!(matches!(err, Error::BadMetadata { .. }), "{err}");
}

#[test]
fn truncated_files_are_malformed() {
    let (meta, tensors) = fresh(TaskId::P);
    let b = bytes_of(&meta, &tensors);
    for cut in [0, 4, 8, 20, b.len() / 2, b.len() - 1] {
        let err = Model::from_bytes(&b[..cut], None).unwrap_err();
        assert!(
            matches!(err, Error::MalformedFile { .. }),
            "cut {cut}: {err}"
        );
    }
}

#[test]
fn wrong_dtype_shape_missing_and_nan_are_named() {
    let (meta, tensors) = fresh(TaskId::P);
    let with = |f: &dyn Fn(&mut Named)| {
        let mut t = tensors.clone();
        f(&mut t);
        t
    };
    let set = |t: &mut Named, name: &str, v: Tensor| {
        t.iter_mut().find(|(n, _)| n == name).unwrap().1 = v;
    };
    // Wrong dtype: an F64 tensor serialised by candle's own writer.
    let map: std::collections::HashMap<String, Tensor> = with(&|t| {
        let v = t
            .iter()
            .find(|(n, _)| n == "fc2.bias")
            .unwrap()
            .1
            .to_dtype(DType::F64)
            .unwrap();
        set(t, "fc2.bias", v)
    })
    .into_iter()
    .collect();
    let path =
        std::env::temp_dir().join(format!("ldl-ik-dtype-{}.safetensors", std::process::id()));
    candle_core::safetensors::save(&map, &path).unwrap();
    let err = Model::from_bytes(&std::fs::read(&path).unwrap(), Some(TaskId::P)).unwrap_err();
    std::fs::remove_file(&path).ok();
    assert!(
        matches!(err, Error::DtypeMismatch { ref tensor, .. } if tensor == "fc2.bias"),
        "{err}"
    );

    let bad_shape = with(&|t| {
        set(
            t,
            "fc2.bias",
            Tensor::zeros(7, DType::F32, &Device::Cpu).unwrap(),
        )
    });
    let err = Model::from_bytes(&bytes_of(&meta, &bad_shape), None).unwrap_err();
    assert!(
        matches!(err, Error::ShapeMismatch { ref tensor, .. } if tensor == "fc2.bias"),
        "{err}"
    );

    let missing = with(&|t| t.retain(|(n, _)| n != "out.bias"));
    let err = Model::from_bytes(&bytes_of(&meta, &missing), None).unwrap_err();
    assert!(
        matches!(err, Error::MissingTensor { ref tensor } if tensor == "out.bias"),
        "{err}"
    );

    let nan = with(&|t| {
        let v = Tensor::new(
            &[1.0f32, f32::NAN, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            &Device::Cpu,
        )
        .unwrap();
        set(t, "fc1.bias", v)
    });
    let err = Model::from_bytes(&bytes_of(&meta, &nan), None).unwrap_err();
    assert!(
        matches!(err, Error::NonFiniteWeight { ref tensor, index: 1 } if tensor == "fc1.bias"),
        "{err}"
    );
}

#[test]
fn bad_metadata_is_named() {
    let (meta, tensors) = fresh(TaskId::PJl1s);
    let mut wrong_arch = meta.clone();
    wrong_arch.architecture.heads = 1;
    let mut wrong_obstacles = meta.clone();
    wrong_obstacles.static_obstacles.clear();
    let mut wrong_format = meta.clone();
    wrong_format.format = "ldl-ik/0".into();
    for m in [wrong_arch, wrong_obstacles, wrong_format] {
        let err = Model::from_bytes(&bytes_of(&m, &tensors), None).unwrap_err();
        assert!(matches!(err, Error::BadMetadata { .. }), "{err}");
    }
    // Metadata that is not JSON at all.
    let err = Model::from_bytes(
        &with_meta_json(&bytes_of(&meta, &tensors), "{not json"),
        None,
    )
    .unwrap_err();
    assert!(matches!(err, Error::BadMetadata { .. }), "{err}");
}

#[test]
fn whole_arm_metadata_round_trips_and_bad_collision_or_link_radius_is_refused() {
    let (meta, tensors) = fresh(TaskId::PJlShelfArm);
    assert_eq!(meta.collision, CollisionModel::Arm);
    let bytes = bytes_of(&meta, &tensors);
    let model = Model::from_bytes(&bytes, None).unwrap();
    assert_eq!(model.meta, meta);
    assert_eq!(model.task(), TaskId::PJlShelfArm.task());
    let json: serde_json::Value = serde_json::to_value(&meta).unwrap();
    assert_eq!(json["collision"], "arm");

    // Edited metadata no longer matches the checksum, so the edits are written as `ldl-ik/1`
    // files (no checksum) to reach the checks after it.
    let edit = |key: &str, value: serde_json::Value| {
        let mut j = json.clone();
        j["format"] = LEGACY_FORMAT.into();
        j[key] = value;
        Model::from_bytes(&with_meta_json(&bytes, &j.to_string()), None).unwrap_err()
    };
    let err = edit("collision", "capsules".into());
    assert!(
        matches!(&err, Error::UnknownCollisionModel { found } if found == "capsules"),
        "{err}"
    );
    let err = edit("collision", 3.into());
    assert!(matches!(err, Error::UnknownCollisionModel { .. }), "{err}");
    // The task's own model, not the other one.
    let err = edit("collision", "joints".into());
    assert!(matches!(err, Error::BadMetadata { .. }), "{err}");
    let err = edit("link_radius", (-0.01).into());
    assert!(
        matches!(
            err,
            Error::OutOfRange {
                what: "link radius",
                ..
            }
        ),
        "{err}"
    );
    // serde_json writes a non-finite float as null, which is no radius at all.
    let err = edit("link_radius", serde_json::Value::Null);
    assert!(matches!(err, Error::BadMetadata { .. }), "{err}");
    // A paper task's file without the key is the paper's check.
    let (meta, tensors) = fresh(TaskId::PJl4d);
    let mut j = serde_json::to_value(&meta).unwrap();
    j.as_object_mut().unwrap().remove("collision");
    j["format"] = LEGACY_FORMAT.into();
    let m = Model::from_bytes(
        &with_meta_json(&bytes_of(&meta, &tensors), &j.to_string()),
        None,
    )
    .unwrap();
    assert_eq!(m.meta.collision, CollisionModel::Joints);
}

#[test]
fn link_radius_and_task_names_are_checked() {
    let task = TaskId::PJl4dArm.task();
    for bad in [-1e-3, f32::NAN, f32::INFINITY, 11.0] {
        assert!(task.clone().with_link_radius(bad).is_err(), "{bad}");
    }
    assert!(matches!(
        task.clone().with_link_radius(f32::NAN),
        Err(Error::NonFinite { .. })
    ));
    assert_eq!(task.clone().with_link_radius(0.1).unwrap().link_radius, 0.1);
    let err = "p-jl-4d-links".parse::<TaskId>().unwrap_err();
    assert!(matches!(err, Error::UnknownTask { .. }), "{err}");
    assert!(err.to_string().contains("p-jl-shelf-arm"), "{err}");
    for id in TaskId::ALL {
        assert_eq!(id.name().parse::<TaskId>().unwrap(), id);
    }
    let err = "capsule".parse::<CollisionModel>().unwrap_err();
    assert!(matches!(err, Error::UnknownCollisionModel { .. }), "{err}");
}

/// Rewrites the `ldl_ik` metadata string of a safetensors file (dropping its checksum, which
/// would no longer match).
fn with_meta_json(bytes: &[u8], json: &str) -> Vec<u8> {
    edit_header(bytes, |header| {
        header["__metadata__"]["ldl_ik"] = serde_json::Value::String(json.into());
        header["__metadata__"]
            .as_object_mut()
            .unwrap()
            .remove(CHECKSUM_KEY);
    })
}

/// Rewrites the JSON header of a safetensors file, keeping its data bytes.
fn edit_header(bytes: &[u8], edit: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    let mut header: serde_json::Value = serde_json::from_slice(&bytes[8..8 + n]).unwrap();
    edit(&mut header);
    let mut text = serde_json::to_string(&header).unwrap();
    while !text.len().is_multiple_of(8) {
        text.push(' ');
    }
    let mut out = (text.len() as u64).to_le_bytes().to_vec();
    out.extend_from_slice(text.as_bytes());
    out.extend_from_slice(&bytes[8 + n..]);
    out
}

#[test]
fn foreign_files_need_a_task() {
    let (_, tensors) = fresh(TaskId::P);
    let map: std::collections::HashMap<String, Tensor> = tensors.into_iter().collect();
    let path =
        std::env::temp_dir().join(format!("ldl-ik-foreign-{}.safetensors", std::process::id()));
    candle_core::safetensors::save(&map, &path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).ok();
    assert!(matches!(
        Model::from_bytes(&bytes, None),
        Err(Error::TaskRequired)
    ));
    let m = Model::from_bytes(&bytes, Some(TaskId::P)).unwrap();
    assert_eq!(m.meta.origin, "paper-checkpoint");
    assert_eq!(m.meta.multipliers, vec![1.0]);
}

/// The paper's checkpoints folder, `../shared/reference/paper-checkpoints` next to the
/// repository (another project's files: read in place, never copied). `None`, with a SKIPPED
/// line on stderr, where it is absent; absent while `LDL_IK_REFERENCE=required` (as `.ci/run`
/// sets it) is a failure.
fn paper_dir() -> Option<PathBuf> {
    let dir =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference/paper-checkpoints");
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(
        std::env::var("LDL_IK_REFERENCE").as_deref() != Ok("required"),
        "LDL_IK_REFERENCE=required but the paper's checkpoints folder {} is missing",
        dir.display()
    );
    eprintln!(
        "SKIPPED: the paper's checkpoints are not at {} (set LDL_IK_REFERENCE=required to \
         make this a failure)",
        dir.display()
    );
    None
}

#[test]
fn the_papers_checkpoints_load_into_the_paper_architecture() {
    let Some(dir) = paper_dir() else { return };
    for id in TaskId::PAPER {
        let path = dir.join(format!("{id}.safetensors"));
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let m = Model::from_bytes(&bytes, Some(id)).unwrap();
        assert_eq!(m.mlp.architecture(), Architecture::PAPER);
        assert_eq!(m.meta.multipliers.len(), Constraints::of(&id.task()).len());
    }
}

/// The fused f32 kernel the page runs gives candle's answers on each of the paper's five
/// checkpoints (random rows, max gap 1e-5).
#[test]
fn the_kernel_matches_candle_on_the_papers_checkpoints() {
    use ldl_ik::{Kernel, INPUT_DIM};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    let Some(dir) = paper_dir() else { return };
    let mut checked = 0;
    for id in TaskId::PAPER {
        let path = dir.join(format!("{id}.safetensors"));
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let m = Model::from_bytes(&bytes, Some(id)).unwrap();
        let n = 33;
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let rows: Vec<f32> = (0..n * INPUT_DIM)
            .map(|_| rng.random_range(-1.5..1.5))
            .collect();
        let x = Tensor::from_slice(&rows, (n, INPUT_DIM), &Device::Cpu).unwrap();
        let want: Vec<f32> = m
            .mlp
            .forward(&x)
            .unwrap()
            .flatten_all()
            .unwrap()
            .to_vec1()
            .unwrap();
        let got = Kernel::from_mlp(&m.mlp).unwrap().forward(&rows).unwrap();
        assert_eq!(got.len(), want.len());
        let gap = got
            .iter()
            .zip(&want)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f32::max);
        assert!(gap <= 1e-5, "{}: max gap {gap}", path.display());
        checked += 1;
    }
    assert_eq!(checked, TaskId::PAPER.len());
}

#[test]
fn our_files_carry_a_checksum_that_catches_any_changed_byte() {
    let (meta, tensors) = fresh(TaskId::PJl1s);
    let b = bytes_of(&meta, &tensors);
    let m = Model::from_bytes(&b, None).unwrap();
    assert_eq!(m.integrity(), Integrity::Verified);
    let n = u64::from_le_bytes(b[..8].try_into().unwrap()) as usize;
    // One flipped mantissa bit in the last weight: still a finite, plausible value.
    let mut flipped = b.clone();
    *flipped.last_mut().unwrap() ^= 0x01;
    let err = Model::from_bytes(&flipped, None).unwrap_err();
    assert!(matches!(err, Error::ChecksumMismatch { .. }), "{err}");
    // A changed digit inside the metadata text (same length, still valid JSON).
    let header = std::str::from_utf8(&b[8..8 + n]).unwrap();
    let at = header.find("lengths\\\":[1.0").unwrap() + "lengths\\\":[".len();
    let mut edited = b.clone();
    edited[8 + at] = b'2';
    let err = Model::from_bytes(&edited, None).unwrap_err();
    assert!(matches!(err, Error::ChecksumMismatch { .. }), "{err}");
}

#[test]
fn files_without_a_checksum_load_unchecked_unless_their_format_promises_one() {
    let (meta, tensors) = fresh(TaskId::P);
    // A foreign file (like the paper's checkpoints).
    let map: std::collections::HashMap<String, Tensor> = tensors.iter().cloned().collect();
    let path = std::env::temp_dir().join(format!(
        "ldl-ik-unchecked-{}.safetensors",
        std::process::id()
    ));
    candle_core::safetensors::save(&map, &path).unwrap();
    let foreign = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).ok();
    let m = Model::from_bytes(&foreign, Some(TaskId::P)).unwrap();
    assert_eq!(m.integrity(), Integrity::Unchecked);
    // One of ours from before checksums.
    let mut legacy = meta.clone();
    legacy.format = LEGACY_FORMAT.into();
    let json = serde_json::to_string(&legacy).unwrap();
    let old = with_meta_json(&bytes_of(&meta, &tensors), &json);
    let m = Model::from_bytes(&old, None).unwrap();
    assert_eq!(m.integrity(), Integrity::Unchecked);
    // The current format without its checksum is refused.
    let stripped = with_meta_json(
        &bytes_of(&meta, &tensors),
        &serde_json::to_string(&meta).unwrap(),
    );
    let err = Model::from_bytes(&stripped, None).unwrap_err();
    assert!(
        matches!(err, Error::BadMetadata { ref reason } if reason.contains("checksum")),
        "{err}"
    );
    // Sealing the legacy file changes its metadata only and makes it verify.
    let sealed = Model::sealed(&old).unwrap();
    let m = Model::from_bytes(&sealed, None).unwrap();
    assert_eq!(m.integrity(), Integrity::Verified);
    assert_eq!(m.meta, meta);
    let (a, b) = (
        safetensors::SafeTensors::deserialize(&old).unwrap(),
        safetensors::SafeTensors::deserialize(&sealed).unwrap(),
    );
    for (name, view) in a.tensors() {
        assert_eq!(view.data(), b.tensor(&name).unwrap().data(), "{name}");
    }
}

/// An empty-tensor header entry.
fn empty_entries(count: usize) -> String {
    (0..count)
        .map(|i| format!("\"t{i:012}\":{{\"dtype\":\"F32\",\"shape\":[0],\"data_offsets\":[0,0]}}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn raw_file(header: &str) -> Vec<u8> {
    let mut out = (header.len() as u64).to_le_bytes().to_vec();
    out.extend_from_slice(header.as_bytes());
    out
}

#[test]
fn caps_refuse_huge_files_headers_and_tensor_counts_before_parsing() {
    // The abuse case: a legal 99 MB file of 1.5 million empty tensors.
    let big = raw_file(&format!("{{{}}}", empty_entries(1_500_000)));
    assert!(big.len() > 95_000_000, "{}", big.len());
    let t = std::time::Instant::now();
    let err = Model::from_bytes(&big, Some(TaskId::P)).unwrap_err();
    println!(
        "99 MB file of 1.5 M empty tensors refused in {:?}: {err}",
        t.elapsed()
    );
    assert!(
        matches!(err, Error::TooLarge { what, .. } if what.contains("file")),
        "{err}"
    );
    // Under the file cap, over the header cap.
    let wide = raw_file(&format!("{{{}}}", empty_entries(20_000)));
    assert!(wide.len() < ldl_ik::network::MAX_FILE_BYTES);
    let err = Model::from_bytes(&wide, Some(TaskId::P)).unwrap_err();
    assert!(
        matches!(err, Error::TooLarge { what, .. } if what.contains("header")),
        "{err}"
    );
    // Under the header cap, over the tensor count.
    let many = raw_file(&format!(
        "{{{}}}",
        empty_entries(ldl_ik::network::MAX_TENSORS + 1)
    ));
    let err = Model::from_bytes(&many, Some(TaskId::P)).unwrap_err();
    assert!(
        matches!(err, Error::TooLarge { what, .. } if what.contains("tensors")),
        "{err}"
    );
}

#[test]
fn renamed_extra_and_missing_layers_are_refused() {
    let (meta, tensors) = fresh(TaskId::P);
    let renamed: Named = tensors
        .iter()
        .map(|(n, t)| {
            (
                if n == "fc2.weight" {
                    "fc2.weightx".into()
                } else {
                    n.clone()
                },
                t.clone(),
            )
        })
        .collect();
    let err = Model::from_bytes(&bytes_of(&meta, &renamed), None).unwrap_err();
    assert!(matches!(err, Error::UnexpectedTensor { .. }), "{err}");
    let mut extra = tensors.clone();
    extra.push(("fc1.extra".into(), tensors[0].1.clone()));
    let err = Model::from_bytes(&bytes_of(&meta, &extra), None).unwrap_err();
    assert!(
        matches!(err, Error::UnexpectedTensor { ref tensor } if tensor == "fc1.extra"),
        "{err}"
    );
}

#[test]
fn a_paper_checkpoint_with_a_renamed_layer_does_not_load_as_a_shallower_net() {
    let Some(dir) = paper_dir() else { return };
    let path = dir.join("p-jl.safetensors");
    let bytes = std::fs::read(&path).unwrap();
    let renamed = edit_header(&bytes, |h| {
        let obj = h.as_object_mut().unwrap();
        let v = obj.remove("fc7.weight").unwrap();
        obj.insert("fc7.weighx".into(), v);
    });
    // Its own `layers` metadata says fc1..fc8, and fc7.weighx is no layer's.
    let err = Model::from_bytes(&renamed, Some(TaskId::PJl)).unwrap_err();
    assert!(
        matches!(err, Error::BadMetadata { ref reason } if reason.contains("8 hidden layers")),
        "{err}"
    );
    let no_layers = edit_header(&renamed, |h| {
        h["__metadata__"].as_object_mut().unwrap().remove("layers");
    });
    let err = Model::from_bytes(&no_layers, Some(TaskId::PJl)).unwrap_err();
    assert!(matches!(err, Error::UnexpectedTensor { .. }), "{err}");
    // Its own metadata names its task: another task is refused.
    let err = Model::from_bytes(&bytes, Some(TaskId::PJl1s)).unwrap_err();
    assert!(
        matches!(err, Error::BadMetadata { .. } | Error::ShapeMismatch { .. }),
        "{err}"
    );
    assert_eq!(
        Model::from_bytes(&bytes, Some(TaskId::PJl))
            .unwrap()
            .integrity(),
        Integrity::Unchecked
    );
}

#[test]
fn arm_lengths_and_multipliers_are_checked() {
    let (meta, tensors) = fresh(TaskId::PJl);
    let cases: Vec<(&str, ModelMeta)> = vec![
        (
            "huge arm",
            ModelMeta {
                arm: ldl_ik::Arm {
                    lengths: [1e20, 1.0, 1.0],
                },
                ..meta.clone()
            },
        ),
        (
            "max arm",
            ModelMeta {
                arm: ldl_ik::Arm {
                    lengths: [3.4e38, 1.0, 1.0],
                },
                ..meta.clone()
            },
        ),
        (
            "another arm",
            ModelMeta {
                arm: ldl_ik::Arm {
                    lengths: [1.0, 1.0, 2.0],
                },
                ..meta.clone()
            },
        ),
        (
            "negative multiplier",
            ModelMeta {
                multipliers: vec![1.0, -1.0, 1.0, 1.0],
                ..meta.clone()
            },
        ),
        (
            "max multiplier",
            ModelMeta {
                multipliers: vec![1.0, f32::MAX, 1.0, f32::INFINITY],
                ..meta.clone()
            },
        ),
    ];
    for (what, m) in cases {
        let err = Model::from_bytes(&bytes_of(&m, &tensors), None).unwrap_err();
        assert!(matches!(err, Error::BadMetadata { .. }), "{what}: {err}");
    }
    let negative: Named = tensors
        .iter()
        .map(|(n, t)| {
            if n == MULTIPLIERS {
                (n.clone(), (t.clone() * -1.0).unwrap())
            } else {
                (n.clone(), t.clone())
            }
        })
        .collect();
    let err = Model::from_bytes(&bytes_of(&meta, &negative), None).unwrap_err();
    assert!(matches!(err, Error::BadMetadata { .. }), "{err}");
}

#[test]
fn a_non_finite_network_output_is_an_error_never_an_answer() {
    let (meta, tensors) = fresh(TaskId::PJl4d);
    // Finite weights whose outputs overflow: every hidden unit is positive, every output
    // weight 3e38.
    let overflowing: Named = tensors
        .iter()
        .map(|(n, t)| {
            let v = if n == MULTIPLIERS {
                t.clone()
            } else if n.starts_with("out.weight") {
                t.ones_like().unwrap().affine(3e38, 0.0).unwrap()
            } else {
                t.ones_like().unwrap()
            };
            (n.clone(), v)
        })
        .collect();
    let solver = Solver::from_bytes(&bytes_of(&meta, &overflowing), None).unwrap();
    let task = solver.task().clone();
    let problem = task
        .problem(
            glam::Vec2::new(1.0, 1.0),
            &[ldl_ik::Circle::try_new(glam::Vec2::new(-1.0, 0.5), 0.2).unwrap()],
        )
        .unwrap();
    let is_non_finite = |e: Error| {
        matches!(e, Error::NonFiniteOutput { .. }) && e.to_string().contains("non-finite angle")
    };
    assert!(is_non_finite(solver.solve(&problem).unwrap_err()));
    assert!(is_non_finite(
        solver
            .solve_batch(&[problem.clone(), problem.clone()])
            .unwrap_err()
    ));
    assert!(is_non_finite(
        solver
            .solve_refined(&problem, &ldl_ik::RefineOptions::NETWORK)
            .unwrap_err()
    ));
    assert!(is_non_finite(
        solver
            .solve_refined_batch(
                std::slice::from_ref(&problem),
                &ldl_ik::RefineOptions::NETWORK
            )
            .unwrap_err()
    ));
    let row = ldl_ik::encode(&task, &problem).unwrap();
    assert!(is_non_finite(solver.forward(&row).unwrap_err()));
    assert!(is_non_finite(solver.forward_raw(&row).unwrap_err()));
}

#[test]
fn f16_files_load_as_f32_at_half_the_size_and_overflow_is_refused() {
    let (meta, tensors) = fresh(TaskId::PJl4d);
    let full = bytes_of(&meta, &tensors);
    let half = Model::to_bytes_as(&meta, &tensors, Precision::F16).unwrap();
    assert!(half.len() < full.len(), "{} vs {}", half.len(), full.len());
    let model = Model::from_bytes(&half, None).unwrap();
    assert_eq!(model.integrity(), Integrity::Verified);
    assert_eq!(model.meta, meta);
    // Every weight is its f32 value rounded to f16 (relative error ≤ 2^-11, or the f16 subnormal step).
    let solver32 = Solver::new(Model::from_bytes(&full, None).unwrap());
    let solver16 = Solver::new(model);
    let p = ldl_ik::Problem {
        goal: glam::Vec2::new(0.8, 0.4),
        obstacles: Vec::new(),
    };
    let (a, b) = (solver32.solve(&p).unwrap(), solver16.solve(&p).unwrap());
    let worst = a
        .theta
        .iter()
        .zip(&b.theta)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    assert!(
        worst > 0.0 && worst < 1e-2,
        "f16 vs f32 angles differ by {worst}"
    );

    // A value past f16's range (65504) does not become infinity in a file.
    let mut big = tensors.clone();
    big[0].1 = (big[0].1.clone() * 1e6).unwrap();
    let err = Model::to_bytes_as(&meta, &big, Precision::F16).unwrap_err();
    assert!(matches!(err, Error::NonFiniteWeight { .. }), "{err}");

    // BF16 is not a model file's dtype.
    let bad = edit_header(&half, |h| {
        h["fc1.weight"]["dtype"] = "BF16".into();
    });
    assert!(matches!(
        Model::from_bytes(&bad, None).unwrap_err(),
        Error::DtypeMismatch { .. } | Error::ChecksumMismatch { .. }
    ));
}

#[test]
fn the_base_angle_frame_round_trips_and_an_unknown_frame_is_refused() {
    let (mut meta, tensors) = fresh(TaskId::P);
    // The paper's frame is left out of the file, so files written before the field read the same.
    let json: serde_json::Value = serde_json::to_value(&meta).unwrap();
    assert!(json["architecture"].get("base_angle").is_none(), "{json}");

    meta.architecture.base_angle = BaseAngle::Goal;
    let bytes = bytes_of(&meta, &tensors);
    let model = Model::from_bytes(&bytes, None).unwrap();
    assert_eq!(model.meta, meta);
    assert_eq!(model.mlp.architecture().base_angle, BaseAngle::Goal);
    let json: serde_json::Value = serde_json::to_value(&meta).unwrap();
    assert_eq!(json["architecture"]["base_angle"], "goal");

    let mut j = json.clone();
    j["format"] = LEGACY_FORMAT.into();
    j["architecture"]["base_angle"] = "sideways".into();
    let err = Model::from_bytes(&with_meta_json(&bytes, &j.to_string()), None).unwrap_err();
    assert!(matches!(err, Error::BadMetadata { .. }), "{err}");

    // The same weights in the two frames answer differently (by the goal's direction).
    let solver = |m: Model| Solver::new(m);
    let goal_frame = solver(model);
    let mut j = json;
    j["format"] = LEGACY_FORMAT.into();
    j["architecture"]
        .as_object_mut()
        .unwrap()
        .remove("base_angle");
    let absolute =
        solver(Model::from_bytes(&with_meta_json(&bytes, &j.to_string()), None).unwrap());
    let task = TaskId::P.task();
    let row = encode(
        &task,
        &task.problem(glam::Vec2::new(0.0, 2.0), &[]).unwrap(),
    )
    .unwrap();
    let (a, g) = (
        absolute.forward_raw(&row).unwrap(),
        goal_frame.forward_raw(&row).unwrap(),
    );
    assert_eq!(a.len(), 6);
    for j in 0..6 {
        let turn = if j % 3 == 0 {
            std::f32::consts::FRAC_PI_2
        } else {
            0.0
        };
        assert!((g[j] - a[j] - turn).abs() < 1e-5, "{a:?} {g:?}");
    }
}

#[test]
fn a_file_records_its_chain_and_one_without_is_the_papers_arm() {
    let (meta, tensors) = fresh(TaskId::PJl);
    let task = TaskId::PJl.task();
    assert_eq!(meta.chain.as_ref(), Some(&task.chain));
    let bytes = bytes_of(&meta, &tensors);
    assert_eq!(
        Model::from_bytes(&bytes, None).unwrap().meta.chain(),
        task.chain
    );

    let mut json: serde_json::Value = serde_json::to_value(&meta).unwrap();
    json["format"] = LEGACY_FORMAT.into();
    // Written before chains were recorded: the paper's arm at the file's joint limit.
    let mut old = json.clone();
    old.as_object_mut().unwrap().remove("chain");
    let model = Model::from_bytes(&with_meta_json(&bytes, &old.to_string()), None).unwrap();
    assert_eq!(
        (model.meta.chain.as_ref(), model.meta.chain()),
        (None, task.chain.clone())
    );

    let tampered = [
        serde_json::json!({"links": [1.0, 1.0, 1.0], "lower": [-2.0, 0.5, -2.0], "upper": [2.0, 0.2, 2.0]}),
        serde_json::json!({"links": [1.0, 1.0, 1.0, 1.0], "lower": [-2.0, -2.0, -2.0, -2.0], "upper": [2.0, 2.0, 2.0, 2.0]}),
        serde_json::json!({"links": [1.0, -1.0, 1.0], "lower": [-2.0, -2.0, -2.0], "upper": [2.0, 2.0, 2.0]}),
        serde_json::json!({"links": [1.0, 1.0, 1.0], "lower": [-1.0, -1.0, -1.0], "upper": [1.0, 1.0, 1.0]}),
        serde_json::json!({"links": [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0], "lower": [-1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0], "upper": [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}),
        serde_json::json!("three links"),
    ];
    for chain in tampered {
        let mut j = json.clone();
        j["chain"] = chain.clone();
        let err = Model::from_bytes(&with_meta_json(&bytes, &j.to_string()), None).unwrap_err();
        assert!(matches!(err, Error::BadMetadata { .. }), "{chain}: {err}");
    }
}
