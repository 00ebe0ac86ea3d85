// The heat-map client: sends the model and the obstacles to the worker (../heatmap-worker.js),
// which solves a grid of goals in one wasm batch, and turns its answer into an image. Grids are
// throttled so the worker leaves the page's frames their share of a small machine's cores.
export const HEAT_SIDE = 48; // cells per axis
const HEAT_GAP_MS = 50; // least idle time of the worker between two grids
const STOPS = [[43, 122, 142], [108, 197, 106], [253, 231, 37]]; // viridis-like ramp, 1 mm → 10 cm
const VIOLATED = [220, 38, 38, 95];

/**
 * The colour of one cell: `[r, g, b, a]` from its error (m) on a log ramp from 1 mm to 10 cm,
 * red where the answer breaks a constraint, null where the goal is out of reach (left blank).
 */
export function heatColour(error, violated, reachable) {
  if (!reachable) return null;
  if (violated) return VIOLATED;
  const t = Math.min(1, Math.max(0, Math.log10(Math.max(error, 1e-4) / 0.001) / 2));
  const k = t < 0.5 ? 0 : 1;
  const u = t < 0.5 ? t * 2 : (t - 0.5) * 2;
  const rgb = STOPS[k].map((c, n) => Math.round(c + (STOPS[k + 1][n] - c) * u));
  return [...rgb, Math.round(70 + 110 * t)];
}

/** RGBA pixels of a grid (row 0 of the grid is its bottom, row 0 of an image its top). */
export function heatPixels({ nx, ny, errors, violated, reachable }) {
  const data = new Uint8ClampedArray(4 * nx * ny);
  for (let j = 0; j < ny; j++) {
    for (let i = 0; i < nx; i++) {
      const src = j * nx + i;
      const c = heatColour(errors[src], violated[src], reachable[src]);
      if (c) data.set(c, 4 * ((ny - 1 - j) * nx + i));
    }
  }
  return data;
}

/**
 * Where grids are computed. A worker must be same-origin with the page, so when this file is
 * served from another origin (a CDN) it cannot start one from its URL, and a blob: worker needs
 * `worker-src blob:`, which a strict CSP does not grant: there the grid is solved on the main
 * thread instead, a band of rows per task, so frames keep their turn.
 */
export function heatMode(workerUrl, pageOrigin) {
  return new URL(workerUrl).origin === pageOrigin ? 'worker' : 'main';
}

const BAND_ROWS = 6; // main-thread mode: rows solved per task

export class HeatMap {
  /** `onImage(canvas, count)` after each grid; `onError(text)` when the worker fails. */
  constructor(view, onImage, onError) {
    this.view = view;
    this.onImage = onImage;
    this.onError = onError;
    this.worker = null;
    this.local = null; // main-thread mode: the page's solver
    this.mode = null;
    this.key = null;
    this.busy = false;
    this.pending = false;
    this.timer = 0;
    this.version = 0;
    this.count = 0;
    this.doneAt = -Infinity;
    this.obstacles = () => new Float32Array();
  }

  /**
   * Loads a model (once per key): `bytes` go to the worker, which starts from the page's compiled
   * wasm `module` (so it fetches nothing); in main-thread mode `solver` (the page's) is used.
   * `obstacles()` gives the current triples.
   */
  setModel({ key, task, bytes, solver, module }, obstacles) {
    this.obstacles = obstacles;
    const url = new URL('../heatmap-worker.js', import.meta.url).href;
    this.mode ??= heatMode(url, globalThis.location?.origin);
    if (this.mode === 'worker' && !this.worker) {
      try {
        this.worker = new Worker(url, { type: 'module' });
      } catch {
        this.mode = 'main'; // e.g. a sandboxed page: same-origin by URL, but no workers
      }
      if (this.worker) {
        this.worker.onmessage = (e) => this.message(e.data);
        this.worker.onerror = (e) => this.onError(`heat-map worker failed: ${e.message}`);
        this.worker.postMessage({ type: 'wasm', module });
      }
    }
    if (this.key !== key) {
      this.key = key;
      this.busy = false;
      if (this.worker) this.worker.postMessage({ type: 'model', key, task, bytes: bytes.slice().buffer });
      else this.local = solver;
    }
    this.request();
  }

  /** Asks for a grid with the current obstacles, now or once the worker is free. */
  request() {
    if ((!this.worker && !this.local) || this.key === null) return;
    if (this.busy || this.timer) {
      this.pending = true;
      return;
    }
    const wait = HEAT_GAP_MS - (performance.now() - this.doneAt);
    if (wait > 0) {
      this.timer = setTimeout(() => {
        this.timer = 0;
        this.request();
      }, wait);
      return;
    }
    this.busy = true;
    this.pending = false;
    const v = this.view;
    const msg = {
      type: 'grid',
      key: this.key,
      version: ++this.version,
      obstacles: this.obstacles(),
      bounds: [-v, v, -v, v],
      nx: HEAT_SIDE,
      ny: HEAT_SIDE,
    };
    if (this.worker) this.worker.postMessage(msg);
    else this.solveLocally(msg);
  }

  /** Main-thread mode: the same grid as the worker's, one band of rows per task. */
  solveLocally({ key, version, obstacles, bounds, nx, ny }) {
    const n = nx * ny;
    const out = { type: 'grid', key, version, nx, ny, errors: new Float32Array(n), violated: new Uint8Array(n), reachable: new Uint8Array(n), ms: 0 };
    const dy = (bounds[3] - bounds[2]) / ny;
    const band = (j0) => {
      if (this.key !== key) return;
      const rows = Math.min(BAND_ROWS, ny - j0);
      const t0 = performance.now();
      try {
        const g = this.local.solveGrid(obstacles, bounds[0], bounds[1], bounds[2] + j0 * dy, bounds[2] + (j0 + rows) * dy, nx, rows);
        out.errors.set(g.errors, j0 * nx);
        out.violated.set(g.violated, j0 * nx);
        out.reachable.set(g.reachable, j0 * nx);
        g.free();
      } catch (err) {
        this.message({ type: 'error', key, version, message: String(err?.message ?? err) });
        return;
      }
      out.ms += performance.now() - t0;
      if (j0 + rows < ny) setTimeout(() => band(j0 + rows), 0);
      else this.message(out);
    };
    band(0);
  }

  message(msg) {
    if (msg.key !== this.key) return;
    this.busy = false;
    if (msg.type === 'error') {
      this.onError(`heat map: ${msg.message}`);
      return;
    }
    this.doneAt = performance.now();
    const canvas = new OffscreenCanvas(msg.nx, msg.ny);
    canvas.getContext('2d').putImageData(new ImageData(heatPixels(msg), msg.nx, msg.ny), 0, 0);
    this.count += 1;
    this.ms = msg.ms;
    if (this.pending) this.request();
    this.onImage(canvas, this.count);
  }

  stop() {
    this.worker?.terminate();
    clearTimeout(this.timer);
    Object.assign(this, { worker: null, local: null, key: null, busy: false, pending: false, timer: 0 });
  }
}
