//! Golden vectors: what native code computes with the committed models, which every build must
//! reproduce. The same test bodies run natively (`cargo test --release --test golden`, which
//! also regenerates the fixture with `LDL_IK_BLESS=1`) and in wasm under Node and headless
//! Chromium (scripts/check.d/20-wasm-tests.sh), where they prove the browser computes what
//! native computes. Each check also has a test showing that it fails when it should.

#[macro_use]
mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use common::fixture::{
    committed, compare, generate, load, reevaluate, tensor_outputs, Comparison, Golden, Quantity,
    REGENERATE,
};
use common::models::{ModelFile, MODELS};

/// Which build is checking, for the report lines.
const TARGET: &str = if cfg!(target_arch = "wasm32") {
    "wasm"
} else {
    "native"
};

#[test]
fn the_fixture_covers_every_embedded_model_with_enough_rows() {
    let golden = committed();
    let paths: Vec<_> = golden
        .cases
        .iter()
        .map(|c| c.header.path.as_str())
        .collect();
    let embedded: Vec<_> = MODELS.iter().map(|m| m.path).collect();
    assert_eq!(
        paths, embedded,
        "the fixture's models differ from the embedded ones; regenerate: {REGENERATE}"
    );
    for case in &golden.cases {
        let rows: usize = case.header.groups.iter().map(|(_, n)| n).sum();
        assert!(rows >= 512, "{}: only {rows} rows", case.header.path);
        assert!(case.header.angles >= 100, "{}", case.header.path);
        for group in [
            "random",
            "workspace-edge",
            "unreachable",
            "overlapping-obstacles",
            "limit-boundary",
        ] {
            assert!(
                case.header.groups.iter().any(|(g, n)| g == group && *n > 0),
                "{}: no {group} rows",
                case.header.path
            );
        }
    }
}

#[test]
fn model_files_match_the_fixture_digests() {
    let problems = digest_problems(committed(), MODELS);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Every embedded model whose SHA-256 differs from the one the fixture was made from.
fn digest_problems(golden: &Golden, models: &[ModelFile<'_>]) -> Vec<String> {
    models
        .iter()
        .filter_map(|m| {
            let case = golden.cases.iter().find(|c| c.header.path == m.path);
            match case {
                None => Some(format!("{} is not in the fixture; regenerate: {REGENERATE}", m.path)),
                Some(c) if c.header.sha256 != m.sha256() => Some(format!(
                    "{} changed since the fixture was made (sha256 {}, fixture {}); regenerate: {REGENERATE}",
                    m.path,
                    m.sha256(),
                    c.header.sha256
                )),
                Some(_) => None,
            }
        })
        .collect()
}

#[test]
fn network_outputs_match_the_fixture() {
    let golden = committed();
    let fresh = reevaluate(golden, MODELS).unwrap();
    let c = compare(golden, &fresh);
    c.assert_passes(&format!("{TARGET} vs fixture"));
    // The comparison really looked at every value: the network outputs were compared.
    assert!(c.worst.iter().any(|(q, _)| *q == Quantity::Network));
}

#[test]
fn tensor_kinematics_and_penalties_match_the_fixture() {
    let golden = committed();
    let mut c = Comparison::default();
    for (case, file) in golden.cases.iter().zip(MODELS) {
        let solver = load(file).unwrap();
        let (kinematics, penalties) = tensor_outputs(case, &solver).unwrap();
        let h = &case.header;
        c.values(
            Quantity::Kinematics,
            h,
            "kinematics (tensor)",
            6,
            &case.out.kinematics,
            &kinematics,
        );
        c.values(
            Quantity::Penalties,
            h,
            "penalties (tensor)",
            h.constraints,
            &case.out.penalties,
            &penalties,
        );
    }
    c.assert_passes(&format!("{TARGET} tensor ops vs fixture"));
}

/// Natively this is the regeneration check: models or code that changed without the fixture
/// being regenerated fail here. In wasm it also proves the sampler and encoding agree.
#[test]
fn regenerating_the_fixture_reproduces_it() {
    let fresh = generate(MODELS).unwrap();
    compare(committed(), &fresh).assert_passes(&format!("{TARGET} regenerated vs fixture"));
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn every_committed_model_is_embedded() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut on_disk = Vec::new();
    for dir in common::models::MODEL_DIRS {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue;
        };
        for e in entries {
            let name = e.unwrap().file_name().into_string().unwrap();
            if name.ends_with(".safetensors") {
                on_disk.push(format!("{dir}/{name}"));
            }
        }
    }
    let embedded: Vec<_> = MODELS.iter().map(|m| m.path.to_owned()).collect();
    let missing: Vec<_> = on_disk.iter().filter(|p| !embedded.contains(p)).collect();
    assert!(
        missing.is_empty(),
        "model files not in tests/common/models.rs (add them, then {REGENERATE}): {missing:?}"
    );
}

// ---- Each check can fail. ----

/// `bytes` with `f` applied to value `index` of the f32 tensor `tensor`, and the file's
/// checksum recomputed (otherwise the loader refuses it before any comparison).
fn with_weight(bytes: &[u8], tensor: &str, index: usize, f: impl Fn(f32) -> f32) -> Vec<u8> {
    let (header_len, meta) = safetensors::SafeTensors::read_metadata(bytes).unwrap();
    let info = meta.info(tensor).unwrap();
    let at = 8 + header_len + info.data_offsets.0 + 4 * index;
    let mut out = bytes.to_vec();
    let v = f32::from_le_bytes(out[at..at + 4].try_into().unwrap());
    out[at..at + 4].copy_from_slice(&f(v).to_le_bytes());
    ldl_ik::Model::sealed(&out).unwrap()
}

/// The fixture's first case re-evaluated with `bytes` in place of the first model.
fn compare_first_with(bytes: &[u8]) -> Comparison {
    let golden = committed();
    let first = Golden {
        cases: vec![golden.cases[0].clone()],
    };
    let file = ModelFile {
        path: MODELS[0].path,
        bytes,
    };
    compare(&first, &reevaluate(&first, &[file]).unwrap())
}

#[test]
fn a_perturbed_weight_is_reported() {
    // An output bias moves head 0's first angle on every row by exactly the perturbation:
    // twice the bound must be reported, at that model and that quantity.
    let bytes = with_weight(MODELS[0].bytes, "out.bias", 0, |v| v + 2e-5);
    let c = compare_first_with(&bytes);
    let failures = c.failures();
    report!("{TARGET} perturbed out.bias[0] by 2e-5: {failures:#?}");
    assert!(c.worst(Quantity::Network) > Quantity::Network.tolerance());
    assert!(c.worst(Quantity::Network) < 3e-5);
    assert!(
        failures
            .iter()
            .any(|f| f.starts_with("network outputs differ") && f.contains(MODELS[0].path)),
        "{failures:#?}"
    );
    // A first-layer weight: some rows activate its unit, so the outputs move.
    let bytes = with_weight(MODELS[0].bytes, "fc1.weight", 0, |v| v + 0.05);
    let c = compare_first_with(&bytes);
    assert!(
        c.worst(Quantity::Network) > Quantity::Network.tolerance(),
        "{c:#?}"
    );
    // And the untouched model passes the same comparison.
    assert!(compare_first_with(MODELS[0].bytes).failures().is_empty());
}

#[test]
fn a_changed_model_byte_is_reported_by_its_digest() {
    // The lowest mantissa bit of one weight: the outputs barely move, the digest must catch it.
    let bytes = with_weight(MODELS[0].bytes, "fc2.weight", 3, |v| {
        f32::from_bits(v.to_bits() ^ 1)
    });
    let changed = ModelFile {
        path: MODELS[0].path,
        bytes: &bytes,
    };
    let problems = digest_problems(committed(), &[changed]);
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(problems[0].contains("changed since the fixture was made"));
    let c = compare_first_with(&bytes);
    assert!(
        c.failures().iter().any(|f| f.contains("changed since")),
        "{:#?}",
        c.failures()
    );
}

#[test]
fn perturbed_kinematics_penalties_and_inputs_are_reported() {
    let golden = committed();
    for (section, quantity) in [
        ("kinematics", Quantity::Kinematics),
        ("penalties", Quantity::Penalties),
        ("rows", Quantity::Inputs),
        ("selected", Quantity::Selected),
    ] {
        let mut other = golden.clone();
        let case = other.cases.last_mut().unwrap();
        let values = match section {
            "kinematics" => &mut case.out.kinematics,
            "penalties" => &mut case.out.penalties,
            "rows" => &mut case.rows,
            _ => &mut case.out.selected,
        };
        let i = values.len() / 2;
        // Twice the bound, relative for large values where the bound is relative.
        values[i] += 2.0 * quantity.tolerance() * values[i].abs().max(1.0);
        let c = compare(golden, &other);
        let failures = c.failures();
        assert_eq!(failures.len(), 1, "{section}: {failures:#?}");
        assert!(
            failures[0].starts_with(quantity.name()) && failures[0].contains(section),
            "{section}: {failures:#?}"
        );
    }
    // A NaN where a number was is infinitely far off.
    let mut other = golden.clone();
    other.cases[0].out.raw[0] = f32::NAN;
    assert_eq!(
        compare(golden, &other).worst(Quantity::Network),
        f32::INFINITY
    );
}

#[test]
fn a_near_tie_may_pick_either_head_but_nothing_else() {
    use common::fixture::TIE_MARGIN;
    use ldl_ik::geometry::DOF;
    let golden = committed();
    let k = golden
        .cases
        .iter()
        .position(|c| c.header.heads > 1)
        .expect("the committed models include multi-head ones (www/models/ours)");
    let heads = golden.cases[k].header.heads;
    let tol = Quantity::Selected.tolerance();
    // A row and a head other than the chosen one, with clearly different angles.
    let case = &golden.cases[k];
    let (r, other) = (0..case.out.margins.len())
        .find_map(|r| {
            let chosen = &case.out.selected[r * DOF..(r + 1) * DOF];
            (0..heads)
                .map(|h| &case.out.raw[(r * heads + h) * DOF..(r * heads + h + 1) * DOF])
                .find(|h| {
                    h.iter()
                        .zip(chosen)
                        .any(|(a, b)| (a - b).abs() > 10.0 * tol)
                })
                .map(|h| (r, h.to_vec()))
        })
        .expect("some row has two distinct heads");
    let picked_other = |margin: f32, angles: &[f32]| {
        let mut expected = golden.clone();
        expected.cases[k].out.margins[r] = margin;
        let mut actual = expected.clone();
        actual.cases[k].out.selected[r * DOF..(r + 1) * DOF].copy_from_slice(angles);
        compare(&expected, &actual)
    };
    let c = picked_other(0.5 * TIE_MARGIN, &other);
    assert!(c.failures().is_empty(), "{:#?}", c.failures());
    assert_eq!(c.ties, 1);
    // Not a near-tie: choosing another head is a failure.
    let c = picked_other(2.0 * TIE_MARGIN, &other);
    assert!(c.failures()[0].starts_with("selected outputs"), "{c:#?}");
    // A near-tie, but angles that are no head's: a failure.
    let c = picked_other(0.0, &[9.0, 9.0, 9.0]);
    assert!(c.failures()[0].starts_with("selected outputs"), "{c:#?}");
}

#[test]
fn the_fixture_format_round_trips_and_rejects_damage() {
    let golden = committed();
    let bytes = golden.to_bytes();
    assert_eq!(&Golden::from_bytes(&bytes).unwrap(), golden);
    for cut in [0, 7, 12, 40, bytes.len() / 2, bytes.len() - 1] {
        assert!(Golden::from_bytes(&bytes[..cut]).is_err(), "cut at {cut}");
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(Golden::from_bytes(&longer).is_err());
}
