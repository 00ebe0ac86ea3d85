// <ik-forward>: lesson 1's figure. Three sliders set the joint angles; the core (wasm
// `solver.pose`) turns them into the joint points and the hand, which the canvas draws and the
// text reads out. Nothing of the arm's geometry is computed here: every point comes from wasm.
// It loads the element's wasm and a model file only for the arm's link lengths and `pose`.
import { drawArms, loadFigure, make } from './canvas.js';

const MODEL = new URL('../ldl-ik/models/ours/p.safetensors', import.meta.url).href;
const NONE = new Float32Array();

class IkForward extends (globalThis.HTMLElement ?? class {}) {
  connectedCallback() {
    if (this.solver !== undefined) return;
    this.solver = null;
    this.dataset.state = 'loading';
    this.canvas = make('canvas', { width: 600, height: 600 });
    this.canvas.setAttribute('role', 'img');
    this.canvas.setAttribute('aria-label', 'The arm at the angles set below; the hand is the orange dot');
    Object.assign(this.canvas.style, { width: '100%', maxWidth: '420px', aspectRatio: '1 / 1', display: 'block' });
    this.sliders = [1, 2, 3].map((j) => {
      const input = make('input', { type: 'range', min: '-3.14', max: '3.14', step: '0.01', value: ['0.6', '0.8', '-0.9'][j - 1], name: `theta${j}` });
      const out = make('output');
      out.style.minWidth = '5em';
      input.addEventListener('input', () => this.draw());
      Object.assign(input.style, { flex: '1', minHeight: '44px', margin: '0 0.5em' }); // a finger's target at 390 px
      const label = make('label', {}, `θ${j}`, input, out);
      Object.assign(label.style, { display: 'flex', alignItems: 'center', maxWidth: '420px' });
      return { input, out, label };
    });
    this.text = make('p', { className: 'hand' });
    this.text.setAttribute('aria-live', 'polite');
    this.append(this.canvas, ...this.sliders.map((s) => make('div', {}, s.label)), this.text);
    loadFigure(this, MODEL);
  }

  /** The angles of the sliders (radians, each relative to the link before). */
  theta() {
    return new Float32Array(this.sliders.map((s) => Number(s.input.value)));
  }

  draw() {
    if (!this.solver) return;
    const theta = this.theta();
    const s = this.solver.pose(0, 0, NONE, theta);
    const pts = [0, 0, ...s.points]; // the base, p1, p2 and the hand, from the core
    s.free();
    this.sliders.forEach((sl, i) => (sl.out.textContent = `${theta[i].toFixed(2)} rad`));
    const [hx, hy] = pts.slice(-2);
    this.dataset.hand = `${hx.toFixed(4)},${hy.toFixed(4)}`;
    this.text.textContent = `The hand is at x = ${hx.toFixed(2)} m, y = ${hy.toFixed(2)} m, ${Math.hypot(hx, hy).toFixed(2)} m from the base (the arm reaches ${this.solver.reach.toFixed(1)} m).`;
    drawArms(this.canvas, this.solver.reach, [{ points: pts }]);
  }
}

if (globalThis.customElements && !customElements.get('ik-forward')) customElements.define('ik-forward', IkForward);
