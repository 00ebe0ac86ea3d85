// <ik-paths>: lesson 8's comparison. The page's circle path (ik/path.js) solved twice by the core
// (wasm) with our model of task p-jl: goal by goal (`solver.solveEach`: each waypoint's own best
// answer) and as one path (`solver.solvePath`). A slider walks the waypoints: both arms drawn at
// the waypoint (goal by goal faint, the path solid; points from `solver.pose`), each run's joint
// angles plotted along the path with its jumps marked (ik/plot.js), and each run's jump count,
// the core's (`Path.jumps`, changes above `Path.jumpRad`). This module only draws and reads out.
import { shapeWaypoints } from '../ldl-ik/ik/path.js';
import { drawPlot } from '../ldl-ik/ik/plot.js';
import { drawArms, loadFigure, make } from './canvas.js';

const MODEL = new URL('../ldl-ik/models/ours/p-jl.safetensors', import.meta.url).href;
const NONE = new Float32Array();
const RUNS = [
  { key: 'each', label: 'Goal by goal', solve: (s, g) => s.solveEach(g, NONE, false) },
  { key: 'path', label: 'As one path', solve: (s, g) => s.solvePath(g, NONE, false) },
];
const PLOT = { width: 320, height: 120 };

class IkPaths extends (globalThis.HTMLElement ?? class {}) {
  connectedCallback() {
    if (this.solver !== undefined) return;
    this.solver = null;
    this.goals = shapeWaypoints('circle');
    this.canvas = make('canvas', { width: 600, height: 600 });
    this.canvas.setAttribute('role', 'img');
    Object.assign(this.canvas.style, { width: '100%', maxWidth: '420px', aspectRatio: '1 / 1', display: 'block' });
    this.slider = make('input', { type: 'range', min: '0', max: String(this.goals.length / 2 - 1), step: '1', value: '0', name: 'waypoint' });
    this.slider.setAttribute('aria-label', 'Waypoint along the circle');
    Object.assign(this.slider.style, { flex: '1', minHeight: '44px', margin: '0 0.5em' });
    this.slider.addEventListener('input', () => this.draw());
    const label = make('label', {}, 'Waypoint', this.slider);
    Object.assign(label.style, { display: 'flex', alignItems: 'center', maxWidth: '420px' });
    this.plots = RUNS.map((r) => {
      const c = make('canvas', { width: PLOT.width * 2, height: PLOT.height * 2 });
      c.setAttribute('aria-hidden', 'true'); // the counts are the text below
      Object.assign(c.style, { width: `${PLOT.width}px`, maxWidth: '100%', height: `${PLOT.height}px`, display: 'block' });
      const caption = make('figcaption');
      const figure = make('figure', {}, caption, c);
      figure.style.margin = '0.5em 0';
      return { ...r, canvas: c, caption, figure };
    });
    this.text = make('p');
    this.text.setAttribute('aria-live', 'polite');
    const row = make('div', {}, ...this.plots.map((p) => p.figure));
    Object.assign(row.style, { display: 'flex', flexWrap: 'wrap', gap: '0 1em' });
    this.append(this.canvas, make('div', {}, label), row, this.text);
    loadFigure(this, MODEL);
  }

  /** Both runs, solved once by the core. */
  solved() {
    if (this.runs) return this.runs;
    const goals = new Float32Array(this.goals);
    this.runs = RUNS.map((r) => {
      const p = r.solve(this.solver, goals);
      const run = { ...r, theta: p.theta, change: p.change, unavoidable: p.unavoidable, jumps: p.jumps, jumpRad: p.jumpRad, violated: p.violated.reduce((a, b) => a + b, 0), worst: Math.max(...p.errors) };
      p.free();
      return run;
    });
    return this.runs;
  }

  draw() {
    if (!this.solver) return;
    const runs = this.solved();
    const t = Number(this.slider.value);
    const n = this.goals.length / 2;
    const goal = [this.goals[2 * t], this.goals[2 * t + 1]];
    const arms = runs.map((r) => {
      const s = this.solver.pose(goal[0], goal[1], NONE, r.theta.subarray(3 * t, 3 * t + 3));
      const points = [0, 0, ...s.points];
      s.free();
      return { points, faint: r.key === 'each' };
    });
    drawArms(this.canvas, this.solver.reach, [arms[1], arms[0]], goal);
    this.plots.forEach((p, k) => {
      const r = runs[k];
      p.caption.textContent = `${r.label}: joint angles, ${r.jumps} jump${r.jumps === 1 ? '' : 's'}`;
      drawPlot(p.canvas.getContext('2d'), PLOT.width, PLOT.height, 2, r, t, r.jumpRad);
    });
    const jumpsHere = runs.map((r) => r.change[t] > r.jumpRad);
    this.text.textContent = `Waypoint ${t + 1} of ${n}. Goal by goal (faint arm): ${runs[0].jumps} jumps of more than ${runs[0].jumpRad} rad between neighbouring waypoints${jumpsHere[0] ? ', one of them onto this waypoint' : ''}. As one path (dark arm): ${runs[1].jumps} jumps. Waypoints with a rule broken: ${runs[0].violated} and ${runs[1].violated}; the largest miss of the target: ${(runs[0].worst * 1000).toFixed(1)} and ${(runs[1].worst * 1000).toFixed(1)} mm.`;
    this.canvas.setAttribute('aria-label', `The arm at waypoint ${t + 1} of the circle: solved as a path (dark) and goal by goal (faint).`);
    Object.assign(this.dataset, { eachJumps: String(runs[0].jumps), pathJumps: String(runs[1].jumps), waypoint: String(t), eachJumpHere: String(jumpsHere[0]) });
  }
}

if (globalThis.customElements && !customElements.get('ik-paths')) customElements.define('ik-paths', IkPaths);
