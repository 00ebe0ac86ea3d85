// The crate's wasm API (Solver, Solution, …) for a page or a Node script that wants the solver
// without the element: `await initWasm()` once, then use the classes. It loads the wasm module
// the way the element does (ik/models.js): in dist/ from the packed twin pkg/ldl_ik_bg.wasm.js,
// so no fetch and no bundler setting is needed; in www/ from pkg/ldl_ik_bg.wasm; or from
// `wasmUrl`. One instance per page, shared with every <ik-demo>.
//
//   import initWasm, { Solver } from 'ldl-ik/wasm';   // dist/wasm.js
//   await initWasm();
//   const solver = Solver.fromBytes(modelFileBytes);  // e.g. the bytes of models/ours/p-jl.safetensors
//   const s = solver.solve(1.2, 0.8, new Float32Array()); // goal x, y (m); obstacles x, y, r, …
//   console.log(s.theta, s.error); s.free();
import { ensureWasm } from './ik/models.js';

export * from './pkg/ldl_ik.js';

/** Initialises the wasm module once (from `wasmUrl`, else the copy next to this file); resolves to the API. */
export default async function initWasm(wasmUrl) {
  return (await ensureWasm(wasmUrl)).glue;
}
