#!/usr/bin/env bash
# CI: the whole benchmark command once, briefly: the native criterion bench and the wasm bench in
# Node and headless Chromium (release, simd128), down to the printed table. The numbers of so
# short a run are not meant to be read; scripts/bench.sh without --quick gives those.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash scripts/bench.sh --quick
# Training throughput, native and wasm (Node), briefly (scripts/train-bench.sh).
bash scripts/train-bench.sh --quick
