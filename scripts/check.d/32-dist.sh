#!/usr/bin/env bash
# dist/ for embedding (scripts/dist.sh): built, its code within 400 KB gzipped; importable in Node
# without a DOM; packed with `npm pack` and installed from the tgz into an empty project, whose
# `import 'ldl-ik'` resolves through package.json "exports"; then served from one origin with
# CORS headers to host pages on another origin and on the same one, each under a strict CSP
# (tests/browser/embed.test.mjs in Chromium: ready, heat map, 0 CSP violations, keys, bad models,
# axe-core, the iframe height, dist/embed.html; embed-engines.test.mjs: the two hosts in all three engines).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash scripts/dist.sh
node --test tests/js/import.test.mjs
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd dist && npm pack --silent --pack-destination "$work" >/dev/null)
tgz=$(ls "$work"/ldl-ik-*.tgz)
echo "dist: npm pack -> $(basename "$tgz") ($(wc -c < "$tgz") B)"
mkdir "$work/host"
(cd "$work/host" && npm init -y >/dev/null && npm install --offline --no-audit --no-fund "$tgz" >/dev/null)
for f in ik-demo.js heatmap-worker.js embed.html page.js style.css ik/models.js pkg/ldl_ik.js pkg/ldl_ik_bg.wasm.js models/ours/p-jl-4d.safetensors models/compact/p.safetensors.js; do
  [ -f "$work/host/node_modules/ldl-ik/$f" ] || { echo "dist: the installed package lacks $f" >&2; exit 1; }
done
(cd "$work/host" && node --input-type=module -e \
  "const m = await import('ldl-ik'); if (typeof m.IkDemo !== 'function') process.exit(1); const w = await import('ldl-ik/wasm'); if (typeof w.default !== 'function') process.exit(1); console.log('dist: npm install ./' + process.argv[1] + ' then import \"ldl-ik\" and \"ldl-ik/wasm\" in Node: ok')" "$(basename "$tgz")")
if [ ! -d tests/browser/node_modules/playwright-core ] || [ ! -d tests/browser/node_modules/axe-core ]; then
  (cd tests/browser && npm ci --no-audit --no-fund)
fi
node tests/browser/embed.test.mjs
# The same two hosts in Chromium, Firefox ESR and WebKitGTK through WebDriver (no touch needed).
node tests/browser/embed-engines.test.mjs chromium firefox webkit
