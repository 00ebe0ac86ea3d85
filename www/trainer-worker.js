// The training worker: the wasm Trainer (www/pkg/ldl_ik_train.js: the core's training, one
// thread) stepped in chunks, so the page never trains on its main thread. Messages in:
//   { type: 'reset', task, settings }   a fresh run (the Trainer's own checks; errors come back)
//   { type: 'run' } | { type: 'pause' } | { type: 'step' }   go on, stop, one chunk
//   { type: 'keep' }   the network as it is now, for "use this model" (answered with keep: true)
// Messages out: { type: 'reset', names }, { type: 'metrics', m }, { type: 'model', bytes, steps,
// keep } (the ArrayBuffer transferred), { type: 'error', message }.
import init, { Trainer } from './pkg/ldl_ik_train.js';

const CHUNK = 25; // steps per chunk: ~0.3 s at the default size, so pause answers at once
const MODEL_EVERY = 4; // chunks between model files sent to the arm

const ready = init();
let trainer = null;
let running = false;
let chunks = 0;

function chunk() {
  const m = trainer.step(CHUNK);
  self.postMessage({ type: 'metrics', m });
  if (++chunks % MODEL_EVERY === 0) sendModel();
}

function sendModel(keep = false) {
  const bytes = trainer.modelBytes();
  self.postMessage({ type: 'model', bytes: bytes.buffer, steps: trainer.steps, keep }, [bytes.buffer]);
}

function loop() {
  if (!running || !trainer) return;
  try {
    chunk();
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
