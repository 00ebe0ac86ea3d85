// Loading a model into <ik-demo>: a burst of attribute changes loads once, the committed model
// (or a trained network's bytes, ik/trained.js) and the one to compare load together, and a
// failure keeps the model shown before. A mixin over the element's class; what it needs of the
// element: `settings`, `ui`, `scene`, `dataset`, `loadToken`, `version`, `primary`, `ghost`,
// `modelUrl()`, `readSettings()`, `fillSelects()`, `chosen()`, `fromBytes()`, `dropReplay()`,
// `setNotice()`, `setHeatmap()` and `changed()`.
import { PACKED } from './build.js';
import { emit, errorDetail } from './events.js';
import { factsOf } from './frame.js';
import { ensureWasm, loadModel } from './models.js';
import { DEFAULT_DYNAMIC, originLabel } from './names.js';
import { renderModel } from './readout.js';

export const Loading = (Base) =>
  class extends Base {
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

    /** How model files load: dist/'s packed twins for its own models, else a fetch (ik/build.js). */
    loadOptions() {
      const wasm = this.getAttribute('wasm');
      return { packed: PACKED && !this.getAttribute('models'), wasmUrl: wasm ? new URL(wasm, document.baseURI).href : undefined };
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
        this.readyPending = true; // 'ready' (and ik-ready) once a frame with this model has been drawn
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
          emit(this, 'ik-error', errorDetail(text));
        }
      }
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
      if (this.settings.heatmap) this.setHeatmap(true);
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
  };
