// Training in the page, the drawing: one small line plot per quantity on its own canvas.
import { scaleSeries } from './train-history.js';

const COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];

/** Colour of series `j` (the legend's too). */
export const seriesColour = (j) => COLOURS[j % COLOURS.length];

/** Draws `series` over `xs` on `canvas`, with the y range written in its corner. */
export function drawPlot(canvas, xs, series, { log = false, fromZero = true, unit = '' } = {}) {
  const ctx = canvas.getContext('2d');
  const { width: w, height: h } = canvas;
  ctx.clearRect(0, 0, w, h);
  ctx.strokeStyle = '#ccc';
  ctx.strokeRect(0.5, 0.5, w - 1, h - 1);
  const { lines, lo, hi } = scaleSeries(xs, series, w, h, { log, fromZero });
  lines.forEach((pts, j) => {
    if (pts.length === 0) return;
    ctx.strokeStyle = seriesColour(j);
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    pts.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.stroke();
  });
  ctx.fillStyle = '#555';
  ctx.font = '11px sans-serif';
  const fmt = (v) => (Math.abs(v) >= 100 || v === 0 ? v.toFixed(0) : v.toPrecision(3));
  ctx.fillText(`${fmt(hi)}${unit}`, 6, 13);
  ctx.fillText(`${fmt(lo)}${unit}`, 6, h - 6);
}
