// A minimal W3C WebDriver client over fetch (Node 20), enough to drive the page in any engine
// whose driver speaks the protocol: geckodriver (Firefox), WebKitWebDriver (WebKitGTK) and
// chromedriver. Each driver is started on a free loopback port and stopped with the session.
import { spawn } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { createServer } from 'node:net';

const ELEMENT = 'element-6066-11e4-a52e-4f735466cecf';

function freePort() {
  return new Promise((resolve, reject) => {
    const s = createServer();
    s.unref();
    s.on('error', reject);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const DELIVERY_MS = 10000; // how long input may take to reach the page

/** Starts `command [...args, --port=P]` (with `env` added to ours) and waits until it answers /status. */
async function startDriver(command, args, env) {
  const port = await freePort();
  const child = spawn(command[0], [...command.slice(1), ...args, `--port=${port}`], {
    env: { ...process.env, ...env },
    stdio: ['ignore', 'ignore', 'pipe'],
    detached: true, // its own process group, so xvfb-run and its children stop together
  });
  let stderr = '';
  child.stderr.setEncoding('utf8');
  child.stderr.on('data', (t) => { stderr = (stderr + t).slice(-4000); });
  const base = `http://127.0.0.1:${port}`;
  for (let i = 0; i < 300; i += 1) {
    if (child.exitCode !== null) throw new Error(`${command.join(' ')} exited: ${stderr}`);
    try {
      const r = await fetch(`${base}/status`);
      if (r.ok) return { base, child };
    } catch { /* not listening yet */ }
    await sleep(100);
  }
  child.kill();
  throw new Error(`${command.join(' ')} did not answer on port ${port}: ${stderr}`);
}

export class Session {
  static async start({ command, args = [], env = {}, capabilities = {} }) {
    const { base, child } = await startDriver(command, args, env);
    const s = new Session(base, child);
    try {
      const v = await s.call('POST', '/session', { capabilities: { alwaysMatch: capabilities } }, false);
      s.id = v.sessionId;
      s.capabilities = v.capabilities;
    } catch (e) {
      s.kill();
      throw e;
    }
    return s;
  }

  constructor(base, child) {
    this.base = base;
    this.child = child;
  }

  async call(method, path, body, inSession = true) {
    const url = `${this.base}${inSession ? `/session/${this.id}` : ''}${path}`;
    const r = await fetch(url, {
      method,
      headers: { 'content-type': 'application/json; charset=utf-8' },
      body: body === undefined ? undefined : JSON.stringify(body),
    });
    const json = await r.json().catch(() => ({}));
    if (!r.ok) {
      const v = json.value ?? {};
      const err = new Error(`${method} ${path}: ${v.error ?? r.status}: ${v.message ?? ''}`);
      err.webdriver = v.error;
      throw err;
    }
    return json.value;
  }

  navigate(url) { return this.call('POST', '/url', { url }); }

  /** Runs `body` (a function body; `arguments` are `args`) in the page and returns its value. */
  run(body, ...args) { return this.call('POST', '/execute/sync', { script: body, args }); }

  /** Like `run`, for a body that returns a promise. */
  runAsync(body, ...args) {
    const script = `const done = arguments[arguments.length - 1];
      (async () => { ${body} })(...Array.from(arguments).slice(0, -1))
        .then((v) => done({ ok: v }), (e) => done({ err: String(e && e.stack || e) }));`;
    return this.call('POST', '/execute/async', { script, args }).then((v) => {
      if (v && 'err' in v) throw new Error(`in page: ${v.err}`);
      return v?.ok;
    });
  }

  async element(css) {
    const v = await this.call('POST', '/element', { using: 'css selector', value: css });
    return v[ELEMENT];
  }

  /** The first element matching `css` inside the shadow root of the element matching `host`. */
  async shadowElement(host, css) {
    const h = await this.element(host);
    const root = await this.call('GET', `/element/${h}/shadow`);
    const id = Object.values(root)[0];
    const v = await this.call('POST', `/shadow/${id}/element`, { using: 'css selector', value: css });
    return v[ELEMENT];
  }

  /** Pointer actions of `type` ('mouse' | 'touch'): `steps` are [dx, dy, 'down' | 'up' | 'move'] from the element's centre. */
  async pointer(element, type, steps) {
    const actions = [];
    for (const [x, y, what] of steps) {
      actions.push({ type: 'pointerMove', duration: 16, origin: { [ELEMENT]: element }, x: Math.round(x), y: Math.round(y) });
      if (what === 'down') actions.push({ type: 'pointerDown', button: 0 });
      if (what === 'up') actions.push({ type: 'pointerUp', button: 0 });
    }
    const ups = steps.filter(([, , what]) => what === 'up').length;
    await this.delivered(element, 'pointerup', ups, async () => {
      await this.call('POST', '/actions', {
        actions: [{ type: 'pointer', id: `${type}1`, parameters: { pointerType: type }, actions }],
      });
      await this.call('DELETE', '/actions');
    });
  }

  /** Types `text` into `element` (WebDriver focuses it first); special keys from `KEYS`. */
  sendKeys(element, text) {
    return this.delivered(element, 'keydown', [...text].length,
      () => this.call('POST', `/element/${element}/value`, { text }));
  }

  /**
   * Runs `send` (input aimed at `element`), then waits until `n` events of `type` reached the
   * element and the page drew a frame after them. A driver may answer before its input arrives
   * (WebKitWebDriver on a loaded machine: a check read the page before the first key got there),
   * so without this fence a reading could be of the page before the input. Input that never
   * arrives is an error, not a wait that passes.
   */
  async delivered(element, type, n, send) {
    const count = `const [e, t] = arguments; const k = '__delivered_' + t;
      if (!(k in e)) { e[k] = 0; e.addEventListener(t, () => { e[k] += 1; }, true); }
      return e[k];`;
    const ref = { [ELEMENT]: element };
    const before = await this.run(count, ref, type);
    await send();
    const t0 = Date.now();
    for (;;) {
      const seen = (await this.run(count, ref, type)) - before;
      if (seen >= n) break;
      if (Date.now() - t0 > DELIVERY_MS) throw new Error(`${n} ${type} event(s) sent, ${seen} reached the page in ${DELIVERY_MS} ms`);
      await sleep(50);
    }
    await this.runAsync('await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));');
  }

  async screenshot() { return Buffer.from(await this.call('GET', '/screenshot'), 'base64'); }

  async close() {
    try { await this.call('DELETE', ''); } catch { /* the driver may already be gone */ }
    this.kill();
  }

  kill() {
    try { process.kill(-this.child.pid, 'SIGTERM'); } catch { /* already stopped */ }
  }
}

/**
 * Polls `body` until two reads 100 ms apart agree (the page updates its hooks once a frame) and
 * the read says the page is not `busy` (an arm still swinging to another branch, whose frames
 * can stall for longer than that on a loaded machine).
 */
export async function settled(session, body) {
  let last = JSON.stringify(await session.run(body));
  for (let i = 0; i < 50; i += 1) {
    await sleep(100);
    const now = JSON.stringify(await session.run(body));
    if (now === last && !JSON.parse(now).busy) return JSON.parse(now);
    last = now;
  }
  throw new Error('the page did not settle within 5 s');
}

/** Polls `body` in the page until it returns a truthy value or `ms` pass. */
export async function waitFor(session, body, ms, what) {
  const t0 = Date.now();
  let last;
  while (Date.now() - t0 < ms) {
    last = await session.run(body);
    if (last) return { value: last, ms: Date.now() - t0 };
    await sleep(100);
  }
  throw new Error(`timed out after ${ms} ms waiting for ${what}`);
}

export const KEYS = { ArrowRight: '\uE014', ArrowLeft: '\uE012', ArrowUp: '\uE013', ArrowDown: '\uE015', Tab: '\uE004' };

const CHROME_ARGS = ['--headless=new', '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage',
  '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'];

/** How each engine's WebDriver server is started, and the capabilities of its session. */
export const ENGINES = {
  chromium: {
    command: [process.env.CHROMEDRIVER ?? '/usr/bin/chromedriver'],
    capabilities: { 'goog:chromeOptions': { binary: process.env.CHROMIUM ?? '/usr/bin/chromium', args: CHROME_ARGS } },
  },
  firefox: {
    command: [process.env.GECKODRIVER ?? 'geckodriver'],
    capabilities: { 'moz:firefoxOptions': { binary: process.env.FIREFOX ?? '/usr/bin/firefox-esr', args: ['-headless'] } },
  },
  // With no capabilities WebKitWebDriver starts MiniBrowser in automation mode; it needs a display.
  webkit: { command: ['xvfb-run', '-a', 'WebKitWebDriver'], env: webkitEnv(), capabilities: {} },
};

/**
 * The JavaScriptCore options WebKit runs with here, `{ NAME: value }` from scripts/webkit.env (one
 * `NAME=value` per line, `#` comments): the one list, which scripts/engines.sh reads too and whose
 * comments say why each option is there.
 */
export function webkitEnv(text = readFileSync(new URL('../../scripts/webkit.env', import.meta.url), 'utf8')) {
  const env = {};
  for (const [i, raw] of text.split('\n').entries()) {
    const line = raw.trim();
    if (line === '' || line.startsWith('#')) continue;
    const m = /^(JSC_[A-Za-z0-9_]+)=(\S+)$/.exec(line);
    if (!m) throw new Error(`scripts/webkit.env line ${i + 1}: not JSC_name=value: ${line}`);
    env[m[1]] = m[2];
  }
  return env;
}
