#!/usr/bin/env bash
# Builds the page's wasm (release; +simd128 comes from .cargo/config.toml) into www/pkg/ and
# prints the shipped sizes: wasm + JS gzipped (budget 400 KB) and each model file (budget 300 KB).
# Two builds: the page's module without the `trainer` feature (www/pkg/ldl_ik.js), and the
# training worker's with it (www/pkg/ldl_ik_train.js: Solver and Trainer), loaded only when the
# page trains, so outside the page's budget. wasm-bindgen writes TypeScript declarations beside
# each (ldl_ik.d.ts, ldl_ik_bg.wasm.d.ts): dist/ ships the page's as the wasm API's types.
set -euo pipefail
shopt -s nullglob
cd "$(dirname "$0")/.."

nice -n 10 cargo build --lib --release --target wasm32-unknown-unknown --no-default-features
# The page's module ships without its name section (function names for stack traces: 88 KB raw,
# a tenth of the module); the training worker's keeps it.
wasm-bindgen --target web --out-dir www/pkg --remove-name-section \
  target/wasm32-unknown-unknown/release/ldl_ik.wasm
nice -n 10 cargo build --lib --release --target wasm32-unknown-unknown
wasm-bindgen --target web --out-dir www/pkg --out-name ldl_ik_train \
  target/wasm32-unknown-unknown/release/ldl_ik.wasm
grep -q "class Trainer" www/pkg/ldl_ik_train.js || { echo "wasm: FAIL ldl_ik_train.js has no Trainer" >&2; exit 1; }
if grep -q "class Trainer" www/pkg/ldl_ik.js; then echo "wasm: FAIL the page's ldl_ik.js carries the Trainer" >&2; exit 1; fi
grep -q "export class Solver" www/pkg/ldl_ik.d.ts || { echo "wasm: FAIL ldl_ik.d.ts declares no Solver" >&2; exit 1; }
printf 'size: training worker wasm %d B gzipped (loaded only when the page trains)\n' \
  "$(gzip -9 -c www/pkg/ldl_ik_train_bg.wasm | wc -c)"

gz() { gzip -9 -c "$1" | wc -c; }
kb() { awk -v b="$1" 'BEGIN { printf "%.1f", b / 1024 }'; }
wasm=$(gz www/pkg/ldl_ik_bg.wasm)
glue=$(gz www/pkg/ldl_ik.js)
page=0
for f in www/*.js www/ik/*.js www/*.html www/*.css; do
  page=$((page + $(gz "$f")))
done
total=$((wasm + glue + page))
printf 'size: wasm %d B raw, %d B gzipped; wasm-bindgen JS %d B gzipped; page JS/HTML/CSS %d B gzipped\n' \
  "$(wc -c < www/pkg/ldl_ik_bg.wasm)" "$wasm" "$glue" "$page"
printf 'size: wasm + JS gzipped total %d B (%s KB; budget 400 KB)\n' "$total" "$(kb "$total")"
status=0
if [ "$total" -gt $((400 * 1024)) ]; then
  echo "size: FAIL wasm + JS gzipped exceeds 400 KB" >&2
  status=1
fi
found=0
for f in www/models/*/*.safetensors; do
  [ -e "$f" ] || continue
  found=1
  bytes=$(wc -c < "$f")
  printf 'size: model %-40s %7d B (%s KB; budget 300 KB)\n' "$f" "$bytes" "$(kb "$bytes")"
  if [ "$bytes" -gt $((300 * 1024)) ]; then
    echo "size: FAIL $f exceeds 300 KB" >&2
    status=1
  fi
done
[ "$found" = 1 ] || echo "size: no model files under www/models/ yet (the trainer commits them)"
# Baseline simd128 only: the module must load in engines without relaxed SIMD (Safari).
if command -v node >/dev/null; then
  flag=()
  node --v8-options | grep -q -- '--experimental-wasm-relaxed-simd' &&
    flag=(--no-experimental-wasm-relaxed-simd)
  if node "${flag[@]}" -e \
    'process.exit(WebAssembly.validate(require("fs").readFileSync(process.argv[1])) ? 0 : 1)' \
    www/pkg/ldl_ik_bg.wasm; then
    echo "wasm: validates with baseline simd128 only (no relaxed SIMD needed)"
  else
    echo "wasm: FAIL the module needs relaxed SIMD (it would not load in Safari)" >&2
    status=1
  fi
fi
exit "$status"
