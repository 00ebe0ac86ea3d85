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
// path (circle | eight | line | none: the target follows that path, ik/pathmode.js),
// origins (the model origins offered, space-separated), models (base URL of the model folders,
// set by the embedding page; default ./models/ next to this file), wasm (URL of ldl_ik_bg.wasm;
// default next to this file; the first element on a page decides for all). Unknown values are
// rejected with a text notice (ik/params.js). Importing this file without a DOM (Node, a
// static-site build) defines nothing and throws nothing.
//
// Test hooks on the element: data-state (loading | ready | error), data-model ("ours/p"),
// data-ee-x / data-ee-y (the drawn end effector, metres), data-goal-x / data-goal-y,
// data-error (metres), data-feasible, data-collision, data-obstacle-hits, data-theta,
// data-obstacles, data-heads, data-head, data-pick (best | nearest | path | given: how the
// core picked the arm), data-change (rad the arm moved from the last frame's pose, while it
// carries one; the hypothesis row says when that is a jump), data-branch-ended (after a jump:
// true where no pose of the arm within 0.5 rad reaches the goal), data-start and data-network-pick
// (when refined), data-heatmap-count,
// data-notice, data-solve-us (µs per solve, from a timed batch), data-heat-mode (worker | main),
// data-load-error; in path mode (ik/pathmode.js) data-path (the shape), data-path-waypoints,
// data-path-at, data-path-jumps (steps > 0.5 rad), data-path-unavoidable, data-path-violated,
// data-path-largest (rad), data-path-ms, data-path-solves (solvePath calls so far),
// data-path-plotted, data-path-playing, and data-hypotheses (arms drawn faintly); methods
// toClient(x, y) (metres to client pixels) and frameTimes() (ms of work per frame).
import { drawFrame } from './ik/draw.js';
import { drawOverlay } from './ik/overlay.js';
import { HeatMap } from './ik/heatmap.js';
import { wireCanvas } from './ik/input.js';
import { PACKED } from './ik/build.js';
import { KeptModels, isKeptId } from './ik/kept.js';
import { ensureWasm, loadModel, solveFrame } from './ik/models.js';
import { timeWhenRested } from './ik/timing.js';
import { DEFAULT_DYNAMIC, ORIGINS, TASKS, VIEW, originById, originLabel } from './ik/names.js';
import { buildPanel, fillSelect } from './ik/panel.js';
import { applyUrlParams, modelUrl, modelsBase, readAttributes } from './ik/params.js';
import { renderFrame, renderModel, writeHooks } from './ik/readout.js';
import { PathMode } from './ik/pathmode.js';
import { Scene } from './ik/scene.js';
import { renderSteps, stepsOf } from './ik/steps.js';
import { stylesheet } from './ik/styles.js';
import { Viewport } from './ik/viewport.js';

export { ORIGINS, TASKS, applyUrlParams };

const WORK_KEPT = 2000; // frame times kept for frameTimes()
const UNFOLDED_PX = 1000; // from this element width the multipliers and the help start unfolded (the project page; not a book or a 900 px iframe)

// Without a DOM (Node, server-side rendering) the class extends a stand-in and is not defined.
const Base = globalThis.HTMLElement ?? class {};

export class IkDemo extends Base {
  static observedAttributes = ['task', 'model', 'compare', 'heatmap', 'refine', 'models', 'wasm', 'goal', 'obstacles', 'origins', 'path'];

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.adoptedStyleSheets = [stylesheet()];
    this.ui = buildPanel(root);
    this.path = new PathMode(this); // the path mode and the hypotheses toggle (ik/pathmode.js)
    this.ctx = this.ui.canvas.getContext('2d');
    this.vp = new Viewport(VIEW);
    this.scene = new Scene();
    this.primary = null; // { solver, bytes, key, name, origin, owned }
    // What drives the arm: null (the committed model the attributes name), 'live' (the Train
    // panel's network as it trains) or a kept network's id. The selector lists all three kinds.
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
    if (this.readSettings(true).path) this.path.setShape(this.settings.path);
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
    if (!this.isConnected || oldValue === newValue) return;
    if (name === 'task' && this.adopting) {
      // The network shown is of this task already (adoptTask): only the panel follows.
      this.readSettings();
      this.fillSelects();
      return;
    }
    if (name === 'heatmap') this.setHeatmap(newValue !== null);
    else if (name === 'refine') {
      this.ui.refine.checked = newValue !== null;
      this.timed = null; // the last batch timed the other kind of solve
      this.changed(false);
    } else if (name === 'path') this.path.setShape(this.readSettings().path ?? 'none');
    else if (name === 'goal' || name === 'obstacles') {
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

  /** The folder every model file of this element comes from (a URL ending in `/`). */
  modelsBase() {
    return modelsBase(this.getAttribute('models'), new URL('./models/', import.meta.url).href, document.baseURI);
  }

  /** How model files load: dist/'s packed twins for its own models, else a fetch (ik/build.js). */
  loadOptions() {
    const wasm = this.getAttribute('wasm');
    return { packed: PACKED && !this.getAttribute('models'), wasmUrl: wasm ? new URL(wasm, document.baseURI).href : undefined };
  }

  wire() {
    const { ui, scene } = this;
    ui.task.addEventListener('change', () => {
      this.choice = null; // a trained network belongs to its task
      this.setAttribute('task', ui.task.value);
    });
    ui.model.addEventListener('change', () => this.choose(ui.model.value));
    ui.compare.addEventListener('change', () => this.setAttribute('compare', ui.compare.value));
    ui.heatmap.addEventListener('change', () => this.toggleAttribute('heatmap', ui.heatmap.checked));
    ui.refine.addEventListener('change', () => this.toggleAttribute('refine', ui.refine.checked));
    ui.steps.toggle.addEventListener('change', () => {
      this.stepIndex = null; // the last iterate first
      this.schedule();
    });
    ui.steps.range.addEventListener('input', () => {
      this.stepIndex = Number(ui.steps.range.value);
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
    ui.heatmap.checked = this.hasAttribute('heatmap');
    ui.refine.checked = this.hasAttribute('refine');
  }

  get refining() {
    return this.hasAttribute('refine');
  }

  async reload() {
    const token = ++this.loadToken;
    this.dropReplay(); // a reload (another task, model or compare) ends a replay
    const { task, origin, compare } = this.settings;
    const hadModel = !!this.primary;
    this.dataset.state = 'loading';
    if (!hadModel) this.showStatus(`Loading the ${originLabel(origin)} model for ${task}…`);
    const opts = this.loadOptions();
    const chosen = this.chosen();
    if (!chosen) this.choice = null;
    try {
      const [p, g, w] = await Promise.all([
        chosen ? this.fromBytes(chosen.bytes) : loadModel(this.modelUrl(origin), task, opts),
        compare ? loadModel(this.modelUrl(compare), task, opts) : null,
        ensureWasm(opts.wasmUrl),
      ]);
      if (token !== this.loadToken) return;
      this.ghost = g && { ...g, key: `${compare}/${task}`, label: originLabel(compare) };
      this.setPrimary(p, chosen ? chosen.origin : origin, w.module);
      this.timed = null;
      this.warmUp(p.solver);
      this.showStatus(null);
      this.setNotice('load', '');
      delete this.dataset.loadError;
      this.heatImage = null;
      this.readyPending = true; // 'ready' once a frame with this model has been drawn
      this.changed(true);
    } catch (err) {
      if (token !== this.loadToken) return;
      const text = `${err?.message ?? err}`;
      this.dataset.loadError = text;
      if (hadModel) {
        // The model shown before stays loaded and usable; the selects show it again.
        this.setNotice('load', `${text}; still showing ${this.primary.name}`);
        this.ui.task.value = this.primary.solver.task;
        this.ui.model.value = this.primary.origin === 'trained' ? 'live' : this.primary.origin;
        this.dataset.state = 'ready';
      } else {
        this.dataset.state = 'error';
        this.showStatus(text, true);
      }
    }
  }

  /** A solver of its own (freed when replaced) from a model file's bytes. */
  async fromBytes(bytes) {
    const w = await ensureWasm(this.loadOptions().wasmUrl);
    return { solver: w.glue.Solver.fromBytes(bytes, undefined), bytes, owned: true };
  }

  /**
   * Makes `p` (`{ solver, bytes, owned }`) the arm's model, named `origin` (a committed origin,
   * 'trained' or a kept id): the readouts, the test hooks, the heat map and the scene follow.
   */
  setPrimary(p, origin, module) {
    const old = this.primary;
    const { solver } = p;
    const name = `${origin}/${solver.task}`;
    // A key per network from bytes, so the heat map's worker takes each one (data-model stays the name).
    const key = p.owned ? `${name}@${++this.version}` : name;
    this.primary = { ...p, facts: factsOf(solver), origin, name, module, key };
    if (old?.solver.task !== solver.task) this.scene.resetFor(solver.maxDynamicObstacles);
    if (old?.owned && old.solver !== solver) old.solver.free(); // only our own: the loaded models are cached
    Object.assign(this.dataset, { model: name, task: solver.task, heads: String(solver.heads) });
    renderModel(this.ui, solver, this.ghost);
    if (this.hasAttribute('heatmap')) this.setHeatmap(true);
  }

  /** The trained network the selection names, if it is of the current task: `{ bytes, origin }`. */
  chosen() {
    const src = this.choice === 'live' ? this.live : isKeptId(this.choice) ? this.kept.get(this.choice) : null;
    return src && src.task === this.settings.task ? { bytes: src.bytes, origin: this.choice === 'live' ? 'trained' : this.choice } : null;
  }

  /** The selector picked `id`: a committed origin, the training network or a kept one. */
  choose(id) {
    if (id === 'replay') return;
    this.dropReplay(); // another model picked while replaying
    if (id === 'live' || isKeptId(id)) {
      const src = id === 'live' ? this.live : this.kept.get(id);
      if (!src) return;
      this.choice = id;
      this.show(src.bytes, id === 'live' ? 'trained' : id).catch((err) => this.setNotice('load', `${err?.message ?? err}`));
      return;
    }
    const wasTrained = this.choice !== null;
    this.choice = null;
    if (this.getAttribute('model') !== id) this.setAttribute('model', id);
    else if (wasTrained) this.scheduleReload(); // the same attribute: back to its model
  }

  /** Sets the task attribute to that of the network shown, without loading that task's model. */
  adoptTask(task) {
    if (task === this.settings.task) return;
    this.adopting = true;
    try {
      this.setAttribute('task', task);
    } finally {
      this.adopting = false;
    }
  }

  /** Shows the model file `bytes` on the arm now (a newer selection or load wins); `p`: its solver, if made already. */
  async show(bytes, origin, p = null) {
    const token = ++this.loadToken;
    const w = await ensureWasm(this.loadOptions().wasmUrl);
    if (token !== this.loadToken) {
      p?.solver.free();
      return;
    }
    p ??= await this.fromBytes(bytes);
    this.present(p, origin, w.module);
  }

  /** `p` on the arm now: its task adopted, the selector refilled, the element ready. */
  present(p, origin, module) {
    this.adoptTask(p.solver.task);
    this.setPrimary(p, origin, module);
    this.fillSelects();
    this.dataset.state = 'ready';
    this.changed(true);
  }

  /** Ends a replay that a selection or a reload overrides, and tells its panel. */
  dropReplay() {
    const r = this.replay;
    if (!r) return;
    this.replay = null;
    r.onEnd?.();
  }

  /**
   * The Train panel's latest network (a model file, `steps` trained): drives the arm while the
   * selector is on "training now"; `follow` puts it there (the panel's Start and Single step).
   */
  async offerTrained(bytes, steps, follow = false) {
    const p = await this.fromBytes(bytes);
    const first = !this.live;
    this.live = { bytes, task: p.solver.task, steps };
    if (follow) this.choice = 'live';
    if (this.choice === 'live' && !this.replay) return this.show(bytes, 'trained', p); // a replay drives the arm until it ends
    p.solver.free();
    if (first) this.fillSelects();
  }

  /**
   * Replay (train-replay.js): shows the snapshot file at `url` (resolved and checked by the
   * panel, params.js replayFileUrl; loaded once, then cached), the network at `iteration` of
   * our committed run, until endReplay() or another selection; `onEnd` is called if a selection
   * or a reload ends it. Resolves to the snapshot's constraint names, or null when a later call
   * overtook it.
   */
  async showSnapshot(url, iteration, onEnd) {
    const token = ++this.loadToken;
    const opts = this.loadOptions();
    const [p, w] = await Promise.all([loadModel(url, undefined, { wasmUrl: opts.wasmUrl }), ensureWasm(opts.wasmUrl)]);
    if (token !== this.loadToken) return null;
    this.replay ??= { task: this.settings.task };
    Object.assign(this.replay, { label: `${p.solver.task} at iteration ${iteration}`, onEnd });
    this.present(p, `replay@${iteration}`, w.module);
    return p.solver.constraintNames;
  }

  /** Leaves a replay: the arm goes back to the model selected before (of the task before). */
  endReplay() {
    const r = this.replay;
    if (!r) return;
    this.replay = null;
    ++this.loadToken; // a snapshot still loading is not shown
    if (r.task !== this.settings.task) this.setAttribute('task', r.task);
    else this.scheduleReload();
  }

  /**
   * "Use this model": keeps the model file `bytes` (`steps` trained) in the selector for the
   * session (the oldest dropped past KEPT_MAX) and shows it; resolves to its label.
   */
  async keepModel(bytes, steps) {
    const p = await this.fromBytes(bytes); // a file that does not load is not kept
    const entry = this.kept.add(bytes, p.solver.task, steps);
    this.choice = entry.id;
    await this.show(entry.bytes, entry.id, p);
    return entry.label;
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
      const { key, bytes, solver, module } = this.primary;
      this.heat.setModel({ key, task: solver.task, bytes, solver, module }, () => this.scene.obstacles());
      this.dataset.heatMode = this.heat.mode;
    }
  }

  /** Something moved: redraw next frame; obstacles moved: the heat map is stale too. */
  changed(obstaclesMoved) {
    if (obstaclesMoved && this.hasAttribute('heatmap')) this.heat.request();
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
    return !!this.sol && !this.path.active && !this.stepping();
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

  // ---- one frame: solve, draw, read out -------------------------------------------------------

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

  frame() {
    this.raf = 0;
    if (!this.primary || !this.cssSize) return;
    if (Math.round(this.cssSize * (window.devicePixelRatio || 1)) !== this.ui.canvas.width) this.resize(); // zoom
    const t0 = performance.now();
    const { primary, ghost, path } = this;
    let { scene } = this;
    let view = null;
    try {
      // Path mode: the whole path solved in one call when it changed, the arm at its waypoint.
      if (path.active) {
        path.update(primary, this.refining, scene);
        if (path.advance(t0)) this.schedule();
        view = path.view(primary.solver, scene);
      }
      if (view) {
        scene = Object.create(scene, { goal: { value: view.goal }, dynamic: { value: view.dynamic } });
        Object.assign(this, { sol: view.sol, netSol: null, ghostSol: null });
        this.lastModels = '';
      } else {
        // The last frame's poses carry over while the models and the refine setting stay;
        // step by step the refined arm is the refinement from scratch whose iterates are shown
        // (not a warm start from the last frame's pose), so the arm and its steps agree.
        const stepping = this.stepping();
        const models = `${primary.key}|${ghost?.key ?? ''}|${this.refining}`;
        const last = this.lastModels === models ? this : {};
        const carried = stepping ? { netSol: last.netSol, ghostSol: last.ghostSol } : last;
        Object.assign(this, solveFrame(primary.solver, ghost?.solver, scene.goal, scene.obstacles(), this.refining, carried));
        if (this.sol.change !== undefined) {
          this.moves.push(this.sol.change);
          this.movesSeen += 1;
        }
        if (this.moves.length > WORK_KEPT) this.moves.splice(0, WORK_KEPT / 2);
        // An arm on its way to another branch goes on over the next frames (`solveDrag`).
        if ([this.sol, this.netSol, this.ghostSol].some((s) => s?.swing !== undefined)) this.schedule();
        this.lastModels = models;
      }
      // Step by step (refining, not in path mode): the same refinement from scratch, every iterate.
      this.steps = !view && this.stepping() ? stepsOf(primary.solver, scene.goal, scene.obstacles()) : null;
    } catch (err) {
      this.showStatus(`solve failed: ${err?.message ?? err}`, true);
      return;
    }
    const { facts } = primary;
    const vp = this.viewport();
    const stepIndex = renderSteps(this.ui.steps, this.steps, this.stepIndex);
    this.ui.steps.row.hidden = !this.refining; // steps exist only when refining
    const overlay = path.overlay(primary.solver, scene.goal, new Float32Array(scene.dynamic.flat()), view ? -1 : this.sol.head);
    drawFrame(this.ctx, vp, this.ui.canvas.width / vp.size, {
      steps: this.steps,
      stepIndex,
      ...facts,
      scene,
      sol: this.sol,
      netSol: this.netSol,
      ghostSol: this.ghostSol,
      // The heat map is for the obstacles where they were placed: not while they move along a path.
      heatImage: this.hasAttribute('heatmap') && !view?.moving ? this.heatImage : null,
      focused: this.shadowRoot.activeElement === this.ui.canvas,
      overlay: (ctx, v) => drawOverlay(ctx, v, overlay),
    });
    const said = renderFrame(this.ui, {
      sol: this.sol,
      netSol: this.netSol,
      ghostSol: this.ghostSol,
      ghostLabel: ghost?.label,
      heads: facts.heads,
      timed: this.timed,
      scene,
      reach: facts.reach,
      nStatic: facts.statics.length / 3,
      collisionModel: facts.collisionModel,
      compactAlone: primary.origin === 'compact' && !this.refining,
      radiusFocused: this.shadowRoot.activeElement === this.ui.radius,
    });
    path.render(this.ui);
    if (said !== this.said) this.ui.live.textContent = this.said = said; // polite, and only on a change
    writeHooks(this.dataset, { sol: this.sol, netSol: this.netSol, ghostSol: this.ghostSol, scene, timed: this.timed });
    if (this.steps) {
      this.dataset.refineSteps = String(this.steps.n);
      this.dataset.stepError = this.steps.errors[stepIndex].toFixed(6);
    } else {
      delete this.dataset.refineSteps;
      delete this.dataset.stepError;
    }
    path.writeFrameHooks();
    if (this.readyPending) {
      this.readyPending = false;
      this.dataset.state = 'ready';
    }
    this.work.push(performance.now() - t0);
    if (this.work.length > WORK_KEPT) this.work.splice(0, WORK_KEPT / 2);
  }
}

/** A model's fixed facts, read once rather than through wasm getters every frame. */
function factsOf(solver) {
  return {
    reach: solver.reach,
    statics: solver.staticObstacles,
    sceneCircles: solver.scene,
    collisionModel: solver.collisionModel,
    jointLimit: solver.jointLimit,
    heads: solver.heads,
  };
}

if (globalThis.customElements && !customElements.get('ik-demo')) customElements.define('ik-demo', IkDemo);
