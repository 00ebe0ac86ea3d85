//! Shared by the golden tests: the committed model files (embedded, so wasm reads the same
//! bytes), the fixture's format, the generator that makes it and the comparison that checks a
//! build against it.
// Each test binary uses a different part of this module.
#![allow(dead_code)]

/// Prints one line of a test's report: to stdout natively, to the console in wasm (shown by
/// wasm-bindgen-test-runner with `--nocapture`).
macro_rules! report {
    ($($t:tt)*) => {{
        #[cfg(target_arch = "wasm32")]
        wasm_bindgen_test::console_log!($($t)*);
        #[cfg(not(target_arch = "wasm32"))]
        println!($($t)*);
    }};
}

pub mod fixture;
pub mod models;
