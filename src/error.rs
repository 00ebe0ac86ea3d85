//! The one error type of the core.

/// Everything that can go wrong in the core, each variant saying what was expected and what came.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A value that must be finite was NaN or infinite.
    #[error("{what} must be finite, found {value}")]
    NonFinite { what: &'static str, value: f32 },

    /// A value was outside the range it must lie in.
    #[error("{what} must lie in {min}..={max}, found {value}")]
    OutOfRange {
        what: &'static str,
        min: f32,
        max: f32,
        value: f32,
    },

    /// A value that must be positive was zero or negative.
    #[error("{what} must be positive, found {value}")]
    NotPositive { what: &'static str, value: f32 },

    /// More obstacles than the 20-value encoding has slots for.
    #[error("at most {max} obstacles fit the encoding, found {found}")]
    TooManyObstacles { max: usize, found: usize },

    /// A flat buffer whose length is not what its layout requires.
    #[error("{what}: expected a length that is {expected}, found {found}")]
    BadLength {
        what: &'static str,
        expected: String,
        found: usize,
    },

    /// A task name that is not one of ours.
    #[error("unknown task {found:?}; expected one of {expected}")]
    UnknownTask { found: String, expected: String },

    /// A collision model name that is neither `joints` nor `arm`.
    #[error("unknown collision model {found:?}; expected \"joints\" or \"arm\"")]
    UnknownCollisionModel { found: String },

    /// A model file without our metadata, and no task named to interpret it.
    #[error(
        "model file has no ldl-ik metadata and names no task; name the task (e.g. --task p-jl)"
    )]
    TaskRequired,

    /// A model file whose bytes are not a valid safetensors container.
    #[error("model file is not valid safetensors: {reason}")]
    MalformedFile { reason: String },

    /// A tensor the architecture needs is absent from the model file.
    #[error("model file lacks tensor {tensor:?}")]
    MissingTensor { tensor: String },

    /// A tensor of the wrong shape.
    #[error("tensor {tensor:?}: expected shape {expected:?}, found {found:?}")]
    ShapeMismatch {
        tensor: String,
        expected: Vec<usize>,
        found: Vec<usize>,
    },

    /// A tensor of the wrong element type.
    #[error("tensor {tensor:?}: expected dtype F32 or F16, found {found}")]
    DtypeMismatch { tensor: String, found: String },

    /// A weight that is NaN or infinite.
    #[error("tensor {tensor:?} holds a non-finite value at index {index}")]
    NonFiniteWeight { tensor: String, index: usize },

    /// A tensor that no layer of the architecture names (a renamed or extra tensor).
    #[error(
        "model file has unexpected tensor {tensor:?} (expected fc1..fcN, out and multipliers only)"
    )]
    UnexpectedTensor { tensor: String },

    /// An input beyond a documented cap, refused before it is read or allocated.
    #[error("{what}: at most {limit} allowed, found {found}")]
    TooLarge {
        what: &'static str,
        limit: usize,
        found: usize,
    },

    /// A model file whose content does not hash to the checksum its metadata records.
    #[error(
        "model file checksum mismatch: its metadata records sha256 {expected}, its content hashes \
         to {found} (the file is corrupted or was edited)"
    )]
    ChecksumMismatch { expected: String, found: String },

    /// A network output (an angle) that is NaN or infinite: never returned as an answer.
    #[error("the model produced a non-finite angle ({value}) at output {index}")]
    NonFiniteOutput { index: usize, value: f32 },

    /// A chain (links and joint limits) that no arm has: see [`Chain`](crate::geometry::Chain).
    #[error("bad chain: {reason}")]
    BadChain { reason: String },

    /// Metadata that does not parse or contradicts the tensors.
    #[error("bad model metadata: {reason}")]
    BadMetadata { reason: String },

    /// A training setting that does not make a run (or an unknown one).
    #[error("training setting {setting}: expected {expected}, found {found}")]
    BadSetting {
        setting: &'static str,
        expected: &'static str,
        found: String,
    },

    /// Training produced a non-finite loss.
    #[error("training diverged: the loss became {loss} at step {step}")]
    Diverged { step: usize, loss: f64 },

    /// A robot description (URDF) that cannot be read as a chain: `element` names the part at
    /// fault (`joint "panda_joint4"`, `link "panda_hand" collision 2`, ...), `reason` says why.
    #[error("URDF {element}: {reason}")]
    Urdf { element: String, reason: String },

    /// An error from candle.
    #[error(transparent)]
    Candle(#[from] candle_core::Error),
}

/// Result with the core's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that `value` is finite.
pub(crate) fn finite(what: &'static str, value: f32) -> Result<f32> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { what, value })
    }
}
