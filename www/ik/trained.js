// Networks that are not a committed model: the Train panel's as it trains ("training now"), the
// ones it kept ("use this model", kept.js) and the replay's snapshots of a committed run. A
// mixin over the element's class: these are the methods ik-train.js and train-replay.js call on
// <ik-demo>, and the element's own selector calls `choose`. What it needs of the element:
// `settings`, `loadToken`, `loadOptions()`, `setPrimary()`, `fillSelects()`, `changed()`,
// `scheduleReload()` and the fields `choice`, `live`, `kept`, `replay`.
import { isKeptId } from './kept.js';
import { ensureWasm, loadModel } from './models.js';

export const Trained = (Base) =>
  class extends Base {
    /** A solver of its own (freed when replaced) from a model file's bytes. */
    async fromBytes(bytes) {
      const w = await ensureWasm(this.loadOptions().wasmUrl);
      return { solver: w.glue.Solver.fromBytes(bytes, undefined), bytes, owned: true };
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
      this.readyPending = true; // ik-ready once its first frame is drawn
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
  };
