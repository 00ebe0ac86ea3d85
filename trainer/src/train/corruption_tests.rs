//! Seeded corruption of a real training checkpoint and its log, then `--resume`: every case
//! must be a typed error that leaves the files as they were, or a resume that ends in exactly
//! the uninterrupted run's model and log. Nothing else passes.

use std::path::{Path, PathBuf};

use clap::Parser;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use safetensors::tensor::TensorView;
use safetensors::SafeTensors;

use super::files::{state_digest, CHECKSUM_KEY, STATE_KEY};
use super::{run, Args};

#[derive(Debug, Parser)]
struct Wrap {
    #[command(flatten)]
    args: Args,
}

const TASK: &str = "p-jl-1s";

fn args(dir: &Path, extra: &[&str]) -> Args {
    let out = dir.join("out");
    let ck = dir.join("ck");
    let mut v: Vec<String> = [
        "t",
        "--task",
        TASK,
        "--depth",
        "2",
        "--width",
        "16",
        "--heads",
        "2",
        "--batch",
        "32",
        "--steps-per-iteration",
        "20",
        "--train-instances",
        "640",
        "--validation-instances",
        "200",
        "--eval-instances",
        "50",
        "--checkpoint-every",
        "1",
        "--quiet",
        "--iterations",
        "6",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.extend(["--out".into(), out.display().to_string()]);
    v.extend(["--checkpoint-dir".into(), ck.display().to_string()]);
    v.extend(extra.iter().map(|s| s.to_string()));
    Wrap::parse_from(v).args
}

struct Files {
    checkpoint: PathBuf,
    log: PathBuf,
    model: PathBuf,
}

fn files(dir: &Path) -> Files {
    Files {
        checkpoint: dir.join("ck").join(format!("{TASK}.ckpt.safetensors")),
        log: dir.join("out").join(format!("{TASK}.metrics.jsonl")),
        model: dir.join("out").join(format!("{TASK}.safetensors")),
    }
}

/// The model file's tensors (name, bytes), without its metadata (which records wall time).
fn tensors(model: &Path) -> Vec<(String, Vec<u8>)> {
    let bytes = std::fs::read(model).unwrap();
    let st = SafeTensors::deserialize(&bytes).unwrap();
    let mut t: Vec<(String, Vec<u8>)> = st
        .tensors()
        .into_iter()
        .map(|(n, v)| (n, v.data().to_vec()))
        .collect();
    t.sort();
    t
}

/// The log without its wall-time field, which differs between any two runs.
fn log_without_time(log: &Path) -> String {
    let text = std::fs::read_to_string(log).unwrap();
    text.lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
            v.as_object_mut().unwrap().remove("elapsed_s");
            serde_json::to_string(&v).unwrap() + "\n"
        })
        .collect()
}

/// Re-writes a checkpoint with its progress edited by `edit` and, if `reseal`, a matching
/// checksum (a consistent forgery, or a bug writing the wrong progress).
fn edit_progress(bytes: &[u8], edit: impl Fn(&mut serde_json::Value), reseal: bool) -> Vec<u8> {
    let st = SafeTensors::deserialize(bytes).unwrap();
    let (_, header) = SafeTensors::read_metadata(bytes).unwrap();
    let meta = header.metadata().clone().unwrap();
    let mut progress: serde_json::Value = serde_json::from_str(&meta[STATE_KEY]).unwrap();
    edit(&mut progress);
    let text = serde_json::to_string(&progress).unwrap();
    let views: Vec<(String, TensorView<'_>)> = st.tensors();
    let digest = if reseal {
        let mut entries: Vec<(&str, &[usize], &[u8])> = views
            .iter()
            .map(|(n, v)| (n.as_str(), v.shape(), v.data()))
            .collect();
        state_digest(&text, &mut entries)
    } else {
        meta[CHECKSUM_KEY].clone()
    };
    let info = std::collections::HashMap::from([
        (STATE_KEY.to_owned(), text),
        (CHECKSUM_KEY.to_owned(), digest),
    ]);
    safetensors::serialize(views, Some(info)).unwrap()
}

/// A weight replaced by NaN, with a matching checksum.
fn poison(bytes: &[u8]) -> Vec<u8> {
    let st = SafeTensors::deserialize(bytes).unwrap();
    let (_, header) = SafeTensors::read_metadata(bytes).unwrap();
    let meta = header.metadata().clone().unwrap();
    let mut owned: Vec<(String, Vec<usize>, Vec<u8>)> = st
        .tensors()
        .into_iter()
        .map(|(n, v)| (n, v.shape().to_vec(), v.data().to_vec()))
        .collect();
    let w = owned
        .iter_mut()
        .find(|(n, _, _)| n.starts_with("w/"))
        .unwrap();
    w.2[..4].copy_from_slice(&f32::NAN.to_le_bytes());
    let mut entries: Vec<(&str, &[usize], &[u8])> = owned
        .iter()
        .map(|(n, s, b)| (n.as_str(), s.as_slice(), b.as_slice()))
        .collect();
    let digest = state_digest(&meta[STATE_KEY], &mut entries);
    let views: Vec<(String, TensorView<'_>)> = owned
        .iter()
        .map(|(n, s, b)| {
            (
                n.clone(),
                TensorView::new(safetensors::Dtype::F32, s.clone(), b).unwrap(),
            )
        })
        .collect();
    let info = std::collections::HashMap::from([
        (STATE_KEY.to_owned(), meta[STATE_KEY].clone()),
        (CHECKSUM_KEY.to_owned(), digest),
    ]);
    safetensors::serialize(views, Some(info)).unwrap()
}

#[derive(Debug)]
enum Corruption {
    Checkpoint(&'static str, Vec<u8>),
    Log(&'static str, Option<String>),
}

fn corrupt(rng: &mut ChaCha8Rng, ck: &[u8], log: &str) -> Corruption {
    let header = 8 + u64::from_le_bytes(ck[..8].try_into().unwrap()) as usize;
    fn set(k: &'static str, v: serde_json::Value) -> impl Fn(&mut serde_json::Value) {
        move |p: &mut serde_json::Value| p[k] = v.clone()
    }
    let it = |n: u64| set("iteration", n.into());
    let t = |n: u64| set("adam_t", n.into());
    let both = |n: u64| {
        move |p: &mut serde_json::Value| {
            p["iteration"] = n.into();
            p["adam_t"] = (n * 20).into();
        }
    };
    use Corruption::*;
    match rng.random_range(0..20) {
        0..=5 => {
            let mut b = ck.to_vec();
            for _ in 0..rng.random_range(1..5) {
                let i = rng.random_range(0..b.len());
                b[i] ^= 1 << rng.random_range(0..8);
            }
            Checkpoint("bit flips", b)
        }
        6..=7 => {
            let mut b = ck.to_vec();
            let i = rng.random_range(0..header);
            b[i] ^= 1 << rng.random_range(0..8);
            Checkpoint("header bit flip", b)
        }
        8 => Checkpoint("truncated", ck[..rng.random_range(0..ck.len())].to_vec()),
        9 => {
            let n = [99, 5, 4, 2, 0][rng.random_range(0..5)];
            Checkpoint("progress edited", edit_progress(ck, it(n), false))
        }
        10 => {
            let n = [99, 5, 4, 2, 0][rng.random_range(0..5)];
            Checkpoint(
                "progress edited, checksum recomputed",
                edit_progress(ck, it(n), true),
            )
        }
        11 => {
            let n = [59, 61, 0, 120, 1 << 40][rng.random_range(0..5)];
            Checkpoint("Adam step edited", edit_progress(ck, t(n), false))
        }
        12 => {
            let n = [59, 61, 0, 120, 1 << 40][rng.random_range(0..5)];
            Checkpoint(
                "Adam step edited, checksum recomputed",
                edit_progress(ck, t(n), true),
            )
        }
        13 => {
            let n = [2, 4, 5, 6][rng.random_range(0..4)];
            Checkpoint(
                "progress and Adam step edited consistently, checksum recomputed",
                edit_progress(ck, both(n), true),
            )
        }
        14 => Checkpoint("NaN weight, checksum recomputed", poison(ck)),
        15 => {
            let s = set("elapsed_s", (-1.0).into());
            Checkpoint(
                "elapsed edited, checksum recomputed",
                edit_progress(ck, s, true),
            )
        }
        16 => {
            let lines: Vec<&str> = log.lines().collect();
            let keep = rng.random_range(0..lines.len());
            Log(
                "log cut to fewer records",
                Some(lines[..keep].iter().map(|l| format!("{l}\n")).collect()),
            )
        }
        17 => {
            let cut = rng.random_range(0..log.len());
            Log("log truncated mid-record", Some(log[..cut].to_owned()))
        }
        18 => {
            // A changed multiplier or record in the last line.
            let lines: Vec<&str> = log.lines().collect();
            let last = lines.len() - 1;
            let mut v: serde_json::Value = serde_json::from_str(lines[last]).unwrap();
            if rng.random::<bool>() {
                v["multipliers"][1] = 7.5.into();
            } else {
                v["iteration"] = 7.into();
            }
            let mut text: String = lines[..last].iter().map(|l| format!("{l}\n")).collect();
            text.push_str(&serde_json::to_string(&v).unwrap());
            text.push('\n');
            Log("log record edited", Some(text))
        }
        _ => {
            if rng.random::<bool>() {
                Log("log deleted", None)
            } else {
                Log("blank line in the log", Some(format!("\n{log}")))
            }
        }
    }
}

#[test]
fn corrupted_checkpoints_are_typed_errors_or_resume_identically() {
    let cases: usize = std::env::var("LDL_IK_CKPT_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(120);
    let tmp = std::env::temp_dir().join(format!("ldl-ik-ckpt-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let full = tmp.join("full");
    run(&args(&full, &[])).unwrap();
    let want = tensors(&files(&full).model);
    let want_log = log_without_time(&files(&full).log);
    let part = tmp.join("part");
    run(&args(&part, &["--stop-after", "3"])).unwrap();
    let ck = std::fs::read(files(&part).checkpoint).unwrap();
    let log = std::fs::read_to_string(files(&part).log).unwrap();
    assert_eq!(log.lines().count(), 3);

    // The uncorrupted resume is identical, model and log (byte for byte but the wall time).
    let clean = tmp.join("clean");
    std::fs::create_dir_all(clean.join("ck")).unwrap();
    std::fs::create_dir_all(clean.join("out")).unwrap();
    std::fs::write(files(&clean).checkpoint, &ck).unwrap();
    std::fs::write(files(&clean).log, &log).unwrap();
    run(&args(&clean, &["--resume"])).unwrap();
    assert_eq!(tensors(&files(&clean).model), want);
    assert_eq!(log_without_time(&files(&clean).log), want_log);

    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut errors, mut identical) = (0, 0);
    let mut kinds = std::collections::BTreeMap::<&str, (usize, usize)>::new();
    let mut failures = Vec::new();
    for k in 0..cases {
        let dir = tmp.join(format!("case{k}"));
        let f = files(&dir);
        std::fs::create_dir_all(dir.join("ck")).unwrap();
        std::fs::create_dir_all(dir.join("out")).unwrap();
        let c = corrupt(&mut rng, &ck, &log);
        let (what, ck_bytes, log_text) = match &c {
            Corruption::Checkpoint(w, b) => (*w, b.clone(), Some(log.clone())),
            Corruption::Log(w, l) => (*w, ck.clone(), l.clone()),
        };
        std::fs::write(&f.checkpoint, &ck_bytes).unwrap();
        if let Some(l) = &log_text {
            std::fs::write(&f.log, l).unwrap();
        }
        let outcome = std::panic::catch_unwind(|| run(&args(&dir, &["--resume"])));
        let entry = kinds.entry(what).or_default();
        match outcome {
            Err(_) => failures.push(format!("case {k} ({what}): panicked")),
            Ok(Err(e)) => {
                errors += 1;
                entry.0 += 1;
                let msg = format!("{e:#}");
                let untouched = std::fs::read(&f.checkpoint).unwrap() == ck_bytes
                    && std::fs::read_to_string(&f.log).ok() == log_text
                    && !f.model.exists();
                if !untouched {
                    failures.push(format!(
                        "case {k} ({what}): failed ({msg}) but changed the files"
                    ));
                }
                if !(msg.contains(".ckpt.safetensors") || msg.contains(".metrics.jsonl")) {
                    failures.push(format!("case {k} ({what}): the error names no file: {msg}"));
                }
            }
            Ok(Ok(())) => {
                if tensors(&f.model) == want && log_without_time(&f.log) == want_log {
                    identical += 1;
                    entry.1 += 1;
                } else {
                    failures.push(format!(
                        "case {k} ({what}): resumed silently to a different model or log"
                    ));
                }
            }
        }
        std::fs::remove_dir_all(&dir).ok();
    }
    std::fs::remove_dir_all(&tmp).ok();
    println!("checkpoint corruption: {cases} cases, {errors} typed errors, {identical} identical resumes, {} failures", failures.len());
    for (what, (e, i)) in &kinds {
        println!("  {what}: {e} errors, {i} identical");
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
