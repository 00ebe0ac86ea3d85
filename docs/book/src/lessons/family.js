// <ik-family goal="x,y">: lesson 2's figure. One slider turns the base joint; the core (wasm
// `solver.withJointAt`) re-closes the other two joints on the target, one pose per bend of the
// elbow, and scores each against the joint limits of task p-jl (`solver.pose`, `solver.jointLimit`). The hand stays
// on the target while the arm moves: the family of poses that reach one point. Every angle and
// point comes from wasm; this module only draws and reads out.
import { drawArms, loadFigure, make } from './canvas.js';

const MODEL = new URL('../ldl-ik/models/ours/p-jl.safetensors', import.meta.url).href;
const NONE = new Float32Array();
const DEFAULT_GOAL = [1.2, 0.8];
const ELBOWS = ['one way', 'the other way'];

/** The `goal` attribute as `[x, y]` (metres, finite, within 3 m of the base), else the default. */
export function goalOf(text) {
  const v = String(text ?? '').split(',').map((s) => Number(s.trim()));
  return v.length === 2 && v.every(Number.isFinite) && Math.hypot(...v) <= 3 ? v : DEFAULT_GOAL;
}

class IkFamily extends (globalThis.HTMLElement ?? class {}) {
  connectedCallback() {
    if (this.solver !== undefined) return;
    this.solver = null;
    this.goal = goalOf(this.getAttribute('goal'));
    this.dataset.state = 'loading';
    this.canvas = make('canvas', { width: 600, height: 600 });
    this.canvas.setAttribute('role', 'img');
    this.canvas.setAttribute('aria-label', 'Two poses of the arm with the hand on the target (orange): the base joint set below, the elbow bent either way');
    Object.assign(this.canvas.style, { width: '100%', maxWidth: '420px', aspectRatio: '1 / 1', display: 'block' });
    this.slider = make('input', { type: 'range', min: '-3.14', max: '3.14', step: '0.01', value: '0.2', name: 'theta1' });
    Object.assign(this.slider.style, { flex: '1', minHeight: '44px', margin: '0 0.5em' });
    this.out = make('output');
    this.out.style.minWidth = '5em';
    this.slider.addEventListener('input', () => this.draw());
    const label = make('label', {}, 'θ1 (base)', this.slider, this.out);
    Object.assign(label.style, { display: 'flex', alignItems: 'center', maxWidth: '420px' });
    this.text = make('p');
    this.text.setAttribute('aria-live', 'polite');
    this.append(this.canvas, make('div', {}, label), this.text);
    loadFigure(this, MODEL);
  }

  draw() {
    if (!this.solver) return;
    const [x, y] = this.goal;
    const angle = Number(this.slider.value);
    this.out.textContent = `${angle.toFixed(2)} rad`;
    const flat = this.solver.withJointAt(0, angle, x, y);
    const poses = [];
    for (let i = 0; i < flat.length; i += 3) {
      const s = this.solver.pose(x, y, NONE, flat.subarray(i, i + 3));
      poses.push({ points: [0, 0, ...s.points], limits: Array.from(s.jointLimit), error: s.error });
      s.free();
    }
    const within = poses.filter((p) => p.limits.every((v) => !v));
    const hand = poses[0]?.points.slice(-2).map((v) => v.toFixed(4)).join(',') ?? ''; // where the core puts the hand ('' for no pose)
    Object.assign(this.dataset, { poses: String(poses.length), within: String(within.length), miss: String(Math.max(0, ...poses.map((p) => p.error))), hand });
    // The poses within the limits drawn solid, the others faint; the target always.
    drawArms(this.canvas, this.solver.reach, poses.map((p) => ({ points: p.points, faint: p.limits.some(Boolean) })).sort((a, b) => a.faint - b.faint), this.goal);
    if (!poses.length) {
      this.text.textContent = 'With the base turned this far, the other two links cannot reach the target: no pose of the family here.';
      return;
    }
    const limit = `${((this.solver.jointLimit ?? Math.PI) * 180 / Math.PI).toFixed(0)}°`; // the task's, from the core
    this.text.textContent = poses.map((p, i) => {
      const broken = p.limits.flatMap((v, j) => (v ? [`joint ${j + 1}`] : []));
      return `Elbow ${ELBOWS[i]}: the hand ${(p.error * 1000).toFixed(1)} mm from the target, ${broken.length ? `${broken.join(' and ')} past its limit of ±${limit} (drawn faint)` : 'every joint within its limit'}.`;
    }).join(' ');
  }
}

if (globalThis.customElements && !customElements.get('ik-family')) customElements.define('ik-family', IkFamily);
