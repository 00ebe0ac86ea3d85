#!/usr/bin/env bash
# The issue's in-browser training targets, measured: the wasm Trainer (one thread, in Node) on
# p-jl for 90 s and p-jl-4d for 180 s, each model file from modelBytes() scored by
# `trainer eval` on 4000 fresh test instances (a seed no training or validation stream uses).
#
#   scripts/train-in-wasm.sh                 # both targets (~5 minutes)
#   scripts/train-in-wasm.sh p-jl 90         # one task and budget
#   scripts/train-in-wasm.sh p-jl 10,60      # the page's defaults, scored at each time
set -euo pipefail
cd "$(dirname "$0")/.."
export RAYON_NUM_THREADS=1
out=${OUT:-target/train-in-wasm}
mkdir -p "$out/pkg"
cargo build --lib --release --target wasm32-unknown-unknown --quiet
wasm-bindgen --target nodejs --no-typescript --out-dir "$out/pkg" \
  target/wasm32-unknown-unknown/release/ldl_ik.wasm
cargo build --release -p trainer --quiet
runs=("p-jl 90" "p-jl-4d 180")
[ $# -ge 2 ] && runs=("$1 $2")
for run in "${runs[@]}"; do
  read -r task secs <<<"$run"
  file="$out/$task.safetensors"
  node scripts/train-in-wasm.mjs "$out/pkg" "$task" "$secs" "$file"
  files=("$file")
  [[ $secs == *,* ]] && { IFS=, read -ra marks <<<"$secs"; files=(); for s in "${marks[@]}"; do files+=("$out/$task-${s}s.safetensors"); done; }
  for f in "${files[@]}"; do
    echo "eval ($task, trainer eval --model $f --task $task --instances 4000 --seed 15):"
    target/release/trainer eval --model "$f" --task "$task" --instances 4000 --seed 15
  done
done
