#!/usr/bin/env bash
# Training throughput, native against wasm (Node), same network, batch and recipe
# (tests/train_bench.rs: the page's 4 × 64, 4 heads, batch 256), one thread, on both engines
# (candle's autograd, the packed kernel); prints every rate and the ratios, among them the
# issue's target: the page's engine in wasm (the kernel) ≥ 1.0 × native candle.
#
#   scripts/train-bench.sh            # 10 s per task and target, then the peer (scripts/peer-train.sh)
#   scripts/train-bench.sh --quick    # every path briefly, no peer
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
rate() { grep -h "^BENCH $1 $2 $3 " "$out/$2.log" | awk '{print $5}'; }
for task in p-jl p-jl-4d; do
  nc=$(rate train native "$task"); nk=$(rate train-kernel native "$task")
  wc=$(rate train wasm "$task"); wk=$(rate train-kernel wasm "$task")
  [ -n "$nc" ] && [ -n "$nk" ] && [ -n "$wc" ] && [ -n "$wk" ] ||
    { echo "train-bench: missing BENCH lines for $task" >&2; exit 1; }
  awk -v t="$task" -v nc="$nc" -v nk="$nk" -v wc="$wc" -v wk="$wk" 'BEGIN {
    printf "RATIO train %s wasm-kernel/native-candle %.2f (target >= 1.00)\n", t, wk / nc
    printf "RATIO train %s wasm-kernel/wasm-candle %.2f, native-kernel/native-candle %.2f\n", t, wk / wc, nk / nc
    printf "RATIO train %s wasm/native candle %.2f, kernel %.2f\n", t, wc / nc, wk / nk
  }'
done
[ "${1:-}" = "--quick" ] || bash scripts/peer-train.sh 5 | grep -E "^(PEER|RATIO)"
