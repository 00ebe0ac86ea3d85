#!/usr/bin/env bash
# wasm parity: the golden-fixture tests (tests/golden.rs), the JS-facing API tests
# (tests/web_api.rs), refinement (tests/refine.rs) and training (tests/train.rs), built once in release for wasm32 and run
# in Node, then in the three browser engines through their WebDriver servers: headless Chromium
# (chromedriver), headless Firefox ESR (geckodriver) and WebKitGTK, Safari's engine
# (WebKitWebDriver driving MiniBrowser under Xvfb; its own headless mode hangs).
# Prints the largest wasm-vs-native differences each engine observed.
set -euo pipefail
cd "$(dirname "$0")/../.."
export RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-1}
source scripts/engines.sh

tests=("${WASM_TESTS[@]}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "-- build: cargo test --release --target wasm32-unknown-unknown ${tests[*]} --no-run"
cargo test --release --target wasm32-unknown-unknown "${tests[@]}" --no-run

for engine in "${ENGINES[@]}"; do
  echo "-- run in $(engine_version "$engine")"
  run_wasm_tests "$engine" "$work" "${tests[@]}" -- --nocapture 2>&1 | tee "$work/$engine.log"
  # The runner names the WebDriver it drove; a silent fallback to another engine fails here.
  if [ "$engine" != node ] && ! grep -q "Running headless tests in $(engine_runner_name "$engine")" "$work/$engine.log"; then
    echo "error: the $engine run did not say it ran in $(engine_runner_name "$engine")" >&2
    exit 1
  fi
done

echo
echo "== largest differences observed, wasm vs the native golden fixture"
for engine in "${ENGINES[@]}"; do
  n=$(grep -c 'max |diff|' "$work/$engine.log" || true)
  if [ "$n" -lt 10 ]; then
    echo "error: $engine printed only $n difference lines; did the tests run with --nocapture?" >&2
    exit 1
  fi
  grep -h 'max |diff|' "$work/$engine.log" | sed "s/^ */$engine: /"
done
