#!/usr/bin/env bash
# No import circles: between the Rust files, between a crate's folders (scripts/circles.py, with
# its self-test first, so the check is seen to fail on a circle), and between the page's modules
# (tests/js/cycles.test.mjs, run with the JS unit tests).
set -euo pipefail
cd "$(dirname "$0")/../.."
python3 scripts/circles.py --self-test
python3 scripts/circles.py
