// Attributes and URL parameters: only known names and numbers pass; models never comes from a link.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { ORIGINS, TASKS } from '../../www/ik/names.js';
import { applyUrlParams, modelUrl, parseFlag, parseGoal, parseObstacles, readAttributes, readUrlParams } from '../../www/ik/params.js';

const HOSTILE = [
  '<img src=x onerror=alert(1)>',
  'x"><img src=x onerror=alert(1)>',
  'javascript:alert(1)',
  'https://evil.example/',
  '//evil.example/',
  'https://x?',
  '//x#',
  '../../etc/passwd',
  'ours/../../x',
  '',
];

test('parseGoal reads two numbers and clamps them to the workspace', () => {
  assert.deepEqual(parseGoal('1.5,1'), [1.5, 1]);
  assert.deepEqual(parseGoal(' -0.2 , 2.2 '), [-0.2, 2.2]);
  assert.deepEqual(parseGoal('9,-9'), [3.3, -3.3]);
  for (const bad of ['1', '1,2,3', 'a,b', '1,,', 'NaN,1', 'Infinity,0', '1e999,0x10', ...HOSTILE]) assert.equal(parseGoal(bad), null, bad);
});

test('parseObstacles reads x,y,r triples, clamps radii, rejects anything else', () => {
  assert.deepEqual(parseObstacles('1.3,-0.3,0.4;-0.6,1.4,0.3'), [[1.3, -0.3, 0.4], [-0.6, 1.4, 0.3]]);
  assert.deepEqual(parseObstacles('0,0,5'), [[0, 0, 1]]);
  assert.deepEqual(parseObstacles('0,0,0.001'), [[0, 0, 0.05]]);
  assert.deepEqual(parseObstacles(''), []);
  assert.equal(parseObstacles(null), null);
  for (const bad of ['1,2', '1,2,-1', '1,2,0', '1,2,3;', 'a,b,c', ...HOSTILE.filter(Boolean)]) assert.equal(parseObstacles(bad), null, bad);
});

test('parseFlag: present means on, unless 0, false or off', () => {
  for (const on of ['', '1', 'true', 'yes', 'x']) assert.equal(parseFlag(on), true, on);
  for (const off of ['0', 'false', 'off', 'OFF', ' 0 ']) assert.equal(parseFlag(off), false, off);
});

test('readAttributes keeps known names and reports every other value as text', () => {
  const attrs = (a) => (n) => (n in a ? a[n] : null);
  const ok = readAttributes(attrs({ task: 'p-jl', model: 'compact', compare: 'paper-recipe', goal: '1,1' }));
  assert.deepEqual(
    { task: ok.task, origin: ok.origin, compare: ok.compare, goal: ok.goal, notices: ok.notices },
    { task: 'p-jl', origin: 'compact', compare: 'paper-recipe', goal: [1, 1], notices: [] },
  );
  assert.deepEqual(ok.origins, ['ours', 'compact', 'paper-recipe']);
  const none = readAttributes(attrs({}));
  assert.deepEqual([none.task, none.origin, none.compare, none.notices], ['p-jl-4d-arm', 'ours', null, []]);
  assert.equal(readAttributes(attrs({ compare: 'ours' })).compare, null, 'comparing a model with itself is nothing');
  assert.equal(readAttributes(attrs({ model: 'ours ' })).origin, 'ours', 'names match exactly');
  assert.deepEqual(readAttributes(attrs({ model: 'ours ' })).notices.length, 1);
  for (const v of HOSTILE) {
    const r = readAttributes(attrs({ task: v, model: v, compare: v, goal: v, obstacles: v, origins: v }));
    assert.equal(r.task, 'p-jl-4d-arm');
    assert.equal(r.origin, 'ours');
    assert.equal(r.compare, null);
    assert.ok(r.origins.every((o) => ORIGINS.some((k) => k.id === o)));
    assert.ok(r.notices.length >= (v === '' ? 2 : 3), `notices for ${JSON.stringify(v)}: ${r.notices}`);
  }
  const long = readAttributes(attrs({ model: 'x'.repeat(5000) }));
  assert.ok(long.notices[0].length < 120, 'a long value is shortened in the notice');
});

test('modelUrl builds a path from known names only, under the given base', () => {
  const base = 'https://host.example/app/index.html';
  const own = 'https://host.example/app/models/';
  assert.equal(modelUrl(null, own, 'ours', 'p', base), 'https://host.example/app/models/ours/p.safetensors');
  assert.equal(modelUrl('/m', own, 'compact', 'p-jl-4d', base), 'https://host.example/m/compact/p-jl-4d.safetensors');
  assert.equal(modelUrl('https://cdn.example/v1/', own, 'ours', 'p-jl', base), 'https://cdn.example/v1/ours/p-jl.safetensors');
  assert.equal(modelUrl('https://cdn.example/v1?x#y', own, 'ours', 'p-jl', base), 'https://cdn.example/v1/ours/p-jl.safetensors');
  for (const v of HOSTILE) {
    assert.throws(() => modelUrl(null, own, v, 'p', base), /unknown model origin/);
    assert.throws(() => modelUrl(null, own, 'ours', v, base), /unknown task/);
  }
  for (const o of ORIGINS) for (const t of TASKS) assert.ok(modelUrl(null, own, o.id, t.id, base).startsWith(own));
});

test('readUrlParams applies known values, rejects the rest, and never applies models', () => {
  const r = readUrlParams('?task=p-jl-4s&model=ours&compare=none&heatmap=1&refine=0&controls=none&goal=0.2,2.2&obstacles=1,1,0.3');
  assert.deepEqual(r.set, [['task', 'p-jl-4s'], ['model', 'ours'], ['compare', 'none'], ['controls', 'none'], ['goal', '0.2,2.2'], ['obstacles', '1,1,0.3']]);
  assert.deepEqual(r.toggle, [['heatmap', true], ['refine', false]]);
  assert.deepEqual(r.rejected, []);
  assert.deepEqual(readUrlParams('?checkpoints').set, [['origins', 'ours compact paper-recipe paper-checkpoints']]);
  for (const v of HOSTILE) {
    const names = ['task', 'model', 'compare', 'controls', 'origins', 'goal', 'obstacles', 'models'];
    const q = new URLSearchParams(names.map((n) => [n, v])).toString();
    const h = readUrlParams(`?${q}`);
    // An empty obstacles list is a legal value (no obstacles); nothing else passes.
    assert.deepEqual(h.set, v === '' ? [['obstacles', '']] : [], `nothing set from ${JSON.stringify(v)}`);
    assert.equal(h.rejected.length, names.length - (v === '' ? 1 : 0), `${JSON.stringify(v)}: ${h.rejected}`);
  }
  assert.ok(readUrlParams('?models=https://evil.example/').rejected[0].includes('models is ignored'));
});

test('applyUrlParams sets attributes on the element and reports rejected ones as its notice', () => {
  const calls = [];
  const el = {
    setAttribute: (n, v) => calls.push(['set', n, v]),
    toggleAttribute: (n, on) => calls.push(['toggle', n, on]),
    setNotice: (src, text) => calls.push(['notice', src, text]),
  };
  applyUrlParams(el, '?task=p&model=%3Cimg%20src%3Dx%3E&models=//evil.example/&heatmap=off');
  assert.deepEqual(calls.slice(0, 2), [['set', 'task', 'p'], ['toggle', 'heatmap', false]]);
  assert.equal(calls[2][0], 'notice');
  assert.match(calls[2][2], /model=“<img src=x>” is not a known value/);
  assert.match(calls[2][2], /models is ignored/);
  assert.equal(calls.length, 3);
});

test('path: a built-in shape or none from an attribute or a link; a drawn path, or anything else, is not', () => {
  const attrs = (a) => (n) => (n in a ? a[n] : null);
  for (const id of ['circle', 'eight', 'line', 'none']) {
    const r = readAttributes(attrs({ path: id }));
    assert.deepEqual([r.path, r.notices], [id, []], id);
    assert.deepEqual(readUrlParams(`?path=${id}`).set, [['path', id]], id);
  }
  assert.equal(readAttributes(attrs({})).path, null, 'no attribute: the element keeps its mode');
  for (const v of ['drawn', 'Circle', ' circle', ...HOSTILE]) {
    const r = readAttributes(attrs({ path: v }));
    assert.equal(r.path, 'none', JSON.stringify(v));
    assert.equal(r.notices.length, 1, JSON.stringify(v));
    const u = readUrlParams(`?path=${encodeURIComponent(v)}`);
    assert.deepEqual([u.set, u.rejected.length], [[], 1], JSON.stringify(v));
  }
});

test('the whole-arm tasks offer only the origins trained for them', () => {
  const attrs = (a) => (n) => (n in a ? a[n] : null);
  const r = readAttributes(attrs({ task: 'p-jl-4d-arm', model: 'paper-recipe', compare: 'paper-recipe' }));
  assert.equal(r.origin, 'ours');
  assert.equal(r.compare, null);
  assert.deepEqual(r.origins, ['ours', 'compact']);
  assert.match(r.notices.join(), /p-jl-4d-arm has no paper-recipe model/);
  assert.deepEqual(readAttributes(attrs({ task: 'p-jl-4d', model: 'paper-recipe' })).origin, 'paper-recipe');
});
