// "Use this model": the kept networks the demo's model selector offers (www/ik/kept.js).
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { KEPT_MAX, KeptModels, isKeptId, keptLabel } from '../../www/ik/kept.js';

test('kept networks: ids, labels, a cap that drops the oldest, bytes copied', () => {
  assert.equal(keptLabel('p-jl', 2400), 'trained here: p-jl, 2,400 steps');
  const k = new KeptModels(2);
  const bytes = new Uint8Array([1, 2, 3]);
  const a = k.add(bytes, 'p-jl', 25);
  bytes[0] = 9;
  assert.equal(a.bytes[0], 1);
  const b = k.add(new Uint8Array([4]), 'p', 50);
  k.add(new Uint8Array([5]), 'p', 75);
  assert.equal(k.get(a.id), null);
  assert.equal(k.get(b.id).label, 'trained here: p, 50 steps');
  assert.deepEqual(k.options().map((o) => o.id), ['kept-2', 'kept-3']);
  assert.ok(isKeptId('kept-3') && !isKeptId('ours') && !isKeptId('kept-') && !isKeptId(undefined));
  assert.throws(() => k.add(new Uint8Array(), 'p', 1), /bytes/);
  assert.throws(() => k.add(new Uint8Array([1]), 'p', -1), /whole number/);
});

test('kept networks: the default cap is KEPT_MAX, the oldest dropped first', () => {
  const k = new KeptModels();
  const ids = Array.from({ length: KEPT_MAX + 1 }, (_, i) => k.add(new Uint8Array([i + 1]), 'p', i + 1).id);
  assert.equal(k.options().length, KEPT_MAX);
  assert.equal(k.get(ids[0]), null);
  assert.deepEqual(k.options().map((o) => o.id), ids.slice(1));
});
