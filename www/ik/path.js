// Paths for the page's path mode, as pure data: the built-in shapes (circle, figure 8, line), a
// drawn polyline resampled to evenly spaced waypoints, and the moving obstacles along a path.
// No DOM, no wasm: positions in metres, waypoints as flat x, y pairs (what solvePath takes).

/** The path choices; `none` is the ordinary mode (drag the target). */
export const PATH_SHAPES = [
  { id: 'none', label: 'none: drag the target' },
  { id: 'circle', label: 'circle' },
  { id: 'eight', label: 'figure 8' },
  { id: 'line', label: 'line' },
  { id: 'drawn', label: 'drawn on the canvas' },
];

/** Waypoints of every path the page solves (120 steps). */
export const WAYPOINTS = 121;
/** Radius of the loop each moving obstacle travels once along a path (m). */
export const OBSTACLE_LOOP_M = 0.1;
/** A drawn stroke keeps a point only this far (m) from the last one kept. */
export const STROKE_STEP_M = 0.01;

// The built-in shapes: within reach, clear of the default obstacles (as they move, too), and
// away from the base, where the arm must fold and the obstacles near its elbow can cut the
// feasible poses in two (a circle there needs an unavoidable jump; a drawn path shows that).
const CIRCLE = { centre: [1.5, 1.0], radius: 0.8 }; // 1.6 m across
const EIGHT = { centre: [1.5, 1.0], halfWidth: 0.8, halfHeight: 0.6 };
const LINE = { from: [-0.4, 2.4], to: [2.3, 0.3] };

/** `n` waypoints round a circle, counter-clockwise from angle 0; the last is the first again. */
export function circle(centre, radius, n = WAYPOINTS) {
  return sample(n, (u) => {
    const a = 2 * Math.PI * u;
    return [centre[0] + radius * Math.cos(a), centre[1] + radius * Math.sin(a)];
  });
}

/** `n` waypoints round a figure 8 (a lemniscate of Gerono) `2·halfWidth` wide; closed. */
export function figureEight(centre, halfWidth, halfHeight, n = WAYPOINTS) {
  return sample(n, (u) => {
    const a = 2 * Math.PI * u;
    return [centre[0] + halfWidth * Math.sin(a), centre[1] + 2 * halfHeight * Math.sin(a) * Math.cos(a)];
  });
}

/** `n` evenly spaced waypoints from `a` to `b`, both included. */
export function line(a, b, n = WAYPOINTS) {
  return sample(n, (u) => [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])]);
}

/** A built-in shape's waypoints, or null for `none` and `drawn` (the user draws those). */
export function shapeWaypoints(id, n = WAYPOINTS) {
  if (id === 'circle') return circle(CIRCLE.centre, CIRCLE.radius, n);
  if (id === 'eight') return figureEight(EIGHT.centre, EIGHT.halfWidth, EIGHT.halfHeight, n);
  if (id === 'line') return line(LINE.from, LINE.to, n);
  return null;
}

/** Whether a shape ends where it starts (playback then loops without a jump). */
export const isClosed = (id) => id === 'circle' || id === 'eight';

/**
 * A polyline (`[[x, y], ...]`, metres) resampled to `n` waypoints evenly spaced along its arc
 * length, both ends kept; null when it has no length (fewer than two distinct points) or holds
 * a non-finite value.
 */
export function resample(points, n = WAYPOINTS) {
  if (!Array.isArray(points) || points.length < 2 || !(n >= 2)) return null;
  if (!points.every((p) => Number.isFinite(p?.[0]) && Number.isFinite(p?.[1]))) return null;
  const cum = [0];
  for (let k = 1; k < points.length; k++) {
    cum.push(cum[k - 1] + Math.hypot(points[k][0] - points[k - 1][0], points[k][1] - points[k - 1][1]));
  }
  const total = cum[cum.length - 1];
  if (!(total > 0)) return null;
  let seg = 1;
  return sample(n, (u) => {
    const s = u * total;
    while (seg < points.length - 1 && cum[seg] < s) seg++;
    const len = cum[seg] - cum[seg - 1];
    const f = len > 0 ? Math.min(1, Math.max(0, (s - cum[seg - 1]) / len)) : 0;
    const [a, b] = [points[seg - 1], points[seg]];
    return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
  });
}

/**
 * Adds world point `w` to a stroke being drawn (`[[x, y], ...]`) when it is at least `step`
 * metres from the last point kept; returns whether it did.
 */
export function extendStroke(stroke, w, step = STROKE_STEP_M) {
  const last = stroke[stroke.length - 1];
  if (last && Math.hypot(w[0] - last[0], w[1] - last[1]) < step) return false;
  stroke.push([w[0], w[1]]);
  return true;
}

/**
 * The dynamic obstacles (`[[x, y, r], ...]`) at each of `n` waypoints, as solvePath takes them
 * (`n × K` x, y, r triples): with `moving`, obstacle k travels once round a loop of radius
 * `loop` metres, starting and ending where it was placed (each one a quarter turn apart, so
 * they do not move in step); without, they stay put.
 */
export function obstacleTrack(dynamic, n = WAYPOINTS, moving = true, loop = OBSTACLE_LOOP_M) {
  const out = new Float32Array(n * dynamic.length * 3);
  for (let t = 0; t < n; t++) {
    const a = n > 1 ? (2 * Math.PI * t) / (n - 1) : 0;
    dynamic.forEach(([x, y, r], k) => {
      const phase = (k * Math.PI) / 2;
      const i = 3 * (t * dynamic.length + k);
      out[i] = moving ? x + loop * (Math.cos(a + phase) - Math.cos(phase)) : x;
      out[i + 1] = moving ? y + loop * (Math.sin(a + phase) - Math.sin(phase)) : y;
      out[i + 2] = r;
    });
  }
  return out;
}

/** Obstacles at waypoint `t` of a track with `k` obstacles per waypoint, as `[[x, y, r], ...]`. */
export function obstaclesAt(track, k, t) {
  const out = [];
  for (let j = 0; j < k; j++) {
    const i = 3 * (t * k + j);
    out.push([track[i], track[i + 1], track[i + 2]]);
  }
  return out;
}

/** `n` points `f(u)` for u evenly spaced over [0, 1], as flat x, y pairs. */
function sample(n, f) {
  const out = new Float32Array(2 * n);
  for (let k = 0; k < n; k++) {
    const [x, y] = f(n > 1 ? k / (n - 1) : 0);
    out[2 * k] = x;
    out[2 * k + 1] = y;
  }
  return out;
}
