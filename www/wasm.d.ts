// The types of wasm.js: the crate's wasm API as wasm-bindgen declares it (pkg/ldl_ik.d.ts),
// and the initialiser that loads the module the way the element does.
export * from './pkg/ldl_ik.js';

/** Initialises the wasm module once (from `wasmUrl`, else the copy next to this file); resolves to the API. */
export default function initWasm(wasmUrl?: string): Promise<typeof import('./pkg/ldl_ik.js')>;
