// The networks trained in the page and kept for the session ("use this model" in the Train
// panel): the entries the <ik-demo> model selector offers beside the committed models. Pure (no
// DOM, no wasm): the element owns one list and asks it for ids, labels and the bytes to load.

/** How many kept networks the selector holds; keeping one more drops the oldest. */
export const KEPT_MAX = 5;

/** The selector's text for a kept network: "trained here: p-jl, 2,400 steps". */
export const keptLabel = (task, steps) => `trained here: ${task}, ${Number(steps).toLocaleString('en')} steps`;

/** Whether a selector value names a kept network (committed origins never start so). */
export const isKeptId = (id) => typeof id === 'string' && /^kept-\d+$/.test(id);

export class KeptModels {
  constructor(max = KEPT_MAX) {
    this.max = max;
    this.entries = [];
    this.made = 0;
  }

  /**
   * Keeps the model file `bytes` (a Uint8Array, copied) of `task` trained for `steps` steps;
   * returns the entry `{ id, task, steps, label, bytes }`.
   */
  add(bytes, task, steps) {
    if (!(bytes instanceof Uint8Array) || bytes.length === 0) throw new Error('a kept model needs the bytes of a model file');
    if (!Number.isInteger(steps) || steps < 0) throw new Error(`a kept model's step count must be a whole number, found ${steps}`);
    const entry = { id: `kept-${++this.made}`, task: String(task), steps, label: keptLabel(task, steps), bytes: bytes.slice() };
    this.entries.push(entry);
    if (this.entries.length > this.max) this.entries.splice(0, this.entries.length - this.max);
    return entry;
  }

  /** The entry with `id`, or null (also for one dropped by the cap). */
  get(id) {
    return this.entries.find((e) => e.id === id) ?? null;
  }

  /** The selector's options for them: `[{ id, label }]`, oldest first. */
  options() {
    return this.entries.map(({ id, label }) => ({ id, label }));
  }
}
