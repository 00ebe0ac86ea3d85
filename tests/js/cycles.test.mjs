// The page's modules import each other without a circle: each module is one job, and a circle
// (panel.js ↔ steps.js, as it was) means two jobs that cannot be read or loaded apart. Reads the
// static `import … from './…'` and `export … from './…'` lines of www/*.js and www/ik/*.js.
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import test from 'node:test';
import { fileURLToPath } from 'node:url';

const WWW = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../www');
const FROM = /^\s*(?:import|export)\s[^;]*?\sfrom\s+['"](\.{1,2}\/[^'"]+)['"]/gm;

/** Module path (relative to www/) → the relative modules it imports statically. */
function graph() {
  const files = [
    ...readdirSync(WWW).filter((f) => f.endsWith('.js')),
    ...readdirSync(path.join(WWW, 'ik')).filter((f) => f.endsWith('.js')).map((f) => `ik/${f}`),
  ];
  const g = new Map();
  for (const f of files) {
    const text = readFileSync(path.join(WWW, f), 'utf8');
    const deps = [...text.matchAll(FROM)].map((m) => path.posix.normalize(path.posix.join(path.posix.dirname(f), m[1])));
    g.set(f, deps.filter((d) => !d.startsWith('pkg/')));
  }
  return g;
}

/** The first import circle found, as a list of modules, or null. */
export function findCycle(g) {
  const state = new Map(); // module -> 'open' | 'done'
  const stack = [];
  const visit = (m) => {
    if (state.get(m) === 'done') return null;
    if (state.get(m) === 'open') return [...stack.slice(stack.indexOf(m)), m];
    state.set(m, 'open');
    stack.push(m);
    for (const d of g.get(m) ?? []) {
      const c = visit(d);
      if (c) return c;
    }
    stack.pop();
    state.set(m, 'done');
    return null;
  };
  for (const m of g.keys()) {
    const c = visit(m);
    if (c) return c;
  }
  return null;
}

test('the cycle finder sees a circle (negative control)', () => {
  assert.deepEqual(findCycle(new Map([['a', ['b']], ['b', ['c']], ['c', ['a']]])), ['a', 'b', 'c', 'a']);
  assert.equal(findCycle(new Map([['a', ['b']], ['b', []]])), null);
});

test("www/'s modules import each other without a circle", () => {
  const g = graph();
  assert.ok(g.get('ik-demo.js').includes('ik/panel.js'), 'the import lines are read');
  assert.equal(findCycle(g)?.join(' → ') ?? null, null);
});
