// Importing the element where there is no DOM (Node; a static-site build such as Docusaurus's
// server-side render) must not throw: the class is defined against a stand-in, nothing is
// registered and no wasm is loaded until an element connects.
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import test from 'node:test';

for (const root of ['www', 'dist']) {
  const file = new URL(`../../${root}/ik-demo.js`, import.meta.url);
  test(`${root}/ik-demo.js imports in Node without a DOM`, { skip: root === 'dist' && !existsSync(file) && 'dist/ is not built (scripts/dist.sh builds and checks it)' }, async () => {
    assert.equal(globalThis.HTMLElement, undefined);
    assert.equal(globalThis.customElements, undefined);
    const m = await import(file.href);
    assert.equal(typeof m.IkDemo, 'function');
    assert.deepEqual(m.TASKS.map((t) => t.id), ['p', 'p-jl', 'p-jl-1s', 'p-jl-4s', 'p-jl-4d', 'p-jl-1s-arm', 'p-jl-4s-arm', 'p-jl-4d-arm', 'p-jl-shelf-arm']);
    assert.equal(typeof m.applyUrlParams, 'function');
  });
}
