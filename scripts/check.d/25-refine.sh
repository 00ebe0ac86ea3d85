#!/usr/bin/env bash
# Refinement on both targets: tests/refine.rs in wasm (Node), a smoke run of the wasm half of
# the comparison, and `trainer compare` on a few instances of the committed models.
set -euo pipefail
cd "$(dirname "$0")/../.."
export RAYON_NUM_THREADS=1
cargo test --release --target wasm32-unknown-unknown --test refine
cargo test --release --target wasm32-unknown-unknown --test wasm_compare -- --include-ignored compare_quick
cargo build --release -p trainer --quiet
target/release/trainer compare --instances 50 > /dev/null
echo "refine (wasm tests, compare smoke): ok"
