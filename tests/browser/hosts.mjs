// The servers of the embedding tests (embed.test.mjs in Chromium through Playwright,
// embed-engines.test.mjs in Firefox and WebKit through WebDriver): dist/ on one loopback origin
// with CORS headers, as a CDN serves it, and host pages on another origin and on that same one,
// each sent with the strict CSP
//   default-src 'self'; script-src 'self' <dist origin> 'wasm-unsafe-eval'; style-src 'self'
// Every host page loads /host-watch.js first (a file: the CSP allows no inline script), which
// records each securitypolicyviolation event in window.__violations, so any client can read them.
import { existsSync, readFileSync, statSync } from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const DIST = path.join(ROOT, 'dist');
const TYPES = { '.svg': 'image/svg+xml', '.woff2': 'font/woff2', '.woff': 'font/woff', '.ttf': 'font/ttf', '.png': 'image/png', '.js': 'text/javascript', '.json': 'application/json', '.html': 'text/html', '.css': 'text/css', '.wasm': 'application/wasm', '.safetensors': 'application/octet-stream', '.md': 'text/markdown' };
const HOST_CSS = 'body { font: 16px system-ui; margin: 0 auto; max-width: 900px; }\nik-demo { display: block; }\nik-demo:not(:defined) { aspect-ratio: 1 / 1; }\n';
const HOST_WATCH = `window.__violations = [];
document.addEventListener('securitypolicyviolation', (e) => window.__violations.push(e.violatedDirective + ' ' + e.blockedURI + ' ' + e.sourceFile + ':' + e.lineNumber));
`;

// A host script that knows the element only through its API: it listens for the events (before
// the element upgrades: the module loads after this classic script) and keeps their details.
const HOST_API = `window.__events = { ready: [], solve: [], error: [] };
const el = document.querySelector('ik-demo');
el.addEventListener('ik-ready', (e) => window.__events.ready.push(e.detail));
el.addEventListener('ik-solve', (e) => window.__events.solve.push(e.detail));
el.addEventListener('ik-error', (e) => window.__events.error.push(e.detail));
`;

export const csp = (distOrigin) => `default-src 'self'; script-src 'self' ${distOrigin} 'wasm-unsafe-eval'; style-src 'self'`;
const hostPage = (src, body) => `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>host page</title>
<script src="/host-watch.js"></script>
<link rel="stylesheet" href="/host.css">
<script type="module" src="${src}"></script></head>
<body><main><h1>A host page</h1>${body}<p id="after">text after the element</p></main></body></html>`;

/** A static server: `files(pathname)` → `{ body, type }` or null; `headers(pathname)` for every response. */
function start(files, headers) {
  const server = http.createServer((req, res) => {
    const { pathname } = new URL(req.url, 'http://x');
    const p = decodeURIComponent(pathname);
    if (p === '/favicon.ico') {
      res.writeHead(204, headers(p));
      res.end();
      return;
    }
    const f = files(p);
    if (!f) {
      res.writeHead(404, { 'content-type': 'text/plain', ...headers(p) });
      res.end('not found');
      return;
    }
    res.writeHead(200, { 'content-type': f.type, 'cache-control': 'no-store', ...headers(p) });
    res.end(f.body);
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve({ server, origin: `http://127.0.0.1:${server.address().port}` })));
}

/** The file under `dir` at URL path `p` (a folder gives its index.html), or null. */
function fromDir(dir, p) {
  let file = path.join(dir, p);
  if (existsSync(file) && statSync(file).isDirectory()) file = path.join(file, 'index.html');
  if (!file.startsWith(dir + path.sep) || !existsSync(file) || !statSync(file).isFile()) return null;
  return { body: readFileSync(file), type: TYPES[path.extname(file)] ?? 'application/octet-stream' };
}
const fromDist = (p) => fromDir(DIST, p);

/** Serves the folder `dir` on a loopback port: `{ origin, close }`. */
export async function serveDir(dir) {
  const { server, origin } = await start((p) => fromDir(path.resolve(dir), p), () => ({}));
  return { origin, close: () => server.close() };
}

/**
 * Starts both servers. Host pages: `${H}/cross.html` (the element from the dist origin) and
 * `${D}/same.html` (from its own origin), each `<ik-demo heatmap task="p-jl-4d">`; `${H}/api.html`
 * (`<ik-demo task="p-jl">` and a host script that records its events); `${D}/bad/`
 * holds a corrupt model; `${H}/control.html` has an inline style the CSP must block and report.
 * `{ D, H, policy, close }`.
 */
export async function startHosts() {
  if (!existsSync(path.join(DIST, 'ik-demo.js'))) throw new Error('dist/ is not built: run bash scripts/dist.sh');
  let pages = {};
  const common = (p) =>
    p === '/host.css' ? { body: HOST_CSS, type: 'text/css' } : p === '/host-watch.js' ? { body: HOST_WATCH, type: 'text/javascript' } : p === '/host-api.js' ? { body: HOST_API, type: 'text/javascript' } : pages[p] ? { body: pages[p], type: 'text/html' } : null;
  let policy = '';
  const headers = (cors) => (p) => ({ ...(cors ? { 'access-control-allow-origin': '*' } : {}), ...(p.endsWith('.html') ? { 'content-security-policy': policy } : {}) });
  const dist = await start(
    (p) => common(p) ?? (p === '/bad/ours/p-jl.safetensors' ? { body: Buffer.from('<html>not a model</html>'), type: 'application/octet-stream' } : fromDist(p)),
    headers(true),
  );
  const host = await start(common, headers(false));
  const D = dist.origin;
  policy = csp(D);
  pages = {
    '/cross.html': hostPage(`${D}/ik-demo.js`, '<ik-demo heatmap task="p-jl-4d"></ik-demo>'),
    '/same.html': hostPage('/ik-demo.js', '<ik-demo heatmap task="p-jl-4d"></ik-demo>'),
    // A host that drives the element through its properties and events only (embed.test.mjs).
    '/api.html': hostPage(`${D}/ik-demo.js`, '<ik-demo task="p-jl"></ik-demo><script src="/host-api.js"></script>'),
    // The negative control: an inline style the CSP blocks, so the listener is seen to report.
    '/control.html': hostPage(`${D}/ik/names.js`, '<p style="color: red">an inline style the policy blocks</p>'),
  };
  return {
    D,
    H: host.origin,
    policy,
    close: () => {
      dist.server.close();
      host.server.close();
    },
  };
}
