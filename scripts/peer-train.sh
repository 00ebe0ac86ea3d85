#!/usr/bin/env bash
# Issue 41's peer: the page's training step (the wasm Trainer's defaults, one thread, in Node)
# against TensorFlow.js's wasm and plain-JS backends on the same network, batch, optimiser and
# loss, in one Node run (scripts/peer-train.mjs). TensorFlow.js comes from npm into
# tests/peer/node_modules (pinned in its package-lock.json); it is never a dependency of the page.
#
#   scripts/peer-train.sh              # p-jl, 3 s a round
#   scripts/peer-train.sh 10           # 10 s a round
set -euo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-target/train-in-wasm}
mkdir -p "$out/pkg"
cargo build --lib --release --target wasm32-unknown-unknown --quiet
wasm-bindgen --target nodejs --no-typescript --out-dir "$out/pkg" \
  target/wasm32-unknown-unknown/release/ldl_ik.wasm
[ -d tests/peer/node_modules/@tensorflow/tfjs-backend-wasm ] ||
  (cd tests/peer && npm ci --no-audit --no-fund --ignore-scripts >/dev/null)
node scripts/peer-train.mjs "$out/pkg" "${1:-3}" 2> >(grep -v -e '^=*$' -e 'tfjs-node' -e 'Hi, looks like' >&2)
