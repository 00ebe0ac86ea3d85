// The test hooks the browser tests read, and a guard that no page module parses markup.
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { writeHooks } from '../../www/ik/readout.js';
import { Scene } from '../../www/ik/scene.js';

const WWW = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../www');

const sol = (extra = {}) => ({
  points: [1, 0, 1, 1, 0.5, 1.25],
  theta: [0, Math.PI / 2, 2],
  error: 0.0123456,
  feasible: false,
  collision: [0, 1, 0],
  linkCollision: [0, 1, 1],
  wholeArmFree: false,
  obstacleHits: [0, 1, 0, 0],
  head: 1,
  ...extra,
});

test('hooks: what is drawn, in metres, and the wasm flags', () => {
  const d = {};
  writeHooks(d, { sol: sol(), netSol: null, ghostSol: null, scene: new Scene(), timed: { us: 12.34, n: 640, ms: 7.9 } });
  assert.deepEqual(
    { eeX: d.eeX, eeY: d.eeY, error: d.error, feasible: d.feasible, theta: d.theta, collision: d.collision, linkCollision: d.linkCollision, wholeArmFree: d.wholeArmFree, obstacleHits: d.obstacleHits, head: d.head, refined: d.refined, solveUs: d.solveUs, selected: d.selected },
    { eeX: '0.5000', eeY: '1.2500', error: '0.01235', feasible: 'false', theta: '0.0000,1.5708,2.0000', collision: '0,1,0', linkCollision: '0,1,1', wholeArmFree: 'false', obstacleHits: '0,1,0,0', head: '1', refined: 'false', solveUs: '12.34', selected: '0' },
  );
  assert.equal(d.obstacles, '1.350,-0.250,0.400;-0.600,1.450,0.400;-1.250,-0.700,0.400;0.350,-1.450,0.400');
  assert.ok(!('start' in d) && !('networkEeX' in d) && !('compareEeX' in d));
});

test('hooks: refined and compared arms appear, and go again when switched off', () => {
  const d = {};
  const scene = new Scene();
  writeHooks(d, { sol: sol({ start: 'mirror of hypothesis 2' }), netSol: sol({ error: 0.5 }), ghostSol: sol({ points: [0, 0, 0, 0, -1, 2] }), scene, timed: null });
  assert.deepEqual([d.refined, d.start, d.networkEeX, d.networkError, d.compareEeX, d.compareEeY], ['true', 'mirror of hypothesis 2', '0.5000', '0.50000', '-1.0000', '2.0000']);
  writeHooks(d, { sol: sol(), netSol: null, ghostSol: null, scene, timed: null });
  assert.ok(!('start' in d) && !('networkEeX' in d) && !('networkError' in d) && !('compareEeX' in d));
});

test('no page module or page parses markup or carries inline styles or scripts', () => {
  const files = [
    ...readdirSync(WWW).filter((f) => /\.(js|html)$/.test(f)),
    ...readdirSync(path.join(WWW, 'ik')).map((f) => `ik/${f}`),
  ];
  assert.ok(files.length >= 14, files.join(' '));
  for (const f of files) {
    const text = readFileSync(path.join(WWW, f), 'utf8');
    // Code may name these in comments; it must not use them.
    const code = f.endsWith('.js') ? text.replace(/\/\/.*$/gm, '').replace(/\/\*[\s\S]*?\*\//g, '') : text;
    const markup = [/\binnerHTML\b/, /\bouterHTML\b/, /insertAdjacentHTML/, /document\.write/, /setAttribute\(\s*['"]style/];
    const inline = [/\bstyle="/, /<style[\s>]/, /<script(?![^>]*\bsrc=)[^>]*>/, /\son[a-z]+=/];
    for (const bad of f.endsWith('.html') ? [...markup, ...inline] : markup) assert.doesNotMatch(code, bad, `${f} contains ${bad}`);
  }
});

test('the live announcement changes with feasibility and the error band only', async () => {
  const { announcement } = await import('../../www/ik/readout.js');
  const ok = { text: 'all satisfied', ok: true };
  assert.equal(announcement({ error: 0.0004 }, ok, null), 'All constraints satisfied; hand under 1 mm from the target.');
  assert.equal(announcement({ error: 0.0004 }, ok, null), announcement({ error: 0.0009 }, ok, null), 'a move within a band says nothing new');
  assert.notEqual(announcement({ error: 0.0004 }, ok, null), announcement({ error: 0.02 }, ok, null));
  assert.equal(
    announcement({ error: 0.5 }, { text: 'the hand inside an obstacle', ok: false }, 'out of reach: x'),
    'Constraint broken: the hand inside an obstacle; hand over 10 cm from the target; out of reach: x.',
  );
});
