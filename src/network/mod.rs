//! The network: its architecture and candle definition, the packed inference kernel, and the
//! model file that carries both.

mod backward;
mod digest;
mod file;
mod gemm;
mod kernel;
mod meta;
mod mlp;
mod precision;

pub use backward::Backprop;
pub use digest::{dims_bytes, field_digest, Integrity};
pub use file::{Model, CHECKSUM_KEY, MAX_FILE_BYTES, MAX_HEADER_BYTES, MAX_TENSORS, MULTIPLIERS};
pub use kernel::Kernel;
pub use meta::{ModelMeta, ENCODING, FORMAT, LEGACY_FORMAT, META_KEY};
pub use mlp::{Architecture, BaseAngle, Mlp};
pub use precision::Precision;
