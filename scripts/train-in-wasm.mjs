// Trains with the wasm Trainer (one thread, Node) for a wall-clock budget and writes the model
// file from modelBytes(); scripts/train-in-wasm.sh scores it with `trainer eval`.
//
//   node scripts/train-in-wasm.mjs PKG_DIR TASK SECONDS OUT.safetensors [SETTINGS_JSON]
//   node scripts/train-in-wasm.mjs PKG_DIR TASK 10,20,60 OUT.safetensors [SETTINGS_JSON]
//
// One budget: the cosine schedule is sized to it (a throwaway run times 300 steps first, not
// counted in the budget; the real run gets `iterations` = budget × steps/s ÷ 200). A list of
// times: the page's defaults as Start gives them (no schedule sizing), one run, a model file
// written at each time (OUT with `-10s` … before the extension), the clock paused while it is.
import { createRequire } from 'node:module';
import { writeFileSync } from 'node:fs';
import path from 'node:path';

const [pkg, task, seconds, out, extra] = process.argv.slice(2);
if (!out) {
  console.error('usage: node scripts/train-in-wasm.mjs PKG_DIR TASK SECONDS OUT [SETTINGS_JSON]');
  process.exit(2);
}
const { Trainer } = createRequire(import.meta.url)(path.resolve(pkg, 'ldl_ik.js'));
const budget = Number(seconds) * 1000;
const given = extra ? JSON.parse(extra) : {};

const report = (m, wall, file) => {
  const jl = m.jlPct === null ? '' : ` jl ${m.jlPct.toFixed(2)} %`;
  const col = m.collisionPct === null ? '' : ` col ${m.collisionPct.toFixed(2)} %`;
  console.log(
    `TRAIN ${task} ${wall.toFixed(1)} s ${m.steps} steps (${(m.steps / wall).toFixed(1)} steps/s): ` +
      `validation err ${m.errCm.toFixed(2)} cm${jl}${col}; wrote ${file}`,
  );
};

if (seconds.includes(',')) {
  const marks = seconds.split(',').map(Number).sort((a, b) => a - b);
  const t = new Trainer(task, given);
  console.log(`defaults: engine ${t.engine}, ${JSON.stringify(t.settings)}`);
  let trained = 0; // ms of training, the model writes not counted
  let m;
  for (const mark of marks) {
    while (trained < mark * 1000) {
      const t0 = performance.now();
      m = t.step(100);
      trained += performance.now() - t0;
    }
    const file = out.replace(/(\.[^./]*)?$/, `-${mark}s$1`);
    writeFileSync(file, t.modelBytes());
    report(m, trained / 1000, file);
  }
  process.exit(0);
}

const probe = new Trainer(task, given);
probe.step(20); // the first epoch's instances are drawn here
let t0 = performance.now();
probe.step(300);
const rate = 300 / ((performance.now() - t0) / 1000);
probe.free();
const spi = given.stepsPerIteration ?? 200;
const iterations = Math.max(1, Math.floor((0.97 * (budget / 1000) * rate) / spi));
const settings = { iterations, ...given };
console.log(`probe: ${rate.toFixed(1)} steps/s; schedule ${iterations} iterations × ${spi} steps`);

const t = new Trainer(task, settings);
t0 = performance.now();
let m;
do {
  m = t.step(100);
} while (performance.now() - t0 < budget);
const wall = (performance.now() - t0) / 1000;
writeFileSync(out, t.modelBytes());
report(m, wall, out);
