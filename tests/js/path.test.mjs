// Path generation for the page's path mode: the shapes, a drawn polyline resampled at even arc
// length, the moving obstacles and the jump count, all in metres and radians.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  PATH_SHAPES, WAYPOINTS, circle, extendStroke, figureEight, isClosed, line, obstacleTrack, obstaclesAt, resample, shapeWaypoints,
} from '../../www/ik/path.js';
import { angleRange, waypointAt } from '../../www/ik/plot.js';

const near = (a, b, eps = 1e-5) => assert.ok(Math.abs(a - b) < eps, `${a} ≉ ${b}`);
const pts = (flat) => Array.from({ length: flat.length / 2 }, (_, k) => [flat[2 * k], flat[2 * k + 1]]);
const steps = (flat) => pts(flat).slice(1).map((p, k) => Math.hypot(p[0] - pts(flat)[k][0], p[1] - pts(flat)[k][1]));

test('circle: n waypoints on the circle, closed, evenly spaced', () => {
  const c = circle([0.9, 0.9], 1, 61);
  assert.equal(c.length, 122);
  for (const [x, y] of pts(c)) near(Math.hypot(x - 0.9, y - 0.9), 1);
  near(c[0], c[120]);
  near(c[1], c[121]);
  const s = steps(c);
  for (const d of s) near(d, s[0]);
  near(s[0], 2 * Math.sin(Math.PI / 60)); // the chord of a 6° arc
});

test('figure 8: closed, crosses its centre twice, as wide and tall as asked', () => {
  const e = pts(figureEight([1, 0.5], 1.2, 0.9, 121));
  near(e[0][0], e[120][0]);
  near(e[0][1], e[120][1]);
  near(Math.max(...e.map((p) => p[0])), 2.2);
  near(Math.min(...e.map((p) => p[0])), -0.2);
  near(Math.max(...e.map((p) => p[1])), 1.4, 1e-3);
  const atCentre = e.filter((p) => Math.hypot(p[0] - 1, p[1] - 0.5) < 1e-5).length;
  assert.equal(atCentre, 3, 'start, middle and end');
});

test('line: both ends kept, equal steps', () => {
  const l = line([-1, 2], [2, -1], 4);
  assert.deepEqual([...l], [-1, 2, 0, 1, 1, 0, 2, -1]);
});

test('shapes: every built-in one gives WAYPOINTS waypoints within the arm\'s 3 m reach; none and drawn give null', () => {
  assert.deepEqual(PATH_SHAPES.map((s) => s.id), ['none', 'circle', 'eight', 'line', 'drawn']);
  for (const id of ['circle', 'eight', 'line']) {
    const w = shapeWaypoints(id);
    assert.equal(w.length, 2 * WAYPOINTS, id);
    for (const [x, y] of pts(w)) assert.ok(Math.hypot(x, y) < 2.95, `${id}: (${x}, ${y}) out of reach`);
  }
  assert.equal(shapeWaypoints('none'), null);
  assert.equal(shapeWaypoints('drawn'), null);
  assert.ok(isClosed('circle') && isClosed('eight') && !isClosed('line') && !isClosed('drawn'));
});

test('resample: even arc length along an L-shaped polyline, ends kept', () => {
  // 1 m right, then 1 m up: 5 waypoints are 0.5 m apart along the polyline, the corner among them.
  const r = pts(resample([[0, 0], [1, 0], [1, 1]], 5));
  const want = [[0, 0], [0.5, 0], [1, 0], [1, 0.5], [1, 1]];
  r.forEach((p, k) => { near(p[0], want[k][0]); near(p[1], want[k][1]); });
  // Unevenly spaced input points (as a mouse gives them) come out even.
  const uneven = [[0, 0], [0.01, 0], [0.02, 0], [0.9, 0], [1, 0]];
  const s = steps(resample(uneven, 11));
  for (const d of s) near(d, 0.1);
});

test('resample: a stroke with no length, or a bad value, is no path', () => {
  assert.equal(resample([[1, 1]]), null);
  assert.equal(resample([[1, 1], [1, 1], [1, 1]]), null);
  assert.equal(resample([]), null);
  assert.equal(resample(null), null);
  assert.equal(resample([[0, 0], [NaN, 1]]), null);
  assert.equal(resample([[0, 0], [1, 1]], 1), null);
  // Repeated points inside a stroke are fine.
  assert.equal(resample([[0, 0], [0, 0], [1, 0], [1, 0]], 3)[2], 0.5);
});

test('extendStroke: keeps points at least a step apart', () => {
  const s = [];
  assert.ok(extendStroke(s, [0, 0]));
  assert.ok(!extendStroke(s, [0.005, 0]));
  assert.ok(extendStroke(s, [0.02, 0]));
  assert.deepEqual(s, [[0, 0], [0.02, 0]]);
});

test('obstacleTrack: moving obstacles start and end where placed, on loops of the given radius', () => {
  const placed = [[1, 0, 0.3], [-1, 1, 0.4]];
  const n = 9;
  const t = obstacleTrack(placed, n, true, 0.2);
  assert.equal(t.length, n * 2 * 3);
  assert.deepEqual(obstaclesAt(t, 2, 0).map((o) => o.map((v) => +v.toFixed(5) + 0)), placed);
  assert.deepEqual(obstaclesAt(t, 2, n - 1).map((o) => o.map((v) => +v.toFixed(5) + 0)), placed);
  const mid = obstaclesAt(t, 2, (n - 1) / 2);
  // Half way, each is across its loop: 0.4 m from where it was placed, radius unchanged.
  mid.forEach((o, k) => { near(Math.hypot(o[0] - placed[k][0], o[1] - placed[k][1]), 0.4); near(o[2], placed[k][2]); });
  const still = obstacleTrack(placed, n, false);
  for (let w = 0; w < n; w++) assert.deepEqual(obstaclesAt(still, 2, w).map((o) => o.map((v) => +v.toFixed(5) + 0)), placed);
  assert.equal(obstacleTrack([], n).length, 0);
});

test('angleRange: the angles\' own range, padded, never narrower than ±1 rad', () => {
  assert.deepEqual(angleRange([0, 0.2, -0.1]), [-1.16, 1.16]);
  const [lo, hi] = angleRange([-3, 2.5]);
  near(lo, -3.44);
  near(hi, 2.94);
});

test('waypointAt: the plot\'s x to a waypoint, clamped to the path', () => {
  // The plot's axes start 34 px from the left and end 8 px from the right.
  assert.equal(waypointAt(34, 542, 121), 0);
  assert.equal(waypointAt(534, 542, 121), 120);
  assert.equal(waypointAt(284, 542, 121), 60);
  assert.equal(waypointAt(-50, 542, 121), 0);
  assert.equal(waypointAt(9999, 542, 121), 120);
});
