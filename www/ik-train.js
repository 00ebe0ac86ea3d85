// <ik-train>: training in the page. A worker (trainer-worker.js) runs the crate's own training
// in wasm; this element holds the controls, the live plots and their explanations, and every few
// iterations shows the network being trained on the page's <ik-demo> (its `for` attribute: the
// id of that element; default the first on the page). Everything heavy is in the worker.
//
// Test hooks: data-state (idle | ready | running | paused | error), data-steps, data-records,
// data-error; method history() (the records so far, see ik/train-history.js); the replay's
// (ik/train-replay.js: "Replay the committed run" of the panel's task).
import { History, RECIPES, trainSettings } from './ik/train-history.js';
import { PLOTS, drawPlot, fillLegend } from './ik/train-plot.js';
import { TASKS } from './ik/names.js';
import { ReplayView } from './ik/train-replay.js';

const Base = globalThis.HTMLElement ?? class {};

/**
 * The page's dual step for the paper's recipe: 100× the paper's 1e-4. Its signed sum over 4,000
 * validation instances moves λ by ~0.002 per iteration at 1e-4, so in a minute's 40 iterations
 * nothing visible happens; at 1e-2 the collapse of λ takes a few iterations (tests/browser/train.test.mjs).
 */
export const PAPER_PAGE_DUAL_STEP = '1e-2';
const PAPER_DUAL_NOTE = 'Dual step 1e-2 here, 100× the paper’s 1e-4, so the multipliers move within a minute: at 1e-4 a λ falls by about 0.002 per iteration, some 500 iterations from 1 to 0 (the paper ran 400). Type 1e-4 for the paper’s own; with learning rate 5e-4 the network learns fast enough that the joint limits’ λ rise and then fall back too.';

const CSS = `
:host { display: block; font: 14px/1.4 system-ui, sans-serif; }
.controls { display: flex; flex-wrap: wrap; gap: 8px; align-items: end; margin-bottom: 10px; }
label { display: flex; flex-direction: column; font-size: 12px; gap: 2px; }
input { width: 6em; }
button, select, input { min-height: 44px; box-sizing: border-box; }
.replay { margin-top: 16px; border-top: 1px solid #cbd5e1; padding-top: 8px; }
.replay h3 { font-size: 15px; margin: 0 0 4px; }
.replay .why, .replay-line, .replay-snap { font-size: 12px; color: #444; margin: 4px 0; }
.replay-head { margin: 6px 0 2px; font-weight: 600; }
.replay label.slider { flex-direction: row; align-items: center; gap: 8px; font-size: 13px; }
.replay input[type=range] { width: 100%; flex: 1; }
.plots { display: grid; grid-template-columns: repeat(auto-fit, minmax(200px, 1fr)); gap: 12px; }
figure { margin: 0; }
canvas { width: 100%; height: 140px; display: block; }
figcaption { font-size: 12px; color: #444; }
.legend { display: flex; flex-wrap: wrap; gap: 4px 10px; font-size: 11px; }
.swatch { display: inline-block; width: 10px; height: 3px; margin-right: 3px; vertical-align: middle; }
.status { font-size: 12px; color: #444; min-height: 1.4em; }
.note { font-size: 12px; color: #444; margin: 0 0 6px; }
.status.error { color: #dc2626; }
@media (prefers-color-scheme: dark) {
  figcaption, .status, .note, label, .legend, .replay .why, .replay-line, .replay-snap { color: #cbd5e1; }
  input, select, button { background: #1e293b; color: #e2e8f0; border-color: #475569; }
  .status.error { color: #f87171; }
}
`;

let sheet = null;
function stylesheet() {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(CSS);
  }
  return sheet;
}

function el(tag, props = {}, children = []) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === 'text') e.textContent = v;
    else e[k] = v;
  }
  for (const c of children) e.append(c);
  return e;
}

/** A rate as typed in its field: `1e-3` rather than `0.001`. */
const rateText = (x) => (x >= 0.01 ? String(x) : x.toExponential());

function select(options, value) {
  const s = el('select');
  for (const o of options) s.append(el('option', { value: o.id, text: o.label, selected: o.id === value }));
  return s;
}


export class IkTrain extends Base {
  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.adoptedStyleSheets = [stylesheet()];
    this.ui = {
      task: select(TASKS, 'p-jl'),
      recipe: select(RECIPES, 'ours'),
      lr: el('input', { type: 'text', value: rateText(RECIPES[0].learningRate), inputMode: 'decimal' }),
      dual: el('input', { type: 'text', value: rateText(RECIPES[0].dualStep), inputMode: 'decimal' }),
      start: el('button', { type: 'button', text: 'Start' }),
      pause: el('button', { type: 'button', text: 'Pause' }),
      step: el('button', { type: 'button', text: 'Single step' }),
      reset: el('button', { type: 'button', text: 'Reset' }),
      keep: el('button', { type: 'button', text: 'Use this model', disabled: true, title: 'keep this network in the model selector above (for this session)' }),
      status: el('div', { className: 'status' }),
      dualNote: el('p', { className: 'note', text: PAPER_DUAL_NOTE, hidden: true }),
      canvases: {},
      legends: {},
    };
    const u = this.ui;
    u.recipe.addEventListener('change', () => {
      // The recipes' own defaults, so switching shows what each really uses; except the paper's
      // dual step, 1e-4, which moves λ too slowly to see here (PAPER_DUAL_NOTE).
      const r = RECIPES.find((x) => x.id === u.recipe.value);
      [u.lr.value, u.dual.value] = [rateText(r.learningRate), r.id === 'paper' ? PAPER_PAGE_DUAL_STEP : rateText(r.dualStep)];
      u.dualNote.hidden = u.recipe.value !== 'paper';
    });
    const controls = el('div', { className: 'controls' }, [
      el('label', { text: 'Task' }, [u.task]),
      el('label', { text: 'Recipe' }, [u.recipe]),
      el('label', { text: 'Learning rate' }, [u.lr]),
      el('label', { text: 'Dual step η' }, [u.dual]),
      u.start, u.pause, u.step, u.reset, u.keep,
    ]);
    const plots = el('div', { className: 'plots' });
    for (const p of PLOTS) {
      const c = el('canvas', { width: 320, height: 140 });
      u.canvases[p.key] = c;
      u.legends[p.key] = el('div', { className: 'legend' });
      plots.append(el('figure', {}, [el('figcaption', { text: p.title }), c, u.legends[p.key], el('figcaption', { text: p.why })]));
    }
    this.replay = new ReplayView(this, el, () => this.demo());
    root.append(controls, u.dualNote, u.status, plots, this.replay.root);
    u.task.addEventListener('change', () => this.replay.on && this.replay.leave());
    this.hist = new History();
    this.worker = null;
    this.dataset.state = 'idle';
    u.start.addEventListener('click', () => this.start());
    u.pause.addEventListener('click', () => this.post({ type: 'pause' }, 'paused'));
    u.step.addEventListener('click', () =>
      this.ensureRun().then((ok) => {
        this.followNext = ok;
        if (ok) this.post({ type: 'step' }, 'paused');
      }),
    );
    u.keep.addEventListener('click', () => this.post({ type: 'keep' }));
    u.reset.addEventListener('click', () => this.reset());
  }

  connectedCallback() {
    // `task`: the panel's task to begin with (an id of the page's tasks; any other value keeps
    // p-jl). Read once: the reader may change it in the panel.
    const asked = this.getAttribute('task');
    if (asked && TASKS.some((t) => t.id === asked) && !this.worker) this.ui.task.value = asked;
  }

  disconnectedCallback() {
    this.worker?.terminate();
    this.worker = null;
  }

  /** The records so far, as plain arrays (a test hook). */
  history() {
    const h = this.hist;
    return { names: h.names, steps: h.steps, loss: h.loss, errCm: h.errCm, violationPct: h.violationPct, multipliers: h.multipliers };
  }

  /** The panel's task (the Train and the Replay sections'). */
  task() {
    return this.ui.task.value;
  }

  demo() {
    const id = this.getAttribute('for');
    return id ? document.getElementById(id) : document.querySelector('ik-demo');
  }

  status(text, error = false) {
    this.ui.status.textContent = text;
    this.ui.status.classList.toggle('error', error);
    if (error) this.dataset.error = text;
  }

  post(msg, state) {
    if (!this.worker) return;
    this.worker.postMessage(msg);
    if (state) this.dataset.state = state;
  }

  spawn() {
    if (this.worker) return;
    this.worker = new Worker(new URL('./trainer-worker.js', import.meta.url), { type: 'module' });
    this.worker.onmessage = (e) => this.receive(e.data);
    this.worker.onerror = (e) => this.status(`the training worker failed: ${e.message ?? e}`, true);
  }

  /** A fresh run with the panel's settings; resolves to whether it started. */
  reset() {
    const u = this.ui;
    const settings = trainSettings({ recipe: u.recipe.value, lr: u.lr.value, dualStep: u.dual.value });
    this.spawn();
    this.hist = new History();
    Object.assign(this.dataset, { records: '0', steps: '0' });
    this.ui.keep.disabled = true;
    this.draw();
    this.status('Drawing the training instances…');
    this.dataset.state = 'idle';
    return new Promise((resolve) => {
      this.onReset = resolve;
      this.worker.postMessage({ type: 'reset', task: u.task.value, settings });
    });
  }

  ensureRun() {
    return this.dataset.state === 'idle' || this.dataset.state === 'error' || !this.worker ? this.reset() : Promise.resolve(true);
  }

  async start() {
    if (!(await this.ensureRun())) return;
    this.followNext = true; // the arm follows the training again from its next network
    this.post({ type: 'run' }, 'running');
  }

  receive(msg) {
    if (msg.type === 'reset') {
      this.hist = new History(msg.names);
      delete this.dataset.error;
      this.status(`Ready: ${this.ui.task.value}, ${msg.names.length} constraints.`);
      this.dataset.state = 'ready';
      this.onReset?.(true);
    } else if (msg.type === 'metrics') {
      const m = msg.m;
      this.hist.push(m);
      this.dataset.steps = String(m.steps);
      this.dataset.records = String(this.hist.length);
      this.status(`step ${m.steps} · loss ${m.loss.toPrecision(3)} · error ${m.errCm.toFixed(2)} cm` + (m.jlPct === null ? '' : ` · joint limits ${m.jlPct.toFixed(2)} %`) + (m.collisionPct === null ? '' : ` · collisions ${m.collisionPct.toFixed(2)} %`));
      if (!this.drawPending) {
        this.drawPending = true;
        requestAnimationFrame(() => {
          this.drawPending = false;
          this.draw();
        });
      }
    } else if (msg.type === 'model') {
      const demo = this.demo();
      const bytes = new Uint8Array(msg.bytes);
      const failed = (err) => this.status(`the arm could not use the network: ${err?.message ?? err}`, true);
      if (msg.keep) {
        demo?.keepModel?.(bytes, msg.steps).then((label) => this.status(`Kept “${label}” in the model selector above.`), failed);
      } else {
        this.ui.keep.disabled = false;
        demo?.offerTrained?.(bytes, msg.steps, this.followNext).catch(failed);
        this.followNext = false;
      }
    } else if (msg.type === 'error') {
      this.status(msg.message, true);
      this.dataset.state = 'error';
      this.onReset?.(false);
    }
  }

  draw() {
    const h = this.hist;
    for (const p of PLOTS) {
      drawPlot(this.ui.canvases[p.key], h.steps, p.series(h), { log: p.log, fromZero: p.fromZero ?? true, colourFrom: p.first ?? 0 });
      fillLegend(this.ui.legends[p.key], p, h.names);
    }
  }
}

if (globalThis.customElements && !customElements.get('ik-train')) customElements.define('ik-train', IkTrain);
