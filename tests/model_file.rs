//! Model files: round trip, the paper's checkpoints, and every kind of malformed file.
#![cfg(not(target_arch = "wasm32"))]

use std::path::PathBuf;

use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};
use ldl_ik::{
    Architecture, CollisionModel, Constraints, Error, Mlp, Model, ModelMeta, TaskId, MULTIPLIERS,
};

type Named = Vec<(String, Tensor)>;

fn tiny() -> Architecture {
    Architecture {
        depth: 2,
        width: 8,
        heads: 2,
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

    let edit = |key: &str, value: serde_json::Value| {
        let mut j = json.clone();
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

/// Rewrites the `ldl_ik` metadata string of a safetensors file.
fn with_meta_json(bytes: &[u8], json: &str) -> Vec<u8> {
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    let mut header: serde_json::Value = serde_json::from_slice(&bytes[8..8 + n]).unwrap();
    header["__metadata__"]["ldl_ik"] = serde_json::Value::String(json.into());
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

fn paper_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference/paper-checkpoints")
}

#[test]
fn the_papers_checkpoints_load_into_the_paper_architecture() {
    let dir = paper_dir();
    assert!(
        dir.is_dir(),
        "the paper's checkpoints folder {} is missing (CI has it; locally link the shared \
         reference next to the repository)",
        dir.display()
    );
    for id in TaskId::PAPER {
        let path = dir.join(format!("{id}.safetensors"));
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let m = Model::from_bytes(&bytes, Some(id)).unwrap();
        assert_eq!(m.mlp.architecture(), Architecture::PAPER);
        assert_eq!(m.meta.multipliers.len(), Constraints::of(&id.task()).len());
    }
}
