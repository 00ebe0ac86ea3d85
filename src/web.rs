//! The wasm facade: the only module that names wasm-bindgen.
