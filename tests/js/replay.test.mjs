// Replay of a committed run, the pure part: the metrics log and the snapshot index checked, the
// snapshot for an iteration, the text; the guard on the files an index names (params.js).
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import { test } from 'node:test';
import { iterationText, parseIndex, parseLog, snapshotAt, snapshotText } from '../../www/ik/replay.js';
import { modelsBase, replayFileUrl, replayIndexUrl } from '../../www/ik/params.js';

const line = (o) => JSON.stringify({ iteration: 1, step: 200, elapsed_s: 8.2, lr: 0.001, loss: 0.77, multipliers: [1, 1, 1.004], pos_err_cm_mean: 43.4, pos_err_cm_median: 38.7, jl_violation_pct: 0.5, collision_pct: null, violation_pct: [99.8, 0, 0.4], ...o });

test('log: series over iterations; every committed log parses', () => {
  const log = parseLog(`${line({})}\n${line({ iteration: 2, step: 400, multipliers: [1, 1.5, 2], pos_err_cm_mean: 11 })}\n`);
  assert.deepEqual(log.iterations, [1, 2]);
  assert.deepEqual(log.errCm, [43.4, 11]);
  assert.deepEqual(log.multipliers[2], [1.004, 2]);
  assert.equal(log.rows[1].collisionPct, null);
  for (const task of ['p', 'p-jl', 'p-jl-4d', 'p-jl-shelf-arm']) {
    const text = readFileSync(new URL(`../../www/models/ours/${task}.metrics.jsonl`, import.meta.url), 'utf8');
    const l = parseLog(text);
    assert.ok([120, 250, 500].includes(l.rows.length), `${task}: ${l.rows.length} iterations`);
  }
});

test('log: missing, non-finite or out-of-order fields are errors naming line and field', () => {
  for (const [text, needle] of [
    ['', 'no lines'],
    ['not json', 'line 1 is not JSON'],
    ['[1,2]', 'not a JSON object'],
    [line({ loss: undefined }), 'loss is missing'],
    [line({ loss: 'NaN' }), 'loss must be a finite number'],
    [line({ pos_err_cm_mean: null }), 'pos_err_cm_mean must be a finite number'],
    [line({ jl_violation_pct: '1' }), 'jl_violation_pct must be a finite number'],
    [line({ multipliers: [1, null, 1] }), 'multipliers[1]'],
    [line({ multipliers: [] }), 'multipliers must be a non-empty array'],
    [line({ violation_pct: [1, 2] }), '3 multipliers but 2 violation rates'],
    [line({ iteration: 2 }), 'iteration 2, expected 1'],
    [`${line({})}\n${line({ iteration: 2, step: 200 })}`, 'line 2: step 200'],
    [`${line({})}\n${line({ iteration: 2, step: 400, multipliers: [1, 1], violation_pct: [1, 1] })}`, 'the lines before have 3'],
  ]) assert.throws(() => parseLog(text), (e) => e.message.includes(needle), `${text} → ${needle}`);
});

const INDEX = {
  format: 'ldl-ik-replay/1', task: 'p-jl', iterations: 250, steps_per_iteration: 200, log: '../p-jl.metrics.jsonl',
  snapshots: [
    { iteration: 0, step: 0, file: 'p-jl.i0000.safetensors' },
    { iteration: 2, step: 400, file: 'p-jl.i0002.safetensors' },
    { iteration: 10, step: 2000, file: 'p-jl.i0010.safetensors' },
    { iteration: 40, step: 8000, file: 'p-jl.i0040.safetensors' },
    { iteration: 250, step: 50000, file: '../p-jl.safetensors' },
  ],
};

test('index: checked against its task and format; snapshots in order within the run', () => {
  const ix = parseIndex(INDEX, 'p-jl');
  assert.equal(ix.snapshots.length, 5);
  assert.equal(ix.stepsPerIteration, 200);
  for (const [o, needle] of [
    [{ ...INDEX, format: 'x' }, 'format'],
    [{ ...INDEX, task: 'p' }, 'for task "p"'],
    [{ ...INDEX, iterations: 0 }, 'iterations must'],
    [{ ...INDEX, snapshots: [] }, 'no snapshots'],
    [{ ...INDEX, snapshots: [INDEX.snapshots[1], INDEX.snapshots[0]] }, 'not after'],
    [{ ...INDEX, snapshots: [{ iteration: 251, step: 0, file: 'a' }] }, 'in 0..250'],
    [{ ...INDEX, snapshots: [{ iteration: 1, step: 0, file: 3 }] }, 'file must'],
    [{ ...INDEX, log: undefined }, 'no log'],
    [[], 'not a JSON object'],
  ]) assert.throws(() => parseIndex(o, 'p-jl'), (e) => e.message.includes(needle), needle);
});

test('snapshot at an iteration: the latest at or before it; the text says which and the next', () => {
  const { snapshots } = parseIndex(INDEX, 'p-jl');
  const at = (i) => snapshotAt(snapshots, i).snapshot.iteration;
  assert.deepEqual([0, 1, 2, 9, 10, 39, 40, 249, 250].map(at), [0, 0, 2, 2, 10, 10, 40, 40, 250]);
  assert.equal(snapshotText(snapshotAt(snapshots, 12), 250), 'network at iteration 10 of 250; the next snapshot is at 40');
  assert.equal(snapshotText(snapshotAt(snapshots, 250), 250), 'network at iteration 250 of 250: the committed model');
  const late = snapshotAt(snapshots.slice(1), 0);
  assert.ok(late.early && late.snapshot.iteration === 2);
  assert.match(snapshotText(late, 250), /no snapshot at or before/);
});

test('iteration text: the numbers of that line, named; iteration 0 is before training', () => {
  const log = parseLog(`${line({})}\n${line({ iteration: 2, step: 400, pos_err_cm_mean: 11.234 })}`);
  const t = iterationText(log, 2, ['position', 'joint 1 limit', 'joint 2 limit']);
  assert.match(t.head, /^iteration 2 of 2 \(step 400\): mean error 11\.23 cm/);
  assert.equal(t.violations, 'violations: position 99.8 % · joint 1 limit 0.00 % · joint 2 limit 0.40 %');
  assert.equal(t.multipliers, 'λ: position 1.000 · joint 1 limit 1.000 · joint 2 limit 1.004');
  assert.match(iterationText(log, 0, []).head, /before training/);
});

test('replay files: resolved against the index, only under the models folder of the same origin', () => {
  const base = modelsBase(null, 'https://host.example/app/models/', 'https://host.example/app/index.html');
  const index = replayIndexUrl(base, 'p-jl');
  assert.equal(index, 'https://host.example/app/models/ours/replay/p-jl.json');
  assert.throws(() => replayIndexUrl(base, '../x'), /unknown task/);
  assert.equal(replayFileUrl('p-jl.i0002.safetensors', index, base), 'https://host.example/app/models/ours/replay/p-jl.i0002.safetensors');
  assert.equal(replayFileUrl('../p-jl.safetensors', index, base), 'https://host.example/app/models/ours/p-jl.safetensors');
  assert.equal(replayFileUrl('../p-jl.metrics.jsonl', index, base), 'https://host.example/app/models/ours/p-jl.metrics.jsonl');
  for (const bad of ['https://evil.example/app/models/x.safetensors', '//evil.example/x.safetensors', '../../../secret.safetensors', '%2e%2e/%2e%2e/%2e%2e/x.safetensors', 'a.safetensors?x=1', 'a.json', 'javascript:alert(1)', 'data:,x.jsonl', '', 7]) {
    assert.throws(() => replayFileUrl(bad, index, base), /refused|must be|not a URL/, String(bad));
  }
});

test('every committed replay index parses, matches its log and names files inside the models folder', () => {
  const dir = new URL('../../www/models/ours/replay/', import.meta.url);
  const tasks = readdirSync(dir).filter((f) => f.endsWith('.json')).map((f) => f.slice(0, -5));
  assert.equal(tasks.length, 9, `replay indexes: ${tasks.join(', ')}`);
  const base = modelsBase(null, 'https://host.example/models/', 'https://host.example/');
  for (const task of tasks) {
    const ix = parseIndex(JSON.parse(readFileSync(new URL(`${task}.json`, dir), 'utf8')), task);
    const indexUrl = replayIndexUrl(base, task);
    const logUrl = replayFileUrl(ix.log, indexUrl, base);
    assert.equal(logUrl, `https://host.example/models/ours/${task}.metrics.jsonl`);
    const log = parseLog(readFileSync(new URL(`../${task}.metrics.jsonl`, dir), 'utf8'));
    assert.equal(log.rows.length, ix.iterations, task);
    assert.equal(ix.snapshots[0].iteration, 0, `${task}: the first snapshot is the untrained network`);
    assert.equal(ix.snapshots.at(-1).iteration, ix.iterations, `${task}: the last is the committed model`);
    assert.equal(replayFileUrl(ix.snapshots.at(-1).file, indexUrl, base), `https://host.example/models/ours/${task}.safetensors`);
    for (const s of ix.snapshots) {
      const rel = replayFileUrl(s.file, indexUrl, base).slice('https://host.example/models/'.length);
      assert.ok(readFileSync(new URL(`../../www/models/${rel}`, import.meta.url)).length > 0, `${task}: ${rel}`);
    }
  }
});
