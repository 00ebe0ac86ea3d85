#!/usr/bin/env bash
# Builds dist/: only what a page that embeds <ik-demo> needs, as an npm package.
#   dist/ik-demo.js, ik/*.js     the element and its modules (dist's own ik/build.js: packed, ours + compact)
#   dist/heatmap-worker.js       the heat map's worker
#   dist/pkg/ldl_ik.js           the wasm-bindgen glue, and ldl_ik_bg.wasm.js: the wasm module as
#                                a JavaScript module (ik/packed.js), loaded by import, so it loads
#                                wherever ik-demo.js loads (script-src), even where the host's CSP
#                                forbids fetching from our origin (connect-src)
#   dist/models/{ours,compact}/  the models (each .safetensors and its .js twin)
#   dist/embed.html              the iframe page (with its page.js, style.css, favicon.svg)
#   dist/package.json            name ldl-ik, "exports" for the element and the wasm API
# The paper-recipe models (a comparison for the project's own page), the training plots and the
# project's other pages stay out. Prints the gzipped size of the code (everything but the models; budget 400 KB)
# and fails past it. `npm pack` in dist/ then makes ldl-ik-<version>.tgz.
set -euo pipefail
shopt -s nullglob
cd "$(dirname "$0")/.."

[ -f www/pkg/ldl_ik_bg.wasm ] || bash scripts/build-wasm.sh
version=$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -1)
rm -rf dist
mkdir -p dist/ik dist/pkg dist/models/ours dist/models/compact
cp www/ik-demo.js www/heatmap-worker.js dist/
# The iframe page, beside the element it loads (page.js imports ./ik-demo.js).
cp www/embed.html www/page.js www/style.css www/favicon.svg dist/
cp www/ik/*.js dist/ik/
cat > dist/ik/build.js <<'JS'
// dist/'s layout (written by scripts/dist.sh; www/ik/build.js is the page's): the wasm module and
// the models load as JavaScript modules (ik/packed.js), and only ours and compact are shipped.
export const PACKED = true;
/** The model origins offered when the element has no `origins` attribute. */
export const DEFAULT_ORIGINS = ['ours', 'compact'];
JS
cp www/pkg/ldl_ik.js dist/pkg/
for origin in ours compact; do
  for f in www/models/$origin/*.safetensors; do cp "$f" "dist/models/$origin/"; done
done
# The packed twins: the wasm module, and each model.
node --input-type=module - "$PWD/www/ik/packed.js" www/pkg/ldl_ik_bg.wasm dist/pkg/ldl_ik_bg.wasm.js \
  $(for f in dist/models/*/*.safetensors; do echo "$f" "$f.js"; done) <<'JS'
import { readFileSync, writeFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
const [packed, ...files] = process.argv.slice(2);
const { packModule } = await import(pathToFileURL(packed).href);
for (let i = 0; i < files.length; i += 2) writeFileSync(files[i + 1], packModule(new Uint8Array(readFileSync(files[i]))));
JS
cp LICENSE* dist/ 2>/dev/null || true
cat > dist/package.json <<JSON
{
  "name": "ldl-ik",
  "version": "$version",
  "description": "<ik-demo>: a learned, constrained inverse-kinematics solver for a planar 3-link arm, as a custom element (WebAssembly)",
  "type": "module",
  "main": "./ik-demo.js",
  "exports": {
    ".": "./ik-demo.js",
    "./ik-demo.js": "./ik-demo.js",
    "./wasm": "./pkg/ldl_ik.js",
    "./wasm-bytes": "./pkg/ldl_ik_bg.wasm.js",
    "./packed": "./ik/packed.js",
    "./models/*": "./models/*",
    "./package.json": "./package.json"
  },
  "files": ["ik-demo.js", "heatmap-worker.js", "ik/", "pkg/", "models/", "embed.html", "page.js", "style.css", "favicon.svg"],
  "sideEffects": ["./ik-demo.js"],
  "license": "MIT OR Apache-2.0"
}
JSON
cat > dist/README.md <<'MD'
# ldl-ik: the `<ik-demo>` element

```html
<script type="module" src="https://your.cdn/ldl-ik/ik-demo.js"></script>
<ik-demo task="p-jl-4d" heatmap></ik-demo>
```

Everything (wasm, models, worker) is found next to `ik-demo.js`. See the project README's
"Embedding" section for the attributes, a strict CSP, another origin and an iframe.
MD

gz() { gzip -9 -c "$1" | wc -c; }
code=0 raw=0 nfiles=0
while IFS= read -r f; do
  code=$((code + $(gz "$f"))); raw=$((raw + $(wc -c < "$f"))); nfiles=$((nfiles + 1))
done < <(find dist -type f ! -path 'dist/models/*' | sort)
models=0
while IFS= read -r f; do models=$((models + $(wc -c < "$f"))); done < <(find dist/models -type f)
kb() { awk -v b="$1" 'BEGIN { printf "%.1f", b / 1024 }'; }
printf 'dist: code (%d files, everything but models/) %d B raw, %d B gzipped (%s KB; budget 400 KB)\n' "$nfiles" "$raw" "$code" "$(kb "$code")"
printf 'dist: models/ (ours, compact; each file and its .js twin) %d B raw (%s KB)\n' "$models" "$(kb "$models")"
printf 'dist: total %s KB raw\n' "$(kb "$(du -sb dist | cut -f1)")"
if [ "$code" -gt $((400 * 1024)) ]; then
  echo "dist: FAIL code exceeds 400 KB gzipped" >&2
  exit 1
fi
