// <ik-forward>: lesson 1's figure. Three sliders set the joint angles, or a joint is dragged on
// the canvas (mouse, pen or finger: press near the end of a link and turn it about the joint
// before it; the pointer's turn about that joint turns its angle, the slider follows); the core
// (wasm `solver.pose`) turns the angles into the joint points and the hand, which the canvas
// draws and the text reads out. Nothing of the arm's geometry is computed here: every point
// comes from wasm; the page only turns the pointer's motion into an angle's change.
// It loads the element's wasm and a model file only for the arm's link lengths and `pose`.
import { drawArms, loadFigure, make, toClient, toWorld } from './canvas.js';

const MODEL = new URL('../ldl-ik/models/ours/p.safetensors', import.meta.url).href;
const NONE = new Float32Array();
/** How near (metres) a press must be to a link's end to grab it. */
const GRAB_M = 0.4;
const wrap = (a) => Math.atan2(Math.sin(a), Math.cos(a));

class IkForward extends (globalThis.HTMLElement ?? class {}) {
  connectedCallback() {
    if (this.solver !== undefined) return;
    this.solver = null;
    this.dataset.state = 'loading';
    this.canvas = make('canvas', { width: 600, height: 600 });
    this.canvas.setAttribute('role', 'img');
    this.canvas.setAttribute('aria-label', 'The arm at the angles set below (drag a joint to turn it); the hand is the orange dot');
    this.canvas.style.touchAction = 'none'; // a finger's drag turns a joint, not the page
    this.canvas.addEventListener('pointerdown', (e) => this.grab(e));
    this.canvas.addEventListener('pointermove', (e) => this.turn(e));
    for (const t of ['pointerup', 'pointercancel']) this.canvas.addEventListener(t, () => this.release());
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

  /** Grabs the link whose far end (a point from the core's last pose) is nearest the press. */
  grab(e) {
    if (!this.points) return;
    const [x, y] = toWorld(this.canvas, e.clientX, e.clientY);
    let best = null;
    for (let k = 1; k <= 3; k++) {
      const d = Math.hypot(this.points[2 * k] - x, this.points[2 * k + 1] - y);
      if (d <= GRAB_M && (!best || d < best.d)) best = { k, d };
    }
    if (!best) return;
    const [px, py] = this.points.slice(2 * best.k - 2, 2 * best.k); // the joint it turns about
    this.drag = { joint: best.k - 1, pivot: [px, py], last: Math.atan2(y - py, x - px), angle: Number(this.sliders[best.k - 1].input.value) };
    this.canvas.setPointerCapture?.(e.pointerId);
    this.dataset.dragging = String(best.k);
    e.preventDefault();
  }

  /** Turns the grabbed joint by the pointer's turn about it since the last move. */
  turn(e) {
    if (!this.drag) return;
    const [x, y] = toWorld(this.canvas, e.clientX, e.clientY);
    const { pivot, joint } = this.drag;
    const a = Math.atan2(y - pivot[1], x - pivot[0]);
    // Summed here, not read back from the slider, whose 0.01 rad step would swallow small turns.
    this.drag.angle = wrap(this.drag.angle + wrap(a - this.drag.last));
    this.drag.last = a;
    this.sliders[joint].input.value = String(this.drag.angle);
    this.draw();
  }

  release() {
    this.drag = null;
    delete this.dataset.dragging;
  }

  /** The client pixel of workspace point (x, y) on the canvas (for tests and hosts). */
  toClient(x, y) {
    return toClient(this.canvas, x, y);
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
    this.points = pts;
    this.dataset.points = pts.map((v) => v.toFixed(4)).join(',');
    const [hx, hy] = pts.slice(-2);
    this.dataset.hand = `${hx.toFixed(4)},${hy.toFixed(4)}`;
    this.text.textContent = `The hand is at x = ${hx.toFixed(2)} m, y = ${hy.toFixed(2)} m, ${Math.hypot(hx, hy).toFixed(2)} m from the base (the arm reaches ${this.solver.reach.toFixed(1)} m).`;
    drawArms(this.canvas, this.solver.reach, [{ points: pts }]);
  }
}

if (globalThis.customElements && !customElements.get('ik-forward')) customElements.define('ik-forward', IkForward);
