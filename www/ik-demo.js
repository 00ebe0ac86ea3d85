// <ik-demo>: the interactive arm, as one custom element.
//
//   <script type="module" src="ik-demo.js"></script>
//   <ik-demo task="p-jl-4d"></ik-demo>
//
// Attributes: task (p, p-jl, p-jl-1s, p-jl-4s, p-jl-4d), model (ours | compact | paper-recipe |
// paper-checkpoints), compare (a second model drawn as a ghost arm, or none), heatmap (present =
// on), refine (present = network + numerical refinement, with the network-only arm drawn too,
// when the wasm build has solveRefined), controls ("none" hides the panel), goal ("x,y" metres), obstacles ("x,y,r;x,y,r" metres),
// models (base URL of the model folders; default ./models/ next to this file).
//
// Test hooks on the element: data-state (loading | ready | error), data-model ("ours/p"),
// data-ee-x / data-ee-y (the drawn end effector, metres), data-goal-x / data-goal-y,
// data-error (metres), data-feasible, data-theta, data-obstacles, data-heatmap-count;
// methods toClient(x, y) (metres to client pixels) and frameTimes() (ms of work per frame).
import init, { Solver } from './pkg/ldl_ik.js';

export const TASKS = [
  { id: 'p', label: 'P — reach only' },
  { id: 'p-jl', label: 'P + JL — joint limits' },
  { id: 'p-jl-1s', label: 'P + JL + 1S — 1 fixed obstacle' },
  { id: 'p-jl-4s', label: 'P + JL + 4S — 4 fixed obstacles' },
  { id: 'p-jl-4d', label: 'P + JL + 4D — 4 moving obstacles' },
];

export const ORIGINS = [
  { id: 'ours', label: 'ours' },
  { id: 'compact', label: 'ours, compact (3×16: a fast start for refinement)' },
  { id: 'paper-recipe', label: "paper's recipe" },
  { id: 'paper-checkpoints', label: "paper's own checkpoint", optional: true },
];

const originById = (id) => ORIGINS.find((o) => o.id === id) ?? null;

const VIEW = 3.3; // half-width of the drawn workspace (m)
const HEAT_SIDE = 48; // heat-map cells per axis
const HEAT_GAP_MS = 50; // least idle time of the worker between two grids
const WEDGE_R = 0.3; // joint-limit wedge radius (m)
const MIN_R = 0.05;
const MAX_R = 1.0;
const DEFAULT_GOAL = [1.55, 1.05];
const DEFAULT_DYNAMIC = [
  [1.35, -0.25, 0.4],
  [-0.6, 1.45, 0.4],
  [-1.25, -0.7, 0.4],
  [0.35, -1.45, 0.4],
];

let wasm = null;
const ensureWasm = () => (wasm ??= init());
const modelCache = new Map(); // url -> Promise<{ solver, bytes }>

function loadModel(url, task) {
  if (!modelCache.has(url)) {
    const p = (async () => {
      await ensureWasm();
      const res = await fetch(url);
      if (!res.ok) throw new Error(`could not load ${url} (HTTP ${res.status})`);
      const bytes = new Uint8Array(await res.arrayBuffer());
      return { solver: Solver.fromBytes(bytes, task), bytes };
    })();
    p.catch(() => modelCache.delete(url));
    modelCache.set(url, p);
  }
  return modelCache.get(url);
}

const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));
const fmtLen = (m) =>
  !Number.isFinite(m) ? '–' : m < 0.01 ? `${(m * 1000).toFixed(1)} mm` : m < 1 ? `${(m * 100).toFixed(1)} cm` : `${m.toFixed(2)} m`;
const fmtLambda = (v) => (v === 0 ? '0' : Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 1 ? v.toFixed(2) : v.toPrecision(2));

function parseTriples(text) {
  if (!text) return null;
  const out = [];
  for (const part of text.split(';')) {
    const v = part.split(',').map(Number);
    if (v.length === 3 && v.every(Number.isFinite) && v[2] > 0) out.push(v);
  }
  return out;
}

const STYLE = `
[hidden] { display: none !important; }
:host { display: block; font: 14px/1.4 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #1e293b;
  --accent: #ea580c; --ok: #15803d; --bad: #dc2626; --arm: #1e293b; --ghost: #7c3aed; --panel: #f8fafc; }
* { box-sizing: border-box; }
.wrap { container-type: inline-size; }
.grid { display: grid; grid-template-columns: 1fr; gap: 12px; }
@container (min-width: 760px) { .grid { grid-template-columns: minmax(0, 1fr) 320px; } }
.stage { position: relative; min-width: 0; }
canvas { display: block; width: min(100%, 78vh); height: auto; aspect-ratio: 1; margin: 0 auto; touch-action: none;
  border-radius: 10px; background: #fff; box-shadow: 0 0 0 1px #cbd5e1; cursor: crosshair; }
canvas:focus-visible { outline: 3px solid #2563eb; outline-offset: 2px; }
.status { position: absolute; inset: 0; display: none; place-items: center; text-align: center; padding: 24px;
  background: rgba(255,255,255,.85); border-radius: 10px; font-weight: 600; }
.status.show { display: grid; }
.status.error { color: var(--bad); }
.panel { background: var(--panel); border: 1px solid #e2e8f0; border-radius: 10px; padding: 12px; display: flex;
  flex-direction: column; gap: 10px; min-width: 0; }
:host([controls="none"]) .panel { display: none; }
:host([controls="none"]) .grid { grid-template-columns: 1fr; }
label { display: flex; flex-direction: column; gap: 2px; font-size: 12px; font-weight: 600; color: #475569; }
select { width: 100%; min-width: 0; }
select, button { font: inherit; font-size: 13px; padding: 5px 8px; border-radius: 6px; border: 1px solid #cbd5e1;
  background: #fff; color: #0f172a; }
button { cursor: pointer; font-weight: 600; }
button:disabled, select:disabled { opacity: .45; cursor: not-allowed; }
button:focus-visible, select:focus-visible, input:focus-visible { outline: 2px solid #2563eb; outline-offset: 1px; }
.row { display: flex; flex-wrap: wrap; gap: 8px; align-items: end; }
.row > label { flex: 1 1 120px; }
.check { flex-direction: row; align-items: center; gap: 6px; font-size: 13px; color: #0f172a; }
input[type=range] { width: 100%; }
.readouts { display: grid; grid-template-columns: auto 1fr; gap: 3px 10px; margin: 0; font-size: 13px; }
.readouts dt { color: #64748b; }
.readouts dd { margin: 0; font-variant-numeric: tabular-nums; font-weight: 600; }
.ok { color: var(--ok); } .bad { color: var(--bad); }
h3 { margin: 0; font-size: 12px; text-transform: uppercase; letter-spacing: .04em; color: #64748b; }
.mult { display: grid; grid-template-columns: auto 1fr auto; gap: 2px 6px; font-size: 12px; align-items: center; }
.mult .bar { height: 8px; border-radius: 4px; background: #e2e8f0; overflow: hidden; }
.mult .bar i { display: block; height: 100%; background: #6366f1; }
.mult .none { grid-column: 1 / -1; color: #64748b; }
.help { margin: 0; font-size: 12px; color: #64748b; }
kbd { font: 11px ui-monospace, monospace; border: 1px solid #cbd5e1; border-bottom-width: 2px; border-radius: 4px;
  padding: 0 3px; background: #fff; }
.legend { display: flex; flex-wrap: wrap; gap: 4px 14px; font-size: 12px; color: #475569; margin-top: 6px; justify-content: center; }
.legend span { display: inline-flex; align-items: center; gap: 5px; }
.sw { width: 14px; height: 10px; border-radius: 3px; display: inline-block; }
.ramp { width: 70px; background: linear-gradient(90deg, #2b7a8e, #6cc56a, #fde725); }
`;

const TEMPLATE = `
<div class="wrap"><div class="grid">
  <div class="stage">
    <canvas tabindex="0" role="application"
      aria-label="Robot arm workspace. Drag the orange target or a blue obstacle. Keys: Tab selects, arrows move, plus and minus resize, Delete removes."></canvas>
    <div class="status" role="status"></div>
    <div class="legend">
      <span><i class="sw" style="background:#ea580c"></i>target (drag it)</span>
      <span><i class="sw" style="background:rgba(59,130,246,.45)"></i>movable obstacle</span>
      <span><i class="sw" style="background:rgba(100,116,139,.45)"></i>fixed obstacle</span>
      <span><i class="sw" style="background:rgba(22,163,74,.3)"></i>allowed joint range</span>
      <span><i class="sw" style="background:#dc2626"></i>constraint broken</span>
      <span class="ghost-key" hidden><i class="sw" style="background:#7c3aed"></i><b class="ghost-name"></b></span>
      <span class="net-key" hidden><i class="sw" style="background:#94a3b8"></i>network alone (before refinement)</span>
      <span class="heat-key" hidden><i class="sw ramp"></i>error 1 mm → 10 cm+ (goal placed there)</span>
    </div>
  </div>
  <div class="panel">
    <div class="row">
      <label>Task <select name="task"></select></label>
    </div>
    <div class="row"><label>Model <select name="model"></select></label></div>
    <div class="row"><label>Compare with (dashed purple arm) <select name="compare"></select></label></div>
    <div class="row">
      <label class="check"><input type="checkbox" name="heatmap"> error heat map</label>
      <label class="check" hidden data-refine-row><input type="checkbox" name="refine"> refine numerically</label>
    </div>
    <div class="row">
      <button name="add" type="button">Add obstacle</button>
      <button name="remove" type="button">Remove selected</button>
    </div>
    <div class="row"><label>Radius of the selected obstacle: <output name="radius-out"></output>
      <input type="range" name="radius" min="${MIN_R}" max="${MAX_R}" step="0.01"></label></div>
    <h3>Live readout</h3>
    <dl class="readouts" aria-live="off">
      <dt>Model</dt><dd data-r="model">–</dd>
      <dt>End-effector error</dt><dd data-r="error">–</dd>
      <dt>Constraints</dt><dd data-r="violations">–</dd>
      <dt>Solve time</dt><dd data-r="time">–</dd>
      <dt class="r-head">Hypothesis</dt><dd class="r-head" data-r="head">–</dd>
      <dt class="r-net">Network alone</dt><dd class="r-net" data-r="net">–</dd>
      <dt class="r-ghost">Compared arm</dt><dd class="r-ghost" data-r="ghost">–</dd>
    </dl>
    <h3>Multipliers λ of this model</h3>
    <div class="mult"></div>
    <p class="help">Drag the target or an obstacle; drag an obstacle's rim to resize it; click anywhere to move the target.
      Keys on the canvas: <kbd>Tab</kbd> selects, arrows move (<kbd>Shift</kbd> faster), <kbd>+</kbd>/<kbd>−</kbd> resize,
      <kbd>Delete</kbd> removes, <kbd>A</kbd> adds.</p>
  </div>
</div></div>`;

export class IkDemo extends HTMLElement {
  static observedAttributes = ['task', 'model', 'compare', 'heatmap', 'refine', 'models', 'goal', 'obstacles', 'origins'];

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.innerHTML = `<style>${STYLE}</style>${TEMPLATE}`;
    const $ = (s) => root.querySelector(s);
    this.ui = {
      canvas: $('canvas'),
      status: $('.status'),
      task: $('select[name=task]'),
      model: $('select[name=model]'),
      compare: $('select[name=compare]'),
      heatmap: $('input[name=heatmap]'),
      refine: $('input[name=refine]'),
      refineRow: $('[data-refine-row]'),
      netKey: $('.net-key'),
      netRows: [...root.querySelectorAll('.r-net')],
      add: $('button[name=add]'),
      remove: $('button[name=remove]'),
      radius: $('input[name=radius]'),
      radiusOut: $('output[name=radius-out]'),
      mult: $('.mult'),
      ghostKey: $('.ghost-key'),
      ghostName: $('.ghost-name'),
      heatKey: $('.heat-key'),
      r: Object.fromEntries([...root.querySelectorAll('[data-r]')].map((e) => [e.dataset.r, e])),
      headRows: [...root.querySelectorAll('.r-head')],
      ghostRows: [...root.querySelectorAll('.r-ghost')],
    };
    this.ctx = this.ui.canvas.getContext('2d');
    this.goal = [...DEFAULT_GOAL];
    this.dynamic = DEFAULT_DYNAMIC.map((o) => [...o]);
    this.selected = 0; // 0 = goal, k = dynamic obstacle k-1
    this.drag = null;
    this.primary = null; // { solver, bytes, key }
    this.ghost = null;
    this.sol = null;
    this.ghostSol = null;
    this.solveTimes = [];
    this.work = [];
    this.heat = { worker: null, busy: false, pending: false, version: 0, image: null, key: null, count: 0 };
    this.loadToken = 0;
    this.raf = 0;
    this.cssSize = 0;
    this.wire();
  }

  connectedCallback() {
    this.readPlacement();
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(this.ui.canvas);
    this.scheduleReload();
  }

  /** Loads once for a burst of attribute changes (e.g. URL parameters applied right after upgrade). */
  scheduleReload() {
    if (this.reloadQueued) return;
    this.reloadQueued = true;
    queueMicrotask(() => {
      this.reloadQueued = false;
      if (!this.isConnected) return;
      this.fillSelects();
      this.reload();
    });
  }

  disconnectedCallback() {
    this.resizeObserver?.disconnect();
    const h = this.heat;
    h.worker?.terminate();
    clearTimeout(h.timer);
    Object.assign(h, { worker: null, key: null, busy: false, pending: false, timer: 0 });
    cancelAnimationFrame(this.raf);
    this.raf = 0;
  }

  attributeChangedCallback(name, oldValue, newValue) {
    if (!this.isConnected || oldValue === newValue) return;
    if (name === 'heatmap') this.setHeatmap(newValue !== null);
    else if (name === 'refine') {
      this.ui.refine.checked = newValue !== null;
      this.schedule();
    }
    else if (name === 'goal' || name === 'obstacles') {
      this.readPlacement();
      this.changed(true);
    } else this.scheduleReload();
  }

  /** Reads the goal ("x,y") and obstacles ("x,y,r;…") attributes, metres. */
  readPlacement() {
    const goal = parseTriples(this.getAttribute('goal') ? `${this.getAttribute('goal')},1` : '');
    if (goal?.length) this.goal = goal[0].slice(0, 2).map((v) => clamp(v, -VIEW, VIEW));
    const obs = parseTriples(this.getAttribute('obstacles'));
    if (obs) {
      this.dynamic = obs.map(([x, y, r]) => [clamp(x, -VIEW, VIEW), clamp(y, -VIEW, VIEW), clamp(r, MIN_R, MAX_R)]);
      this.explicitObstacles = true;
    }
  }

  get task() {
    const t = this.getAttribute('task');
    return TASKS.some((x) => x.id === t) ? t : 'p-jl-4d';
  }
  /** The model origin: only a known name (ORIGINS) picks a folder; anything else is `ours`. */
  get origin() {
    const m = this.getAttribute('model');
    return originById(m) ? m : 'ours';
  }
  get compareOrigin() {
    const c = this.getAttribute('compare');
    return originById(c) && c !== this.origin ? c : null;
  }
  get origins() {
    const list = (this.getAttribute('origins') || 'ours compact paper-recipe').split(/\s+/);
    return ORIGINS.filter((o) => list.includes(o.id));
  }
  modelUrl(origin) {
    const base = this.getAttribute('models') || new URL('./models/', import.meta.url).href;
    return new URL(`${origin}/${this.task}.safetensors`, new URL(base, document.baseURI)).href;
  }

  // ---- wiring -------------------------------------------------------------------------------

  wire() {
    const { ui } = this;
    ui.task.addEventListener('change', () => this.setAttribute('task', ui.task.value));
    ui.model.addEventListener('change', () => this.setAttribute('model', ui.model.value));
    ui.compare.addEventListener('change', () => this.setAttribute('compare', ui.compare.value));
    ui.heatmap.addEventListener('change', () => this.toggleAttribute('heatmap', ui.heatmap.checked));
    ui.refine.addEventListener('change', () => this.toggleAttribute('refine', ui.refine.checked));
    ui.add.addEventListener('click', () => this.addObstacle());
    ui.remove.addEventListener('click', () => this.removeSelected());
    ui.radius.addEventListener('input', () => {
      const o = this.dynamic[this.selected - 1];
      if (o) {
        o[2] = Number(ui.radius.value);
        this.changed(true);
      }
    });
    const c = ui.canvas;
    c.addEventListener('pointerdown', (e) => this.pointerDown(e));
    c.addEventListener('pointermove', (e) => this.pointerMove(e));
    c.addEventListener('pointerup', (e) => this.pointerUp(e));
    c.addEventListener('pointercancel', (e) => this.pointerUp(e));
    c.addEventListener('keydown', (e) => this.keyDown(e));
    c.addEventListener('focus', () => this.schedule());
    c.addEventListener('blur', () => this.schedule());
  }

  fillSelects() {
    const { ui } = this;
    // Options are built as text (new Option), never markup: attribute values are untrusted.
    const fill = (select, list) => select.replaceChildren(...list.map((o) => new Option(o.label, o.id)));
    fill(ui.task, TASKS);
    ui.task.value = this.task;
    const origins = this.origins.some((o) => o.id === this.origin) ? this.origins : [...this.origins, originById(this.origin)];
    fill(ui.model, origins);
    ui.model.value = this.origin;
    fill(ui.compare, [{ id: 'none', label: 'nothing' }, ...origins.filter((o) => o.id !== this.origin)]);
    ui.compare.value = this.compareOrigin ?? 'none';
    ui.heatmap.checked = this.hasAttribute('heatmap');
    ui.refine.checked = this.hasAttribute('refine');
    const bad = [];
    const t = this.getAttribute('task');
    if (t !== null && !TASKS.some((x) => x.id === t)) bad.push(`unknown task “${t}”, showing ${this.task}`);
    const m = this.getAttribute('model');
    if (m !== null && !originById(m)) bad.push(`unknown model “${m}”, showing ${this.origin}`);
    const c = this.getAttribute('compare');
    if (c !== null && c !== 'none' && !originById(c)) bad.push(`unknown model to compare “${c}”, comparing nothing`);
    this.notice = bad.join('; ');
  }

  /** Whether this wasm build offers the numerical refinement. */
  get canRefine() {
    return typeof this.primary?.solver.solveRefined === 'function';
  }

  get refining() {
    return this.canRefine && this.hasAttribute('refine');
  }

  async reload() {
    const token = ++this.loadToken;
    const task = this.task;
    const originLabel = (id) => (ORIGINS.find((o) => o.id === id)?.label ?? id).replace(/ \(.*\)$/, '');
    this.dataset.state = 'loading';
    this.showStatus(`Loading the ${originLabel(this.origin)} model for ${task}…`);
    try {
      const primaryUrl = this.modelUrl(this.origin);
      const ghostUrl = this.compareOrigin && this.modelUrl(this.compareOrigin);
      const [p, g] = await Promise.all([loadModel(primaryUrl, task), ghostUrl ? loadModel(ghostUrl, task) : null]);
      if (token !== this.loadToken) return;
      const previousTask = this.primary?.solver.task;
      this.primary = { ...p, key: `${this.origin}/${task}` };
      this.ghost = g && { ...g, key: `${this.compareOrigin}/${task}`, label: originLabel(this.compareOrigin) };
      if (previousTask !== task) this.resetObstaclesFor(p.solver);
      this.solveTimes = [];
      this.warmUp(p.solver);
      this.showStatus(this.notice || null, !!this.notice);
      this.dataset.model = this.primary.key;
      this.dataset.task = task;
      this.dataset.heads = String(p.solver.heads);
      this.renderStatic();
      this.heat.image = null;
      if (this.hasAttribute('heatmap')) this.setHeatmap(true);
      this.readyPending = true; // 'ready' once a frame with this model has been drawn
      this.changed(true);
    } catch (err) {
      if (token !== this.loadToken) return;
      this.dataset.state = 'error';
      this.showStatus(`${err.message ?? err}`, true);
    }
  }

  /** A few untimed solves, so the readout does not show the first calls' one-off costs. */
  warmUp(solver) {
    const obstacles = new Float32Array(DEFAULT_DYNAMIC.slice(0, solver.maxDynamicObstacles).flat());
    for (let k = 0; k < 20; k++) solver.solve(0.5 + 0.05 * k, 1.0, obstacles).free();
  }

  resetObstaclesFor(solver) {
    const max = solver.maxDynamicObstacles;
    if (max === 0) this.dynamic = [];
    else if (this.explicitObstacles && this.dynamic.length <= max) this.explicitObstacles = false;
    else if (this.dynamic.length === 0 || this.dynamic.length > max) this.dynamic = DEFAULT_DYNAMIC.slice(0, max).map((o) => [...o]);
    this.selected = Math.min(this.selected, this.dynamic.length);
  }

  showStatus(text, isError = false) {
    const s = this.ui.status;
    s.textContent = text ?? '';
    s.classList.toggle('show', !!text);
    s.classList.toggle('error', isError);
  }

  // ---- model facts (panel) ------------------------------------------------------------------

  renderStatic() {
    const s = this.primary.solver;
    const { ui } = this;
    ui.r.model.textContent = `${s.taskLabel} · ${s.depth}×${s.width}, ${s.heads} head${s.heads > 1 ? 's' : ''}, ${s.parameters.toLocaleString('en')} weights`;
    ui.headRows.forEach((e) => (e.hidden = s.heads < 2));
    ui.ghostRows.forEach((e) => (e.hidden = !this.ghost));
    ui.refineRow.hidden = !this.canRefine;
    ui.ghostKey.hidden = !this.ghost;
    if (this.ghost) ui.ghostName.textContent = `compared: ${this.ghost.label}`;
    const lambda = [...s.multipliers];
    const labels = ['position (distal loss)'];
    if (s.jointLimit !== undefined) labels.push('joint limit θ0', 'joint limit θ1', 'joint limit θ2');
    const nObs = (lambda.length - labels.length) / 3;
    for (let k = 0; k < nObs; k++) for (const p of ['p1', 'p2', 'hand']) labels.push(`obstacle ${k + 1} · ${p}`);
    if (!lambda.length) {
      ui.mult.replaceChildren(Object.assign(document.createElement('span'), { className: 'none', textContent: 'This file stores no multipliers.' }));
      return;
    }
    const max = Math.max(...lambda, 1e-9);
    const span = (text) => Object.assign(document.createElement('span'), { textContent: text });
    ui.mult.replaceChildren(
      ...lambda.flatMap((v, i) => {
        const bar = Object.assign(document.createElement('span'), { className: 'bar' });
        const fill = bar.appendChild(document.createElement('i'));
        fill.style.width = `${((100 * v) / max).toFixed(1)}%`;
        return [span(labels[i] ?? `#${i}`), bar, span(fmtLambda(v))];
      }),
    );
  }

  // ---- interaction --------------------------------------------------------------------------

  get maxDynamic() {
    return this.primary?.solver.maxDynamicObstacles ?? 0;
  }

  addObstacle() {
    if (this.dynamic.length >= this.maxDynamic) return;
    // The default slot that is farthest from everything already placed.
    const free = DEFAULT_DYNAMIC.map((d) => ({
      d,
      gap: Math.min(...this.dynamic.map((o) => Math.hypot(o[0] - d[0], o[1] - d[1])), Infinity),
    })).sort((a, b) => b.gap - a.gap)[0].d;
    this.dynamic.push([...free]);
    this.selected = this.dynamic.length;
    this.changed(true);
  }

  removeSelected() {
    if (this.selected < 1 || this.selected > this.dynamic.length) return;
    this.dynamic.splice(this.selected - 1, 1);
    this.selected = Math.min(this.selected, this.dynamic.length);
    this.changed(true);
  }

  toWorld(e) {
    const rect = this.ui.canvas.getBoundingClientRect();
    const s = rect.width / (2 * VIEW);
    return [(e.clientX - rect.left) / s - VIEW, VIEW - (e.clientY - rect.top) / s];
  }

  /** Client pixel coordinates of a workspace point (metres); a test hook. */
  toClient(x, y) {
    const rect = this.ui.canvas.getBoundingClientRect();
    const s = rect.width / (2 * VIEW);
    return { x: rect.left + (x + VIEW) * s, y: rect.top + (VIEW - y) * s };
  }

  /** Milliseconds of work (solve + draw) of each recent frame; a test hook. */
  frameTimes() {
    return [...this.work];
  }

  pxPerMetre() {
    return this.ui.canvas.getBoundingClientRect().width / (2 * VIEW);
  }

  hit(w, touch = false) {
    const tol = (touch ? 24 : 12) / this.pxPerMetre();
    if (Math.hypot(w[0] - this.goal[0], w[1] - this.goal[1]) < tol) return { handle: 0, mode: 'move' };
    for (let k = this.dynamic.length - 1; k >= 0; k--) {
      const [x, y, r] = this.dynamic[k];
      const d = Math.hypot(w[0] - x, w[1] - y);
      if (Math.abs(d - r) < tol * 0.7) return { handle: k + 1, mode: 'radius' };
      if (d < r) return { handle: k + 1, mode: 'move' };
    }
    return null;
  }

  pointerDown(e) {
    if (!this.primary || e.button > 0) return;
    const w = this.toWorld(e);
    let h = this.hit(w, e.pointerType !== 'mouse');
    if (!h) {
      this.goal = [clamp(w[0], -VIEW, VIEW), clamp(w[1], -VIEW, VIEW)];
      h = { handle: 0, mode: 'move' };
    }
    const pos = h.handle === 0 ? this.goal : this.dynamic[h.handle - 1];
    this.selected = h.handle;
    this.drag = { ...h, id: e.pointerId, dx: pos[0] - w[0], dy: pos[1] - w[1] };
    this.ui.canvas.setPointerCapture(e.pointerId);
    if (e.pointerType === 'mouse') this.ui.canvas.focus({ preventScroll: true });
    e.preventDefault();
    this.changed(h.handle > 0);
  }

  pointerMove(e) {
    const w = this.toWorld(e);
    if (!this.drag || this.drag.id !== e.pointerId) {
      if (e.pointerType === 'mouse') {
        const h = this.hit(w);
        this.ui.canvas.style.cursor = !h ? 'crosshair' : h.mode === 'radius' ? 'nwse-resize' : 'grab';
      }
      return;
    }
    const d = this.drag;
    if (d.handle === 0) {
      this.goal = [clamp(w[0] + d.dx, -VIEW, VIEW), clamp(w[1] + d.dy, -VIEW, VIEW)];
      this.changed(false);
    } else {
      const o = this.dynamic[d.handle - 1];
      if (d.mode === 'radius') o[2] = clamp(Math.hypot(w[0] - o[0], w[1] - o[1]), MIN_R, MAX_R);
      else {
        o[0] = clamp(w[0] + d.dx, -VIEW, VIEW);
        o[1] = clamp(w[1] + d.dy, -VIEW, VIEW);
      }
      this.changed(true);
    }
  }

  pointerUp(e) {
    if (this.drag?.id === e.pointerId) this.drag = null;
  }

  keyDown(e) {
    const n = this.dynamic.length + 1;
    if (e.key === 'Tab') {
      const next = this.selected + (e.shiftKey ? -1 : 1);
      if (next >= 0 && next < n) {
        this.selected = next;
        e.preventDefault();
        this.changed(false);
      }
      return;
    }
    const step = e.shiftKey ? 0.1 : 0.02;
    const move = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] }[e.key];
    const o = this.selected === 0 ? this.goal : this.dynamic[this.selected - 1];
    if (move && o) {
      o[0] = clamp(o[0] + move[0], -VIEW, VIEW);
      o[1] = clamp(o[1] + move[1], -VIEW, VIEW);
      this.changed(this.selected > 0);
    } else if ((e.key === '+' || e.key === '=') && this.selected > 0) {
      o[2] = clamp(o[2] + 0.02, MIN_R, MAX_R);
      this.changed(true);
    } else if ((e.key === '-' || e.key === '_') && this.selected > 0) {
      o[2] = clamp(o[2] - 0.02, MIN_R, MAX_R);
      this.changed(true);
    } else if (e.key === 'Delete' || e.key === 'Backspace') {
      this.removeSelected();
    } else if (e.key === 'a' || e.key === 'A' || e.key === 'Insert') {
      this.addObstacle();
    } else return;
    e.preventDefault();
  }

  /** Something moved: redraw next frame; obstacles moved: the heat map is stale too. */
  changed(obstaclesMoved) {
    if (obstaclesMoved) this.requestHeat();
    this.schedule();
  }

  schedule() {
    if (!this.raf && this.isConnected) this.raf = requestAnimationFrame(() => this.frame());
  }

  // ---- heat map (worker) --------------------------------------------------------------------

  setHeatmap(on) {
    this.ui.heatmap.checked = on;
    this.ui.heatKey.hidden = !on;
    if (!on) {
      this.heat.image = null;
      this.schedule();
      return;
    }
    if (!this.primary) return;
    const h = this.heat;
    if (!h.worker) {
      h.worker = new Worker(new URL('./heatmap-worker.js', import.meta.url), { type: 'module' });
      h.worker.onmessage = (e) => this.heatMessage(e.data);
      h.worker.onerror = (e) => this.showStatus(`heat-map worker failed: ${e.message}`, true);
    }
    if (h.key !== this.primary.key) {
      h.key = this.primary.key;
      h.image = null;
      h.busy = false;
      h.worker.postMessage({ type: 'model', key: h.key, task: this.task, bytes: this.primary.bytes.slice().buffer });
    }
    this.requestHeat();
  }

  requestHeat() {
    const h = this.heat;
    if (!h.worker || !this.hasAttribute('heatmap') || !this.primary) return;
    if (h.busy || h.timer) {
      h.pending = true;
      return;
    }
    // Leave the worker idle a little between grids, so on a machine with few cores it does not
    // take the time the page needs to draw.
    const wait = HEAT_GAP_MS - (performance.now() - (h.doneAt ?? -Infinity));
    if (wait > 0) {
      h.timer = setTimeout(() => {
        h.timer = 0;
        this.requestHeat();
      }, wait);
      return;
    }
    h.busy = true;
    h.pending = false;
    h.worker.postMessage({
      type: 'grid',
      key: h.key,
      version: ++h.version,
      obstacles: new Float32Array(this.dynamic.flat()),
      bounds: [-VIEW, VIEW, -VIEW, VIEW],
      nx: HEAT_SIDE,
      ny: HEAT_SIDE,
    });
  }

  heatMessage(msg) {
    const h = this.heat;
    if (msg.key !== h.key) return;
    h.busy = false;
    if (msg.type === 'error') {
      this.showStatus(`heat map: ${msg.message}`, true);
      return;
    }
    h.doneAt = performance.now();
    h.image = this.heatImage(msg);
    h.count += 1;
    h.ms = msg.ms;
    this.dataset.heatmapCount = String(h.count);
    if (h.pending) this.requestHeat();
    this.schedule();
  }

  heatImage({ nx, ny, errors, violated }) {
    const canvas = new OffscreenCanvas(nx, ny);
    const g = canvas.getContext('2d');
    const img = g.createImageData(nx, ny);
    const reach = this.primary.solver.linkLengths.reduce((a, b) => a + b, 0);
    const stops = [[43, 122, 142], [108, 197, 106], [253, 231, 37]];
    const cell = (2 * VIEW) / nx;
    for (let j = 0; j < ny; j++) {
      for (let i = 0; i < nx; i++) {
        const src = j * nx + i;
        const dst = 4 * ((ny - 1 - j) * nx + i); // row 0 of the grid is the bottom
        const x = -VIEW + (i + 0.5) * cell;
        const y = -VIEW + (j + 0.5) * cell;
        if (Math.hypot(x, y) > reach) continue; // unreachable goals: left blank
        let rgb;
        let a;
        if (violated[src]) {
          rgb = [220, 38, 38];
          a = 95;
        } else {
          const t = clamp(Math.log10(Math.max(errors[src], 1e-4) / 0.001) / 2, 0, 1);
          const k = t < 0.5 ? 0 : 1;
          const u = t < 0.5 ? t * 2 : (t - 0.5) * 2;
          rgb = stops[k].map((c, n) => c + (stops[k + 1][n] - c) * u);
          a = 70 + 110 * t;
        }
        img.data.set([rgb[0], rgb[1], rgb[2], a], dst);
      }
    }
    g.putImageData(img, 0, 0);
    return canvas;
  }

  // ---- solving and drawing ------------------------------------------------------------------

  resize() {
    const c = this.ui.canvas;
    const css = c.getBoundingClientRect().width;
    const dpr = window.devicePixelRatio || 1;
    const px = Math.round(css * dpr);
    if (css > 0 && (c.width !== px || this.cssSize !== css)) {
      c.width = px;
      c.height = px;
      this.cssSize = css;
      this.dpr = dpr;
      this.schedule();
    }
  }

  solveWith(solver, obstacles, refined = false) {
    const t0 = performance.now();
    const s = refined
      ? solver.solveRefined(this.goal[0], this.goal[1], obstacles)
      : solver.solve(this.goal[0], this.goal[1], obstacles);
    const us = (performance.now() - t0) * 1000;
    const out = {
      theta: s.theta,
      points: s.points,
      error: s.error,
      jointLimit: s.jointLimit,
      collision: s.collision,
      feasible: s.feasible,
      head: s.head,
      us,
    };
    s.free();
    return out;
  }

  frame() {
    this.raf = 0;
    if (!this.primary || !this.cssSize) return;
    if (Math.round(this.cssSize * (window.devicePixelRatio || 1)) !== this.ui.canvas.width) this.resize(); // zoom
    const t0 = performance.now();
    const obstacles = new Float32Array(this.dynamic.flat());
    try {
      const refining = this.refining;
      this.sol = this.solveWith(this.primary.solver, obstacles, refining);
      this.netSol = refining ? this.solveWith(this.primary.solver, obstacles) : null;
      this.ghostSol = this.ghost ? this.solveWith(this.ghost.solver, obstacles) : null;
    } catch (err) {
      this.showStatus(`solve failed: ${err.message ?? err}`, true);
      return;
    }
    this.solveTimes.push(this.sol.us);
    if (this.solveTimes.length > 30) this.solveTimes.shift();
    this.draw();
    this.readout();
    if (this.readyPending) {
      this.readyPending = false;
      this.dataset.state = 'ready';
    }
    this.work.push(performance.now() - t0);
    if (this.work.length > 2000) this.work.splice(0, 1000);
  }

  readout() {
    const { ui, sol } = this;
    const s = this.primary.solver;
    ui.r.error.textContent = fmtLen(sol.error);
    ui.r.error.className = sol.error < 0.01 ? 'ok' : 'bad';
    const v = [];
    sol.jointLimit.forEach((b, j) => b && v.push(`θ${j} past its limit`));
    ['p1', 'p2', 'the hand'].forEach((p, j) => sol.collision[j] && v.push(`${p} inside an obstacle`));
    ui.r.violations.textContent = v.length ? v.join('; ') : 'all satisfied';
    ui.r.violations.className = v.length ? 'bad' : 'ok';
    const mean = this.solveTimes.reduce((a, b) => a + b, 0) / this.solveTimes.length;
    ui.r.time.textContent = `${mean.toFixed(0)} µs (mean of last ${this.solveTimes.length})${this.netSol ? ', network + refinement' : ''}`;
    if (s.heads > 1) ui.r.head.textContent = `${sol.head + 1} of ${s.heads} (the one with the lowest error + violation score)`;
    ui.netRows.forEach((e) => (e.hidden = !this.netSol));
    ui.netKey.hidden = !this.netSol;
    if (this.netSol) {
      const g = this.netSol;
      ui.r.net.textContent = `${fmtLen(g.error)}${g.feasible ? '' : ', breaks a constraint'}, ${g.us.toFixed(0)} µs`;
    }
    if (this.ghostSol) {
      const g = this.ghostSol;
      ui.r.ghost.textContent = `${this.ghost.label}: ${fmtLen(g.error)}${g.feasible ? '' : ', breaks a constraint'}`;
    }
    const sel = this.dynamic[this.selected - 1];
    ui.add.disabled = this.dynamic.length >= this.maxDynamic;
    ui.add.title = this.maxDynamic ? `up to ${this.maxDynamic} obstacles` : 'this task was trained with fixed obstacles only';
    ui.remove.disabled = !sel;
    ui.radius.disabled = !sel;
    if (sel && this.shadowRoot.activeElement !== ui.radius) ui.radius.value = String(sel[2]);
    ui.radiusOut.textContent = sel ? `${sel[2].toFixed(2)} m` : '(select a movable obstacle)';
    // Test hooks: what is drawn, in metres.
    const d = this.dataset;
    d.eeX = sol.points[4].toFixed(4);
    d.eeY = sol.points[5].toFixed(4);
    d.goalX = this.goal[0].toFixed(4);
    d.goalY = this.goal[1].toFixed(4);
    d.error = sol.error.toFixed(5);
    d.feasible = String(sol.feasible);
    d.theta = Array.from(sol.theta, (t) => t.toFixed(4)).join(',');
    d.obstacles = this.dynamic.map((o) => o.map((v) => v.toFixed(3)).join(',')).join(';');
    d.solveUs = mean.toFixed(1);
    d.selected = String(this.selected);
    d.refined = String(!!this.netSol);
    if (this.netSol) {
      d.networkEeX = this.netSol.points[4].toFixed(4);
      d.networkEeY = this.netSol.points[5].toFixed(4);
      d.networkError = this.netSol.error.toFixed(5);
    } else {
      delete d.networkEeX;
      delete d.networkEeY;
      delete d.networkError;
    }
    if (this.ghostSol) {
      d.compareEeX = this.ghostSol.points[4].toFixed(4);
      d.compareEeY = this.ghostSol.points[5].toFixed(4);
    } else {
      delete d.compareEeX;
      delete d.compareEeY;
    }
  }

  draw() {
    const { ctx, cssSize: size } = this;
    const dpr = this.ui.canvas.width / size;
    const s = size / (2 * VIEW);
    const X = (x) => size / 2 + x * s;
    const Y = (y) => size / 2 - y * s;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, size, size);
    const solver = this.primary.solver;
    const reach = solver.linkLengths.reduce((a, b) => a + b, 0);

    // Workspace: grid every 0.5 m, axes, reach circle.
    ctx.lineWidth = 1;
    for (let v = -3; v <= 3; v += 0.5) {
      ctx.strokeStyle = v === 0 ? '#cbd5e1' : Number.isInteger(v) ? '#e2e8f0' : '#f1f5f9';
      ctx.beginPath();
      ctx.moveTo(X(v), 0);
      ctx.lineTo(X(v), size);
      ctx.moveTo(0, Y(v));
      ctx.lineTo(size, Y(v));
      ctx.stroke();
    }
    ctx.fillStyle = '#94a3b8';
    ctx.font = '11px system-ui, sans-serif';
    ctx.textAlign = 'center';
    for (const v of [-3, -2, -1, 1, 2, 3]) ctx.fillText(`${v} m`, X(v), Y(0) + 14);
    ctx.textAlign = 'left';
    for (const v of [-3, -2, -1, 1, 2, 3]) ctx.fillText(`${v}`, X(0) + 5, Y(v) + 4);

    if (this.heat.image && this.hasAttribute('heatmap')) {
      ctx.imageSmoothingEnabled = true;
      ctx.drawImage(this.heat.image, X(-VIEW), Y(VIEW), 2 * VIEW * s, 2 * VIEW * s);
    }

    ctx.setLineDash([5, 5]);
    ctx.strokeStyle = '#94a3b8';
    ctx.beginPath();
    ctx.arc(X(0), Y(0), reach * s, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = '#94a3b8';
    ctx.textAlign = 'right';
    ctx.fillText('reach of the arm', X(reach * Math.SQRT1_2) - 4, Y(reach * Math.SQRT1_2) + 4);

    // Obstacles: which ones the drawn arm touches.
    const sol = this.sol;
    const pts = [[0, 0], [sol.points[0], sol.points[1]], [sol.points[2], sol.points[3]], [sol.points[4], sol.points[5]]];
    const touched = (x, y, r) => pts.slice(1).some((p) => Math.hypot(p[0] - x, p[1] - y) < r);
    const statics = solver.staticObstacles;
    for (let k = 0; k < statics.length; k += 3) {
      const [x, y, r] = [statics[k], statics[k + 1], statics[k + 2]];
      this.circle(X(x), Y(y), r * s, 'rgba(100,116,139,0.28)', touched(x, y, r) ? '#dc2626' : '#64748b', 1.5);
      ctx.fillStyle = '#475569';
      ctx.textAlign = 'center';
      ctx.fillText('fixed', X(x), Y(y) + 4);
    }
    const focused = this.shadowRoot.activeElement === this.ui.canvas;
    this.dynamic.forEach(([x, y, r], k) => {
      const sel = this.selected === k + 1;
      this.circle(X(x), Y(y), r * s, 'rgba(59,130,246,0.22)', touched(x, y, r) ? '#dc2626' : '#2563eb', sel ? 3 : 1.5);
      ctx.fillStyle = '#1d4ed8';
      ctx.textAlign = 'center';
      ctx.fillText(`${k + 1}`, X(x), Y(y) + 4);
      if (sel && focused) this.focusRing(X(x), Y(y), r * s + 6);
    });

    // The main arm, then the comparison arms over it, thin and dashed, so both stay visible.
    this.arm(sol, X, Y, s, null);
    if (this.netSol) this.arm(this.netSol, X, Y, s, '100,116,139');
    if (this.ghostSol) this.arm(this.ghostSol, X, Y, s, '124,58,237');

    // Target and the miss.
    const [gx, gy] = [X(this.goal[0]), Y(this.goal[1])];
    const [ex, ey] = [X(sol.points[4]), Y(sol.points[5])];
    if (sol.error > 0.01) {
      ctx.setLineDash([3, 3]);
      ctx.strokeStyle = '#dc2626';
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.moveTo(ex, ey);
      ctx.lineTo(gx, gy);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.strokeStyle = '#ea580c';
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    ctx.arc(gx, gy, 10, 0, 2 * Math.PI);
    ctx.moveTo(gx - 15, gy);
    ctx.lineTo(gx - 5, gy);
    ctx.moveTo(gx + 5, gy);
    ctx.lineTo(gx + 15, gy);
    ctx.moveTo(gx, gy - 15);
    ctx.lineTo(gx, gy - 5);
    ctx.moveTo(gx, gy + 5);
    ctx.lineTo(gx, gy + 15);
    ctx.stroke();
    if (this.selected === 0 && focused) this.focusRing(gx, gy, 18);

    // Scale bar.
    ctx.fillStyle = '#334155';
    ctx.fillRect(14, size - 18, s, 3);
    ctx.textAlign = 'left';
    ctx.fillText('1 m', 14, size - 24);
  }

  /** Draws an arm; `ghost` is an "r,g,b" colour for a dashed comparison arm, or null for the main one. */
  arm(sol, X, Y, s, ghost) {
    const { ctx } = this;
    const limit = this.primary.solver.jointLimit;
    const p = [[0, 0], [sol.points[0], sol.points[1]], [sol.points[2], sol.points[3]], [sol.points[4], sol.points[5]]];
    let phi = 0;
    if (!ghost && limit !== undefined) {
      // Joint-limit wedge at each joint: the allowed |θj| <= θmax around the previous link's direction.
      for (let j = 0; j < 3; j++) {
        const [x, y] = [X(p[j][0]), Y(p[j][1])];
        const bad = sol.jointLimit[j];
        ctx.beginPath();
        ctx.moveTo(x, y);
        ctx.arc(x, y, WEDGE_R * s, -(phi + limit), -(phi - limit));
        ctx.closePath();
        ctx.fillStyle = bad ? 'rgba(220,38,38,0.35)' : 'rgba(22,163,74,0.13)';
        ctx.strokeStyle = bad ? '#dc2626' : 'rgba(22,163,74,0.55)';
        ctx.lineWidth = 1;
        ctx.fill();
        ctx.stroke();
        if (j > 0) {
          // The previous link's direction, continued: θj is measured from here.
          ctx.setLineDash([2, 3]);
          ctx.strokeStyle = 'rgba(30,41,59,0.35)';
          ctx.beginPath();
          ctx.moveTo(x, y);
          ctx.lineTo(x + WEDGE_R * s * Math.cos(phi), y - WEDGE_R * s * Math.sin(phi));
          ctx.stroke();
          ctx.setLineDash([]);
        }
        phi += sol.theta[j];
      }
    }
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    ctx.strokeStyle = ghost ? `rgba(${ghost},0.9)` : '#1e293b';
    ctx.lineWidth = ghost ? 3 : 8;
    if (ghost) ctx.setLineDash([9, 5]);
    ctx.beginPath();
    ctx.moveTo(X(0), Y(0));
    for (let j = 1; j < 4; j++) ctx.lineTo(X(p[j][0]), Y(p[j][1]));
    ctx.stroke();
    ctx.setLineDash([]);
    if (!ghost) {
      // Base: a pedestal under the first joint.
      ctx.fillStyle = '#334155';
      ctx.beginPath();
      ctx.moveTo(X(0) - 11, Y(0) + 14);
      ctx.lineTo(X(0) + 11, Y(0) + 14);
      ctx.lineTo(X(0) + 5, Y(0));
      ctx.lineTo(X(0) - 5, Y(0));
      ctx.closePath();
      ctx.fill();
    }
    for (let j = 0; j < 4; j++) {
      const bad = j > 0 && sol.collision[j - 1];
      const limitBad = j < 3 && sol.jointLimit[j];
      const r = ghost ? 3.5 : j === 3 ? 5 : 7;
      if (bad && !ghost) this.circle(X(p[j][0]), Y(p[j][1]), 13, 'rgba(220,38,38,0.25)', null, 0);
      this.circle(
        X(p[j][0]),
        Y(p[j][1]),
        r,
        bad || limitBad ? '#dc2626' : ghost ? '#fff' : j === 3 ? '#1e293b' : '#fff',
        ghost ? `rgb(${ghost})` : bad || limitBad ? '#7f1d1d' : '#1e293b',
        2,
      );
    }
  }

  circle(x, y, r, fill, stroke, width) {
    const { ctx } = this;
    ctx.beginPath();
    ctx.arc(x, y, Math.max(r, 0.5), 0, 2 * Math.PI);
    if (fill) {
      ctx.fillStyle = fill;
      ctx.fill();
    }
    if (stroke && width) {
      ctx.strokeStyle = stroke;
      ctx.lineWidth = width;
      ctx.stroke();
    }
  }

  focusRing(x, y, r) {
    const { ctx } = this;
    ctx.setLineDash([4, 3]);
    ctx.strokeStyle = '#2563eb';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.setLineDash([]);
  }
}

if (!customElements.get('ik-demo')) customElements.define('ik-demo', IkDemo);

/**
 * Copies URL parameters (task, model, compare, heatmap, refine, controls, goal, obstacles, origins)
 * onto an element. A link is untrusted: names must be known ones (tasks, model origins), and no
 * parameter chooses where models are fetched from (`models` is an attribute for the embedder only).
 */
export function applyUrlParams(el, search = location.search) {
  const q = new URLSearchParams(search);
  const known = {
    task: (v) => TASKS.some((t) => t.id === v),
    model: (v) => !!originById(v),
    compare: (v) => v === 'none' || !!originById(v),
    controls: (v) => v === 'none',
    origins: (v) => v.split(/\s+/).every((o) => originById(o)),
    goal: (v) => /^[-+0-9.e, ]*$/i.test(v),
    obstacles: (v) => /^[-+0-9.e,; ]*$/i.test(v),
  };
  for (const [name, ok] of Object.entries(known)) {
    if (q.has(name) && ok(q.get(name))) el.setAttribute(name, q.get(name));
  }
  if (q.has('heatmap')) el.toggleAttribute('heatmap', !['0', 'false', 'off'].includes(q.get('heatmap')));
  if (q.has('refine')) el.toggleAttribute('refine', !['0', 'false', 'off'].includes(q.get('refine')));
  // The paper's own checkpoints are offered when the server provides them (scripts/serve.py does,
  // from ../shared/reference/paper-checkpoints; they are never committed).
  if (q.has('checkpoints') && !q.has('origins')) el.setAttribute('origins', 'ours compact paper-recipe paper-checkpoints');
}
