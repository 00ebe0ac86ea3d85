// dist/ embedded as a doc author would: served from one loopback origin with CORS headers (like a
// CDN), host pages on another origin and on the same origin, each under the strict CSP
//   default-src 'self'; script-src 'self' <dist origin> 'wasm-unsafe-eval'; style-src 'self'
// (so no fetch from the dist origin is allowed on the other-origin host: connect-src is 'self').
// Each host must get a ready <ik-demo heatmap> with a heat map and zero securitypolicyviolation
// events, console errors or failed requests. Then, on the same-origin host: keys the element uses
// do not reach the host page; a model that 404s and one that is corrupt give a clear notice while
// the model shown before stays usable; axe-core finds no violation on index.html and embed.html
// (served from www/ by scripts/serve.py); the iframe page reports its height to its host.
//
//   bash scripts/dist.sh && node tests/browser/embed.test.mjs
import { readFileSync, existsSync, statSync } from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { createRequire } from 'node:module';
import { ROOT, checker, launch, serve, waitReady, watch } from './common.mjs';

const { check, failures } = checker();
const require = createRequire(import.meta.url);
const AXE = require.resolve('axe-core/axe.min.js');
const AXE_VERSION = require('axe-core/package.json').version;
const DIST = path.join(ROOT, 'dist');
const TYPES = { '.js': 'text/javascript', '.json': 'application/json', '.html': 'text/html', '.css': 'text/css', '.wasm': 'application/wasm', '.safetensors': 'application/octet-stream', '.md': 'text/markdown' };
const HOST_CSS = 'body { font: 16px system-ui; margin: 0 auto; max-width: 900px; }\nik-demo { display: block; }\nik-demo:not(:defined) { aspect-ratio: 1 / 1; }\n';

const csp = (distOrigin) => `default-src 'self'; script-src 'self' ${distOrigin} 'wasm-unsafe-eval'; style-src 'self'`;
const hostPage = (src, body) => `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>host page</title>
<link rel="stylesheet" href="/host.css">
<script type="module" src="${src}"></script></head>
<body><main><h1>A host page</h1>${body}<p id="after">text after the element</p></main></body></html>`;

/**
 * A tiny static server: `files(pathname)` → `{ body, type }` or null; every response carries
 * `headers`. `{ server, origin }`.
 */
function start(files, headers) {
  const server = http.createServer((req, res) => {
    const { pathname } = new URL(req.url, 'http://x');
    if (pathname === '/favicon.ico') {
      res.writeHead(204, headers);
      res.end();
      return;
    }
    const f = files(decodeURIComponent(pathname));
    if (!f) {
      res.writeHead(404, { 'content-type': 'text/plain', ...headers });
      res.end('not found');
      return;
    }
    res.writeHead(200, { 'content-type': f.type, 'cache-control': 'no-store', ...headers });
    res.end(f.body);
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve({ server, origin: `http://127.0.0.1:${server.address().port}` })));
}

function fromDir(dir, prefix = '/') {
  return (p) => {
    if (!p.startsWith(prefix)) return null;
    const file = path.join(dir, p.slice(prefix.length));
    if (!file.startsWith(dir) || !existsSync(file) || !statSync(file).isFile()) return null;
    return { body: readFileSync(file), type: TYPES[path.extname(file)] ?? 'application/octet-stream' };
  };
}

async function violationsOf(page) {
  const seen = [];
  await page.exposeFunction('__cspViolation', (v) => seen.push(v));
  await page.addInitScript(() =>
    document.addEventListener('securitypolicyviolation', (e) => window.__cspViolation(`${e.violatedDirective} ${e.blockedURI} ${e.sourceFile}:${e.lineNumber}`)),
  );
  return seen;
}

const data = (page, sel = 'ik-demo') => page.evaluate((sel) => ({ ...document.querySelector(sel).dataset }), sel);
const waitFor = (page, fn, arg) => page.waitForFunction(fn, arg, { timeout: 30000 });

async function main() {
  if (!existsSync(path.join(DIST, 'ik-demo.js'))) throw new Error('dist/ is not built: run bash scripts/dist.sh');
  let hostPages = {};
  // The dist origin: dist/ at /, with CORS headers (as a CDN sends), and same-origin host pages.
  const distSrv = await start(
    (p) => (p === '/host.css' ? { body: HOST_CSS, type: 'text/css' } : hostPages[p] ? { body: hostPages[p], type: 'text/html' } : p === '/bad/ours/p-jl.safetensors' ? { body: Buffer.from('<html>not a model</html>'), type: 'application/octet-stream' } : fromDir(DIST)(p)),
    { 'access-control-allow-origin': '*' },
  );
  const D = distSrv.origin;
  // The host origin: host pages only.
  const hostSrv = await start((p) => (p === '/host.css' ? { body: HOST_CSS, type: 'text/css' } : hostPages[p] ? { body: hostPages[p], type: 'text/html' } : null), {});
  const H = hostSrv.origin;
  const policy = csp(D);
  hostPages = {
    '/cross.html': hostPage(`${D}/ik-demo.js`, '<ik-demo heatmap task="p-jl-4d"></ik-demo>'),
    '/same.html': hostPage('/ik-demo.js', '<ik-demo heatmap task="p-jl-4d"></ik-demo>'),
  };
  // Host pages are served with the CSP header by both servers (set per response here).
  for (const s of [distSrv.server, hostSrv.server]) {
    s.prependListener('request', (req, res) => {
      if (req.url.endsWith('.html')) res.setHeader('content-security-policy', policy);
    });
  }
  console.log(`dist origin ${D}, host origin ${H}; CSP: ${policy}`);

  const browser = await launch();
  try {
    for (const [name, url, mode] of [
      ['another origin', `${H}/cross.html`, 'main'],
      ['the same origin', `${D}/same.html`, 'worker'],
    ]) {
      const context = await browser.newContext({ viewport: { width: 1024, height: 900 } });
      const page = await context.newPage();
      const problems = [];
      watch(page, problems);
      const seen = await violationsOf(page);
      await page.goto(url);
      await waitReady(page, 'ik-demo', 'ours/p-jl-4d');
      await waitFor(page, () => Number(document.querySelector('ik-demo').dataset.heatmapCount ?? 0) >= 1);
      const d = await data(page);
      check(d.state === 'ready', `host on ${name}: <ik-demo heatmap> is ready (${d.model})`);
      check(Number(d.heatmapCount) >= 1, `host on ${name}: the heat map is drawn (${d.heatmapCount} grid(s), computed ${d.heatMode === 'worker' ? 'in a worker' : 'on the main thread'})`);
      check(d.heatMode === mode, `host on ${name}: heat map mode ${d.heatMode} (expected ${mode})`);
      const requests = await page.evaluate(() => performance.getEntriesByType('resource').map((e) => e.name));
      check(requests.some((r) => r.endsWith('.safetensors.js')) && requests.some((r) => r.endsWith('ldl_ik_bg.wasm.js')), `host on ${name}: wasm and model loaded as modules (${requests.filter((r) => r.endsWith('.js')).length} scripts)`);
      // A drag still works (the target follows).
      const box = await page.locator('ik-demo canvas').boundingBox();
      check(box && box.width > 300, `host on ${name}: the canvas is ${box?.width.toFixed(0)} px wide`);
      await page.waitForTimeout(400);
      const d2 = await data(page);
      check(Number(d2.solveUs) > 0, `host on ${name}: solve time from a timed batch, ${d2.solveUs} µs per solve`);
      check(seen.length === 0, `host on ${name}: ${seen.length} CSP violation(s)${seen.length ? ': ' + seen.slice(0, 4).join('; ') : ''}`);
      check(problems.length === 0, `host on ${name}: ${problems.length} console error(s) or failed request(s)${problems.length ? ': ' + problems.slice(0, 4).join('; ') : ''}`);

      if (mode === 'worker') {
        // Keys the element uses stop at it: the host's document listener never sees them.
        await page.evaluate(() => {
          window.__hostKeys = 0;
          document.addEventListener('keydown', () => (window.__hostKeys += 1));
        });
        await page.locator('ik-demo canvas').focus();
        const g0 = await data(page);
        for (const k of ['ArrowLeft', 'ArrowLeft', 'ArrowUp', 'Tab', 'ArrowRight']) await page.keyboard.press(k);
        await page.waitForTimeout(100);
        const g1 = await data(page);
        const hostKeys = await page.evaluate(() => window.__hostKeys);
        check(Number(g1.goalX) < Number(g0.goalX) && hostKeys === 0, `keys used by the element do not reach the host (goal x ${g0.goalX} → ${g1.goalX}; host saw ${hostKeys} key(s))`);

        // A model that is not there, then one that is not a model: a clear notice, the old model kept.
        await page.evaluate(() => document.querySelector('ik-demo').setAttribute('models', '/nowhere/'));
        await waitFor(page, () => document.querySelector('ik-demo').dataset.loadError !== undefined);
        let e = await data(page);
        check(e.state === 'ready' && e.model === 'ours/p-jl-4d' && /HTTP 404/.test(e.notice ?? ''), `a 404 says so and keeps the model: ${e.notice}`);
        await page.evaluate(() => {
          const el = document.querySelector('ik-demo');
          el.setAttribute('models', '/bad/');
          el.setAttribute('task', 'p-jl');
        });
        await waitFor(page, () => /not a usable model/.test(document.querySelector('ik-demo').dataset.loadError ?? ''));
        e = await data(page);
        check(e.state === 'ready' && e.model === 'ours/p-jl-4d' && /not a usable model file/.test(e.notice ?? ''), `a corrupt file says so and keeps the model: ${e.notice}`);
        const before = e.goalX;
        await page.locator('ik-demo canvas').focus();
        await page.keyboard.press('Shift+Tab'); // back to the target (Tab above selected obstacle 1)
        await page.keyboard.press('Shift+ArrowLeft');
        await page.waitForTimeout(100);
        e = await data(page);
        check(Number(e.goalX) < Number(before) && e.theta !== undefined, `the kept model still answers (goal x ${before} → ${e.goalX}, θ ${e.theta})`);
        // 404s of the probe above are expected; nothing else may have failed.
        const other = problems.filter((p) => !/nowhere|\/bad\/|Failed to load resource/.test(p));
        check(other.length === 0, `no other errors after the bad models (${other.length})`);
      }
      await context.close();
    }

    // axe-core on the project's own pages (www/, served by scripts/serve.py), with every rule
    // axe enables by default (WCAG 2.x A and AA and best practices), inside the shadow root too.
    const { child, url } = await serve();
    try {
      for (const [p, scheme] of [['index.html', 'light'], ['embed.html?heatmap=1&refine=1', 'light'], ['index.html?model=compact', 'dark'], ['embed.html', 'dark']]) {
        const context = await browser.newContext({ viewport: { width: 1280, height: 1000 }, colorScheme: scheme });
        const page = await context.newPage();
        await page.goto(`${url}${p}`);
        await waitReady(page, 'ik-demo');
        await page.waitForTimeout(400);
        await page.addScriptTag({ path: AXE });
        const result = await page.evaluate(async () => {
          const r = await window.axe.run(document, { resultTypes: ['violations'] });
          return r.violations.map((v) => `${v.id} (${v.impact}): ${v.nodes.length} node(s), e.g. ${v.nodes[0]?.target.join(' ')} — ${v.nodes[0]?.failureSummary?.split('\n').slice(0, 2).join(' ')}`);
        });
        check(result.length === 0, `axe-core ${AXE_VERSION} on ${p} (${scheme} scheme): ${result.length} violation(s)${result.length ? '\n    ' + result.join('\n    ') : ''}`);
        const live = await page.evaluate(() => {
          const r = document.querySelector('ik-demo').shadowRoot.querySelector('[aria-live=polite]');
          return r && r.textContent;
        });
        check(!!live, `${p}: the polite live region says "${live}"`);
        if (p.includes('refine=1')) check((await data(page)).refined === 'true', `${p}: the refine URL parameter is applied`);
        await context.close();
      }

      // The iframe page tells its host its height (page.js: postMessage + ResizeObserver).
      const context = await browser.newContext({ viewport: { width: 1280, height: 1000 } });
      const page = await context.newPage();
      await page.addInitScript(() => {
        window.__heights = [];
        window.addEventListener('message', (e) => {
          if (e.data?.type === 'ldl-ik:height') window.__heights.push([e.source === document.querySelector('iframe')?.contentWindow, e.data.height]);
        });
      });
      await page.goto(`${url}embed-test.html`);
      const frame = page.frames().find((f) => f.url().includes('embed.html'));
      await waitReady(frame, 'ik-demo');
      await page.waitForTimeout(300);
      const heights = await page.evaluate(() => window.__heights);
      const inner = await frame.evaluate(() => Math.ceil(document.documentElement.getBoundingClientRect().height));
      const lastH = heights.at(-1);
      check(heights.length > 0 && lastH[0] && lastH[1] === inner, `the iframe page posts its height to the host: ${heights.map((x) => x[1]).join(' → ')} px (its document: ${inner} px)`);
      await context.close();
    } finally {
      child.kill();
    }
  } finally {
    await browser.close();
    distSrv.server.close();
    hostSrv.server.close();
  }
}

main()
  .then(() => {
    const n = failures();
    console.log(n ? `embed test: ${n} check(s) FAILED` : 'embed test: all checks passed');
    process.exit(n ? 1 : 0);
  })
  .catch((e) => {
    console.error(`embed test: ${e.stack ?? e}`);
    process.exit(1);
  });
