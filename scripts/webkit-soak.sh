#!/usr/bin/env bash
# Runs the wasm tests of scripts/check.d/20-wasm-tests.sh in WebKitGTK again and again and counts
# the runs that fail, to measure an intermittent engine fault (see scripts/webkit.env).
#
#   bash scripts/webkit-soak.sh RUNS            # with the options of scripts/webkit.env
#   bash scripts/webkit-soak.sh RUNS --bare     # without them, as WebKitGTK runs by default
#
# Two at a time on a 2-core machine is how the figures in scripts/webkit.env were taken. Logs of
# failing runs are kept in target/webkit-soak/.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:?usage: webkit-soak.sh RUNS [--bare]}
mode=${2:-}
source scripts/engines.sh
if [ "$mode" = --bare ]; then webkit_jsc_env=(); fi

tests=("${WASM_TESTS[@]}")
cargo test --release --target wasm32-unknown-unknown "${tests[@]}" --no-run
out=target/webkit-soak
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

failed=0
for i in $(seq 1 "$runs"); do
  log="$out/run-$$-$i.log"
  if run_wasm_tests webkit "$work" "${tests[@]}" -- --nocapture >"$log" 2>&1; then
    rm -f "$log"
  else
    failed=$((failed + 1))
    why=$(grep -m1 -E "RuntimeError|panicked at|timed out" "$log" || echo "see the log")
    echo "run $i failed: $(echo "$why" | sed 's/^ *//') ($log)"
  fi
done
echo "webkit-soak: $failed of $runs runs failed (JSC options: ${webkit_jsc_env[*]:-none})"
