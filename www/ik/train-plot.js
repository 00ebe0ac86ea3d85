// Training in the page, the drawing: one small line plot per quantity on its own canvas.
import { scaleSeries } from './train-history.js';

const COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];

/** Colour of series `j` (the legend's too). */
export const seriesColour = (j) => COLOURS[j % COLOURS.length];

/**
 * The plots of a run, live (ik-train.js) or replayed (train-replay.js): the record's key, the
 * title, the scale, and the line of explanation beside it.
 */
export const PLOTS = [
  { key: 'loss', title: 'Training loss (log scale)', log: true, why: 'The Lagrangian the gradient steps lower: the distance to the target plus λ times each penalty.' },
  { key: 'errCm', title: 'Mean end-effector error (cm, validation, log scale)', log: true, why: 'How far the hand misses, on instances the steps never see.' },
  { key: 'violationPct', title: 'Violation rate per constraint (%, log scale)', log: true, why: 'Violations fall as λ rises: each rise makes breaking that rule cost more in the loss, so the steps push the network away from it.' },
  {
    key: 'multipliers',
    title: 'Multipliers λ per constraint',
    fromZero: false,
    why: 'λ rises while its constraint is violated on the validation set (dual ascent). The paper’s signed ascent moves λ by the sum of the signed penalties over the validation set: the many instances that keep a rule with room to spare add small negative bonuses that outweigh the few that break it, so λ falls, often to 0, while the rule is still broken (try the paper’s recipe on P + JL + 1S: the λ of p2 and the hand fall to 0 while some instances still put them in the obstacle).',
  },
];

/**
 * Draws `series` over `xs` on `canvas`, with the y range written in its corner; `cursor` (an
 * abscissa, optional) is marked by a vertical line.
 */
export function drawPlot(canvas, xs, series, { log = false, fromZero = true, unit = '', cursor = null } = {}) {
  const ctx = canvas.getContext('2d');
  const { width: w, height: h } = canvas;
  ctx.clearRect(0, 0, w, h);
  ctx.strokeStyle = '#ccc';
  ctx.strokeRect(0.5, 0.5, w - 1, h - 1);
  const { lines, lo, hi, px } = scaleSeries(xs, series, w, h, { log, fromZero });
  lines.forEach((pts, j) => {
    if (pts.length === 0) return;
    ctx.strokeStyle = seriesColour(j);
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
