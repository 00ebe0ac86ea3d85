// The element's public API without a browser: api.js lists what ik-demo.js observes and
// defines; props.js turns host values into attribute text or a refusal; reflect.js's
// properties read and write a stand-in element; events.js's details are JSON-safe; the styles
// and the panel carry the CSS custom properties and parts api.js documents.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import test from 'node:test';
import { ATTRIBUTES, ATTRIBUTE_NAMES, CSS_PROPERTIES, EVENTS, PARTS, TEST_HOOKS } from '../../www/ik/api.js';
import { errorDetail, readyDetail, solveDetail, solveKey } from '../../www/ik/events.js';
import { DEFAULT_TASK, TASKS } from '../../www/ik/names.js';
import { parseBooleanAttribute, readAttributes } from '../../www/ik/params.js';
import { describe, propertyToAttribute } from '../../www/ik/props.js';
import { defineProperties, upgradeProperties } from '../../www/ik/reflect.js';
import { Scene } from '../../www/ik/scene.js';
import { CSS } from '../../www/ik/styles.js';

const read = (rel) => readFileSync(new URL(`../../www/${rel}`, import.meta.url), 'utf8');

test('api.js: the element observes exactly the attributes it documents, each once', async () => {
  const { IkDemo } = await import('../../www/ik-demo.js');
  assert.deepEqual(IkDemo.observedAttributes, ATTRIBUTE_NAMES);
  assert.equal(new Set(ATTRIBUTE_NAMES).size, ATTRIBUTE_NAMES.length);
  for (const name of ATTRIBUTE_NAMES) assert.ok(Object.getOwnPropertyDescriptor(IkDemo.prototype, name)?.set, `${name} has a property setter`);
  assert.equal(ATTRIBUTES.find((a) => a.name === 'task').default, DEFAULT_TASK);
  for (const t of TASKS) assert.ok(ATTRIBUTES[0].type.includes(`'${t.id}'`), `the task type names ${t.id}`);
  assert.deepEqual(EVENTS.map((e) => e.name), ['ik-ready', 'ik-solve', 'ik-error']);
  assert.ok(TEST_HOOKS.every((h) => h.startsWith('data-') || h.endsWith(')')));
});

test('api.js: every CSS custom property is read by the stylesheet, every part is set by the panel', () => {
  for (const { name } of CSS_PROPERTIES) assert.match(CSS, new RegExp(`var\\(${name},`), name);
  const panel = read('ik/panel.js');
  for (const { name } of PARTS) assert.match(panel, new RegExp(`part: '${name}'`), name);
});

test('boolean attributes follow HTML: presence is on; false, 0, off and no are refused', () => {
  assert.equal(parseBooleanAttribute(null), false);
  for (const t of ['', 'true', 'heatmap', 'yes']) assert.equal(parseBooleanAttribute(t), true, t);
  for (const t of ['false', '0', 'off', 'no', ' FALSE ']) assert.equal(parseBooleanAttribute(t), null, t);
  const attrs = { heatmap: 'false' };
  const s = readAttributes((n) => attrs[n] ?? null);
  assert.equal(s.heatmap, false);
  assert.match(s.notices.join(), /heatmap=“false” is refused/);
  // On a live element the setting before is kept.
  assert.equal(readAttributes((n) => attrs[n] ?? null, { ...s, heatmap: true }).heatmap, true);
});

test('a refused attribute keeps the previous settings (task, model, path)', () => {
  const before = readAttributes((n) => ({ task: 'p-jl', model: 'compact', path: 'circle' })[n] ?? null);
  const after = readAttributes((n) => ({ task: 'nope', model: 'nope', path: 'nope' })[n] ?? null, before);
  assert.equal(after.task, 'p-jl');
  assert.equal(after.origin, 'compact');
  assert.equal(after.path, 'circle');
  assert.equal(after.notices.length, 3);
});

test('properties: good values become attribute text', () => {
  assert.deepEqual(propertyToAttribute('goal', [1, -0.5]), { attr: '1,-0.5' });
  assert.deepEqual(propertyToAttribute('goal', new Float32Array([9, 0])), { attr: '3.3,0' });
  assert.deepEqual(propertyToAttribute('obstacles', [[1, 1, 0.3], [0, -1, 5]]), { attr: '1,1,0.3;0,-1,1' });
  assert.deepEqual(propertyToAttribute('obstacles', []), { attr: '' });
  assert.deepEqual(propertyToAttribute('heatmap', true), { attr: '' });
  assert.deepEqual(propertyToAttribute('heatmap', false), { attr: null });
  assert.deepEqual(propertyToAttribute('task', 'p-jl'), { attr: 'p-jl' });
  assert.deepEqual(propertyToAttribute('compare', null), { attr: null });
  assert.deepEqual(propertyToAttribute('origins', ['ours', 'compact']), { attr: 'ours compact' });
  assert.deepEqual(propertyToAttribute('path', 'eight'), { attr: 'eight' });
  assert.deepEqual(propertyToAttribute('models', new URL('https://x.example/m/')), { attr: 'https://x.example/m/' });
});

test('properties: nonsense is refused with a sentence naming it, by type, unread', () => {
  const refused = (name, value, ctx) => {
    const r = propertyToAttribute(name, value, ctx);
    assert.ok(r.error && !('attr' in r), `${name} = ${describe(value)} refused`);
    return r.error;
  };
  assert.match(refused('goal', [NaN, 1]), /goal = \[NaN, 1\] is refused/);
  assert.match(refused('goal', '1,1'), /goal = “1,1” is refused/);
  assert.match(refused('goal', [1, 2, 3]), /two finite numbers/);
  assert.match(refused('goal', { 0: 1, 1: 2, length: 2 }), /an object/);
  const million = new Array(1e6).fill([0, 0, 0.1]);
  assert.match(refused('obstacles', million), /an array of 1000000 items is refused: this task takes at most 4/, 'by length');
  assert.match(refused('obstacles', million, { task: 'p-jl-4d', maxObstacles: 4 }), /at most 4 movable obstacles/);
  assert.match(refused('obstacles', [[1, 1, 0.3]], { task: 'p', maxObstacles: 0 }), /p takes at most 0/);
  refused('obstacles', [[1, 1, -1]]);
  refused('obstacles', [[1, 1, Infinity]]);
  assert.match(refused('task', 'p-jl-99'), /task = “p-jl-99” is refused: it is one of p, p-jl/);
  refused('task', 7);
  assert.match(refused('model', 'paper-recipe', { task: 'p-jl-4d-arm' }), /has no paper-recipe model/);
  refused('heatmap', 'false');
  refused('heatmap', 1);
  refused('origins', []);
  refused('path', 'drawn');
  refused('controls', 'some');
  refused('models', 42);
  const hostile = { toString: () => assert.fail('toString called') };
  assert.match(refused('task', hostile), /an object/);
  assert.equal(describe('<img src=x>'.repeat(20)).length <= 43, true, 'a long string is shortened');
});

test('the obstacle message names the task when it is known', () => {
  assert.match(propertyToAttribute('obstacles', new Array(5).fill([0, 0, 0.1]), { task: 'p-jl-4d', maxObstacles: 4 }).error, /p-jl-4d takes at most 4/);
});

/** A stand-in element: attributes in a Map, setProperty as ik-demo.js does it (refusals kept). */
class Stub {
  constructor() {
    this.attrs = new Map();
    this.refusals = [];
    this.settings = null;
    this.scene = new Scene();
  }
  getAttribute(n) {
    return this.attrs.has(n) ? this.attrs.get(n) : null;
  }
  current() {
    return readAttributes((n) => this.getAttribute(n), this.settings);
  }
  setProperty(name, value) {
    const r = propertyToAttribute(name, value);
    if (r.error) this.refusals.push(r.error);
    else if (r.attr === null) this.attrs.delete(name);
    else this.attrs.set(name, r.attr);
  }
}
defineProperties(Stub);

test('reflect.js: properties read and write the attributes before the element connects', () => {
  const el = new Stub();
  assert.equal(el.task, DEFAULT_TASK);
  assert.equal(el.heatmap, false);
  assert.equal(el.compare, 'none');
  el.heatmap = true;
  assert.equal(el.getAttribute('heatmap'), '');
  assert.equal(el.heatmap, true);
  el.attrs.set('heatmap', 'false'); // refused: stays off
  assert.equal(el.heatmap, false);
  el.goal = [1, 2];
  assert.equal(el.getAttribute('goal'), '1,2');
  assert.deepEqual(el.goal, [1, 2]);
  el.obstacles = [[0.5, 0.5, 0.2]];
  assert.deepEqual(el.obstacles, [[0.5, 0.5, 0.2]]);
  el.goal = [NaN, 1];
  assert.deepEqual(el.goal, [1, 2], 'the last good value stays');
  assert.equal(el.refusals.length, 1);
  el.attrs.set('task', 'p-jl');
  assert.equal(el.task, 'p-jl');
  el.attrs.set('origins', 'ours compact');
  assert.deepEqual(el.origins, ['ours', 'compact']);
});

test('reflect.js: a value a page set before the class was defined goes through the setter', () => {
  const el = new Stub();
  Object.defineProperty(el, 'goal', { value: [0.5, 0.5], writable: true, configurable: true, enumerable: true });
  upgradeProperties(el);
  assert.equal(el.getAttribute('goal'), '0.5,0.5');
  assert.equal(Object.hasOwn(el, 'goal'), false);
});

test('events.js: details are plain and JSON-safe', () => {
  const sol = {
    theta: new Float32Array([0.5, -0.25, 1]),
    error: 0.001,
    feasible: false,
    jointLimit: new Uint8Array([0, 1, 0]),
    pointCollision: new Uint8Array([0, 0, 1]),
    crossings: new Uint8Array([0, 0, 1]),
  };
  const d = solveDetail(sol, { goal: [1, 1], dynamic: [[0, 1, 0.4]], refined: true, nStatic: 0 });
  assert.deepEqual(d.theta, [0.5, -0.25, 1]);
  assert.deepEqual(d.violations, ['joint 2 past its limit', 'the hand inside an obstacle', 'link 3 crosses obstacle 1']);
  assert.deepEqual(JSON.parse(JSON.stringify(d)), d);
  assert.equal(solveDetail({ ...sol, error: NaN }, { goal: [1, 1], dynamic: [] }).error, null);
  assert.equal(solveKey(d), solveKey({ ...d, error: 0.5 }), 'the key follows the answer, not its readout');
  assert.deepEqual(readyDetail('p', 'ours'), { task: 'p', model: 'ours' });
  assert.deepEqual(errorDetail(new Error('x').message), { message: 'x' });
});
