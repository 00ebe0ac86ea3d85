//! The network: its architecture and candle definition, the packed inference kernel, and the
//! model file that carries both.

mod backward;
mod file;
mod gemm;
mod kernel;
mod mlp;

pub use backward::Backprop;
pub use file::{
    dims_bytes, field_digest, Integrity, Model, ModelMeta, Precision, CHECKSUM_KEY, ENCODING,
    FORMAT, LEGACY_FORMAT, MAX_FILE_BYTES, MAX_HEADER_BYTES, MAX_TENSORS, META_KEY, MULTIPLIERS,
};
pub use kernel::Kernel;
pub use mlp::{Architecture, BaseAngle, Mlp};
