// The path mode: the target follows a path (circle, figure 8, line, or one drawn on the canvas
// with the mouse or a finger), the whole path solved in ONE `solvePath` call (with the page's
// refine setting) whenever the path, the obstacles, the model or the setting change; play, pause
// and scrub along it; a plot of the joint angles with unavoidable jumps marked. Also the toggle
// that draws every hypothesis of the network faintly, in either mode. The arm at a waypoint is
// scored by wasm (`Solver.pose`): points and violation flags are the core's.
// Its pointer and keys are ik/path-input.js.
//
// On tasks with movable obstacles they can move along the path (each on a small loop, starting
// and ending where it was placed): every waypoint is solved with the obstacles where they are at
// that waypoint, and the canvas draws them there. While they move they cannot be dragged (their
// placed positions are not where they are drawn), and the heat map, computed for the placed
// positions, is hidden.
import { plainSolution } from './models.js';
import { fillSelect, h } from './panel.js';
import { PATH_SHAPES, WAYPOINTS, isClosed, obstacleTrack, obstaclesAt, shapeWaypoints } from './path.js';
import { PathInput } from './path-input.js';
import { drawPlot, waypointAt } from './plot.js';

const PLAY_SECONDS = 8; // one pass along a path

const fmtMm = (m) => (m < 0.001 ? `${(m * 1000).toFixed(3)} mm` : m < 0.01 ? `${(m * 1000).toFixed(2)} mm` : `${(m * 100).toFixed(1)} cm`);

export class PathMode extends PathInput(Object) {
  /** Builds its controls into the element's panel and its plot under the canvas. */
  constructor(el) {
    super();
    this.el = el;
    this.shape = 'none';
    this.builtIn = null; // a built-in shape's goals (flat x, y)
    this.drawn = null; // the drawn path's goals (flat x, y), once drawn
    this.stroke = null; // [[x, y], ...] while a stroke is drawn
    this.strokeId = null;
    this.result = null; // the solved path: { theta, change, unavoidable, errors, violated, n, k, ms }
    this.track = null; // the obstacles per waypoint, as solvePath took them
    this.solvedFor = '';
    this.version = 0; // bumped when the drawn path changes
    this.at = 0;
    this.phase = 0; // playback position in waypoints, unfolded (open paths play back and forth)
    this.playing = false;
    this.lastTime = 0;
    this.solves = 0;
    this.error = '';
    this.build(el.ui);
  }

  build(ui) {
    const p = (this.ui = {});
    p.shape = h('select', { name: 'path' });
    fillSelect(p.shape, PATH_SHAPES, 'none');
    p.play = h('button', { type: 'button', name: 'play' }, 'Play');
    p.at = h('input', { type: 'range', name: 'path-at', min: '0', max: String(WAYPOINTS - 1), step: '1', value: '0', attrs: { 'aria-label': 'Position along the path' } });
    p.atOut = h('output', { name: 'path-at-out' });
    p.moving = h('input', { type: 'checkbox', name: 'path-obstacles', checked: true });
    p.movingRow = h('label', { className: 'check' }, p.moving, ' obstacles move along the path');
    p.hypotheses = h('input', { type: 'checkbox', name: 'hypotheses' });
    p.controls = h('div', { className: 'row path-controls', hidden: true }, p.play, h('label', { className: 'grow' }, 'Waypoint ', p.atOut, p.at), p.movingRow);
    const shapeRow = h('div', { className: 'row' }, h('label', {}, 'Path for the target ', p.shape));
    const checks = h('div', { className: 'row' }, h('label', { className: 'check' }, p.hypotheses, ' every hypothesis (faint)'));
    ui.checksRow.after(shapeRow, p.controls, checks);

    p.box = null; // the plot, made when a path is first chosen (the element has one canvas until then)
    p.hypKey = h('span', { hidden: true }, h('i', { className: 'sw hyp' }), 'every hypothesis of the network');
    ui.legend.append(p.hypKey);

    // A built-in shape is the element's `path` attribute (as the task select sets `task`); a
    // drawn path has no attribute.
    p.shape.addEventListener('change', () => {
      if (p.shape.value !== 'drawn') return this.el.setAttribute('path', p.shape.value);
      this.el.removeAttribute('path');
      this.setShape('drawn');
    });
    p.play.addEventListener('click', () => this.setPlaying(!this.playing));
    p.at.addEventListener('input', () => this.seek(Number(p.at.value)));
    p.moving.addEventListener('change', () => this.el.changed(true));
    p.hypotheses.addEventListener('change', () => this.el.schedule());
  }

  /** The plot under the canvas, its legend and the path's summary, made on first use. */
  ensureBox() {
    const p = this.ui;
    if (p.box) return p.box;
    p.plot = h('canvas', { className: 'plot', attrs: { role: 'img', 'aria-label': 'Joint angles along the path' } });
    const key = (colour, text) => h('span', {}, h('i', { className: `sw ${colour}` }), text);
    // Not a live region: it changes with every re-solve (while an obstacle is dragged), which
    // would flood a screen reader; the plot's label and the element's polite readout say it.
    p.summary = h('p', { className: 'path-summary' });
    p.box = h(
      'div',
      { className: 'path-box' },
      p.plot,
      h('div', { className: 'legend' }, key('j1', 'θ1'), key('j2', 'θ2'), key('j3', 'θ3'), key('broken', 'unavoidable jump'), key('now', 'current waypoint')),
      p.summary,
    );
    this.el.ui.canvas.after(p.box);
    // A press on the plot seeks to that waypoint (the slider is the keyboard's way).
    p.plot.addEventListener('pointerdown', (e) => {
      if (!this.result) return;
      const rect = p.plot.getBoundingClientRect();
      this.seek(waypointAt(e.clientX - rect.left, rect.width, this.result.n));
    });
    return p.box;
  }

  /** Whether the target follows a path (a drawn one only once drawn). */
  get active() {
    return this.shape !== 'none';
  }

  get showHypotheses() {
    return this.ui.hypotheses.checked;
  }

  /** The path's goals (flat x, y), or null (none chosen, or nothing drawn yet). */
  get goals() {
    return this.shape === 'drawn' ? this.drawn : this.builtIn;
  }

  /** Whether the obstacles move along the path (and there are any). */
  moves(scene) {
    return this.ui.moving.checked && scene.dynamic.length > 0;
  }

  setShape(id) {
    this.shape = PATH_SHAPES.some((s) => s.id === id) ? id : 'none';
    this.builtIn = shapeWaypoints(this.shape); // null for none and drawn
    this.ui.shape.value = this.shape;
    this.setPlaying(false);
    this.seek(0);
    this.el.ui.canvas.toggleAttribute('data-drawing', this.shape === 'drawn');
    this.el.dataset.path = this.shape;
    this.el.changed(true);
  }

  setPlaying(on) {
    this.playing = on && !!this.result;
    this.lastTime = 0;
    this.ui.play.textContent = this.playing ? 'Pause' : 'Play';
    this.el.dataset.pathPlaying = String(this.playing);
    this.el.schedule();
  }

  /** Goes to waypoint `t` (pauses playback: the user took over). */
  seek(t) {
    const n = this.result?.n ?? WAYPOINTS;
    this.at = Math.min(Math.max(Math.round(Number.isFinite(t) ? t : 0), 0), n - 1);
    this.phase = this.at;
    if (this.playing) this.setPlaying(false);
    this.el.schedule();
  }

  // ---- solving and one frame --------------------------------------------------------------------

  /** Solves the whole path in one call when anything it depends on changed. */
  update(primary, refine, scene) {
    const goals = this.goals;
    const moving = this.moves(scene);
    const key = `${primary.key}|${refine}|${moving}|${this.shape}|${this.version}|${JSON.stringify(scene.dynamic)}`;
    if (!goals) {
      if (this.result || this.solvedFor) {
        this.result = null;
        this.solvedFor = '';
        this.writeHooks();
      }
      return;
    }
    if (key === this.solvedFor) return;
    this.solvedFor = key;
    const n = goals.length / 2;
    const k = scene.dynamic.length;
    this.track = obstacleTrack(scene.dynamic, n, moving);
    try {
      const t0 = performance.now();
      const p = primary.solver.solvePath(goals, this.track, refine);
      const ms = performance.now() - t0;
      // The jumps and their threshold are the core's (one owner): the page counts nothing itself.
      this.result = { theta: p.theta, change: p.change, unavoidable: p.unavoidable, errors: p.errors, violated: p.violated, jumps: p.jumps, jumpRad: p.jumpRad, n, k, ms, refine };
      p.free();
      this.error = '';
    } catch (err) {
      this.result = null;
      this.error = `the path could not be solved: ${err?.message ?? err}`;
    }
    this.solves += 1;
    this.at = Math.min(this.at, n - 1);
    this.writeHooks();
  }

  /** Advances playback by the time since the last frame; returns whether another frame is due. */
  advance(now) {
    if (!this.playing || !this.result) return false;
    const last = this.result.n - 1;
    if (this.lastTime) this.phase += ((now - this.lastTime) / 1000) * (last / PLAY_SECONDS);
    this.lastTime = now;
    const closed = isClosed(this.shape);
    const span = closed ? last : 2 * last;
    this.phase %= span;
    const q = Math.floor(this.phase);
    this.at = closed || q <= last ? Math.min(q, last) : span - q;
    return true;
  }

  /**
   * The frame's view at the current waypoint, or null when no path is solved: `{ goal, dynamic,
   * sol, moving }`, `sol` scored by wasm with that waypoint's obstacles.
   */
  view(solver, scene) {
    const r = this.result;
    const goals = this.goals;
    if (!r || !goals) return null;
    const t = this.at;
    const goal = [goals[2 * t], goals[2 * t + 1]];
    const dynamic = obstaclesAt(this.track, r.k, t);
    const s = solver.pose(goal[0], goal[1], this.track.subarray(3 * r.k * t, 3 * r.k * (t + 1)), r.theta.subarray(3 * t, 3 * t + 3));
    const sol = plainSolution(s, -1); // the head is the path's choice, not one network pick
    return { goal, dynamic, sol, moving: this.moves(scene) };
  }

  /** What drawFrame's overlay draws: the path, a stroke, the hypotheses at `goal`. */
  overlay(solver, goal, obstacles, chosen) {
    const o = { trace: this.active ? this.goals : null, closed: isClosed(this.shape), stroke: this.stroke };
    if (this.showHypotheses) {
      o.hypotheses = solver.hypothesisPoints(goal[0], goal[1], obstacles);
      o.chosen = chosen;
      this.el.dataset.hypotheses = String(o.hypotheses.length / 6);
    } else delete this.el.dataset.hypotheses;
    this.ui.hypKey.hidden = !this.showHypotheses;
    return o;
  }

  /** The plot, the slider and the summary; the panel's hypothesis and time rows in path mode. */
  render(ui) {
    const p = this.ui;
    const r = this.result;
    p.controls.hidden = !this.active;
    p.movingRow.hidden = this.el.scene.maxDynamic === 0;
    if (p.box) p.box.hidden = !this.active;
    if (!this.active) return;
    this.ensureBox();
    p.play.disabled = p.at.disabled = !r;
    if (!r) {
      p.summary.textContent = this.error || (this.shape === 'drawn' ? 'Draw a path on the canvas: press and drag, with the mouse or a finger.' : '');
      p.summary.classList.toggle('bad', !!this.error);
      p.atOut.textContent = '';
      this.clearPlot();
      return;
    }
    p.summary.classList.remove('bad');
    p.at.max = String(r.n - 1);
    p.at.value = String(this.at);
    p.atOut.textContent = `${this.at + 1} of ${r.n}`;
    p.at.setAttribute('aria-valuetext', `waypoint ${this.at + 1} of ${r.n}`);
    const { jumps } = r;
    const unavoidable = r.unavoidable.reduce((a, b) => a + b, 0);
    const violated = r.violated.reduce((a, b) => a + b, 0);
    const worst = r.errors.reduce((a, b) => Math.max(a, b), 0);
    const text = `${r.n} waypoints solved in one call${r.refine ? ' (refined)' : ''}, ${r.ms.toFixed(1)} ms: ` +
      `${jumps} jump${jumps === 1 ? '' : 's'} > ${r.jumpRad} rad (${unavoidable} unavoidable), ` +
      `${violated} waypoint${violated === 1 ? '' : 's'} with a constraint broken, largest error ${fmtMm(worst)}.`;
    p.summary.textContent = text;
    p.plot.setAttribute('aria-label', `Joint angles θ1, θ2, θ3 along the path. ${text}`);
    this.plot(r);
    ui.r.head.textContent = 'chosen along the path (dynamic programming)';
    ui.r.time.textContent = `${(1000 * r.ms / r.n).toFixed(1)} µs per waypoint (one call for the path)`;
  }

  plot(r) {
    const c = this.ui.plot;
    const rect = c.getBoundingClientRect();
    if (!rect.width) return;
    const dpr = window.devicePixelRatio || 1;
    const [w, hgt] = [Math.round(rect.width * dpr), Math.round(rect.height * dpr)];
    if (c.width !== w || c.height !== hgt) [c.width, c.height] = [w, hgt];
    drawPlot(c.getContext('2d'), rect.width, rect.height, dpr, r, this.at, r.jumpRad);
    this.el.dataset.pathPlotted = String(r.n);
  }

  clearPlot() {
    const c = this.ui.plot;
    if (!c) return;
    c.getContext('2d').clearRect(0, 0, c.width, c.height);
    delete this.el.dataset.pathPlotted;
  }

  /** Test hooks of the solved path: data-path-waypoints, -jumps, -unavoidable, -violated, -solves, -ms. */
  writeHooks() {
    const d = this.el.dataset;
    d.pathSolves = String(this.solves);
    const r = this.result;
    if (!r) {
      for (const k of ['pathWaypoints', 'pathJumps', 'pathUnavoidable', 'pathViolated', 'pathMs', 'pathLargest']) delete d[k];
      return;
    }
    d.pathWaypoints = String(r.n);
    d.pathJumps = String(r.jumps);
    d.pathLargest = r.change.reduce((a, b) => Math.max(a, b), 0).toFixed(4);
    d.pathUnavoidable = String(r.unavoidable.reduce((a, b) => a + b, 0));
    d.pathViolated = String(r.violated.reduce((a, b) => a + b, 0));
    d.pathMs = r.ms.toFixed(3);
  }

  /** Per frame: the current waypoint (data-path-at). */
  writeFrameHooks() {
    if (this.active && this.result) {
      this.el.dataset.pathAt = String(this.at);
      this.el.dataset.refined = String(this.result.refine); // the path's arm is the refined one
    } else delete this.el.dataset.pathAt;
  }
}

