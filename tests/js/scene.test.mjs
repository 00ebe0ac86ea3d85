// The scene: hit tests, drags, keys, adding and removing obstacles, all in metres.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { DEFAULT_DYNAMIC, DEFAULT_GOAL, MAX_R, MIN_R, VIEW } from '../../www/ik/names.js';
import { Scene } from '../../www/ik/scene.js';

const near = (a, b, eps = 1e-9) => assert.ok(Math.abs(a - b) < eps, `${a} ≉ ${b}`);

test('hit: the goal first, then obstacles from the top, rims resize', () => {
  const s = new Scene();
  assert.deepEqual(s.hit(DEFAULT_GOAL, 0.05), { handle: 0, mode: 'move' });
  const [x, y, r] = DEFAULT_DYNAMIC[0];
  assert.deepEqual(s.hit([x, y], 0.05), { handle: 1, mode: 'move' });
  assert.deepEqual(s.hit([x + r, y], 0.05), { handle: 1, mode: 'radius' });
  assert.deepEqual(s.hit([x + r + 0.03, y], 0.05), { handle: 1, mode: 'radius' }, 'just outside the rim');
  assert.equal(s.hit([x + r + 0.1, y], 0.05), null);
  assert.equal(s.hit([0, 0], 0.05), null);
  s.dynamic.push([x, y, 0.2]); // on top of obstacle 1: the later one wins
  assert.deepEqual(s.hit([x, y], 0.05), { handle: 5, mode: 'move' });
});

test('press on empty space moves the goal there; a drag keeps the grab offset', () => {
  const s = new Scene();
  assert.equal(s.press([0.1, 0.2], 0.05, 7), false);
  assert.deepEqual(s.goal, [0.1, 0.2]);
  assert.equal(s.dragTo([0.5, 0.5], 8), null, 'another pointer drags nothing');
  assert.equal(s.dragTo([0.5, 0.5], 7), 'goal');
  assert.deepEqual(s.goal, [0.5, 0.5]);
  s.release(7);
  assert.equal(s.dragTo([1, 1], 7), null);

  const [x, y] = DEFAULT_DYNAMIC[1];
  assert.equal(s.press([x + 0.1, y], 0.05, 1), true);
  assert.equal(s.selected, 2);
  assert.equal(s.dragTo([0.1, 0], 1), 'obstacles');
  near(s.dynamic[1][0], 0);
  near(s.dynamic[1][1], 0);
  assert.equal(s.dragTo([99, -99], 1), 'obstacles');
  assert.deepEqual(s.dynamic[1].slice(0, 2), [VIEW, -VIEW], 'clamped to the workspace');
});

test('a rim drag sets the radius, within the allowed range', () => {
  const s = new Scene();
  const [x, y, r] = DEFAULT_DYNAMIC[0];
  s.press([x + r, y], 0.05, 1);
  s.dragTo([x + 0.6, y], 1);
  near(s.dynamic[0][2], 0.6);
  s.dragTo([x + 5, y], 1);
  assert.equal(s.dynamic[0][2], MAX_R);
  s.dragTo([x, y], 1);
  assert.equal(s.dynamic[0][2], MIN_R);
});

test('keys: Tab cycles within the handles, arrows move, + and − resize, Delete and A', () => {
  const s = new Scene();
  assert.equal(s.key({ key: 'Tab', shiftKey: true }), null, 'Shift+Tab on the goal leaves the canvas');
  assert.equal(s.key({ key: 'ArrowRight' }), 'goal');
  near(s.goal[0], DEFAULT_GOAL[0] + 0.02);
  assert.equal(s.key({ key: 'ArrowUp', shiftKey: true }), 'goal');
  near(s.goal[1], DEFAULT_GOAL[1] + 0.1);
  assert.equal(s.key({ key: '+' }), null, 'the goal has no radius');
  for (let k = 1; k <= 4; k++) {
    assert.equal(s.key({ key: 'Tab' }), 'selection');
    assert.equal(s.selected, k);
  }
  assert.equal(s.key({ key: 'Tab' }), null, 'Tab past the last obstacle leaves the canvas');
  assert.equal(s.key({ key: '+' }), 'obstacles');
  near(s.dynamic[3][2], DEFAULT_DYNAMIC[3][2] + 0.02);
  assert.equal(s.key({ key: '-' }), 'obstacles');
  assert.equal(s.key({ key: '_' }), 'obstacles');
  near(s.dynamic[3][2], DEFAULT_DYNAMIC[3][2] - 0.02);
  assert.equal(s.key({ key: 'ArrowDown' }), 'obstacles');
  near(s.dynamic[3][1], DEFAULT_DYNAMIC[3][1] - 0.02);
  assert.equal(s.key({ key: 'Delete' }), 'obstacles');
  assert.equal(s.dynamic.length, 3);
  assert.equal(s.selected, 3);
  assert.equal(s.key({ key: 'a' }), 'obstacles');
  assert.equal(s.dynamic.length, 4);
  assert.equal(s.selected, 4);
  assert.equal(s.key({ key: 'A' }), 'selection', 'full: nothing added, the key is still used');
  assert.equal(s.dynamic.length, 4);
  assert.equal(s.key({ key: 'q' }), null);
});

test('add picks the free default slot; remove and resetFor keep the selection valid', () => {
  const s = new Scene();
  s.selected = 2;
  assert.ok(s.removeSelected());
  assert.equal(s.dynamic.length, 3);
  assert.ok(s.add());
  assert.deepEqual(s.dynamic[3], DEFAULT_DYNAMIC[1], 'the removed slot is the farthest from the others');
  s.resetFor(0);
  assert.deepEqual([s.dynamic, s.selected, s.add(), s.removeSelected()], [[], 0, false, false]);
  s.resetFor(4);
  assert.deepEqual(s.dynamic, DEFAULT_DYNAMIC);
  s.place([1, 2], [[0.5, 0.5, 0.3]]);
  s.resetFor(4);
  assert.deepEqual([s.goal, s.dynamic], [[1, 2], [[0.5, 0.5, 0.3]]], 'placed obstacles survive the first load');
  assert.deepEqual(Array.from(s.obstacles()), [0.5, 0.5, 0.30000001192092896]);
});

test('setRadius ignores non-numbers and clamps', () => {
  const s = new Scene();
  assert.equal(s.setRadius(0.5), false, 'goal selected: no radius');
  s.selected = 1;
  assert.equal(s.setRadius(NaN), false);
  assert.ok(s.setRadius(9));
  assert.equal(s.dynamic[0][2], MAX_R);
});
