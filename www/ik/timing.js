// The solve-time readout, measured truly: one solve takes ~10–70 µs, below what
// performance.now() resolves on a page that is not cross-origin isolated (0.1–1 ms steps), so
// a per-frame figure would be mostly timer noise. Instead a batch of the same solve is timed
// once the scene has rested.

const TIME_IDLE_MS = 250; // the solve time is measured once the scene has rested this long

/**
 * The time of one solve (µs), measured truly: the same solve repeated until at least `minMs` of
 * wall time has passed, so a coarse `performance.now()` (pages that are not cross-origin
 * isolated get 0.1–1 ms steps) still gives a per-solve figure within a few per cent.
 * With `previous` (the arm's pose) it times what the next frame runs, `solveDrag` from that
 * pose; without, `solve` (or `solveRefined`). `{ us, n, ms, near }`.
 */
export function timeSolves(solver, goal, obstacles, refined, previous = null, minMs = 8, maxN = 4000) {
  const [x, y] = goal;
  const call = previous
    ? () => solver.solveDrag(x, y, obstacles, previous, refined, false).free()
    : refined ? () => solver.solveRefined(x, y, obstacles).free() : () => solver.solve(x, y, obstacles).free();
  call();
  let n = 0;
  const t0 = performance.now();
  let ms = 0;
  while (ms < minMs && n < maxN) {
    for (let k = 0; k < 16; k++) call();
    n += 16;
    ms = performance.now() - t0;
  }
  return { us: (1000 * ms) / n, n, ms, near: !!previous };
}

/**
 * Times a batch of solves of the element's current scene (`el.primary.solver`, `el.scene`,
 * `el.refining`) once it has rested TIME_IDLE_MS, into `el.timed`, then redraws. The solve
 * timed is the one the next frame runs: from the arm's pose (`el.sol`) when frames carry it
 * over (`el.carriesPose()`), else from scratch.
 */
export function timeWhenRested(el) {
  clearTimeout(el.timer);
  el.timer = setTimeout(() => {
    el.timer = 0;
    if (!el.primary || !el.isConnected) return;
    const { scene } = el;
    try {
      const previous = el.carriesPose() ? el.sol.theta : null;
      el.timed = timeSolves(el.primary.solver, scene.goal, scene.obstacles(), el.refining, previous);
    } catch {
      el.timed = null;
    }
    el.schedule();
  }, TIME_IDLE_MS);
}
