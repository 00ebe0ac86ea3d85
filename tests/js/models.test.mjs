// The page's plain copy of a wasm Solution keeps every fact the core's class exposes, named only
// in Rust (src/web/solution.rs): a getter added there reaches the readout without a JS edit.
import test from 'node:test';
import assert from 'node:assert/strict';
import { plainSolution } from '../../www/ik/models.js';

/** A stand-in with the shape wasm-bindgen gives a class: getters on the prototype, and free(). */
class FakeSolution {
  constructor() { this.freed = 0; }
  get theta() { return new Float32Array([0.1, 0.2, 0.3]); }
  get head() { return 2; }
  get nearestPoseChange() { return undefined; }
  get aNewFact() { return 'reaches the page'; }
  free() { this.freed += 1; }
}

test('plainSolution copies every getter and frees the wasm object once', () => {
  const s = new FakeSolution();
  const plain = plainSolution(s);
  assert.deepEqual(Object.keys(plain).sort(), ['aNewFact', 'head', 'nearestPoseChange', 'theta']);
  assert.equal(plain.aNewFact, 'reaches the page');
  assert.deepEqual([...plain.theta], [...new Float32Array([0.1, 0.2, 0.3])]);
  assert.equal(plain.head, 2);
  assert.equal(s.freed, 1);
});

test('plainSolution takes the head the caller gives (a path pose is no one network pick)', () => {
  assert.equal(plainSolution(new FakeSolution(), -1).head, -1);
});
