//! How a model file stores its values ([`Precision`]: F32 or F16) and the views that write them.

use safetensors::tensor::{Dtype, View};

/// How a model file stores its values: F32 (the trained models) or F16 (the replay's weight
/// snapshots, half the size; loaded back as f32).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// IEEE single precision, little-endian.
    F32,
    /// IEEE half precision, little-endian.
    F16,
}

impl Precision {
    pub(super) fn of(dtype: Dtype) -> Option<Self> {
        match dtype {
            Dtype::F32 => Some(Self::F32),
            Dtype::F16 => Some(Self::F16),
            _ => None,
        }
    }

    pub(super) fn dtype(self) -> Dtype {
        match self {
            Self::F32 => Dtype::F32,
            Self::F16 => Dtype::F16,
        }
    }

    /// The values of little-endian `bytes` (a trailing partial value is ignored; safetensors
    /// has checked the length against the shape).
    pub(super) fn decode(self, bytes: &[u8]) -> Vec<f32> {
        match self {
            Self::F32 => bytes
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect(),
            Self::F16 => bytes
                .chunks_exact(2)
                .map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32())
                .collect(),
        }
    }

    pub(super) fn encode(self, values: &[f32]) -> Vec<u8> {
        match self {
            Self::F32 => values.iter().flat_map(|v| v.to_le_bytes()).collect(),
            Self::F16 => values
                .iter()
                .flat_map(|v| half::f16::from_f32(*v).to_le_bytes())
                .collect(),
        }
    }
}

/// A little-endian tensor for `safetensors::serialize`.
pub(super) struct EncodedView {
    pub(super) precision: Precision,
    shape: Vec<usize>,
    pub(super) bytes: Vec<u8>,
}

impl EncodedView {
    pub(super) fn new(precision: Precision, shape: Vec<usize>, values: &[f32]) -> Self {
        Self {
            precision,
            shape,
            bytes: precision.encode(values),
        }
    }
}

impl View for EncodedView {
    fn dtype(&self) -> Dtype {
        self.precision.dtype()
    }
    fn shape(&self) -> &[usize] {
        &self.shape
    }
    fn data(&self) -> std::borrow::Cow<'_, [u8]> {
        std::borrow::Cow::Borrowed(&self.bytes)
    }
    fn data_len(&self) -> usize {
        self.bytes.len()
    }
}
