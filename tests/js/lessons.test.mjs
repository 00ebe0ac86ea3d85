// The lessons' pure choices (docs/book/src/lessons/choose.js): what a figure plots and picks.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { collapsed, nearestLimit, span } from '../../docs/book/src/lessons/choose.js';

test('a penalty is plotted over evenly spaced amounts, both ends included', () => {
  const xs = span(-0.4, 0.2, 7);
  assert.equal(xs.length, 7);
  assert.ok(Math.abs(xs[0] + 0.4) < 1e-6 && Math.abs(xs[6] - 0.2) < 1e-6 && Math.abs(xs[3] + 0.1) < 1e-6);
});

test("the joint nearest its limit is the joint rule with the largest amount; other rules don't count", () => {
  const names = ['position', 'joint 1 limit', 'joint 2 limit', 'joint 3 limit', 'hand in obstacle 1'];
  assert.equal(nearestLimit(names, [5, -1, -0.2, -0.5, 3]), 2);
  assert.equal(nearestLimit(names, [0, 0.1, -0.2, 0.3, 9]), 3);
  assert.equal(nearestLimit(['position', 'hand in obstacle 1'], [0, 1]), -1);
});

test('the rule a run let fall furthest: the lowest last λ past the position term, the first of equals', () => {
  assert.equal(collapsed([[0, 0], [1, 2], [1, 0], [1, 0]]), 2);
  assert.equal(collapsed([[9, 0], [1, 0.5], [1, 0.7]]), 1);
});
