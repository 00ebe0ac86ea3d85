#!/usr/bin/env bash
# dist/ for embedding (scripts/dist.sh): built, its code within 400 KB gzipped; importable in Node
# without a DOM; packed with `npm pack` and installed from the tgz into an empty project, whose
# `import 'ldl-ik'` resolves through package.json "exports", the wasm snippet solves in Node, the
# manifest matches ik/api.js, and a TypeScript host type-checks (tsc --noEmit); then served from one origin with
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
for f in ik-demo.js ik-demo.d.ts wasm.js wasm.d.ts custom-elements.json LICENSE-MIT LICENSE-APACHE heatmap-worker.js embed.html page.js style.css ik/models.js \
  pkg/ldl_ik.js pkg/ldl_ik.d.ts pkg/ldl_ik_bg.wasm.js models/ours/p-jl-4d.safetensors models/compact/p.safetensors.js; do
  [ -f "$work/host/node_modules/ldl-ik/$f" ] || { echo "dist: the installed package lacks $f" >&2; exit 1; }
done
(cd "$work/host" && node --input-type=module -e \
  "const m = await import('ldl-ik'); if (typeof m.IkDemo !== 'function') process.exit(1); const w = await import('ldl-ik/wasm'); if (typeof w.default !== 'function') process.exit(1); console.log('dist: npm install ./' + process.argv[1] + ' then import \"ldl-ik\" and \"ldl-ik/wasm\" in Node: ok')" "$(basename "$tgz")")
# The wasm-initialisation snippet of dist/README.md and the book's Embedding chapter, run on the
# installed package: initWasm() (the packed module, no fetch), a model's bytes, one solve.
(cd "$work/host" && node --input-type=module -e "
import { readFileSync } from 'node:fs';
import initWasm, { Solver } from 'ldl-ik/wasm';
await initWasm();
const solver = Solver.fromBytes(new Uint8Array(readFileSync('node_modules/ldl-ik/models/ours/p-jl.safetensors')));
const s = solver.solve(1.2, 0.8, new Float32Array());
const [theta, error] = [Array.from(s.theta), s.error];
s.free();
if (theta.length !== 3 || !(error < 0.01)) { console.error('dist: the wasm snippet solved badly', theta, error); process.exit(1); }
console.log('dist: the wasm snippet (initWasm(), Solver.fromBytes, solve) on the installed package: theta', theta.map((t) => t.toFixed(3)).join(' '), 'error', error.toExponential(2), 'm');
")
# The manifest names the element and every attribute of ik/api.js.
node --input-type=module -e "
import { readFileSync } from 'node:fs';
import { ATTRIBUTE_NAMES } from './www/ik/api.js';
const m = JSON.parse(readFileSync(process.argv[1], 'utf8'));
const el = m.modules[0].declarations[0];
const names = el.attributes.map((a) => a.name);
if (el.tagName !== 'ik-demo' || names.join() !== ATTRIBUTE_NAMES.join() || el.events.length !== 3) { console.error('dist: custom-elements.json does not match ik/api.js'); process.exit(1); }
console.log('dist: custom-elements.json: <' + el.tagName + '>, ' + names.length + ' attributes, ' + el.events.length + ' events, ' + el.cssProperties.length + ' CSS properties, ' + el.cssParts.length + ' parts');
" "$work/host/node_modules/ldl-ik/custom-elements.json"
if [ ! -d tests/browser/node_modules/playwright-core ] || [ ! -d tests/browser/node_modules/axe-core ] || [ ! -d tests/browser/node_modules/typescript ]; then
  (cd tests/browser && npm ci --no-audit --no-fund)
fi
# A TypeScript host type-checks against the shipped declarations (tsc --noEmit, strict, the
# declarations checked too), and one that misuses them does not.
cat > "$work/host/tsconfig.json" <<'JSON'
{ "compilerOptions": { "target": "es2022", "module": "esnext", "moduleResolution": "bundler", "lib": ["es2022", "esnext.disposable", "dom"],
    "strict": true, "noEmit": true, "skipLibCheck": false, "types": [] }, "files": ["host.ts"] }
JSON
cat > "$work/host/host.ts" <<'TS'
import 'ldl-ik';
import type { IkSolveDetail } from 'ldl-ik';
import initWasm, { Solver } from 'ldl-ik/wasm';

const el = document.createElement('ik-demo'); // IkDemo, through HTMLElementTagNameMap
el.task = 'p-jl';
el.goal = [1.2, 0.8];
el.obstacles = [[0.5, 1, 0.3]];
el.heatmap = true;
const ready: 'loading' | 'ready' | 'error' = el.state;
el.addEventListener('ik-ready', (e) => console.log(e.detail.task, e.detail.model));
el.addEventListener('ik-solve', (e) => {
  const d: IkSolveDetail = e.detail;
  const theta: number[] = d.theta;
  console.log(theta, d.error ?? NaN, d.feasible, d.violations.join('; '));
});
el.addEventListener('ik-error', (e) => console.log(e.detail.message.toUpperCase()));
document.querySelector('ik-demo')?.setAttribute('path', 'circle');
document.body.append(el);
console.log(ready);

const api = await initWasm();
const solver: Solver = api.Solver.fromBytes(new Uint8Array(0), undefined);
const s = solver.solve(1, 1, new Float32Array());
console.log(s.theta, s.error);
s.free();
TS
tsc=tests/browser/node_modules/.bin/tsc
"$tsc" -p "$work/host/tsconfig.json" || { echo "dist: FAIL the TypeScript host does not type-check against the shipped declarations" >&2; exit 1; }
sed -e "s/el.task = 'p-jl';/el.task = 'no-such-task';/" "$work/host/host.ts" > "$work/host/bad.ts"
sed -e 's/"host.ts"/"bad.ts"/' "$work/host/tsconfig.json" > "$work/host/tsconfig.bad.json"
if "$tsc" -p "$work/host/tsconfig.bad.json" >/dev/null; then echo "dist: FAIL a host setting an unknown task type-checks" >&2; exit 1; fi
echo "dist: a TypeScript host type-checks with tsc --noEmit against the shipped declarations ($("$tsc" --version)); one setting an unknown task does not"
node tests/browser/embed.test.mjs
# The same two hosts in Chromium, Firefox ESR and WebKitGTK through WebDriver (no touch needed).
node tests/browser/embed-engines.test.mjs chromium firefox webkit
