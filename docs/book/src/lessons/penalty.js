// <ik-penalty for="id">: lesson 4's plot. The penalty a joint-limit rule adds to the loss (per
// unit of its λ) against how far the joint is past its limit: the paper's bent line and our hinge
// with its margin, both evaluated by the core (wasm `solver.penaltyCurve`, for the model the
// <ik-demo> `for` names shows), and the current answer's point on its own model's curve: the
// joint nearest its limit, its violation amount from the core (`solver.violationAmounts` of the
// answer's angles) and its penalty under the recipe the model's file records (`"model"`). It
// redraws on each of that element's answers (ik-solve). This module only scales and strokes.
import { make } from './canvas.js';
import { nearestLimit, span } from './choose.js';

const W = 600;
const H = 320;
const PAD = { left: 56, right: 12, top: 14, bottom: 40 };
const CURVES = [
  { recipe: 'paper', label: "the paper's bent line", colour: '#7c3aed', dash: [8, 6] },
  { recipe: 'ours', label: 'our hinge with its margin', colour: '#0f766e', dash: [] },
];
class IkPenalty extends (globalThis.HTMLElement ?? class {}) {
  connectedCallback() {
    if (this.canvas) return;
    this.dataset.state = 'loading';
    this.canvas = make('canvas', { width: W, height: H });
    this.canvas.setAttribute('role', 'img');
    Object.assign(this.canvas.style, { width: '100%', maxWidth: '600px', aspectRatio: `${W} / ${H}`, display: 'block' });
    this.key = make('p', { className: 'key' });
    const swatch = (colour, dashed) => {
      const sw = make('span');
      Object.assign(sw.style, { display: 'inline-block', width: '2em', verticalAlign: 'middle', borderTop: `3px ${dashed ? 'dashed' : 'solid'} ${colour}` });
      return sw;
    };
    const dot = make('span');
    Object.assign(dot.style, { display: 'inline-block', width: '0.8em', height: '0.8em', borderRadius: '50%', background: '#c2410c', verticalAlign: 'middle' });
    this.key.append(...CURVES.flatMap((c, i) => [i ? ' · ' : '', swatch(c.colour, c.dash.length > 0), ` ${c.label}`]), ' · ', dot, ' this answer');
    this.zoom = make('canvas', { width: W, height: H / 2 });
    this.zoom.setAttribute('aria-hidden', 'true'); // the text below says what it shows
    Object.assign(this.zoom.style, { width: '100%', maxWidth: '600px', aspectRatio: `${W} / ${H / 2}`, display: 'block', marginTop: '4px' });
    this.text = make('p');
    this.text.setAttribute('aria-live', 'polite');
    this.append(this.canvas, this.zoom, this.key, this.text);
    const demo = () => document.getElementById(this.getAttribute('for')) ?? document.querySelector('ik-demo');
    // Each answer of the demo (its ik-solve detail: angles, goal, obstacles); before the first,
    // what its test hooks say it shows.
    document.addEventListener('ik-solve', (e) => e.target === demo() && this.draw(demo(), e.detail));
    customElements.whenDefined('ik-demo').then(() => this.draw(demo(), null));
  }

  /** Draws for `demo`'s answer `shown` (an ik-solve detail), or the one its hooks describe. */
  draw(demo, shown) {
    const solver = demo?.primary?.solver;
    const d = demo?.dataset;
    const a = shown ?? (d?.theta && { theta: d.theta.split(',').map(Number), goal: [Number(d.goalX), Number(d.goalY)], obstacles: d.obstacles ? d.obstacles.split(';').map((o) => o.split(',').map(Number)) : [] });
    if (!solver || !a) return;
    const theta = new Float32Array(a.theta);
    const obstacles = new Float32Array(a.obstacles.flat());
    const names = solver.constraintNames;
    const amounts = solver.violationAmounts(a.goal[0], a.goal[1], obstacles, theta);
    const j = nearestLimit(names, amounts);
    if (j < 0) {
      this.text.textContent = 'This model has no joint limits: no rule to plot a penalty for.';
      this.dataset.state = 'ready';
      return;
    }
    const v = amounts[j];
    const lo = Math.min(-0.4, v - 0.1);
    const hi = Math.max(0.3, v + 0.1);
    const xs = span(lo, hi);
    const curves = CURVES.map((c) => ({ ...c, ys: solver.penaltyCurve(c.recipe, j, xs) }));
    const [y] = solver.penaltyCurve('model', j, new Float32Array([v]));
    const recipe = (() => {
      try {
        return JSON.parse(solver.trainingSettings ?? 'null')?.penalty ?? null;
      } catch {
        return null;
      }
    })();
    const all = curves.flatMap((k) => Array.from(k.ys));
    this.plot(this.canvas, xs, curves, v, y, [Math.min(0, ...all), Math.max(...all)], '← safe side   violation (rad)   broken →');
    // The safe side magnified: the paper's reward is a slope hundreds of times gentler than its
    // penalty (the task's slopes), too small to see above.
    const safe = span(lo, 0);
    const near = CURVES.map((k) => ({ ...k, ys: solver.penaltyCurve(k.recipe, j, safe) }));
    const dip = Math.min(...near[0].ys);
    this.plot(this.zoom, safe, near, v, y, [1.3 * dip || -1e-3, -1.3 * dip || 1e-3], 'the safe side, magnified');
    const paperAt = solver.penaltyCurve('paper', j, new Float32Array([v]))[0];
    const own = recipe === 'hinge' ? 'its hinge' : recipe === 'paper' ? "the paper's bent line" : 'its recorded penalty';
    const side = v > 0 ? `${v.toFixed(3)} rad past its limit` : `${(-v).toFixed(3)} rad inside its limit`;
    this.text.textContent = `This answer's ${names[j]} (the joint nearest its limit) is ${side}. This model (trained with ${own}) charges ${y.toFixed(4)} × λ for it; the paper's line would give ${paperAt.toFixed(4)} (${paperAt < 0 ? 'a reward for keeping clear' : paperAt > 0 ? 'a penalty' : 'nothing'}).`;
    this.canvas.setAttribute('aria-label', `The penalty of a joint limit against how far the joint is past it, for the paper's bent line and our hinge. ${this.text.textContent}`);
    Object.assign(this.dataset, {
      state: 'ready',
      constraint: names[j],
      v: v.toFixed(5),
      y: y.toFixed(6),
      recipe: String(recipe),
      paperMin: Math.min(...curves[0].ys).toFixed(5),
      hingeMin: Math.min(...curves[1].ys).toFixed(5),
    });
  }

  /**
   * Strokes `curves` over `xs` on `canvas` within the y range `[ylo, yhi]` (clipped to it), the
   * zero line, the limit (v = 0) where it is in range, `v`, `y` as the dot, and the labels.
   */
  plot(canvas, xs, curves, v, y, [ylo, yhi], xlabel) {
    const c = canvas.getContext('2d');
    const [Wc, Hc] = [canvas.width, canvas.height];
    const w = Wc - PAD.left - PAD.right;
    const h = Hc - PAD.top - PAD.bottom;
    const X = (x) => PAD.left + ((x - xs[0]) / (xs[xs.length - 1] - xs[0])) * w;
    const Y = (u) => PAD.top + ((yhi - u) / (yhi - ylo || 1)) * h;
    c.fillStyle = '#f8fafc';
    c.fillRect(0, 0, Wc, Hc);
    c.strokeStyle = '#94a3b8';
    c.lineWidth = 1;
    c.beginPath();
    c.moveTo(PAD.left, Y(0));
    c.lineTo(PAD.left + w, Y(0)); // penalty 0
    if (xs[xs.length - 1] >= 0) {
      c.moveTo(X(0), PAD.top);
      c.lineTo(X(0), PAD.top + h); // the limit
    }
    c.stroke();
    c.fillStyle = '#334155';
    c.font = '15px system-ui, sans-serif';
    c.textAlign = 'center';
    // The limit's label kept inside the plot where the limit is at its right edge.
    const half = c.measureText('the limit').width / 2;
    if (xs[xs.length - 1] >= 0) c.fillText('the limit', Math.min(X(0), Wc - half - 2), Hc - 22);
    c.fillText(xlabel, PAD.left + w / 2, Hc - 6);
    c.textAlign = 'right';
    const fmt = (u) => (u === 0 ? '0' : Math.abs(u) >= 0.01 ? u.toFixed(2) : u.toExponential(0));
    c.fillText(fmt(yhi), PAD.left - 6, PAD.top + 12);
    c.fillText('0', PAD.left - 6, Y(0) + 5);
    // The lowest value labelled only where it does not sit on the zero's label.
    if (ylo < 0 && PAD.top + h - Y(0) > 18) c.fillText(fmt(ylo), PAD.left - 6, PAD.top + h);
    c.save();
    c.beginPath();
    c.rect(PAD.left, PAD.top, w, h);
    c.clip();
    c.lineWidth = 3;
    for (const k of curves) {
      c.strokeStyle = k.colour;
      c.setLineDash(k.dash);
      c.beginPath();
      xs.forEach((x, i) => (i ? c.lineTo : c.moveTo).call(c, X(x), Y(k.ys[i])));
      c.stroke();
    }
    c.setLineDash([]);
    c.fillStyle = '#c2410c';
    c.beginPath();
    c.arc(X(v), Y(y), 8, 0, 2 * Math.PI);
    c.fill();
    c.restore();
  }
}

if (globalThis.customElements && !customElements.get('ik-penalty')) customElements.define('ik-penalty', IkPenalty);
