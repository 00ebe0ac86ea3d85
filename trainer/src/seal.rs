//! `trainer seal`: re-writes `ldl-ik/1` model files as `ldl-ik/2` with their checksum, leaving
//! every tensor's bytes as they are (how the committed models got theirs).

use std::path::PathBuf;

use anyhow::{ensure, Context, Result};
use ldl_ik::{Integrity, Model};
use safetensors::SafeTensors;

use crate::atomic::write_atomic;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model files to seal in place.
    #[arg(required = true)]
    pub models: Vec<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    for path in &args.models {
        let old = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
        let new = Model::sealed(&old).with_context(|| format!("sealing {}", path.display()))?;
        same_tensors(&old, &new).with_context(|| format!("checking {}", path.display()))?;
        let model = Model::from_bytes(&new, None)?;
        ensure!(
            model.integrity() == Integrity::Verified,
            "{} does not verify",
            path.display()
        );
        write_atomic(path, &new).with_context(|| format!("writing {}", path.display()))?;
        eprintln!(
            "{}: sealed ({} → {} bytes)",
            path.display(),
            old.len(),
            new.len()
        );
    }
    Ok(())
}

/// Every tensor of `old` is in `new` with the same dtype, shape and bytes, and no other.
fn same_tensors(old: &[u8], new: &[u8]) -> Result<()> {
    let (a, b) = (
        SafeTensors::deserialize(old)?,
        SafeTensors::deserialize(new)?,
    );
    ensure!(a.len() == b.len(), "tensor count changed");
    for (name, view) in a.tensors() {
        let other = b.tensor(&name)?;
        ensure!(
            view.dtype() == other.dtype()
                && view.shape() == other.shape()
                && view.data() == other.data(),
            "tensor {name} changed"
        );
    }
    Ok(())
}
