// The one world ↔ pixel transform: round trips, orientation, scale.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { Viewport } from '../../www/ik/viewport.js';

test('world → client → world is the identity', () => {
  const vp = new Viewport(3.3, { left: 37.5, top: 120.25, width: 660 });
  for (const [x, y] of [[0, 0], [1.5, -2], [-3.3, 3.3], [0.123, 2.999]]) {
    const c = vp.toClient(x, y);
    const [wx, wy] = vp.toWorld(c.x, c.y);
    assert.ok(Math.abs(wx - x) < 1e-12 && Math.abs(wy - y) < 1e-12, `${x},${y} → ${wx},${wy}`);
  }
});

test('the workspace fills the canvas, y up, at the stated scale', () => {
  const vp = new Viewport(3.3, { left: 10, top: 20, width: 660 });
  assert.equal(vp.scale, 100);
  assert.deepEqual(vp.toClient(0, 0), { x: 340, y: 350 });
  assert.deepEqual(vp.toClient(-3.3, 3.3), { x: 10, y: 20 });
  assert.deepEqual([vp.x(3.3), vp.y(-3.3)], [660, 660]);
  assert.ok(vp.y(1) < vp.y(0), 'up in the world is up on screen');
  assert.equal(vp.px(0.5), 50);
  vp.set({ left: 0, top: 0, width: 330 });
  assert.equal(vp.scale, 50);
});
