//! A model file's checksum: SHA-256 over its metadata and tensors, each field length-prefixed,
//! and whether a loaded file was checked against it ([`Integrity`]).

use safetensors::tensor::Dtype;
use sha2::{Digest, Sha256};

/// Whether a loaded file's content was checked against a recorded checksum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Integrity {
    /// The file records a SHA-256 under [`super::CHECKSUM_KEY`] and its content matches it.
    Verified,
    /// The file records none (the paper's checkpoints, `ldl-ik/1` files): its structure and
    /// values were checked, but a changed weight would go unnoticed.
    Unchecked,
}

impl Integrity {
    /// `verified` or `unchecked`.
    pub fn name(self) -> &'static str {
        match self {
            Integrity::Verified => "verified",
            Integrity::Unchecked => "unchecked",
        }
    }
}

pub(super) fn digest_entries<'a>(
    views: &'a [(String, safetensors::tensor::TensorView<'a>)],
) -> Vec<(&'a str, Dtype, &'a [usize], &'a [u8])> {
    views
        .iter()
        .map(|(n, v)| (n.as_str(), v.dtype(), v.shape(), v.data()))
        .collect()
}

/// The checksum of a model file: [`field_digest`] over our metadata text and every tensor in
/// name order (name, dtype, dimensions, bytes).
pub(super) fn content_digest(
    meta: Option<&str>,
    mut tensors: Vec<(&str, Dtype, &[usize], &[u8])>,
) -> String {
    tensors.sort_by(|a, b| a.0.cmp(b.0));
    let dtypes: Vec<String> = tensors.iter().map(|t| format!("{:?}", t.1)).collect();
    let dims: Vec<Vec<u8>> = tensors.iter().map(|t| dims_bytes(t.2)).collect();
    let mut fields: Vec<&[u8]> = vec![b"ldl-ik content v1", meta.unwrap_or("").as_bytes()];
    for (k, (name, _, _, data)) in tensors.iter().enumerate() {
        fields.extend([name.as_bytes(), dtypes[k].as_bytes(), &dims[k], data]);
    }
    field_digest(&fields)
}

/// A shape as the bytes a digest covers: each dimension as a little-endian u64.
pub fn dims_bytes(shape: &[usize]) -> Vec<u8> {
    shape
        .iter()
        .flat_map(|&d| (d as u64).to_le_bytes())
        .collect()
}

/// SHA-256 (lower-case hex) over `fields`, each prefixed by its length, so no two field lists
/// share a digest by concatenation. Model files and the trainer's checkpoints use it.
pub fn field_digest(fields: &[&[u8]]) -> String {
    let mut h = Sha256::new();
    for f in fields {
        h.update((f.len() as u64).to_le_bytes());
        h.update(f);
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}
