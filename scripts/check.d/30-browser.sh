#!/usr/bin/env bash
# The real-browser tests of the demo page (Playwright + Debian's Chromium): builds the wasm
# (prints wasm + JS gzipped size and each model file's size, failing past the budgets), then
# drags, switches, embeds, and prints per-frame times (demo.test.mjs; screenshots:
# target/browser/), then sends hostile values through every URL parameter, attribute and property (and
# drives the element through its properties and events) and loads
# the pages under a strict CSP (hostile.test.mjs; prints script runs, injected elements and
# requests to other origins, all of which must be 0), then the path mode (path.test.mjs: each
# shape solved in one solvePath call, played, plotted, scrubbed, drawn by mouse and finger; prints
# the jumps along a circle on p-jl-4d with refine; axe-core in path mode). Training in the page
# and "use this model" (train.test.mjs), the replay of a committed run (replay.test.mjs).
set -euo pipefail
cd "$(dirname "$0")/../.."
export RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-1}

bash scripts/build-wasm.sh
for task in p p-jl p-jl-1s p-jl-4s p-jl-4d; do
  for origin in ours compact paper-recipe; do
    f=www/models/$origin/$task.safetensors
    [ -f "$f" ] || { echo "browser test: $f is missing (the trainer commits it)" >&2; exit 1; }
  done
done
if [ ! -d tests/browser/node_modules/playwright-core ] || [ ! -d tests/browser/node_modules/axe-core ]; then
  (cd tests/browser && npm ci --no-audit --no-fund)
fi
node tests/browser/demo.test.mjs
# Training in the page: 10 s of the wasm Trainer in its worker (train.test.mjs).
TRAIN_SECONDS=10 node tests/browser/train.test.mjs
# Replay of a committed run (p-jl: its snapshots www/models/ours/replay/p-jl.json, from the
# trainer's deterministic re-run), scrubbed from the untrained network to the committed one.
[ -f www/models/ours/replay/p-jl.json ] || { echo "browser test: www/models/ours/replay/p-jl.json is missing (the trainer's replay snapshots)" >&2; exit 1; }
node tests/browser/replay.test.mjs
node tests/browser/hostile.test.mjs
node tests/browser/path.test.mjs
