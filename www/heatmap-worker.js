// The heat map's worker: batched inference over a grid of goals, off the main thread, so the
// page keeps drawing at full rate while a grid is computed. Its client is ik/heatmap.js, whose
// first message is the page's compiled wasm module, so the worker fetches nothing itself.
import init, { Solver } from './pkg/ldl_ik.js';

let started;
const ready = new Promise((resolve) => (started = resolve));
let solver = null;
let modelKey = null;

self.onmessage = async (event) => {
  const msg = event.data;
  try {
    if (msg.type === 'wasm') {
      await init({ module_or_path: msg.module });
      started();
      return;
    }
    await ready;
    if (msg.type === 'model') {
      solver?.free();
      solver = null;
      modelKey = null;
      solver = Solver.fromBytes(new Uint8Array(msg.bytes), msg.task);
      modelKey = msg.key;
    } else if (msg.type === 'grid') {
      if (!solver || msg.key !== modelKey) return; // a newer model is on its way
      const { nx, ny, bounds } = msg;
      const t0 = performance.now();
      const grid = solver.solveGrid(msg.obstacles, bounds[0], bounds[1], bounds[2], bounds[3], nx, ny);
      const errors = grid.errors;
      const violated = grid.violated;
      const reachable = grid.reachable;
      grid.free();
      const ms = performance.now() - t0;
      self.postMessage(
        { type: 'grid', key: msg.key, version: msg.version, nx, ny, errors, violated, reachable, ms },
        [errors.buffer, violated.buffer, reachable.buffer],
      );
    }
  } catch (err) {
    self.postMessage({ type: 'error', key: msg.key, version: msg.version, message: String(err?.message ?? err) });
  }
};
