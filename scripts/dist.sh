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
#   dist/wasm.js                 the wasm API without the element (initWasm(), Solver, …), as the element loads it
#   dist/*.d.ts, pkg/ldl_ik.d.ts the TypeScript declarations: the element (ik-demo.d.ts, from ik/api.js:
#                                its properties, events, HTMLElementTagNameMap entry), wasm.js, wasm-bindgen's
#   dist/custom-elements.json    the custom-elements manifest (from ik/api.js)
#   dist/package.json            name ldl-ik, "types", "exports" for the element and the wasm API
#   dist/LICENSE-MIT, LICENSE-APACHE
# The paper-recipe models (a comparison for the project's own page), the training plots and the
# project's other pages stay out. Prints the gzipped size of the code (what a browser loads, but the models:
# not the declarations, the manifest or the licences; budget 400 KB)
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
cp www/wasm.js www/wasm.d.ts dist/
# The modules under ik/ that the entry points import (statically, or by new URL('./…js')): the
# Train panel's (train-*.js, replay.js) and ik/manifest.js (it writes the files below) stay out.
node --input-type=module - www ik-demo.js page.js heatmap-worker.js wasm.js <<'JS' | while IFS= read -r f; do cp "www/$f" "dist/$f"; done
import { readFileSync } from 'node:fs';
import path from 'node:path';
const [root, ...entries] = process.argv.slice(2);
const seen = new Set();
const IMPORT = /(?:^|\n)\s*(?:import|export)\s[^;]*?\sfrom\s+['"](\.{1,2}\/[^'"]+)['"]|new URL\(['"](\.{1,2}\/[^'"]+\.js)['"]/g;
const walk = (f) => {
  if (seen.has(f) || f.startsWith('pkg/')) return;
  seen.add(f);
  for (const m of readFileSync(path.join(root, f), 'utf8').matchAll(IMPORT)) walk(path.posix.normalize(path.posix.join(path.posix.dirname(f), m[1] ?? m[2])));
};
entries.forEach(walk);
for (const f of [...seen].sort()) if (f.startsWith('ik/')) console.log(f);
JS
cat > dist/ik/build.js <<'JS'
// dist/'s layout (written by scripts/dist.sh; www/ik/build.js is the page's): the wasm module and
// the models load as JavaScript modules (ik/packed.js), and only ours and compact are shipped.
export const PACKED = true;
/** The model origins offered when the element has no `origins` attribute. */
export const DEFAULT_ORIGINS = ['ours', 'compact'];
JS
cp www/pkg/ldl_ik.js www/pkg/ldl_ik.d.ts dist/pkg/
cat > dist/pkg/ldl_ik_bg.wasm.packed.d.ts <<'TS'
/** The wasm module's bytes, one character each (ik/packed.js unpack() turns it into a Uint8Array). */
declare const packed: string;
export default packed;
TS
# The element's declarations and manifest, from its API as data (www/ik/api.js, www/ik/manifest.js).
node --input-type=module - "$PWD/www/ik/manifest.js" "$version" <<'JS'
import { writeFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
const [manifest, version] = process.argv.slice(2);
const { customElementsManifest, typeDeclarations } = await import(pathToFileURL(manifest).href);
writeFileSync('dist/custom-elements.json', `${JSON.stringify(customElementsManifest(version), null, 2)}\n`);
writeFileSync('dist/ik-demo.d.ts', typeDeclarations());
JS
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
for f in LICENSE-MIT LICENSE-APACHE; do
  [ -f "$f" ] || { echo "dist: $f is missing" >&2; exit 1; }
  cp "$f" dist/
done
cat > dist/package.json <<JSON
{
  "name": "ldl-ik",
  "version": "$version",
  "description": "<ik-demo>: a learned, constrained inverse-kinematics solver for a planar 3-link arm, as a custom element (WebAssembly)",
  "type": "module",
  "main": "./ik-demo.js",
  "types": "./ik-demo.d.ts",
  "customElements": "custom-elements.json",
  "exports": {
    ".": { "types": "./ik-demo.d.ts", "default": "./ik-demo.js" },
    "./ik-demo.js": { "types": "./ik-demo.d.ts", "default": "./ik-demo.js" },
    "./wasm": { "types": "./wasm.d.ts", "default": "./wasm.js" },
    "./wasm-glue": { "types": "./pkg/ldl_ik.d.ts", "default": "./pkg/ldl_ik.js" },
    "./wasm-bytes": { "types": "./pkg/ldl_ik_bg.wasm.packed.d.ts", "default": "./pkg/ldl_ik_bg.wasm.js" },
    "./packed": "./ik/packed.js",
    "./models/*": "./models/*",
    "./custom-elements.json": "./custom-elements.json",
    "./package.json": "./package.json"
  },
  "files": ["ik-demo.js", "ik-demo.d.ts", "wasm.js", "wasm.d.ts", "custom-elements.json", "heatmap-worker.js", "ik/", "pkg/", "models/",
    "embed.html", "page.js", "style.css", "favicon.svg", "LICENSE-MIT", "LICENSE-APACHE"],
  "sideEffects": ["./ik-demo.js"],
  "license": "MIT OR Apache-2.0"
}
JSON
cat > dist/README.md <<'MD'
# ldl-ik: the `<ik-demo>` element

```html
<script type="module" src="https://your.cdn/ldl-ik/ik-demo.js"></script>
<ik-demo task="p-jl-4d" heatmap></ik-demo>
<script type="module">
  const el = document.querySelector('ik-demo');
  el.addEventListener('ik-solve', (e) => console.log(e.detail.theta, e.detail.error));
  el.goal = [1.2, 0.8]; // metres
</script>
```

Everything (wasm, models, worker) is found next to `ik-demo.js`. The wasm API without the
element: `import initWasm, { Solver } from 'ldl-ik/wasm'; await initWasm();`. Types:
`ik-demo.d.ts` (the element, its events, `HTMLElementTagNameMap`), `wasm.d.ts`; the manifest:
`custom-elements.json`. The attributes, properties, events, CSS custom properties and parts
are in the book's "Embedding" chapter (docs/book/src/embedding.md in the repository).
Licence: MIT OR Apache-2.0 (LICENSE-MIT, LICENSE-APACHE).
MD
gz() { gzip -9 -c "$1" | wc -c; }
code=0 raw=0 nfiles=0
while IFS= read -r f; do
  code=$((code + $(gz "$f"))); raw=$((raw + $(wc -c < "$f"))); nfiles=$((nfiles + 1))
done < <(find dist -type f ! -path 'dist/models/*' \( -name '*.js' -o -name '*.html' -o -name '*.css' -o -name '*.svg' \) | sort)
models=0
while IFS= read -r f; do models=$((models + $(wc -c < "$f"))); done < <(find dist/models -type f)
kb() { awk -v b="$1" 'BEGIN { printf "%.1f", b / 1024 }'; }
printf 'dist: code (%d files a browser loads: .js .html .css .svg, but models/) %d B raw, %d B gzipped (%s KB; budget 400 KB)\n' "$nfiles" "$raw" "$code" "$(kb "$code")"
printf 'dist: models/ (ours, compact; each file and its .js twin) %d B raw (%s KB)\n' "$models" "$(kb "$models")"
printf 'dist: total %s KB raw\n' "$(kb "$(du -sb dist | cut -f1)")"
if [ "$code" -gt $((400 * 1024)) ]; then
  echo "dist: FAIL code exceeds 400 KB gzipped" >&2
  exit 1
fi
