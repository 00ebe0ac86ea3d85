// The path mode's plot: the three joint angles along a solved path (one line per joint), the
// steps where a jump was unavoidable marked in red, and the current waypoint marked. The angles
// and the marks come from the wasm Path; this file only scales and strokes them.
export const JOINT_COLOURS = ['#2563eb', '#db2777', '#0d9488'];
const JUMP_COLOUR = '#dc2626';
const PAD = { left: 34, right: 8, top: 8, bottom: 16 };

/** The waypoint (0 … n−1) under x CSS px of a plot `width` px wide: a click on the plot seeks there. */
export function waypointAt(x, width, n) {
  const w = width - PAD.left - PAD.right;
  const u = Math.min(Math.max((x - PAD.left) / w, 0), 1);
  return Math.round(u * (n - 1));
}

/**
 * The plot's y range (radians): the angles' own, padded, and at least ±1 rad, so a still joint
 * does not fill the plot with noise.
 */
export function angleRange(theta) {
  let lo = -1;
  let hi = 1;
  for (const v of theta) {
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  const pad = 0.08 * (hi - lo);
  return [lo - pad, hi + pad];
}

/**
 * Draws the plot into `canvas` (CSS size `width` × `height`, device pixels `dpr` per CSS px).
 * `path`: `{ theta (T × 3), unavoidable (T, 0/1), change (T) }`, `at`: the current waypoint,
 * `jumpRad`: the jump threshold; steps above it that were avoidable do not exist after the
 * core's path solve, but if the network alone leaves one it is marked too (dashed).
 */
export function drawPlot(ctx, width, height, dpr, path, at, jumpRad) {
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, width, height);
  const n = path.unavoidable.length;
  if (!n) return;
  const [lo, hi] = angleRange(path.theta);
  const w = width - PAD.left - PAD.right;
  const h = height - PAD.top - PAD.bottom;
  const x = (t) => PAD.left + (n > 1 ? (t / (n - 1)) * w : w / 2);
  const y = (v) => PAD.top + ((hi - v) / (hi - lo)) * h;

  ctx.font = '10px system-ui, sans-serif';
  ctx.lineWidth = 1;
  ctx.strokeStyle = '#e2e8f0';
  ctx.fillStyle = '#64748b';
  ctx.textAlign = 'right';
  for (let v = Math.ceil(lo); v <= Math.floor(hi); v++) {
    ctx.beginPath();
    ctx.moveTo(PAD.left, y(v));
    ctx.lineTo(PAD.left + w, y(v));
    ctx.stroke();
    ctx.fillText(`${v}`, PAD.left - 4, y(v) + 3);
  }
  ctx.textAlign = 'left';
  ctx.fillText('rad', 2, PAD.top + 8);
  ctx.fillText('waypoint 1', PAD.left, height - 3);
  ctx.textAlign = 'right';
  ctx.fillText(`${n}`, PAD.left + w, height - 3);

  // Jumps: a red band at each step whose change is above the threshold.
  for (let t = 1; t < n; t++) {
    const unavoidable = path.unavoidable[t] === 1;
    if (!unavoidable && !(path.change[t] > jumpRad)) continue;
    ctx.strokeStyle = JUMP_COLOUR;
    ctx.lineWidth = 2;
    ctx.setLineDash(unavoidable ? [] : [3, 2]);
    ctx.beginPath();
    ctx.moveTo((x(t - 1) + x(t)) / 2, PAD.top);
    ctx.lineTo((x(t - 1) + x(t)) / 2, PAD.top + h);
    ctx.stroke();
    ctx.setLineDash([]);
  }

  // One line per joint; a line is broken at a jump rather than drawn across it.
  ctx.lineWidth = 1.75;
  for (let j = 0; j < 3; j++) {
    ctx.strokeStyle = JOINT_COLOURS[j];
    ctx.beginPath();
    for (let t = 0; t < n; t++) {
      const px = x(t);
      const py = y(path.theta[3 * t + j]);
      if (t === 0 || path.change[t] > jumpRad) ctx.moveTo(px, py);
      else ctx.lineTo(px, py);
    }
    ctx.stroke();
  }

  // The current waypoint: a vertical line and a dot on each joint's curve.
  const cx = x(Math.min(Math.max(at, 0), n - 1));
  ctx.strokeStyle = '#0f172a';
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  ctx.moveTo(cx, PAD.top);
  ctx.lineTo(cx, PAD.top + h);
  ctx.stroke();
  for (let j = 0; j < 3; j++) {
    ctx.fillStyle = JOINT_COLOURS[j];
    ctx.beginPath();
    ctx.arc(cx, y(path.theta[3 * at + j]), 3.5, 0, 2 * Math.PI);
    ctx.fill();
  }
}
