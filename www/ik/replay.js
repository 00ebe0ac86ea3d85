// Replay of a committed run, the pure part: the trainer's metrics log (one JSON object per dual
// iteration, www/models/ours/<task>.metrics.jsonl) and the snapshot index
// (www/models/ours/replay/<task>.json, format ldl-ik-replay/1) read and checked, the snapshot
// that drives the arm at an iteration, and the replay's text. No DOM, no wasm, no fetch
// (tests/js/replay.test.mjs). Both files are untrusted: anything missing or non-finite is an
// Error naming the line and field.

export const REPLAY_FORMAT = 'ldl-ik-replay/1';

const finite = (v) => typeof v === 'number' && Number.isFinite(v);
const whole = (v) => Number.isInteger(v) && v >= 0;

/**
 * The iterations of a metrics log (JSON lines text) as series over iterations: `{ iterations,
 * steps, loss, errCm, errCmMedian, jlPct, collisionPct, violationPct[j][], multipliers[j][],
 * rows }` (`rows[i]` is the i-th line's record). Throws on an empty log, a line that is not a
 * JSON object, a missing or non-finite field, iterations that do not count up from 1, or
 * vectors whose length changes.
 */
export function parseLog(text) {
  if (typeof text !== 'string') throw new Error('the metrics log is not text');
  const lines = text.split('\n').map((l) => l.trim());
  const rows = [];
  let width = -1;
  lines.forEach((line, k) => {
    if (line === '') return;
    const where = `metrics log line ${k + 1}`;
    let o;
    try {
      o = JSON.parse(line);
    } catch {
      throw new Error(`${where} is not JSON`);
    }
    if (o === null || typeof o !== 'object' || Array.isArray(o)) throw new Error(`${where} is not a JSON object`);
    const num = (key) => {
      if (!(key in o)) throw new Error(`${where}: ${key} is missing`);
      if (!finite(o[key])) throw new Error(`${where}: ${key} must be a finite number, found ${JSON.stringify(o[key])}`);
      return o[key];
    };
    const orNull = (key) => (o[key] === null ? null : num(key));
    const vec = (key) => {
      const v = o[key];
      if (!Array.isArray(v) || v.length === 0) throw new Error(`${where}: ${key} must be a non-empty array of numbers`);
      const i = v.findIndex((x) => !finite(x));
      if (i >= 0) throw new Error(`${where}: ${key}[${i}] must be a finite number, found ${JSON.stringify(v[i])}`);
      return v;
    };
    const iteration = num('iteration');
    if (iteration !== rows.length + 1) throw new Error(`${where}: iteration ${iteration}, expected ${rows.length + 1} (one line per dual iteration, from 1)`);
    const step = num('step');
    if (!whole(step) || (rows.length && step <= rows[rows.length - 1].step)) throw new Error(`${where}: step ${step} must be a whole number above the last line's`);
    const row = {
      iteration,
      step,
      loss: num('loss'),
      lr: num('lr'),
      errCm: num('pos_err_cm_mean'),
      errCmMedian: num('pos_err_cm_median'),
      jlPct: orNull('jl_violation_pct'),
      collisionPct: orNull('collision_pct'),
      multipliers: vec('multipliers'),
      violationPct: vec('violation_pct'),
    };
    if (row.violationPct.length !== row.multipliers.length) throw new Error(`${where}: ${row.multipliers.length} multipliers but ${row.violationPct.length} violation rates`);
    if (width >= 0 && row.multipliers.length !== width) throw new Error(`${where}: ${row.multipliers.length} multipliers, the lines before have ${width}`);
    width = row.multipliers.length;
    rows.push(row);
  });
  if (rows.length === 0) throw new Error('the metrics log has no lines');
  const col = (f) => rows.map(f);
  return {
    rows,
    iterations: col((r) => r.iteration),
    steps: col((r) => r.step),
    loss: col((r) => r.loss),
    errCm: col((r) => r.errCm),
    errCmMedian: col((r) => r.errCmMedian),
    violationPct: Array.from({ length: width }, (_, j) => col((r) => r.violationPct[j])),
    multipliers: Array.from({ length: width }, (_, j) => col((r) => r.multipliers[j])),
  };
}

/**
 * A replay index (parsed JSON) checked against the task it was fetched for: `{ task,
 * iterations, stepsPerIteration, log, snapshots: [{ iteration, step, file }] }`, the snapshots in
 * strictly increasing iteration order within 0..iterations. File names are left to the caller
 * to resolve (params.js, replayFileUrl).
 */
export function parseIndex(o, task) {
  if (o === null || typeof o !== 'object' || Array.isArray(o)) throw new Error('the replay index is not a JSON object');
  if (o.format !== REPLAY_FORMAT) throw new Error(`the replay index's format is ${JSON.stringify(o.format)}, expected ${JSON.stringify(REPLAY_FORMAT)}`);
  if (o.task !== task) throw new Error(`the replay index is for task ${JSON.stringify(o.task)}, expected ${JSON.stringify(task)}`);
  if (!whole(o.iterations) || o.iterations < 1) throw new Error(`the replay index's iterations must be a whole number ≥ 1, found ${JSON.stringify(o.iterations)}`);
  if (!whole(o.steps_per_iteration) || o.steps_per_iteration < 1) throw new Error(`the replay index's steps_per_iteration must be a whole number ≥ 1, found ${JSON.stringify(o.steps_per_iteration)}`);
  if (typeof o.log !== 'string') throw new Error('the replay index names no log');
  if (!Array.isArray(o.snapshots) || o.snapshots.length === 0) throw new Error('the replay index lists no snapshots');
  const snapshots = o.snapshots.map((s, i) => {
    const where = `replay snapshot ${i + 1}`;
    if (s === null || typeof s !== 'object') throw new Error(`${where} is not an object`);
    if (!whole(s.iteration) || s.iteration > o.iterations) throw new Error(`${where}: iteration must be a whole number in 0..${o.iterations}, found ${JSON.stringify(s.iteration)}`);
    if (!whole(s.step)) throw new Error(`${where}: step must be a whole number, found ${JSON.stringify(s.step)}`);
    if (typeof s.file !== 'string' || s.file === '') throw new Error(`${where}: file must be a file name`);
    if (i > 0 && s.iteration <= o.snapshots[i - 1].iteration) throw new Error(`${where}: iteration ${s.iteration} is not after the one before`);
    return { iteration: s.iteration, step: s.step, file: s.file };
  });
  return { task, iterations: o.iterations, stepsPerIteration: o.steps_per_iteration, log: o.log, snapshots };
}

/**
 * The snapshot that drives the arm at `iteration`: the latest at or before it, else the first.
 * `{ index, snapshot, next (the following snapshot or null), early (true when none is at or
 * before it) }`.
 */
export function snapshotAt(snapshots, iteration) {
  let index = -1;
  for (let i = 0; i < snapshots.length && snapshots[i].iteration <= iteration; i++) index = i;
  const early = index < 0;
  if (early) index = 0;
  return { index, snapshot: snapshots[index], next: snapshots[index + 1] ?? null, early };
}

/** Which network drives the arm, in words: "network at iteration 10 of 250; the next snapshot is at 50". */
export function snapshotText({ snapshot, next, early }, total) {
  if (early) return `no snapshot at or before this iteration: network at iteration ${snapshot.iteration} of ${total} (the first snapshot)`;
  const at = `network at iteration ${snapshot.iteration} of ${total}`;
  if (next) return `${at}; the next snapshot is at ${next.iteration}`;
  return snapshot.iteration === total ? `${at}: the committed model` : `${at}; no later snapshot`;
}

const pct = (v) => `${v.toFixed(v < 1 ? 2 : 1)} %`;
const lam = (v) => (Math.abs(v) >= 100 ? v.toFixed(1) : v.toPrecision(4));

/**
 * One iteration's numbers as text lines, `{ head, violations, multipliers }`; iteration 0 (the
 * network before training) has no logged validation. `names`: the constraints, in order.
 */
export function iterationText(log, iteration, names) {
  const total = log.rows.length;
  if (iteration <= 0) return { head: `iteration 0 of ${total}: before training (nothing validated yet)`, violations: '', multipliers: '' };
  const r = log.rows[Math.min(iteration, total) - 1];
  const named = (v, f) => v.map((x, j) => `${names[j] ?? `#${j + 1}`} ${f(x)}`).join(' · ');
  return {
    head: `iteration ${r.iteration} of ${total} (step ${r.step.toLocaleString('en')}): mean error ${r.errCm.toFixed(2)} cm, median ${r.errCmMedian.toFixed(2)} cm, loss ${r.loss.toPrecision(3)}`,
    violations: `violations: ${named(r.violationPct, pct)}`,
    multipliers: `λ: ${named(r.multipliers, lam)}`,
  };
}
