// What the browser tests share: the static server (scripts/serve.py on a free port), Debian's
// Chromium through playwright-core, and a watcher that collects console errors and failed requests.
import { spawn } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const OUT = path.join(ROOT, 'target', 'browser');
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const ARGS = [
  '--headless=new', '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage',
  '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run',
];

/** A check that prints its result; `failures()` counts the failed ones. */
export function checker() {
  let failed = 0;
  const check = (ok, what) => {
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
    if (!ok) failed += 1;
    return ok;
  };
  return { check, failures: () => failed };
}

/** Serves www/ with scripts/serve.py on a free port: `{ child, url }`. */
export function serve(extra = []) {
  return new Promise((resolve, reject) => {
    const child = spawn('python3', [path.join(ROOT, 'scripts/serve.py'), '--port', '0', ...extra], {
      stdio: ['ignore', 'pipe', 'inherit'],
    });
    child.on('error', reject);
    child.stdout.setEncoding('utf8');
    child.stdout.on('data', (text) => {
      const m = text.match(/serving (http:\/\/\S+)/);
      if (m) resolve({ child, url: m[1] });
    });
    child.on('exit', (code) => reject(new Error(`scripts/serve.py exited with ${code}`)));
  });
}

export const launch = () => chromium.launch({ executablePath: CHROMIUM, args: ARGS });

/** Runs `body(browser, url)` with a server and a browser, and exits 1 on failed checks or a throw. */
export function run(name, body, failures) {
  finish(name, (async () => {
    const { child, url } = await serve(process.env.IK_MODELS_DIR ? ['--models', process.env.IK_MODELS_DIR] : []);
    const browser = await launch();
    try {
      await body(browser, url);
    } finally {
      await browser.close();
      child.kill();
    }
  })(), failures);
}

/** Prints the verdict once `work` settles and exits: 1 on failed checks or a throw, else 0. */
export function finish(name, work, failures) {
  work
    .then(() => {
      const n = failures();
      console.log(n ? `${name}: ${n} check(s) FAILED` : `${name}: all checks passed`);
      process.exit(n ? 1 : 0);
    })
    .catch((e) => {
      console.error(`${name}: ${e.stack ?? e}`);
      process.exit(1);
    });
}

/** Collects console errors, page errors, failed requests and HTTP errors of a page into `problems`. */
export function watch(page, problems) {
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console error: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on('response', (r) => {
    if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`);
  });
}

/** Waits until the element `sel` is ready (with `model` loaded, if given); its error state throws. */
export async function waitReady(target, sel, model) {
  await target.waitForFunction(
    ([sel, model]) => {
      const e = document.querySelector(sel);
      if (e?.dataset.state === 'error') throw new Error(e.shadowRoot.querySelector('.status').textContent);
      return e?.dataset.state === 'ready' && (!model || e.dataset.model === model) && e.dataset.eeX !== undefined;
    },
    [sel, model],
    { timeout: 30000 },
  );
}
