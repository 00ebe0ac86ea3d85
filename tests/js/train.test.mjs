// Training in the page, the pure part: the fields read as settings, the history, the plots' scaling.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { History, RECIPES, scaleSeries, trainSettings } from '../../www/ik/train-history.js';

test('settings: the fields as numbers, blanks left to the recipe; the checks are the Trainer\'s', () => {
  assert.deepEqual(trainSettings({ recipe: 'ours', lr: '1e-3', dualStep: '2' }), { recipe: 'ours', learningRate: 1e-3, dualStep: 2 });
  assert.deepEqual(trainSettings({ recipe: 'paper', lr: '', dualStep: '' }), { recipe: 'paper' });
  // Not checked here: the wasm Trainer refuses these with its own message (tests/train.rs).
  assert.ok(Number.isNaN(trainSettings({ recipe: 'ours', lr: 'fast', dualStep: '' }).learningRate));
  assert.equal(trainSettings({ recipe: 'adam', lr: '-1', dualStep: '' }).learningRate, -1);
});

test('recipes: the core\'s, ours first, each with the rates its run starts from', () => {
  assert.deepEqual(RECIPES.map((r) => r.id), ['ours', 'paper']);
  for (const r of RECIPES) {
    assert.ok(typeof r.label === 'string' && r.label.length > 0, r.id);
    assert.ok(r.learningRate > 0 && r.dualStep > 0, r.id);
  }
});

test('history: one series per constraint; the most raised multiplier', () => {
  const h = new History();
  const m = (steps, lam, rate) => ({ steps, loss: 1 / steps, errCm: 10 / steps, names: ['position', 'joint 1 limit', 'joint 2 limit'], multipliers: new Float32Array(lam), violationPct: new Float32Array(rate) });
  h.push(m(25, [1, 1, 1], [90, 5, 1]));
  h.push(m(50, [1, 1.2, 1.01], [80, 2, 0.5]));
  assert.equal(h.length, 2);
  assert.deepEqual(h.steps, [25, 50]);
  assert.deepEqual(h.multipliers[1].map((v) => Math.round(v * 100) / 100), [1, 1.2]);
  assert.deepEqual(h.violationPct[0], [90, 80]);
  assert.equal(h.mostRaised(), 1);
  assert.equal(new History(['position']).mostRaised(), -1);
});

test('scaling: inside the box, y from 0 up, log scale over positives, non-finite skipped', () => {
  const { lines, lo, hi } = scaleSeries([0, 10], [[0, 5], [2, NaN]], 100, 50, { pad: 0 });
  assert.equal(lo, 0);
  assert.equal(hi, 5);
  assert.deepEqual(lines[0], [[0, 50], [100, 0]]);
  assert.deepEqual(lines[1], [[0, 30]]);
  const log = scaleSeries([0, 1], [[1, 100]], 10, 10, { log: true, pad: 0 });
  assert.deepEqual([log.lo, log.hi], [1, 100]);
  assert.deepEqual(log.lines[0], [[0, 10], [10, 0]]);
  assert.deepEqual(scaleSeries([], [[]], 10, 10).lines, [[]]);
  const near = scaleSeries([0, 1], [[1, 1.5]], 10, 10, { fromZero: false, pad: 0 });
  assert.deepEqual([near.lo, near.hi], [1, 1.5]);
});

test('ik-train.js imports in Node without a DOM, defining nothing', async () => {
  assert.equal(globalThis.customElements, undefined);
  const m = await import('../../www/ik-train.js');
  assert.equal(typeof m.IkTrain, 'function');
});
