// <ik-demo>: the interactive arm, as one custom element. This file is the element and its
// attributes; each feature is a module under ik/ (scene, viewport, drawing, heat map, readout, …).
//
//   <script type="module" src="ik-demo.js"></script>
//   <ik-demo task="p-jl-4d"></ik-demo>
//
// Attributes: task (p, p-jl, p-jl-1s, p-jl-4s, p-jl-4d), model (ours | compact | paper-recipe |
// paper-checkpoints), compare (a second model drawn as a ghost arm, or none), heatmap (present =
// on), refine (present = network + numerical refinement, with the network-only arm drawn too),
// controls ("none" hides the panel), goal ("x,y" metres), obstacles ("x,y,r;x,y,r" metres),
// origins (the model origins offered, space-separated), models (base URL of the model folders,
// set by the embedding page; default ./models/ next to this file). Unknown values are rejected
// with a text notice (ik/params.js).
//
// Test hooks on the element: data-state (loading | ready | error), data-model ("ours/p"),
// data-ee-x / data-ee-y (the drawn end effector, metres), data-goal-x / data-goal-y,
// data-error (metres), data-feasible, data-collision, data-obstacle-hits, data-theta,
// data-obstacles, data-heads, data-head, data-start (when refined), data-heatmap-count,
// data-notice; methods toClient(x, y) (metres to client pixels) and frameTimes() (ms of work per
// frame).
import { drawFrame } from './ik/draw.js';
import { HeatMap } from './ik/heatmap.js';
import { loadModel, solveFrame } from './ik/models.js';
import { DEFAULT_DYNAMIC, ORIGINS, TASKS, VIEW, originById, originLabel } from './ik/names.js';
import { buildPanel, fillSelect } from './ik/panel.js';
import { applyUrlParams, modelUrl, readAttributes } from './ik/params.js';
import { renderFrame, renderModel, writeHooks } from './ik/readout.js';
import { Scene } from './ik/scene.js';
import { stylesheet } from './ik/styles.js';
import { Viewport } from './ik/viewport.js';

export { ORIGINS, TASKS, applyUrlParams };

const HIT_PX = 12; // pointer hit tolerance (CSS px); touch: HIT_PX_TOUCH
const HIT_PX_TOUCH = 24;
const SOLVE_TIMES = 30; // solve times averaged in the readout
const WORK_KEPT = 2000; // frame times kept for frameTimes()

export class IkDemo extends HTMLElement {
  static observedAttributes = ['task', 'model', 'compare', 'heatmap', 'refine', 'models', 'goal', 'obstacles', 'origins'];

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.adoptedStyleSheets = [stylesheet()];
    this.ui = buildPanel(root);
    this.ctx = this.ui.canvas.getContext('2d');
    this.vp = new Viewport(VIEW);
    this.scene = new Scene();
    this.primary = null; // { solver, bytes, key }
    this.ghost = null; // { solver, key, label }
    this.sol = this.netSol = this.ghostSol = null;
    this.solveTimes = [];
    this.work = [];
    this.notices = {}; // source ('attributes', 'url', 'heat') -> text
    this.heatImage = null;
    this.heat = new HeatMap(
      VIEW,
      (image, count) => {
        this.heatImage = image;
        this.dataset.heatmapCount = String(count);
        this.schedule();
      },
      (text) => this.setNotice('heat', text),
    );
    this.loadToken = 0;
    this.raf = 0;
    this.wire();
  }

  connectedCallback() {
    this.readSettings(true);
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(this.ui.canvas);
    this.scheduleReload();
  }

  disconnectedCallback() {
    this.resizeObserver?.disconnect();
    this.heat.stop();
    cancelAnimationFrame(this.raf);
    this.raf = 0;
  }

  attributeChangedCallback(name, oldValue, newValue) {
    if (!this.isConnected || oldValue === newValue) return;
    if (name === 'heatmap') this.setHeatmap(newValue !== null);
    else if (name === 'refine') {
      this.ui.refine.checked = newValue !== null;
      this.schedule();
    } else if (name === 'goal' || name === 'obstacles') {
      this.readSettings(true);
      this.changed(true);
    } else this.scheduleReload();
  }

  /** Validated settings from the attributes; `place` also moves the goal and obstacles to theirs. */
  readSettings(place = false) {
    this.settings = readAttributes((n) => this.getAttribute(n));
    if (place) this.scene.place(this.settings.goal, this.settings.obstacles);
    this.setNotice('attributes', this.settings.notices.join('; '));
    return this.settings;
  }

  /** Shows (or, with empty text, clears) a text notice from one source under the canvas. */
  setNotice(source, text) {
    if (text) this.notices[source] = text;
    else delete this.notices[source];
    const all = Object.values(this.notices).join(' · ');
    this.ui.notice.textContent = all;
    this.ui.notice.hidden = !all;
    if (all) this.dataset.notice = all;
    else delete this.dataset.notice;
  }

  /** Loads once for a burst of attribute changes (e.g. URL parameters applied right after upgrade). */
  scheduleReload() {
    if (this.reloadQueued) return;
    this.reloadQueued = true;
    queueMicrotask(() => {
      this.reloadQueued = false;
      if (!this.isConnected) return;
      this.readSettings();
      this.fillSelects();
      this.reload();
    });
  }

  get task() {
    return this.settings.task;
  }

  modelUrl(origin) {
    return modelUrl(this.getAttribute('models'), new URL('./models/', import.meta.url).href, origin, this.task, document.baseURI);
  }

  wire() {
    const { ui, scene } = this;
    ui.task.addEventListener('change', () => this.setAttribute('task', ui.task.value));
    ui.model.addEventListener('change', () => this.setAttribute('model', ui.model.value));
    ui.compare.addEventListener('change', () => this.setAttribute('compare', ui.compare.value));
    ui.heatmap.addEventListener('change', () => this.toggleAttribute('heatmap', ui.heatmap.checked));
    ui.refine.addEventListener('change', () => this.toggleAttribute('refine', ui.refine.checked));
    ui.add.addEventListener('click', () => scene.add() && this.changed(true));
    ui.remove.addEventListener('click', () => scene.removeSelected() && this.changed(true));
    ui.radius.addEventListener('input', () => scene.setRadius(Number(ui.radius.value)) && this.changed(true));
    const c = ui.canvas;
    c.addEventListener('pointerdown', (e) => this.pointerDown(e));
    c.addEventListener('pointermove', (e) => this.pointerMove(e));
    c.addEventListener('pointerup', (e) => scene.release(e.pointerId));
    c.addEventListener('pointercancel', (e) => scene.release(e.pointerId));
    c.addEventListener('keydown', (e) => this.keyDown(e));
    c.addEventListener('focus', () => this.schedule());
    c.addEventListener('blur', () => this.schedule());
  }

  fillSelects() {
    const { ui, settings: s } = this;
    const origins = s.origins.map(originById);
    fillSelect(ui.task, TASKS, s.task);
    fillSelect(ui.model, origins, s.origin);
    fillSelect(ui.compare, [{ id: 'none', label: 'nothing' }, ...origins.filter((o) => o.id !== s.origin)], s.compare ?? 'none');
    ui.heatmap.checked = this.hasAttribute('heatmap');
    ui.refine.checked = this.hasAttribute('refine');
  }

  get refining() {
    return this.hasAttribute('refine');
  }

  async reload() {
    const token = ++this.loadToken;
    const { task, origin, compare } = this.settings;
    this.dataset.state = 'loading';
    this.showStatus(`Loading the ${originLabel(origin)} model for ${task}…`);
    try {
      const [p, g] = await Promise.all([
        loadModel(this.modelUrl(origin), task),
        compare ? loadModel(this.modelUrl(compare), task) : null,
      ]);
      if (token !== this.loadToken) return;
      const previousTask = this.primary?.solver.task;
      const { solver } = p;
      // The model's fixed facts, read once rather than through wasm getters every frame.
      const facts = { reach: solver.reach, statics: solver.staticObstacles, jointLimit: solver.jointLimit, heads: solver.heads };
      this.primary = { ...p, facts, key: `${origin}/${task}` };
      this.ghost = g && { ...g, key: `${compare}/${task}`, label: originLabel(compare) };
      if (previousTask !== task) this.scene.resetFor(p.solver.maxDynamicObstacles);
      this.solveTimes = [];
      this.warmUp(p.solver);
      this.showStatus(null);
      Object.assign(this.dataset, { model: this.primary.key, task, heads: String(p.solver.heads) });
      renderModel(this.ui, p.solver, this.ghost);
      this.heatImage = null;
      if (this.hasAttribute('heatmap')) this.setHeatmap(true);
      this.readyPending = true; // 'ready' once a frame with this model has been drawn
      this.changed(true);
    } catch (err) {
      if (token !== this.loadToken) return;
      this.dataset.state = 'error';
      this.showStatus(`${err?.message ?? err}`, true);
    }
  }

  /** A few untimed solves, so the readout does not show the first calls' one-off costs. */
  warmUp(solver) {
    const obstacles = new Float32Array(DEFAULT_DYNAMIC.slice(0, solver.maxDynamicObstacles).flat());
    for (let k = 0; k < 20; k++) solver.solve(0.5 + 0.05 * k, 1.0, obstacles).free();
  }

  /** The status over the canvas (loading, or a failure): text only. */
  showStatus(text, isError = false) {
    const s = this.ui.status;
    s.textContent = text ?? '';
    s.classList.toggle('show', !!text);
    s.classList.toggle('error', isError);
  }

  setHeatmap(on) {
    this.ui.heatmap.checked = on;
    this.ui.heatKey.hidden = !on;
    if (!on) {
      this.heatImage = null;
      this.schedule();
    } else if (this.primary) {
      const { key, bytes } = this.primary;
      this.heat.setModel(key, this.task, bytes, () => this.scene.obstacles());
    }
  }

  /** Something moved: redraw next frame; obstacles moved: the heat map is stale too. */
  changed(obstaclesMoved) {
    if (obstaclesMoved && this.hasAttribute('heatmap')) this.heat.request();
    this.schedule();
  }

  schedule() {
    if (!this.raf && this.isConnected) this.raf = requestAnimationFrame(() => this.frame());
  }

  // ---- pointer and keys: the scene decides, the viewport converts -----------------------------

  /** The viewport for the canvas's current client rectangle. */
  viewport() {
    return this.vp.set(this.ui.canvas.getBoundingClientRect());
  }

  pointerDown(e) {
    if (!this.primary || e.button > 0) return;
    const vp = this.viewport();
    const tol = (e.pointerType === 'mouse' ? HIT_PX : HIT_PX_TOUCH) / vp.scale;
    const moved = this.scene.press(vp.toWorld(e.clientX, e.clientY), tol, e.pointerId);
    this.ui.canvas.setPointerCapture(e.pointerId);
    if (e.pointerType === 'mouse') this.ui.canvas.focus({ preventScroll: true });
    e.preventDefault();
    this.changed(moved);
  }

  pointerMove(e) {
    const vp = this.viewport();
    const w = vp.toWorld(e.clientX, e.clientY);
    const what = this.scene.dragTo(w, e.pointerId);
    if (what) this.changed(what === 'obstacles');
    else if (e.pointerType === 'mouse') {
      const h = this.scene.hit(w, HIT_PX / vp.scale);
      this.ui.canvas.dataset.cursor = !h ? '' : h.mode === 'radius' ? 'resize' : 'grab';
    }
  }

  keyDown(e) {
    const what = this.scene.key(e);
    if (!what) return;
    e.preventDefault();
    e.stopPropagation(); // a used key is the canvas's: a host page (e.g. a book) must not act on it too
    this.changed(what === 'obstacles');
  }

  /** Client pixel coordinates of a workspace point (metres); a test hook. */
  toClient(x, y) {
    return this.viewport().toClient(x, y);
  }

  /** Milliseconds of work (solve + draw) of each recent frame; a test hook. */
  frameTimes() {
    return [...this.work];
  }

  // ---- one frame: solve, draw, read out -------------------------------------------------------

  resize() {
    const c = this.ui.canvas;
    const css = c.getBoundingClientRect().width;
    const px = Math.round(css * (window.devicePixelRatio || 1));
    if (css > 0 && (c.width !== px || this.cssSize !== css)) {
      c.width = c.height = px;
      this.cssSize = css;
      this.schedule();
    }
  }

  frame() {
    this.raf = 0;
    if (!this.primary || !this.cssSize) return;
    if (Math.round(this.cssSize * (window.devicePixelRatio || 1)) !== this.ui.canvas.width) this.resize(); // zoom
    const t0 = performance.now();
    const { scene, primary, ghost } = this;
    try {
      Object.assign(this, solveFrame(primary.solver, ghost?.solver, scene.goal, scene.obstacles(), this.refining));
    } catch (err) {
      this.showStatus(`solve failed: ${err?.message ?? err}`, true);
      return;
    }
    this.solveTimes.push(this.sol.us);
    if (this.solveTimes.length > SOLVE_TIMES) this.solveTimes.shift();
    const { facts } = primary;
    const vp = this.viewport();
    drawFrame(this.ctx, vp, this.ui.canvas.width / vp.size, {
      ...facts,
      scene,
      sol: this.sol,
      netSol: this.netSol,
      ghostSol: this.ghostSol,
      heatImage: this.hasAttribute('heatmap') ? this.heatImage : null,
      focused: this.shadowRoot.activeElement === this.ui.canvas,
    });
    const meanUs = renderFrame(this.ui, {
      sol: this.sol,
      netSol: this.netSol,
      ghostSol: this.ghostSol,
      ghostLabel: ghost?.label,
      heads: facts.heads,
      times: this.solveTimes,
      scene,
      radiusFocused: this.shadowRoot.activeElement === this.ui.radius,
    });
    writeHooks(this.dataset, { sol: this.sol, netSol: this.netSol, ghostSol: this.ghostSol, scene, meanUs });
    if (this.readyPending) {
      this.readyPending = false;
      this.dataset.state = 'ready';
    }
    this.work.push(performance.now() - t0);
    if (this.work.length > WORK_KEPT) this.work.splice(0, WORK_KEPT / 2);
  }
}

if (!customElements.get('ik-demo')) customElements.define('ik-demo', IkDemo);
