// Training in the page, the pure part: the metrics history the plots draw, the controls'
// fields read as settings, and the plots' scaling. No DOM, no wasm (tests/js/train.test.mjs).

import { CORE_RECIPES } from './recipes.js';

/**
 * The recipes the Train panel offers, the core's (`Preset::IN_PAGE`): `{ id, label,
 * learningRate, dualStep }`, the id the wasm Trainer's `recipe` setting, the rates those its
 * run starts from.
 */
export const RECIPES = CORE_RECIPES;

/**
 * The Trainer settings from the panel's text fields: the recipe, and each rate typed as a number
 * (blank: the recipe's own). The wasm Trainer checks them; its message comes back from the
 * worker.
 */
export function trainSettings({ recipe, lr, dualStep }) {
  const out = { recipe: String(recipe) };
  for (const [key, text] of [['learningRate', lr], ['dualStep', dualStep]]) {
    if (text === '' || text === undefined || text === null) continue;
    out[key] = Number(text);
  }
  return out;
}

/** The records of one run, as series over steps. */
export class History {
  constructor(names = []) {
    this.names = names;
    this.steps = [];
    this.loss = [];
    this.errCm = [];
    this.violationPct = names.map(() => []);
    this.multipliers = names.map(() => []);
  }

  /** Appends one `Trainer.step` result (plain object; typed arrays are copied). */
  push(m) {
    if (this.names.length === 0 && m.names) {
      this.names = [...m.names];
      this.violationPct = this.names.map(() => []);
      this.multipliers = this.names.map(() => []);
    }
    this.steps.push(m.steps);
    this.loss.push(m.loss);
    this.errCm.push(m.errCm);
    this.names.forEach((_, j) => {
      this.violationPct[j].push(m.violationPct[j]);
      this.multipliers[j].push(m.multipliers[j]);
    });
  }

  get length() {
    return this.steps.length;
  }

  /** The constraint (not position) whose multiplier rose most since the first record, or -1. */
  mostRaised() {
    let best = -1;
    let rise = 0;
    for (let j = 1; j < this.names.length; j++) {
      const s = this.multipliers[j];
      const d = s[s.length - 1] - s[0];
      if (d > rise) [best, rise] = [j, d];
    }
    return best;
  }
}

/**
 * Canvas points of series over `xs`, in a `w × h` box with `pad` px margins: shared y range from 0
 * (`fromZero: false`: from the smallest value; `log`: log10 over positive values) to the largest
 * value. Non-finite values are skipped. `px(x)`: the canvas x of an abscissa (a cursor's).
 */
export function scaleSeries(xs, series, w, h, { log = false, pad = 4, fromZero = true } = {}) {
  const f = log ? (v) => (v > 0 ? Math.log10(v) : NaN) : (v) => v;
  const all = series.flat().map(f).filter(Number.isFinite);
  if (xs.length === 0 || all.length === 0) return { lines: series.map(() => []), lo: 0, hi: 1, px: () => NaN };
  let lo = log || !fromZero ? Math.min(...all) : Math.min(0, ...all);
  let hi = Math.max(...all);
  if (hi - lo < 1e-9) hi = lo + 1;
  const [x0, x1] = [xs[0], Math.max(xs[xs.length - 1], xs[0] + 1)];
  const px = (x) => pad + ((x - x0) / (x1 - x0)) * (w - 2 * pad);
  const py = (v) => h - pad - ((v - lo) / (hi - lo)) * (h - 2 * pad);
  const lines = series.map((s) =>
    s.flatMap((v, i) => {
      const y = f(v);
      return Number.isFinite(y) ? [[px(xs[i]), py(y)]] : [];
    }),
  );
  return { lines, lo: log ? 10 ** lo : lo, hi: log ? 10 ** hi : hi, px };
}
