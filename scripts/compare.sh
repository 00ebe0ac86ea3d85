#!/usr/bin/env bash
# The README's refinement table: network alone, network + refine and numerical IK on the same
# fresh instances (default 4000 per task, test seed 0), timed natively and in wasm (Node).
# Usage: scripts/compare.sh [trainer compare options, e.g. --instances 1000 --models DIR]
# (the wasm column always uses the committed models in www/models/{ours,compact}, 4000 instances).
set -euo pipefail
cd "$(dirname "$0")/.."
export RAYON_NUM_THREADS=1
mkdir -p target
cargo build --release -p trainer --quiet
wasm=target/compare-wasm.jsonl
cargo test --release --target wasm32-unknown-unknown --test wasm_compare \
  -- --include-ignored --nocapture compare_full 2>/dev/null \
  | sed -n 's/^COMPARE //p' > "$wasm"
test -s "$wasm" || { echo "no wasm timings in $wasm" >&2; exit 1; }
target/release/trainer compare --wasm "$wasm" "$@"
