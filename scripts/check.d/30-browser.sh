#!/usr/bin/env bash
# The real-browser tests of the demo page (Playwright + Debian's Chromium): builds the wasm
# (prints wasm + JS gzipped size and each model file's size, failing past the budgets), then
# drags, switches, embeds, and prints per-frame times (demo.test.mjs; screenshots:
# target/browser/), then sends hostile values through every URL parameter and attribute and loads
# the pages under a strict CSP (hostile.test.mjs; prints script runs, injected elements and
# requests to other origins, all of which must be 0), then the path mode (path.test.mjs: each
# shape solved in one solvePath call, played, plotted, scrubbed, drawn by mouse and finger; prints
# the jumps along a circle on p-jl-4d with refine; axe-core in path mode).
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
node tests/browser/hostile.test.mjs
node tests/browser/path.test.mjs
