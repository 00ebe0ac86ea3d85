#!/usr/bin/env bash
# Training throughput, native against wasm (Node), same network, batch and recipe
# (tests/train_bench.rs: the page's 4 × 64, 4 heads, batch 256), one thread; prints both and
# the ratio (the issue's target: wasm ≥ 1/2 of native).
#
#   scripts/train-bench.sh            # 10 s per task and target
#   scripts/train-bench.sh --quick    # every path briefly
set -euo pipefail
cd "$(dirname "$0")/.."
export RAYON_NUM_THREADS=1
test=bench_train_full
[ "${1:-}" = "--quick" ] && test=bench_train_quick
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cargo test --release --test train_bench -- --include-ignored --nocapture --exact "$test" >"$out/native.log" 2>&1 ||
  { cat "$out/native.log" >&2; exit 1; }
cargo test --release --target wasm32-unknown-unknown --test train_bench -- --include-ignored --nocapture --exact "$test" >"$out/wasm.log" 2>&1 ||
  { cat "$out/wasm.log" >&2; exit 1; }
grep -h "^BENCH train" "$out/native.log" "$out/wasm.log"
for task in p-jl p-jl-4d; do
  n=$(grep -h "^BENCH train native $task " "$out/native.log" | awk '{print $5}')
  w=$(grep -h "^BENCH train wasm $task " "$out/wasm.log" | awk '{print $5}')
  [ -n "$n" ] && [ -n "$w" ] || { echo "train-bench: missing BENCH lines for $task" >&2; exit 1; }
  awk -v t="$task" -v n="$n" -v w="$w" 'BEGIN { printf "RATIO train %s wasm/native %.2f (target >= 0.50)\n", t, w / n }'
done
