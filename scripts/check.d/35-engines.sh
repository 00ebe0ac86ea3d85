#!/usr/bin/env bash
# The page in Chromium, Firefox ESR and WebKitGTK through their WebDriver servers
# (tests/browser/engines.test.mjs, no npm packages): ready, heat map, mouse drag, keys, touch,
# the same angles as Chromium, the path mode (a circle, refined: no jump), and each engine's
# per-goal cost. Screenshots: target/browser/.
set -euo pipefail
cd "$(dirname "$0")/../.."
[ -f www/pkg/ldl_ik_bg.wasm ] || bash scripts/build-wasm.sh
node tests/browser/engines.test.mjs chromium firefox webkit
