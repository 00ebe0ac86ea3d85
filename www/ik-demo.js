// <ik-demo>: the interactive arm, as one custom element. This file is the element: its
// attributes and properties and the frame loop's scheduling; each feature is a module under ik/
// (loading a model, scene, viewport, drawing, heat map, readout, path mode, trained networks, …).
//
//   <script type="module" src="ik-demo.js"></script>
//   <ik-demo task="p-jl-4d" heatmap></ik-demo>
//
// The public API (attributes, properties, events, CSS custom properties, parts) is data in
// ik/api.js, and is documented from there (docs/book/src/embedding.md, dist/custom-elements.json).
// Every attribute has a property of the same name, reflected both ways and usable before the
// element connects (ik/reflect.js); a property's value is checked (ik/props.js) and a refused one
// leaves the element as it was, with a text notice and an `ik-error` event. Events: `ik-ready`,
// `ik-solve`, `ik-error` (ik/events.js). Unknown attribute values are rejected with a text notice
// (ik/params.js). Importing this file without a DOM (Node, a static-site build) defines nothing
// and throws nothing.
//
// Test hooks (ik/api.js TEST_HOOKS; not an API, they may change): data-* attributes the element
// writes on itself (data-state, data-model, data-ee-x, …) and the methods toClient(x, y),
// frameTimes() and frameMoves(since).
import { ATTRIBUTE_NAMES } from './ik/api.js';
import { emit, errorDetail } from './ik/events.js';
import { frame } from './ik/frame.js';
import { HeatMap } from './ik/heatmap.js';
import { wireCanvas } from './ik/input.js';
import { KeptModels } from './ik/kept.js';
import { Loading } from './ik/loading.js';
import { DEFAULT_DYNAMIC, ORIGINS, TASKS, VIEW, originById } from './ik/names.js';
import { buildPanel, fillSelect } from './ik/panel.js';
import { applyUrlParams, modelUrl, modelsBase, readAttributes } from './ik/params.js';
import { PathMode } from './ik/pathmode.js';
import { propertyToAttribute } from './ik/props.js';
import { defineProperties, upgradeProperties } from './ik/reflect.js';
import { Scene } from './ik/scene.js';
import { stylesheet } from './ik/styles.js';
import { timeWhenRested } from './ik/timing.js';
import { Trained } from './ik/trained.js';
import { Viewport } from './ik/viewport.js';

export { ORIGINS, TASKS, applyUrlParams };

const UNFOLDED_PX = 1000; // from this element width the multipliers and the help start unfolded (the project page; not a book or a 900 px iframe)

// Without a DOM (Node, server-side rendering) the class extends a stand-in and is not defined.
const Base = globalThis.HTMLElement ?? class {};

export class IkDemo extends Loading(Trained(Base)) {
  static observedAttributes = ATTRIBUTE_NAMES;

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.adoptedStyleSheets = [stylesheet()];
    this.ui = buildPanel(root);
    this.pathMode = new PathMode(this); // the path mode and the hypotheses toggle (ik/pathmode.js)
    this.ctx = this.ui.canvas.getContext('2d');
    this.vp = new Viewport(VIEW);
    this.scene = new Scene();
    this.settings = null; // the validated attributes, read on connect and on each change
    this.primary = null; // { solver, bytes, key, name, origin, owned }
    // What drives the arm: null (the committed model the attributes name), 'live' (the Train
    // panel's network as it trains) or a kept network's id (ik/trained.js).
    this.choice = null;
    this.live = null; // { bytes, task, steps }: the Train panel's latest network
    this.kept = new KeptModels(); // "use this model": trained networks kept for the session
    this.version = 0; // makes each network from bytes its own key (the heat map's worker reloads)
    this.ghost = null; // { solver, key, label }
    this.sol = this.netSol = this.ghostSol = null;
    this.timed = null; // { us, n, ms } of the last timed batch
    this.timer = 0;
    this.said = '';
    this.work = [];
    this.moves = [];
    this.movesSeen = 0;
    this.notices = {}; // source ('attributes', 'property', 'url', 'load', 'heat') -> text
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
    upgradeProperties(this); // values a page set before this class was defined
    if (this.readSettings(true).path) this.pathMode.setShape(this.settings.path);
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(this.ui.canvas);
    this.scheduleReload();
  }

  disconnectedCallback() {
    this.resizeObserver?.disconnect();
    this.heat.stop();
    clearTimeout(this.timer);
    cancelAnimationFrame(this.raf);
    this.raf = 0;
  }

  attributeChangedCallback(name, oldValue, newValue) {
    if (!this.isConnected || !this.settings || oldValue === newValue) return;
    if (name === 'task' && this.adopting) {
      // The network shown is of this task already (adoptTask): only the panel follows.
      this.readSettings();
      this.fillSelects();
      return;
    }
    if (name === 'heatmap') this.setHeatmap(this.readSettings().heatmap);
    else if (name === 'refine') {
      this.ui.refine.checked = this.readSettings().refine;
      this.timed = null; // the last batch timed the other kind of solve
      this.changed(false);
    } else if (name === 'path') this.pathMode.setShape(this.readSettings().path ?? 'none');
    else if (name === 'goal' || name === 'obstacles') this.place();
    else if (name === 'controls') this.readSettings(); // the stylesheet hides the panel; a bad value is a notice
    else this.scheduleReload();
  }

  /** Validated settings from the attributes (a refused value keeps the one before); `place` also moves the goal and obstacles to theirs. */
  readSettings(place = false) {
    this.settings = this.current();
    if (place) this.scene.place(this.settings.goal, this.settings.obstacles);
    this.setNotice('attributes', this.settings.notices.join('; '));
    return this.settings;
  }

  /** The settings the attributes say now (before connecting too: the properties read these). */
  current() {
    return readAttributes((n) => this.getAttribute(n), this.settings);
  }

  /** The goal and obstacles attributes (or properties) changed: the scene takes them. */
  place() {
    this.readSettings(true);
    this.changed(true);
  }

  /**
   * A property's setter (ik/reflect.js): the value checked (ik/props.js) becomes its attribute,
   * or is refused, with a notice and `ik-error`, and nothing changes.
   */
  setProperty(name, value) {
    const max = this.primary?.solver.maxDynamicObstacles ?? DEFAULT_DYNAMIC.length;
    const r = propertyToAttribute(name, value, { task: this.primary?.solver.task ?? null, maxObstacles: max });
    if (r.error) {
      delete this.notices.property; // the same refusal twice is told twice
      this.setNotice('property', r.error);
      return;
    }
    this.setNotice('property', '');
    const same = this.getAttribute(name) === r.attr;
    if (r.attr === null) this.removeAttribute(name);
    else this.setAttribute(name, r.attr);
    // The same text again still moves the goal or obstacles back from where they were dragged.
    if (same && (name === 'goal' || name === 'obstacles') && this.settings) this.place();
  }

  /** Whether a model is loaded and drawn: 'loading', 'ready' or 'error' (the data-state hook). */
  get state() {
    return this.dataset.state ?? 'loading';
  }

  /**
   * Shows (or, with empty text, clears) a text notice from one source under the canvas; a new
   * text is also told to the host as `ik-error`.
   */
  setNotice(source, text) {
    const fresh = !!text && this.notices[source] !== text;
    if (text) this.notices[source] = text;
    else delete this.notices[source];
    const all = Object.values(this.notices).join(' · ');
    this.ui.notice.textContent = all;
    this.ui.notice.hidden = !all;
    if (all) this.dataset.notice = all;
    else delete this.dataset.notice;
    if (fresh) emit(this, 'ik-error', errorDetail(text));
  }

  modelUrl(origin) {
    return modelUrl(this.getAttribute('models'), new URL('./models/', import.meta.url).href, origin, this.settings.task, document.baseURI);
  }

  /** The folder every model file of this element comes from (a URL ending in `/`). */
  modelsBase() {
    return modelsBase(this.getAttribute('models'), new URL('./models/', import.meta.url).href, document.baseURI);
  }

  wire() {
    const { ui, scene } = this;
    ui.task.addEventListener('change', () => {
      this.choice = null; // a trained network belongs to its task
      this.setAttribute('task', ui.task.value);
    });
    ui.model.addEventListener('change', () => this.choose(ui.model.value));
    ui.compare.addEventListener('change', () => this.setAttribute('compare', ui.compare.value));
    ui.heatmap.addEventListener('change', () => (this.heatmap = ui.heatmap.checked));
    ui.refine.addEventListener('change', () => (this.refine = ui.refine.checked));
    ui.steps.toggle.addEventListener('change', () => {
      this.stepIndex = null; // the last iterate first
      this.schedule();
    });
    ui.steps.range.addEventListener('input', () => {
      this.stepIndex = Number(ui.steps.range.value);
      this.schedule();
    });
    ui.self.range.addEventListener('input', () => {
      this.selfAngle = Number(ui.self.range.value);
      this.schedule();
    });
    ui.add.addEventListener('click', () => scene.add() && this.changed(true));
    ui.remove.addEventListener('click', () => scene.removeSelected() && this.changed(true));
    ui.radius.addEventListener('input', () => scene.setRadius(Number(ui.radius.value)) && this.changed(true));
    wireCanvas(this);
  }

  fillSelects() {
    const { ui, settings: s } = this;
    const origins = s.origins.map(originById);
    fillSelect(ui.task, TASKS, s.task);
    const trained = this.kept.options();
    if (this.live) trained.unshift({ id: 'live', label: `training now: ${this.live.task}` });
    if (this.replay?.label) trained.unshift({ id: 'replay', label: `replay of ours: ${this.replay.label}` });
    const shown = this.replay?.label ? 'replay' : this.choice;
    const chosen = trained.some((o) => o.id === shown) ? shown : s.origin;
    fillSelect(ui.model, [...origins, ...trained], chosen);
    fillSelect(ui.compare, [{ id: 'none', label: 'nothing' }, ...origins.filter((o) => o.id !== s.origin)], s.compare ?? 'none');
    ui.heatmap.checked = s.heatmap;
    ui.refine.checked = s.refine;
  }

  get refining() {
    return !!this.settings?.refine;
  }

  setHeatmap(on) {
    this.ui.heatmap.checked = on;
    this.ui.heatKey.hidden = !on;
    if (!on) {
      this.heatImage = null;
      this.schedule();
    } else if (this.primary) {
      const { key, bytes, solver, module } = this.primary;
      this.heat.setModel({ key, task: solver.task, bytes, solver, module }, () => this.scene.obstacles());
      this.dataset.heatMode = this.heat.mode;
    }
  }

  /** Something moved: redraw next frame; obstacles moved: the heat map is stale too. */
  changed(obstaclesMoved) {
    this.selfAngle = null; // a moved goal or obstacle: the network's answer again, from this pose
    if (obstaclesMoved && this.settings?.heatmap) this.heat.request();
    timeWhenRested(this);
    this.schedule();
  }

  schedule() {
    if (!this.raf && this.isConnected) this.raf = requestAnimationFrame(() => this.frame());
  }

  // ---- the viewport (pointer and keys are wired in ik/input.js) ---------------------------------

  /** The viewport for the canvas's current client rectangle. */
  viewport() {
    return this.vp.set(this.ui.canvas.getBoundingClientRect());
  }

  /** Client pixel coordinates of a workspace point (metres); a test hook. */
  toClient(x, y) {
    return this.viewport().toClient(x, y);
  }

  /** Whether the next frame solves from this frame's pose (`solveDrag`): off a path, not step by step. */
  carriesPose() {
    return !!this.sol && !this.pathMode.active && !this.stepping();
  }

  /** Step by step: refining with the steps shown, so the refinement runs from scratch. */
  stepping() {
    return this.refining && this.ui.steps.toggle.checked;
  }

  /**
   * The arm's move (radians, the core's `change`) of each frame solved from the last pose since
   * frame `since` of them (as far back as kept), and how many there have been; a test hook.
   */
  frameMoves(since = 0) {
    const first = this.movesSeen - this.moves.length;
    return { seen: this.movesSeen, moves: this.moves.slice(Math.max(0, since - first)) };
  }

  /** Milliseconds of work (solve + draw) of each recent frame; a test hook. */
  frameTimes() {
    return [...this.work];
  }

  resize() {
    const c = this.ui.canvas;
    const css = c.getBoundingClientRect().width;
    const px = Math.round(css * (window.devicePixelRatio || 1));
    // The multipliers and the help start open where the element is wide (panel beside a large
    // canvas), folded elsewhere (a book's column, a phone), so the element stays compact there.
    if (css > 0 && this.foldsSet === undefined) {
      this.foldsSet = this.getBoundingClientRect().width >= UNFOLDED_PX;
      this.ui.multBox.open = this.ui.helpBox.open = this.foldsSet;
    }
    if (css > 0 && (c.width !== px || this.cssSize !== css)) {
      c.width = c.height = px;
      this.cssSize = css;
      this.schedule();
    }
  }

  /** One frame: solve, draw, read out, tell the host (ik/frame.js). */
  frame() {
    this.raf = 0;
    if (!this.primary || !this.cssSize) return;
    if (Math.round(this.cssSize * (window.devicePixelRatio || 1)) !== this.ui.canvas.width) this.resize(); // zoom
    frame(this);
  }
}

defineProperties(IkDemo); // a property for every attribute (ik/reflect.js)

if (globalThis.customElements && !customElements.get('ik-demo')) customElements.define('ik-demo', IkDemo);
