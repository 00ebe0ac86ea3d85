import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startRuns, stepText, stepsSummary } from '../../www/ik/steps.js';

// Two starts: hypothesis 1 given up after two steps, its mirror kept after one.
const steps = {
  n: 5,
  errors: [0.042, 0.01, 0.003, 0.031, 0.000002],
  starts: ['hypothesis 1', 'hypothesis 1', 'hypothesis 1', 'mirror of hypothesis 1', 'mirror of hypothesis 1'],
  chosen: 'mirror of hypothesis 1',
  success: true,
};

test('refinement iterates group by start, in order', () => {
  assert.deepEqual(startRuns(steps), [
    { start: 'hypothesis 1', from: 0, to: 2 },
    { start: 'mirror of hypothesis 1', from: 3, to: 4 },
  ]);
});

test('each iterate is named by its start and its step', () => {
  assert.equal(stepText(steps, 0), 'hypothesis 1, before any step: error 4.2 cm (start 1 of 2 tried)');
  assert.equal(stepText(steps, 2), 'iteration 2 of 2 from hypothesis 1: error 3.0 mm (start 1 of 2 tried)');
  assert.equal(stepText(steps, 4), 'iteration 1 of 1 from mirror of hypothesis 1: error 0.0 mm (start 2 of 2 tried)');
  assert.equal(stepText({ ...steps, n: 2, starts: steps.starts.slice(0, 2) }, 1), 'iteration 1 of 1 from hypothesis 1: error 1.0 cm');
  assert.equal(stepText(steps, 9), '');
});

test('the summary says which start was kept and whether it succeeded', () => {
  assert.equal(
    stepsSummary(steps),
    'hypothesis 1: 4.2 cm → 3.0 mm in 2 steps, given up; mirror of hypothesis 1: 3.1 cm → 0.0 mm in 1 step, kept',
  );
  assert.match(stepsSummary({ ...steps, success: false }), /kept as the best, not a success$/);
});
