// Replay of a committed run, in the Train panel: "Replay the committed run" loads our committed
// model's metrics log and snapshot index for the panel's task (www/models/ours/replay/<task>.json,
// ik/replay.js reads both), plots the whole run with a cursor, and a slider over the iterations
// shows that iteration's numbers and puts the latest snapshot at or before it on the <ik-demo>
// arm (and heat map). Leaving the replay gives the arm back to the selected model. Every file
// name from the index goes through params.js (replayFileUrl): the models folder only.
//
// Test hooks on the panel element: data-replay (off | loading | on | error), data-replay-iteration,
// data-replay-snapshot (the iteration of the snapshot on the arm, or "none"), data-replay-error.
import { fetchBytes } from './models.js';
import { replayFileUrl, replayIndexUrl } from './params.js';
import { iterationText, parseIndex, parseLog, snapshotAt, snapshotText } from './replay.js';
import { PLOTS, drawPlot, fillLegend } from './train-plot.js';

const text = async (url, what) => new TextDecoder().decode(await fetchBytes(url, what));

export class ReplayView {
  /** `host`: the panel element (its dataset gets the hooks); `el`: its element builder; `demo()`: the <ik-demo>. */
  constructor(host, el, demo) {
    this.host = host;
    this.demo = demo;
    this.token = 0;
    const u = (this.ui = {
      toggle: el('button', { type: 'button', text: 'Replay the committed run' }),
      status: el('p', { className: 'status' }),
      slider: el('input', { type: 'range', min: '0', max: '0', step: '1', value: '0', disabled: true }),
      iteration: el('p', { className: 'replay-head' }),
      snapshot: el('p', { className: 'replay-snap' }),
      violations: el('p', { className: 'replay-line' }),
      multipliers: el('p', { className: 'replay-line' }),
      canvases: {},
      legends: {},
    });
    u.slider.setAttribute('aria-label', 'Iteration of the committed run');
    const plots = el('div', { className: 'plots' });
    for (const p of PLOTS) {
      const c = el('canvas', { width: 320, height: 140 });
      c.setAttribute('aria-hidden', 'true'); // the numbers at the cursor are the text below the slider
      u.canvases[p.key] = c;
      u.legends[p.key] = el('div', { className: 'legend' });
      plots.append(el('figure', {}, [el('figcaption', { text: p.title }), c, u.legends[p.key]]));
    }
    u.body = el('div', { className: 'replay-body', hidden: true }, [
      el('label', { className: 'slider', text: 'Iteration' }, [u.slider]),
      u.iteration,
      u.snapshot,
      u.violations,
      u.multipliers,
      plots,
    ]);
    this.root = el('section', { className: 'replay' }, [
      el('h3', { text: 'Replay the committed run' }),
      el('p', { className: 'why', text: 'Our committed model of this task, trained offline: its whole training log, and the network as it was at a few iterations along the way. Drag the slider to see that moment of training on the arm above.' }),
      u.toggle,
      u.status,
      u.body,
    ]);
    host.dataset.replay = 'off';
    u.toggle.addEventListener('click', () => (this.on ? this.leave() : this.open(host.task())));
    u.slider.addEventListener('input', () => this.at(Number(u.slider.value)));
  }

  status(t, error = false) {
    this.ui.status.textContent = t;
    this.ui.status.classList.toggle('error', error);
    if (error) this.host.dataset.replayError = t;
  }

  /** Loads the run of our committed `task` model and shows iteration 0. */
  async open(task) {
    const token = ++this.token;
    const demo = this.demo();
    const d = this.host.dataset;
    Object.assign(d, { replay: 'loading' });
    delete d.replayError;
    this.on = true;
    this.ui.toggle.textContent = 'Leave replay';
    this.status(`Loading the committed run of ${task}…`);
    try {
      if (!demo) throw new Error('no <ik-demo> on the page to show the networks on');
      const base = demo.modelsBase();
      const indexUrl = replayIndexUrl(base, task);
      let index = null;
      try {
        index = parseIndex(JSON.parse(await text(indexUrl, 'the replay index')), task);
      } catch (err) {
        if (err?.status !== 404) throw err;
      }
      // Without an index the log still plots (it sits beside the model); the arm stays put.
      const logUrl = index ? replayFileUrl(index.log, indexUrl, base) : replayFileUrl(`${task}.metrics.jsonl`, new URL('ours/', base).href, base);
      const log = parseLog(await text(logUrl, 'the metrics log'));
      if (index && log.rows.length !== index.iterations) throw new Error(`the metrics log has ${log.rows.length} iterations, the replay index says ${index.iterations}`);
      const snapshots = index ? index.snapshots.map((s) => ({ ...s, url: replayFileUrl(s.file, indexUrl, base) })) : [];
      if (token !== this.token) return;
      Object.assign(this, { task, log, snapshots, names: null, shown: null });
      const u = this.ui;
      u.slider.max = String(log.rows.length);
      u.slider.value = '0';
      u.slider.disabled = false;
      u.body.hidden = false;
      this.status(snapshots.length ? `${task}: ${log.rows.length} iterations, ${snapshots.length} snapshots (iterations ${snapshots.map((s) => s.iteration).join(', ')}).` : `${task}: no snapshots for this task; the curves are its training log, the arm stays on the selected model.`);
      d.replay = 'on';
      await this.at(0);
    } catch (err) {
      if (token !== this.token) return;
      this.status(`replay: ${err?.message ?? err}`, true);
      d.replay = 'error';
    }
  }

  /** Moves the replay to `iteration`: cursor, numbers, and the snapshot on the arm. */
  async at(iteration) {
    const { log, snapshots, ui: u } = this;
    if (!log) return;
    const total = log.rows.length;
    this.iteration = iteration;
    this.host.dataset.replayIteration = String(iteration);
    u.slider.setAttribute('aria-valuetext', `iteration ${iteration} of ${total}`);
    const names = this.names ?? log.multipliers.map((_, j) => (j === 0 ? 'position' : `constraint ${j}`));
    const t = iterationText(log, iteration, names);
    u.iteration.textContent = t.head;
    u.violations.textContent = t.violations;
    u.multipliers.textContent = t.multipliers;
    this.draw();
    if (!snapshots.length) {
      u.snapshot.textContent = 'no snapshots for this task: the arm shows the selected model';
      this.host.dataset.replaySnapshot = 'none';
      return;
    }
    const pick = snapshotAt(snapshots, iteration);
    u.snapshot.textContent = snapshotText(pick, total);
    if (this.shown === pick.index) return;
    this.shown = pick.index;
    try {
      const names = await this.demo().showSnapshot(pick.snapshot.url, pick.snapshot.iteration, () => this.ended());
      if (names === null || this.iteration !== iteration) return; // overtaken by a later move
      this.host.dataset.replaySnapshot = String(pick.snapshot.iteration);
      if (!this.names) {
        if (names.length !== log.multipliers.length) throw new Error(`the snapshot has ${names.length} constraints, the log ${log.multipliers.length}`);
        this.names = names;
        this.at(iteration); // the numbers again, named
      }
    } catch (err) {
      this.shown = null;
      this.status(`replay: ${err?.message ?? err}`, true);
      this.host.dataset.replay = 'error';
    }
  }

  draw() {
    const { log, ui: u } = this;
    const cursor = this.iteration >= 1 ? this.iteration : log.iterations[0];
    for (const p of PLOTS) {
      drawPlot(u.canvases[p.key], log.iterations, p.series(log), { log: p.log, fromZero: p.fromZero ?? true, cursor, colourFrom: p.first ?? 0 });
      if (this.names) fillLegend(u.legends[p.key], p, this.names);
    }
  }

  /** Leaves the replay: the arm goes back to the selected model. */
  leave() {
    ++this.token;
    this.ended();
    this.demo()?.endReplay();
  }

  /** The replay is over (left here, or ended by a selection on the demo). */
  ended() {
    this.on = false;
    this.log = null;
    this.shown = null;
    this.ui.body.hidden = true;
    this.ui.slider.disabled = true;
    this.ui.toggle.textContent = 'Replay the committed run';
    this.status('');
    this.host.dataset.replay = 'off';
    delete this.host.dataset.replaySnapshot;
  }
}
