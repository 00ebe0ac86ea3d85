// The training worker: the wasm Trainer (www/pkg/ldl_ik_train.js: the core's training, one
// thread) stepped in chunks, so the page never trains on its main thread. Messages in:
//   { type: 'reset', task, settings }   a fresh run (the Trainer's own checks; errors come back)
//   { type: 'run' } | { type: 'pause' } | { type: 'step' }   go on, stop, one chunk
//   { type: 'keep' }   the network as it is now, for "use this model" (answered with keep: true)
// Messages out: { type: 'reset', names }, { type: 'metrics', m }, { type: 'model', bytes, steps,
// keep } (the ArrayBuffer transferred), { type: 'error', message }.
import init, { Trainer } from './pkg/ldl_ik_train.js';

const CHUNK = 25; // steps of a single step, and the first chunk of a run
// A running chunk's length: short enough that pause answers at once, long enough that the
// validation every chunk ends with (4,000 instances) stays a small share of the time: at the
// kernel's ~700 steps/s a chunk of 25 steps spent about as long validating as stepping.
const CHUNK_SECONDS = 0.2;
const MAX_CHUNK = 2000;
const MODEL_EVERY = 4; // chunks between model files sent to the arm

const ready = init();
let trainer = null;
let running = false;
let chunks = 0;
let size = CHUNK; // steps of the next running chunk, sized to CHUNK_SECONDS by the last one

/** `n` steps, their metrics posted; returns the seconds they took. */
function chunk(n = CHUNK) {
  const t0 = performance.now();
  const m = trainer.step(n);
  const seconds = (performance.now() - t0) / 1000;
  self.postMessage({ type: 'metrics', m });
  if (++chunks % MODEL_EVERY === 0) sendModel();
  return seconds;
}

function sendModel(keep = false) {
  const bytes = trainer.modelBytes();
  self.postMessage({ type: 'model', bytes: bytes.buffer, steps: trainer.steps, keep }, [bytes.buffer]);
}

function loop() {
  if (!running || !trainer) return;
  try {
    const seconds = chunk(size);
    const next = Math.round((size * CHUNK_SECONDS) / Math.max(seconds, 1e-3));
    size = Math.min(MAX_CHUNK, Math.max(CHUNK, next));
  } catch (err) {
    running = false;
    self.postMessage({ type: 'error', message: String(err?.message ?? err) });
    return;
  }
  setTimeout(loop, 0); // lets a 'pause' in
}

self.onmessage = async (event) => {
  const msg = event.data;
  try {
    await ready;
    if (msg.type === 'reset') {
      running = false;
      trainer?.free();
      trainer = null;
      trainer = new Trainer(msg.task, msg.settings);
      chunks = 0;
      size = CHUNK;
      self.postMessage({ type: 'reset', names: trainer.constraintNames });
    } else if (msg.type === 'run') {
      if (!trainer) throw new Error('no run: reset first');
      if (!running) {
        running = true;
        loop();
      }
    } else if (msg.type === 'pause') {
      running = false;
      if (trainer) sendModel();
    } else if (msg.type === 'keep') {
      if (!trainer) throw new Error('no network yet: start or step first');
      sendModel(true);
    } else if (msg.type === 'step') {
      if (!trainer) throw new Error('no run: reset first');
      running = false;
      chunk();
      sendModel();
    }
  } catch (err) {
    self.postMessage({ type: 'error', message: String(err?.message ?? err) });
  }
};
