// Training in the page, the drawing: one small line plot per quantity on its own canvas.
import { scaleSeries } from './train-history.js';

const COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];

/** Colour of series `j` (the legend's too). */
export const seriesColour = (j) => COLOURS[j % COLOURS.length];

/**
 * The plots of a run, live (ik-train.js) or replayed (train-replay.js): the title, the scale,
 * the series drawn from a record of series (`series(r)`; `first`: the constraint index of the
 * first one, for the legend and the colours, or undefined for no legend), and the line of
 * explanation beside it.
 */
export const PLOTS = [
  { key: 'loss', title: 'Training loss (log scale)', log: true, series: (r) => [r.loss], why: 'The Lagrangian the gradient steps lower: the distance to the target plus λ times each penalty.' },
  { key: 'errCm', title: 'Mean end-effector error (cm, validation, log scale)', log: true, series: (r) => [r.errCm], why: 'How far the hand misses, on instances the steps never see.' },
  { key: 'violationPct', title: 'Violation rate per constraint (%, log scale)', log: true, series: (r) => r.violationPct, first: 0, why: 'Violations fall as λ rises: each rise makes breaking that rule cost more in the loss, so the steps push the network away from it.' },
  {
    key: 'multipliers',
    title: 'Multipliers λ per constraint',
    fromZero: false,
    series: (r) => r.multipliers.slice(1),
    first: 1,
    why: 'λ rises while its constraint is violated on the validation set (dual ascent). The paper’s signed ascent moves λ by the sum of the signed penalties over the validation set: the many instances that keep a rule with room to spare add small negative bonuses that outweigh the few that break it, so λ falls, often to 0, while the rule is still broken (try the paper’s recipe on P + JL + 1S: the λ of p2 and the hand fall to 0 while some instances still put them in the obstacle).',
  },
  {
    key: 'lambdaPosition',
    title: 'Multiplier λ of the position term',
    fromZero: false,
    series: (r) => [r.multipliers[0] ?? []],
    why: 'Ours keeps it at 1. The paper’s recipe raises it like the others; the hand never lands exactly, so its signed sum only grows, and it soon dwarfs the constraints’ λ (hence its own plot).',
  },
];

/**
 * Draws `series` over `xs` on `canvas`, with the y range written in its corner; `cursor` (an
 * abscissa, optional) is marked by a vertical line; series j is coloured `seriesColour(colourFrom + j)`.
 */
export function drawPlot(canvas, xs, series, { log = false, fromZero = true, unit = '', cursor = null, colourFrom = 0 } = {}) {
  const ctx = canvas.getContext('2d');
  const { width: w, height: h } = canvas;
  ctx.clearRect(0, 0, w, h);
  ctx.strokeStyle = '#ccc';
  ctx.strokeRect(0.5, 0.5, w - 1, h - 1);
  const { lines, lo, hi, px } = scaleSeries(xs, series, w, h, { log, fromZero });
  lines.forEach((pts, j) => {
    if (pts.length === 0) return;
    ctx.strokeStyle = seriesColour(colourFrom + j);
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    pts.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.stroke();
  });
  if (cursor !== null && Number.isFinite(px(cursor))) {
    ctx.strokeStyle = '#f59e0b'; // amber: visible on the light and the dark page
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(px(cursor), 0);
    ctx.lineTo(px(cursor), h);
    ctx.stroke();
  }
  ctx.fillStyle = '#555';
  ctx.font = '11px sans-serif';
  const fmt = (v) => (Math.abs(v) >= 100 || v === 0 ? v.toFixed(0) : v.toPrecision(3));
  ctx.fillText(`${fmt(hi)}${unit}`, 6, 13);
  ctx.fillText(`${fmt(lo)}${unit}`, 6, h - 6);
}

/** The legend of plot `p` (a swatch and a name per series, as text), filled once per constraint set. */
export function fillLegend(legend, p, names) {
  if (p.first === undefined) return;
  const shown = names.slice(p.first);
  if (!shown.length || legend.dataset.names === shown.join('|')) return;
  legend.dataset.names = shown.join('|');
  legend.replaceChildren(
    ...shown.map((n, j) => {
      const sw = document.createElement('span');
      sw.className = 'swatch';
      sw.style.background = seriesColour(p.first + j); // CSSOM, allowed under a strict CSP
      const s = document.createElement('span');
      s.append(sw, n);
      return s;
    }),
  );
}
