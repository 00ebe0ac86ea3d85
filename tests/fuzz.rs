//! Seeded mutation fuzzing of every committed model file through the loader and a solve.
//!
//! Each case mutates one committed file and loads it; a file that loads is then run on a few
//! problems of its task (`solve`, `solve_batch`, `forward`, and `solve_refined` on every
//! eighth case). A case fails the test if it panics, takes longer than [`HANG`], returns a
//! non-finite angle or error as an answer, or, for a mutation whose checksum was left as it
//! was, loads as `Verified` with a different network or metadata (a silent wrong model).
//!
//! Mutation kinds, in proportion:
//! - **raw** (1/2): bit flips (often in the header), byte overwrites, truncation, appended,
//!   deleted or duplicated ranges, a corrupted header length: what a disk, a download or an
//!   editor does; the checksum is left as it was.
//! - **resealed** (3/10): tensor values replaced by NaN, ±∞, huge, tiny or flipped-exponent
//!   values and the checksum recomputed, as if the trainer itself had written them: this
//!   reaches the value checks and the non-finite-output check behind the checksum.
//! - **edited** (1/10): metadata and structure edits, resealed: arm lengths, multipliers,
//!   task, architecture, tensor names, shapes, extra and missing tensors.
//! - **unchecked** (1/10): value mutations of a file with its checksum removed and the
//!   legacy format tag, the path the paper's checkpoints take.
//!
//! `LDL_IK_FUZZ_CASES` sets the number of cases (default 100,000 in release, 10,000 in a debug
//! build); `LDL_IK_FUZZ_SEED` the seed (default 1). The long run:
//! `LDL_IK_FUZZ_CASES=1000000 cargo test --release --test fuzz -- --nocapture`.
#![cfg(not(target_arch = "wasm32"))]

#[path = "common/models.rs"]
#[allow(dead_code)]
mod models;

use std::collections::{BTreeMap, HashMap};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

use glam::Vec2;
use ldl_ik::network::{CHECKSUM_KEY, META_KEY};
use ldl_ik::{encode, Integrity, Model, Problem, RefineOptions, Solver, TaskId};
use models::MODELS;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use safetensors::tensor::{Dtype, TensorView};
use safetensors::SafeTensors;

/// A single case taking longer than this counts as a hang.
const HANG: Duration = Duration::from_secs(2);

fn env_or<T: std::str::FromStr>(key: &str, default: T) -> T {
    std::env::var(key)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Raw,
    Resealed,
    Edited,
    Unchecked,
}

/// An original committed model and what it answers, to tell a silently changed model.
struct Original {
    bytes: Vec<u8>,
    /// The same file as an unchecked legacy one: format `ldl-ik/1`, no checksum.
    unchecked: Vec<u8>,
    header_end: usize,
    unchecked_header_end: usize,
    meta: ldl_ik::ModelMeta,
    probe: Vec<f32>,
    answers: Vec<u32>,
}

/// The problems every loaded model is run on, per task: two sampled ones and the farthest
/// legal goal.
fn problems_of(task: TaskId) -> Vec<Problem> {
    let t = task.task();
    let mut v: Vec<Problem> = t
        .sample_many(&ldl_ik::Arm::default(), 2, 7)
        .into_iter()
        .map(|i| i.problem)
        .collect();
    let dynamic: Vec<_> = v[0]
        .obstacles
        .iter()
        .skip(t.static_obstacles.len())
        .map(|o| o.circle)
        .collect();
    v.push(t.problem(Vec2::new(10.0, -10.0), &dynamic).unwrap());
    v
}

fn raw_answers(solver: &Solver, probe: &[f32]) -> Option<Vec<u32>> {
    solver
        .forward_raw(probe)
        .ok()
        .map(|v| v.iter().map(|x| x.to_bits()).collect())
}

/// Rebuilds a safetensors file from (possibly edited) metadata JSON and tensors.
fn rebuild(meta: Option<String>, tensors: &[(String, Dtype, Vec<usize>, Vec<u8>)]) -> Vec<u8> {
    let views: Vec<(String, TensorView<'_>)> = tensors
        .iter()
        .filter_map(|(n, d, s, b)| Some((n.clone(), TensorView::new(*d, s.clone(), b).ok()?)))
        .collect();
    let info = meta.map(|m| std::collections::HashMap::from([(META_KEY.to_owned(), m)]));
    safetensors::serialize(views, info).unwrap()
}

type Owned = Vec<(String, Dtype, Vec<usize>, Vec<u8>)>;

fn parts(bytes: &[u8]) -> (Option<String>, Owned) {
    let st = SafeTensors::deserialize(bytes).unwrap();
    let (_, header) = SafeTensors::read_metadata(bytes).unwrap();
    let meta = header
        .metadata()
        .as_ref()
        .and_then(|m| m.get(META_KEY))
        .cloned();
    let mut t: Owned = st
        .tensors()
        .into_iter()
        .map(|(n, v)| (n, v.dtype(), v.shape().to_vec(), v.data().to_vec()))
        .collect();
    t.sort_by(|a, b| a.0.cmp(&b.0));
    (meta, t)
}

/// A float chosen to break things.
fn nasty(rng: &mut ChaCha8Rng, old: f32) -> f32 {
    match rng.random_range(0..9) {
        0 => f32::NAN,
        1 => f32::INFINITY,
        2 => f32::NEG_INFINITY,
        3 => f32::MAX,
        4 => -3.0e38,
        5 => 1.0e30 * if rng.random::<bool>() { 1.0 } else { -1.0 },
        6 => f32::MIN_POSITIVE / 4.0,
        7 => f32::from_bits(old.to_bits() ^ (1 << rng.random_range(23..31))),
        _ => old * rng.random_range(1.0e3..1.0e12),
    }
}

/// Replaces a few f32 values in the data section (which starts at `data`, all tensors f32).
fn poison_values(rng: &mut ChaCha8Rng, bytes: &mut [u8], data: usize) {
    for _ in 0..rng.random_range(1..4) {
        let i = data + rng.random_range(0..(bytes.len() - data) / 4) * 4;
        let old = f32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
        bytes[i..i + 4].copy_from_slice(&nasty(rng, old).to_le_bytes());
    }
}

fn raw_mutation(rng: &mut ChaCha8Rng, o: &Original, all: &[Original]) -> Vec<u8> {
    let mut b = o.bytes.clone();
    let pos = |rng: &mut ChaCha8Rng, len: usize, header: usize| {
        if rng.random_range(0..2) == 0 {
            rng.random_range(0..header.min(len).max(1))
        } else {
            rng.random_range(0..len.max(1))
        }
    };
    match rng.random_range(0..10) {
        0..=3 => {
            for _ in 0..rng.random_range(1..9) {
                let i = pos(rng, b.len(), o.header_end);
                b[i] ^= 1 << rng.random_range(0..8);
            }
        }
        4 => {
            for _ in 0..rng.random_range(1..5) {
                let i = pos(rng, b.len(), o.header_end);
                b[i] = [0, 0xff, 0x7f, 0x80, b'"', b'{', b'}', b',', b'0', b'9']
                    [rng.random_range(0..10)];
            }
        }
        5 => b.truncate(rng.random_range(0..b.len())),
        6 => {
            let n = rng.random_range(1..64);
            b.extend((0..n).map(|_| rng.random::<u8>()));
        }
        7 => {
            let i = pos(rng, b.len(), o.header_end);
            let j = (i + rng.random_range(1..64)).min(b.len());
            b.drain(i..j);
        }
        8 => {
            let i = pos(rng, b.len(), o.header_end);
            let j = (i + rng.random_range(1..64)).min(b.len());
            let chunk = b[i..j].to_vec();
            b.splice(i..i, chunk);
        }
        _ => {
            // Header length: off by a little, zero, huge; or another model's header spliced in.
            if rng.random::<bool>() {
                let n = u64::from_le_bytes(b[..8].try_into().unwrap());
                let m = match rng.random_range(0..4) {
                    0 => n.wrapping_add(rng.random_range(1..16)),
                    1 => n.wrapping_sub(rng.random_range(1..16)),
                    2 => 0,
                    _ => rng.random::<u64>(),
                };
                b[..8].copy_from_slice(&m.to_le_bytes());
            } else {
                let other = &all[rng.random_range(0..all.len())];
                let cut = o.header_end.min(other.header_end);
                b[..cut].copy_from_slice(&other.bytes[..cut]);
            }
        }
    }
    b
}

fn edit_json(rng: &mut ChaCha8Rng, json: &str) -> String {
    let mut v: serde_json::Value = serde_json::from_str(json).unwrap();
    let huge = [1e20, 3.4e38, -1.0, 0.0, 1e-30, 2.0];
    match rng.random_range(0..8) {
        0 => {
            let i = rng.random_range(0..3);
            v["arm"]["lengths"][i] = huge[rng.random_range(0..huge.len())].into();
        }
        1 => {
            if let Some(m) = v["multipliers"].as_array_mut() {
                if !m.is_empty() {
                    let i = rng.random_range(0..m.len());
                    m[i] = [1e39, -1.0, -1e-9, 3.4e38][rng.random_range(0..4)].into();
                }
            }
        }
        2 => {
            let names = ["p", "p-jl", "p-jl-1s", "p-jl-4s", "p-jl-4d", "p-jl-9", ""];
            v["task"] = names[rng.random_range(0..names.len())].into();
        }
        3 => {
            let k = ["depth", "width", "heads"][rng.random_range(0..3)];
            v["architecture"][k] = rng.random_range(0..200).into();
        }
        4 => v["joint_limit"] = [3.0, -1.0, 0.0][rng.random_range(0..3)].into(),
        5 => v["static_obstacles"] = serde_json::json!([]),
        6 => v["format"] = ["ldl-ik/1", "ldl-ik/3", ""][rng.random_range(0..3)].into(),
        _ => v["encoding"] = "something else".into(),
    }
    serde_json::to_string(&v).unwrap()
}

fn edit_structure(rng: &mut ChaCha8Rng, tensors: &mut Owned) {
    match rng.random_range(0..6) {
        0 => {
            // Rename one tensor (the paper checkpoint's fc7.weight → fc7.weightx).
            let k = rng.random_range(0..tensors.len());
            tensors[k].0.push('x');
        }
        1 => {
            let k = rng.random_range(0..tensors.len());
            tensors.remove(k);
        }
        2 => {
            let k = rng.random_range(0..tensors.len());
            let mut t = tensors[k].clone();
            t.0 = format!("extra{}", rng.random_range(0..100));
            tensors.push(t);
        }
        3 => {
            // Many empty tensors (within the header cap or past it).
            for i in 0..rng.random_range(1..2000) {
                tensors.push((format!("e{i}"), Dtype::F32, vec![0], Vec::new()));
            }
        }
        4 => {
            // A shape that still matches the byte count.
            let k = rng.random_range(0..tensors.len());
            let n = tensors[k].3.len() / 4;
            tensors[k].2 = vec![1, n];
        }
        _ => {
            let k = rng.random_range(0..tensors.len());
            tensors[k].1 = [Dtype::F16, Dtype::I32, Dtype::U8][rng.random_range(0..3)];
            if tensors[k].1 == Dtype::F16 {
                let n = tensors[k].3.len() / 2;
                tensors[k].2 = vec![n];
            } else if tensors[k].1 == Dtype::U8 {
                let n = tensors[k].3.len();
                tensors[k].2 = vec![n];
            }
        }
    }
}

fn mutate(rng: &mut ChaCha8Rng, kind: Kind, o: &Original, all: &[Original]) -> Vec<u8> {
    match kind {
        Kind::Raw => raw_mutation(rng, o, all),
        Kind::Resealed => {
            let mut b = o.bytes.clone();
            poison_values(rng, &mut b, o.header_end);
            Model::sealed(&b).unwrap()
        }
        Kind::Edited => {
            let (meta, mut t) = parts(&o.bytes);
            let mut meta = meta.unwrap();
            if rng.random::<bool>() {
                meta = edit_json(rng, &meta);
            } else {
                edit_structure(rng, &mut t);
            }
            let bytes = rebuild(Some(meta), &t);
            // Resealing needs the format tag; a file whose tag was edited away stays unsealed.
            Model::sealed(&bytes).unwrap_or(bytes)
        }
        Kind::Unchecked => {
            let mut b = o.unchecked.clone();
            poison_values(rng, &mut b, o.unchecked_header_end);
            b
        }
    }
}

#[derive(Default)]
struct Tally {
    cases: usize,
    by_kind: BTreeMap<(Kind, &'static str), usize>,
    errors: BTreeMap<String, usize>,
    solves: usize,
    solve_errors: usize,
    failures: Vec<String>,
    slowest: Duration,
}

/// The variant name of an error (`ChecksumMismatch`), for the tally.
fn variant(e: &ldl_ik::Error) -> String {
    let d = format!("{e:?}");
    d.split([' ', '(', '{']).next().unwrap_or("?").to_owned()
}

fn run_case(
    bytes: &[u8],
    kind: Kind,
    o: &Original,
    problems: &HashMap<TaskId, Vec<Problem>>,
    refine: bool,
    t: &mut Tally,
) -> Result<(), String> {
    let model = match Model::from_bytes(bytes, None) {
        Err(e) => {
            *t.errors.entry(variant(&e)).or_default() += 1;
            *t.by_kind.entry((kind, "error")).or_default() += 1;
            return Ok(());
        }
        Ok(m) => m,
    };
    let integrity = model.integrity();
    let solver = Solver::new(model);
    if kind == Kind::Raw {
        // The checksum was not touched: a model that loads must be the original, verified.
        let same = solver.model().meta == o.meta
            && raw_answers(&solver, &o.probe).as_ref() == Some(&o.answers);
        match (integrity, same) {
            (Integrity::Verified, true) => {}
            (Integrity::Verified, false) => {
                return Err("loaded as verified with a different model".to_owned())
            }
            // Both the checksum key and the format tag mangled: loaded, but flagged (the caller
            // reads `integrity()`); counted below, not silent.
            (Integrity::Unchecked, _) => {}
        }
    }
    *t.by_kind
        .entry((
            kind,
            if integrity == Integrity::Verified {
                "verified"
            } else {
                "unchecked"
            },
        ))
        .or_default() += 1;
    let finite =
        |theta: &[f32], error: f32| theta.iter().all(|v| v.is_finite()) && error.is_finite();
    for p in &problems[&solver.task().id] {
        t.solves += 1;
        match solver.solve(p) {
            Ok(s) if !finite(&s.theta, s.outcome.error_m) => {
                return Err(format!(
                    "solve answered {:?}, error {}",
                    s.theta, s.outcome.error_m
                ))
            }
            Ok(_) => {}
            Err(_) => t.solve_errors += 1,
        }
        if refine {
            t.solves += 1;
            match solver.solve_refined(p, &RefineOptions::NETWORK) {
                Ok(r) if !finite(&r.theta, r.outcome.error_m) => {
                    return Err(format!(
                        "solve_refined answered {:?}, error {}",
                        r.theta, r.outcome.error_m
                    ))
                }
                Ok(r) if r.success && !r.outcome.error_m.is_finite() => {
                    return Err("solve_refined: success with a non-finite error".to_owned())
                }
                Ok(_) => {}
                Err(_) => t.solve_errors += 1,
            }
        }
    }
    let rows: Vec<f32> = problems[&solver.task().id]
        .iter()
        .flat_map(|p| encode(solver.task(), p).unwrap())
        .collect();
    if let Ok(out) = solver.forward(&rows) {
        if out.iter().any(|v| !v.is_finite()) {
            return Err("forward returned a non-finite angle".to_owned());
        }
    }
    if let Ok(batch) = solver.solve_batch(&problems[&solver.task().id]) {
        if batch.iter().any(|s| !finite(&s.theta, s.outcome.error_m)) {
            return Err("solve_batch returned a non-finite answer".to_owned());
        }
    }
    Ok(())
}

/// Case `i`: mutate, load, solve, and tally the outcome.
fn fuzz_case(
    seed: u64,
    i: usize,
    originals: &[Original],
    problems: &HashMap<TaskId, Vec<Problem>>,
    t: &mut Tally,
) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ i as u64);
    let o = &originals[i % originals.len()];
    let kind = match rng.random_range(0..10) {
        0..=4 => Kind::Raw,
        5..=7 => Kind::Resealed,
        8 => Kind::Edited,
        _ => Kind::Unchecked,
    };
    let case_start = Instant::now();
    let bytes = mutate(&mut rng, kind, o, originals);
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        run_case(&bytes, kind, o, problems, i.is_multiple_of(8), t)
    }));
    let took = case_start.elapsed();
    t.slowest = t.slowest.max(took);
    t.cases += 1;
    let fail = match outcome {
        Err(_) => Some("panicked".to_owned()),
        Ok(Err(why)) => Some(why),
        Ok(Ok(())) if took > HANG => Some(format!("took {took:?} (hang)")),
        Ok(Ok(())) => None,
    };
    if let Some(why) = fail {
        t.failures.push(format!(
            "case {i} ({kind:?}, {}): {why}",
            MODELS[i % MODELS.len()].path
        ));
    }
}

#[test]
fn mutated_model_files_never_panic_hang_or_answer_silently_wrong() {
    // A debug build is several times slower: a tenth of the cases there.
    let default = if cfg!(debug_assertions) {
        10_000
    } else {
        100_000
    };
    let cases: usize = env_or("LDL_IK_FUZZ_CASES", default);
    let seed: u64 = env_or("LDL_IK_FUZZ_SEED", 1);
    let problems: HashMap<TaskId, Vec<Problem>> = TaskId::ALL
        .iter()
        .map(|&id| (id, problems_of(id)))
        .collect();
    let originals: Vec<Original> = MODELS
        .iter()
        .map(|f| {
            let solver = Solver::from_bytes(f.bytes, None).unwrap();
            assert_eq!(
                solver.model().integrity(),
                Integrity::Verified,
                "{} has no checksum (run `trainer seal` on it)",
                f.path
            );
            let probe: Vec<f32> = problems[&solver.task().id]
                .iter()
                .flat_map(|p| encode(solver.task(), p).unwrap())
                .collect();
            let n = u64::from_le_bytes(f.bytes[..8].try_into().unwrap()) as usize;
            let (meta, t) = parts(f.bytes);
            let legacy =
                meta.unwrap()
                    .replacen("\"format\":\"ldl-ik/2\"", "\"format\":\"ldl-ik/1\"", 1);
            let unchecked = rebuild(Some(legacy), &t);
            let m = Model::from_bytes(&unchecked, None).unwrap();
            assert_eq!(m.integrity(), Integrity::Unchecked);
            let un = u64::from_le_bytes(unchecked[..8].try_into().unwrap()) as usize;
            Original {
                bytes: f.bytes.to_vec(),
                unchecked_header_end: 8 + un,
                unchecked,
                header_end: 8 + n,
                meta: solver.model().meta.clone(),
                answers: raw_answers(&solver, &probe).unwrap(),
                probe,
            }
        })
        .collect();
    assert!(originals.iter().all(|o| {
        std::str::from_utf8(&o.bytes[8..o.header_end]).is_ok_and(|h| h.contains(CHECKSUM_KEY))
    }));

    // Each case has its own seeded stream, so the cases are the same whatever the threads.
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(4);
    let start = Instant::now();
    let tallies: Vec<Tally> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|w| {
                let (originals, problems) = (&originals, &problems);
                scope.spawn(move || {
                    let mut t = Tally::default();
                    for i in (w..cases).step_by(threads) {
                        fuzz_case(seed, i, originals, problems, &mut t);
                    }
                    t
                })
            })
            .collect();
        workers.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let mut t = Tally::default();
    for part in tallies {
        t.cases += part.cases;
        t.solves += part.solves;
        t.solve_errors += part.solve_errors;
        t.slowest = t.slowest.max(part.slowest);
        t.failures.extend(part.failures);
        for (k, n) in part.by_kind {
            *t.by_kind.entry(k).or_default() += n;
        }
        for (k, n) in part.errors {
            *t.errors.entry(k).or_default() += n;
        }
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "fuzz: {} cases (seed {seed}) over {} model files in {secs:.1} s on {threads} threads ({:.0} cases/s), slowest case {:?}",
        t.cases,
        originals.len(),
        t.cases as f64 / secs,
        t.slowest
    );
    for ((kind, outcome), n) in &t.by_kind {
        println!("  {kind:?} {outcome}: {n}");
    }
    for (e, n) in &t.errors {
        println!("  error {e}: {n}");
    }
    println!(
        "  solves on loaded files: {} ({} typed errors, 0 non-finite answers allowed)",
        t.solves, t.solve_errors
    );
    println!("  failures: {}", t.failures.len());
    let shown: Vec<&String> = t.failures.iter().filter(|f| !f.is_empty()).collect();
    assert!(
        t.failures.is_empty(),
        "{} failing cases, first ones:\n{shown:#?}",
        t.failures.len()
    );
}
