#!/usr/bin/env bash
# wasm parity: the golden-fixture tests (tests/golden.rs) and the JS-facing API tests
# (tests/web_api.rs), built once in release for wasm32 and run in Node, then in headless
# Chromium through chromedriver. Prints the largest wasm-vs-native differences each observed.
set -euo pipefail
cd "$(dirname "$0")/../.."
export RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-1}

target=wasm32-unknown-unknown
tests=(--test golden --test web_api)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "-- build: cargo test --release --target $target ${tests[*]} --no-run"
cargo test --release --target "$target" "${tests[@]}" --no-run

echo "-- run in Node $(node --version)"
cargo test --release --target "$target" "${tests[@]}" -- --nocapture 2>&1 | tee "$work/node.log"

chromium_bin=$(command -v chromium || command -v chromium-browser || echo /usr/bin/chromium)
cat >"$work/webdriver.json" <<JSON
{
  "goog:chromeOptions": {
    "binary": "$chromium_bin",
    "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--no-first-run"]
  }
}
JSON
echo "-- run in headless $("$chromium_bin" --version 2>/dev/null | head -1)"
CHROMEDRIVER=${CHROMEDRIVER:-/usr/bin/chromedriver} \
  WASM_BINDGEN_USE_BROWSER=1 \
  WASM_BINDGEN_TEST_WEBDRIVER_JSON="$work/webdriver.json" \
  cargo test --release --target "$target" "${tests[@]}" -- --nocapture 2>&1 | tee "$work/chromium.log"

echo
echo "== largest differences observed, wasm vs the native golden fixture"
for env in node chromium; do
  n=$(grep -c 'max |diff|' "$work/$env.log" || true)
  if [ "$n" -lt 10 ]; then
    echo "error: $env printed only $n difference lines; did the tests run with --nocapture?" >&2
    exit 1
  fi
  grep -h 'max |diff|' "$work/$env.log" | sed "s/^ */$env: /"
done
