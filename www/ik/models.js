// Model loading: one wasm instance per page, one fetch and parse per model file, shared by every
// <ik-demo> on the page. Where a file lives is decided by params.js (modelUrl), never here.
import init, { Solver } from '../pkg/ldl_ik.js';

let wasm = null;
const cache = new Map(); // url -> Promise<{ solver, bytes }>

/** The wasm module, initialised once (its URL is relative to the glue, pkg/ldl_ik.js). */
export const ensureWasm = () => (wasm ??= init());

/** The solver for the model file at `url` (a paper checkpoint needs `task`). A failure is not cached. */
export function loadModel(url, task) {
  if (!cache.has(url)) {
    const p = (async () => {
      await ensureWasm();
      const res = await fetch(url);
      if (!res.ok) throw new Error(`could not load ${url} (HTTP ${res.status})`);
      const bytes = new Uint8Array(await res.arrayBuffer());
      return { solver: Solver.fromBytes(bytes, task), bytes };
    })();
    p.catch(() => cache.delete(url));
    cache.set(url, p);
  }
  return cache.get(url);
}

/** One solve as plain values (`us`: its wall time in µs); the wasm Solution is freed at once. */
export function solveWith(solver, goal, obstacles, refined) {
  const t0 = performance.now();
  const s = refined ? solver.solveRefined(goal[0], goal[1], obstacles) : solver.solve(goal[0], goal[1], obstacles);
  const us = (performance.now() - t0) * 1000;
  const out = {
    theta: s.theta,
    points: s.points,
    error: s.error,
    jointLimit: s.jointLimit,
    collision: s.collision,
    obstacleHits: s.obstacleHits,
    feasible: s.feasible,
    head: s.head,
    start: s.start,
    us,
  };
  s.free();
  return out;
}

/**
 * One frame's solutions: `sol` (refined when `refining`), `netSol` (the network alone, when
 * refining) and `ghostSol` (the compared model's network, if any). `sol.head` is the network's
 * hypothesis, `sol.start` (refined only) the refinement's start in the core's words.
 */
export function solveFrame(solver, ghost, goal, obstacles, refining) {
  const sol = solveWith(solver, goal, obstacles, refining);
  const netSol = refining ? solveWith(solver, goal, obstacles, false) : null;
  const ghostSol = ghost ? solveWith(ghost, goal, obstacles, false) : null;
  return { sol, netSol, ghostSol };
}
