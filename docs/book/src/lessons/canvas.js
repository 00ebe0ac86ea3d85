// The lessons' small figures load and draw here: a model for its wasm solver, and arms by the
// joint points the core (wasm) gives, on the demo's workspace (VIEW metres either side of the
// base), with the reach circle and the target.
import { loadModel } from '../ldl-ik/ik/models.js';
import { VIEW } from '../ldl-ik/ik/names.js';

/** An element `tag` with properties `props` and `children`. */
export const make = (tag, props = {}, ...children) => {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...children);
  return e;
};

/**
 * Loads the model at `url` for figure `el` (an element with `draw()` and a text node `el.text`):
 * `data-state` loading, then ready with `el.solver` set and drawn once, or error with the reason
 * as the figure's text.
 */
export function loadFigure(el, url) {
  el.dataset.state = 'loading';
  loadModel(url, undefined, { packed: true })
    .then(({ solver }) => {
      el.solver = solver;
      el.draw();
      el.dataset.state = 'ready';
    })
    .catch((err) => {
      el.dataset.state = 'error';
      el.text.textContent = `The figure could not load: ${err?.message ?? err}`;
    });
}

/** The workspace point (metres, `[x, y]`) under client pixel `(cx, cy)` of `canvas`, as drawArms draws it. */
export function toWorld(canvas, cx, cy) {
  const r = canvas.getBoundingClientRect();
  const k = r.width / (2 * VIEW);
  return [(cx - r.left - r.width / 2) / k, (r.top + r.height / 2 - cy) / k];
}

/** The client pixel (`{ x, y }`) of workspace point `(x, y)` (metres) on `canvas`: toWorld's inverse. */
export function toClient(canvas, x, y) {
  const r = canvas.getBoundingClientRect();
  const k = r.width / (2 * VIEW);
  return { x: r.left + r.width / 2 + x * k, y: r.top + r.height / 2 - y * k };
}

/**
 * Clears `canvas` and draws the reach circle (`reach`, metres), each arm of `arms`
 * (`{ points: [x, y, …] from the base to the hand, faint }`), and the hand of the first arm
 * as an orange dot (or `target`, `[x, y]`, where given).
 */
export function drawArms(canvas, reach, arms, target = null) {
  const c = canvas.getContext('2d');
  const k = canvas.width / (2 * VIEW);
  const X = (x) => canvas.width / 2 + x * k;
  const Y = (y) => canvas.height / 2 - y * k;
  c.fillStyle = '#f8fafc';
  c.fillRect(0, 0, canvas.width, canvas.height);
  c.setLineDash([6, 6]);
  c.lineWidth = 1;
  c.strokeStyle = '#64748b';
  c.beginPath();
  c.arc(X(0), Y(0), reach * k, 0, 2 * Math.PI);
  c.stroke();
  c.setLineDash([]);
  c.lineCap = 'round';
  for (const { points, faint } of arms) {
    c.lineWidth = faint ? 5 : 8;
    c.strokeStyle = faint ? '#94a3b8' : '#1e293b';
    c.beginPath();
    for (let i = 0; i < points.length; i += 2) (i ? c.lineTo : c.moveTo).call(c, X(points[i]), Y(points[i + 1]));
    c.stroke();
  }
  const dot = target ?? arms[0]?.points.slice(-2);
  if (!dot) return;
  c.fillStyle = '#ea580c';
  c.beginPath();
  c.arc(X(dot[0]), Y(dot[1]), 10, 0, 2 * Math.PI);
  c.fill();
}
