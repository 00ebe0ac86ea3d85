// Refinement step by step: the Levenberg–Marquardt iterates of one refined solve (wasm
// `refineSteps`: every start tried, in order, each start's projected pose then every accepted
// step), the words for the one on show, and its part of the panel. The text functions are pure
// (tested with node:test); `stepsOf` calls wasm and frees what it returns.
import { fmtLen } from './format.js';
import { h } from './dom.js';

/** One refined solve's iterates as plain values: `{ n, points (n × 6), errors, starts, success, chosen }`. */
export function stepsOf(solver, goal, obstacles) {
  const s = solver.refineSteps(goal[0], goal[1], obstacles);
  const out = { n: s.length, points: s.points, errors: s.errors, starts: s.starts, success: s.success, chosen: s.chosen };
  s.free();
  return out;
}

/** The starts tried, in order: `[{ start, from, to }]`, the first and last index of each one's iterates. */
export function startRuns(steps) {
  const runs = [];
  for (let k = 0; k < steps.n; k++) {
    const last = runs.at(-1);
    if (last && last.start === steps.starts[k]) last.to = k;
    else runs.push({ start: steps.starts[k], from: k, to: k });
  }
  return runs;
}

/** The line for iterate `k`: "iteration 2 of 3 from hypothesis 1: error 0.4 mm". */
export function stepText(steps, k) {
  const runs = startRuns(steps);
  const r = runs.findIndex((run) => k >= run.from && k <= run.to);
  if (r < 0) return '';
  const run = runs[r];
  const i = k - run.from;
  const what = i === 0 ? `${run.start}, before any step` : `iteration ${i} of ${run.to - run.from} from ${run.start}`;
  const tried = runs.length > 1 ? ` (start ${r + 1} of ${runs.length} tried)` : '';
  return `${what}: error ${fmtLen(steps.errors[k])}${tried}`;
}

/**
 * What the refinement did, start by start: "hypothesis 1: 4.2 cm → 3.0 mm in 2 steps, given up;
 * mirror of hypothesis 1: 3.1 cm → 0.0 mm in 3 steps, kept".
 */
export function stepsSummary(steps) {
  return startRuns(steps)
    .map(({ start, from, to }) => {
      const n = to - from;
      const kept = start === steps.chosen ? (steps.success ? 'kept' : 'kept as the best, not a success') : 'given up';
      return `${start}: ${fmtLen(steps.errors[from])} → ${fmtLen(steps.errors[to])} in ${n} step${n === 1 ? '' : 's'}, ${kept}`;
    })
    .join('; ');
}

/** The panel's part: a toggle, then (while on) a slider over the iterates and their words. */
export function buildSteps() {
  const ui = {};
  ui.toggle = h('input', { type: 'checkbox', name: 'steps' });
  ui.range = h('input', { type: 'range', name: 'step', min: '0', max: '0', step: '1', value: '0', attrs: { 'aria-label': 'refinement iterate shown' } });
  ui.text = h('p', { className: 'step-text' });
  ui.summary = h('p', { className: 'help' });
  ui.box = h('div', { className: 'steps', hidden: true }, ui.range, ui.text, ui.summary);
  ui.row = h(
    'div',
    { className: 'row' },
    h('label', { className: 'check' }, ui.toggle, ' show the refinement step by step (faint arm per iteration)'),
  );
  ui.root = h('div', { className: 'steps-part' }, ui.row, ui.box);
  return ui;
}

/** Shows iterate `k` of `steps` (or hides the box when `steps` is null); returns the index shown. */
export function renderSteps(ui, steps, k) {
  ui.box.hidden = !steps;
  if (!steps) return null;
  const shown = Math.min(Math.max(k ?? steps.n - 1, 0), steps.n - 1);
  ui.range.max = String(steps.n - 1);
  ui.range.value = String(shown);
  ui.text.textContent = stepText(steps, shown);
  ui.summary.textContent = stepsSummary(steps);
  return shown;
}
