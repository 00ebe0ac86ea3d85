// The scene the user edits: the goal, the movable obstacles, which one is selected, and how
// pointers and keys change them. Pure (no DOM, no wasm): positions in metres, hit tolerances in
// metres (the element converts pixels with the viewport).
import { DEFAULT_DYNAMIC, DEFAULT_GOAL, MAX_R, MIN_R, VIEW } from './names.js';

const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));
const inView = (v) => clamp(v, -VIEW, VIEW);
const RADIUS_STEP = 0.02; // + / − (m)
const KEY_STEP = 0.02; // arrow keys (m); Shift: KEY_STEP_FAST
const KEY_STEP_FAST = 0.1;
/** Share of the hit tolerance within which an obstacle's rim resizes instead of moving it. */
const RIM_SHARE = 0.7;

export class Scene {
  constructor() {
    this.goal = [...DEFAULT_GOAL];
    this.dynamic = DEFAULT_DYNAMIC.map((o) => [...o]);
    this.selected = 0; // 0 = goal, k = dynamic obstacle k-1
    this.maxDynamic = DEFAULT_DYNAMIC.length;
    this.drag = null;
    this.explicitObstacles = false;
  }

  /** The dynamic obstacles as `x, y, r` triples for the solver. */
  obstacles() {
    return new Float32Array(this.dynamic.flat());
  }

  /** The selected obstacle, or undefined when the goal is selected. */
  get selectedObstacle() {
    return this.selected > 0 ? this.dynamic[this.selected - 1] : undefined;
  }

  /** Places the goal and obstacles given by attributes (already parsed; null = keep). */
  place(goal, obstacles) {
    if (goal) this.goal = [inView(goal[0]), inView(goal[1])];
    if (obstacles) {
      this.dynamic = obstacles.map((o) => [...o]);
      this.explicitObstacles = true;
    }
    this.selected = Math.min(this.selected, this.dynamic.length);
  }

  /** A new task takes `max` dynamic obstacles: keep placed ones that fit, else the defaults. */
  resetFor(max) {
    this.maxDynamic = max;
    if (max === 0) this.dynamic = [];
    else if (this.explicitObstacles && this.dynamic.length <= max) this.explicitObstacles = false;
    else if (this.dynamic.length === 0 || this.dynamic.length > max) this.dynamic = DEFAULT_DYNAMIC.slice(0, max).map((o) => [...o]);
    this.selected = Math.min(this.selected, this.dynamic.length);
  }

  /** What is under world point `w` within `tol` metres: `{ handle, mode: 'move' | 'radius' }` or null. */
  hit(w, tol) {
    if (Math.hypot(w[0] - this.goal[0], w[1] - this.goal[1]) < tol) return { handle: 0, mode: 'move' };
    for (let k = this.dynamic.length - 1; k >= 0; k--) {
      const [x, y, r] = this.dynamic[k];
      const d = Math.hypot(w[0] - x, w[1] - y);
      if (Math.abs(d - r) < tol * RIM_SHARE) return { handle: k + 1, mode: 'radius' };
      if (d < r) return { handle: k + 1, mode: 'move' };
    }
    return null;
  }

  /** Starts a drag at `w`; a press on empty space moves the goal there. Returns whether obstacles moved. */
  press(w, tol, id) {
    let h = this.hit(w, tol);
    if (!h) {
      this.goal = [inView(w[0]), inView(w[1])];
      h = { handle: 0, mode: 'move' };
    }
    const pos = h.handle === 0 ? this.goal : this.dynamic[h.handle - 1];
    this.selected = h.handle;
    this.drag = { ...h, id, dx: pos[0] - w[0], dy: pos[1] - w[1] };
    return h.handle > 0;
  }

  /**
   * Moves the dragged handle to `w` for pointer `id`: `'goal'`, `'obstacles'` (what moved) or
   * null when that pointer drags nothing.
   */
  dragTo(w, id) {
    const d = this.drag;
    if (!d || d.id !== id) return null;
    if (d.handle === 0) {
      this.goal = [inView(w[0] + d.dx), inView(w[1] + d.dy)];
      return 'goal';
    }
    const o = this.dynamic[d.handle - 1];
    if (d.mode === 'radius') o[2] = clamp(Math.hypot(w[0] - o[0], w[1] - o[1]), MIN_R, MAX_R);
    else {
      o[0] = inView(w[0] + d.dx);
      o[1] = inView(w[1] + d.dy);
    }
    return 'obstacles';
  }

  release(id) {
    if (this.drag?.id === id) this.drag = null;
  }

  /** Adds an obstacle at the default slot farthest from those placed. Returns whether it did. */
  add() {
    if (this.dynamic.length >= this.maxDynamic) return false;
    const gap = (d) => Math.min(...this.dynamic.map((o) => Math.hypot(o[0] - d[0], o[1] - d[1])), Infinity);
    const free = DEFAULT_DYNAMIC.map((d) => ({ d, gap: gap(d) })).sort((a, b) => b.gap - a.gap)[0].d;
    this.dynamic.push([...free]);
    this.selected = this.dynamic.length;
    return true;
  }

  /** Removes the selected obstacle. Returns whether it did. */
  removeSelected() {
    if (this.selected < 1 || this.selected > this.dynamic.length) return false;
    this.dynamic.splice(this.selected - 1, 1);
    this.selected = Math.min(this.selected, this.dynamic.length);
    return true;
  }

  /** Sets the selected obstacle's radius (m). Returns whether it did. */
  setRadius(r) {
    const o = this.selectedObstacle;
    if (!o || !Number.isFinite(r)) return false;
    o[2] = clamp(r, MIN_R, MAX_R);
    return true;
  }

  /**
   * Applies a key (`{ key, shiftKey }`): `null` if the scene does not use it, else what changed:
   * `'selection'`, `'goal'` or `'obstacles'`. Tab past either end is not used (focus leaves).
   */
  key({ key, shiftKey = false }) {
    if (key === 'Tab') {
      const next = this.selected + (shiftKey ? -1 : 1);
      if (next < 0 || next > this.dynamic.length) return null;
      this.selected = next;
      return 'selection';
    }
    const step = shiftKey ? KEY_STEP_FAST : KEY_STEP;
    const move = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] }[key];
    const o = this.selected === 0 ? this.goal : this.selectedObstacle;
    if (move && o) {
      o[0] = inView(o[0] + move[0]);
      o[1] = inView(o[1] + move[1]);
      return this.selected > 0 ? 'obstacles' : 'goal';
    }
    if ((key === '+' || key === '=') && this.selected > 0) return this.setRadius(o[2] + RADIUS_STEP) ? 'obstacles' : null;
    if ((key === '-' || key === '_') && this.selected > 0) return this.setRadius(o[2] - RADIUS_STEP) ? 'obstacles' : null;
    if (key === 'Delete' || key === 'Backspace') return this.removeSelected() ? 'obstacles' : 'selection';
    if (key === 'a' || key === 'A' || key === 'Insert') return this.add() ? 'obstacles' : 'selection';
    return null;
  }
}
