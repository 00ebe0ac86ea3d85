// Importing the element where there is no DOM (Node; a static-site build such as Docusaurus's
// server-side render) must not throw: the class is defined against a stand-in, nothing is
// registered and no wasm is loaded until an element connects.
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import test from 'node:test';

// The core's tasks, as `trainer tasks --json` prints them (scripts/check.d/05-js-unit.sh writes
// target/tasks.json before these tests run).
const TASKS_JSON = new URL('../../target/tasks.json', import.meta.url);
const coreTasks = () => {
  assert.ok(existsSync(TASKS_JSON), 'target/tasks.json is missing: run `cargo run --release -p trainer -- tasks --json > target/tasks.json` (05-js-unit.sh does)');
  return JSON.parse(readFileSync(TASKS_JSON, 'utf8')).map((t) => t.id);
};

for (const root of ['www', 'dist']) {
  const file = new URL(`../../${root}/ik-demo.js`, import.meta.url);
  test(`${root}/ik-demo.js imports in Node without a DOM`, { skip: root === 'dist' && !existsSync(file) && 'dist/ is not built (scripts/dist.sh builds and checks it)' }, async () => {
    assert.equal(globalThis.HTMLElement, undefined);
    assert.equal(globalThis.customElements, undefined);
    const m = await import(file.href);
    assert.equal(typeof m.IkDemo, 'function');
    assert.deepEqual(m.TASKS.map((t) => t.id), coreTasks(), "the page's tasks are the core's, in its order");
    assert.equal(typeof m.applyUrlParams, 'function');
  });
}
