//! How the project measures itself, written once for the native and the wasm runs: the ways
//! of solving that `trainer compare` sets side by side ([`Method`]) and the protocol that
//! times them ([`timed_turns`]). `trainer compare` runs it natively, tests/wasm_compare.rs
//! inside wasm; neither keeps a copy.

mod method;
mod turns;

pub use method::Method;
pub use turns::{timed_turns, warm_up, Timing, ROUNDS, TURN};
