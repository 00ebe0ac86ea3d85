// The page's training step against a peer's, in one Node run: the wasm Trainer (its defaults for
// p-jl, the packed kernel) and TensorFlow.js (wasm backend with SIMD, and its plain-JS
// backend) training the same network (the Trainer's depth × width ReLU MLP, its heads × 3
// outputs) on the same batch size with Adam at the same rate and the same loss: per head the
// distance from the hand to the goal plus the joint-limit hinges (margin 0.02 rad, multiplier 1),
// winner-takes-all over the heads (the best head's weight 1, the others' 0.01). The peer gets
// the easier job: one fixed batch, no sampling, no validation, no multiplier updates. Engines
// alternate, twice each; the rates are steps per second of the last round.
//
//   node scripts/peer-train.mjs PKG_DIR [SECONDS_PER_ROUND]
import { createRequire } from 'node:module';
import path from 'node:path';

const [pkg, secs = '3'] = process.argv.slice(2);
// The peer's loss is p-jl's (reach and joint limits); a task with obstacles would give ours more work.
const task = 'p-jl';
if (!pkg) {
  console.error('usage: node scripts/peer-train.mjs PKG_DIR [SECONDS_PER_ROUND]');
  process.exit(2);
}
const require = createRequire(import.meta.url);
const { Trainer } = require(path.resolve(pkg, 'ldl_ik.js'));
const peer = createRequire(path.resolve('tests/peer/package.json'));
const tf = peer('@tensorflow/tfjs');
const wasmBackend = peer('@tensorflow/tfjs-backend-wasm');
const budget = Number(secs) * 1000;

const ours = new Trainer(task, {});
const s = ours.settings;
const { depth, width, heads } = s.architecture;
const batch = s.batch;
const limit = (2 * Math.PI) / 3;
console.log(
  `PEER ${task}: network ${depth} × ${width}, ${heads} heads, batch ${batch}, Adam lr ${s.lr}; ` +
    `our engine ${ours.engine}; tfjs ${tf.version_core}`,
);

/** Steps per second of `step()` (which runs `n` steps) over the budget, after a warm-up. */
function rate(step, n) {
  step(n);
  step.loss?.();
  let steps = 0;
  const t0 = performance.now();
  while (performance.now() - t0 < budget) {
    step(n);
    steps += n;
  }
  step.loss?.();
  return steps / ((performance.now() - t0) / 1000);
}

/** The peer's network, optimiser and one fixed batch, on the current backend. */
function peerStep() {
  const inputDim = 20;
  const dims = [inputDim, ...Array(depth).fill(width), heads * 3];
  const vars = [];
  for (let i = 0; i + 1 < dims.length; i++) {
    const scale = Math.sqrt(2 / dims[i]);
    vars.push(tf.variable(tf.mul(tf.randomNormal([dims[i], dims[i + 1]]), scale)));
    vars.push(tf.variable(tf.zeros([dims[i + 1]])));
  }
  const angle = tf.randomUniform([batch], -Math.PI, Math.PI);
  const radius = tf.randomUniform([batch], 0.3, 2.9);
  const gx = tf.mul(radius, tf.cos(angle));
  const gy = tf.mul(radius, tf.sin(angle));
  const x = tf.concat([tf.stack([gx, gy], 1), tf.zeros([batch, inputDim - 2])], 1);
  // Upper-triangular ones: theta · U is each link's absolute angle.
  const upper = tf.tensor2d([1, 1, 1, 0, 1, 1, 0, 0, 1], [3, 3]);
  const opt = tf.train.adam(s.lr);
  const loss = () => {
    let h = x;
    for (let i = 0; i < vars.length; i += 2) {
      h = tf.add(tf.matMul(h, vars[i]), vars[i + 1]);
      if (i + 2 < vars.length) h = tf.relu(h);
    }
    const theta = tf.reshape(h, [batch * heads, 3]);
    const phi = tf.matMul(theta, upper);
    const ex = tf.reshape(tf.sum(tf.cos(phi), 1), [batch, heads]);
    const ey = tf.reshape(tf.sum(tf.sin(phi), 1), [batch, heads]);
    const dx = tf.sub(ex, tf.reshape(gx, [batch, 1]));
    const dy = tf.sub(ey, tf.reshape(gy, [batch, 1]));
    const dist = tf.sqrt(tf.add(tf.add(tf.square(dx), tf.square(dy)), 1e-12));
    const hinge = tf.reshape(tf.sum(tf.relu(tf.sub(tf.abs(theta), limit - 0.02)), 1), [batch, heads]);
    const perHead = tf.add(dist, hinge);
    const best = tf.oneHot(tf.argMin(perHead, 1), heads);
    const weight = tf.add(tf.mul(best, 0.99), 0.01);
    return tf.mean(tf.sum(tf.mul(perHead, weight), 1));
  };
  const step = (n) => {
    for (let i = 0; i < n; i++) tf.dispose(opt.minimize(loss, true, vars));
  };
  // The loss now, read back (which also waits for the backend to finish the steps).
  step.loss = () => tf.tidy(() => loss().dataSync()[0]);
  return step;
}

wasmBackend.setWasmPaths(path.resolve('tests/peer/node_modules/@tensorflow/tfjs-backend-wasm/dist') + '/');
const rates = {};
const losses = {};
for (let round = 0; round < 2; round++) {
  rates.ours = rate((n) => ours.step(n), 50);
  for (const backend of ['wasm', 'cpu']) {
    await tf.setBackend(backend);
    await tf.ready();
    if (backend === 'wasm' && round === 0) {
      const simd = await tf.env().getAsync('WASM_HAS_SIMD_SUPPORT');
      const threads = await tf.env().getAsync('WASM_HAS_MULTITHREAD_SUPPORT');
      console.log(`PEER tfjs-wasm: SIMD ${simd}, threads ${threads}`);
    }
    const step = peerStep();
    const before = step.loss();
    rates[`tfjs-${backend}`] = rate(step, 10);
    losses[`tfjs-${backend}`] = [before, step.loss()];
    tf.disposeVariables();
  }
}
for (const [engine, r] of Object.entries(rates)) {
  const l = losses[engine];
  const trained = l ? ` (its loss ${l[0].toFixed(3)} -> ${l[1].toFixed(3)} on its batch)` : '';
  console.log(`PEER ${task} ${engine} ${r.toFixed(1)} steps/s${trained}`);
}
console.log(
  `RATIO peer ${task} ours/tfjs-wasm ${(rates.ours / rates['tfjs-wasm']).toFixed(2)} (target > 1.00), ` +
    `ours/tfjs-cpu ${(rates.ours / rates['tfjs-cpu']).toFixed(2)}`,
);
