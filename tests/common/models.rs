//! The committed model files, embedded with `include_bytes!` (wasm has no filesystem).
//!
//! The paper's checkpoints are never embedded: only the models trained here, which the page
//! ships. Adding a model file means adding it below and regenerating the fixture; a native test
//! fails while a committed model is missing from this list.

use sha2::{Digest, Sha256};

/// A model file: its path from the repository root and its bytes.
#[derive(Clone, Copy, Debug)]
pub struct ModelFile<'a> {
    /// Path from the repository root, e.g. `www/models/ours/p.safetensors`.
    pub path: &'a str,
    /// The file's bytes.
    pub bytes: &'a [u8],
}

impl ModelFile<'_> {
    /// SHA-256 of the bytes, lowercase hex (what `sha256sum` prints).
    pub fn sha256(&self) -> String {
        sha256_hex(self.bytes)
    }
}

/// SHA-256 of `bytes`, lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Directories (from the repository root) whose `*.safetensors` files must all be listed here.
pub const MODEL_DIRS: [&str; 3] = [
    "www/models/ours",
    "www/models/compact",
    "www/models/paper-recipe",
];

macro_rules! embed {
    ($root:literal; $($set:literal / $task:literal),* $(,)?) => {
        &[$(ModelFile {
            path: concat!($root, "/", $set, "/", $task, ".safetensors"),
            bytes: include_bytes!(concat!(
                env!("CARGO_MANIFEST_DIR"), "/", $root, "/", $set, "/", $task, ".safetensors"
            )),
        }),*]
    };
}

/// Every committed model, in fixture order.
pub const MODELS: &[ModelFile<'static>] = embed![
    "www/models";
    "ours" / "p",
    "ours" / "p-jl",
    "ours" / "p-jl-1s",
    "ours" / "p-jl-4s",
    "ours" / "p-jl-4d",
    "compact" / "p",
    "compact" / "p-jl",
    "compact" / "p-jl-1s",
    "compact" / "p-jl-4s",
    "compact" / "p-jl-4d",
    "paper-recipe" / "p",
    "paper-recipe" / "p-jl",
    "paper-recipe" / "p-jl-1s",
    "paper-recipe" / "p-jl-4s",
    "paper-recipe" / "p-jl-4d",
    "ours" / "p-jl-1s-arm",
    "ours" / "p-jl-4s-arm",
    "ours" / "p-jl-4d-arm",
    "ours" / "p-jl-shelf-arm",
    "compact" / "p-jl-1s-arm",
    "compact" / "p-jl-4s-arm",
    "compact" / "p-jl-4d-arm",
    "compact" / "p-jl-shelf-arm",
];
