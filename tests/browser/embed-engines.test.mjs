// dist/ embedded from another origin and from the same origin under the strict CSP (hosts.mjs),
// in every engine through WebDriver: Chromium, Firefox ESR and WebKitGTK (Safari's engine). In
// each: <ik-demo heatmap> becomes ready and draws its heat map, the host page's own
// securitypolicyviolation listener saw nothing, and arrow keys on the canvas move the target
// without reaching the host's document listener.
//
//   bash scripts/dist.sh && node tests/browser/embed-engines.test.mjs [chromium firefox webkit]
import { startHosts } from './hosts.mjs';
import { ENGINES, KEYS, Session, settled, waitFor } from './webdriver.mjs';

let failures = 0;
const check = (engine, ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} [${engine}] ${what}`);
  if (!ok) failures += 1;
};

const STATE = `const e = document.querySelector('ik-demo'); const d = e.dataset;
  return { state: d.state, heat: Number(d.heatmapCount ?? 0), mode: d.heatMode, goalX: Number(d.goalX),
           violations: window.__violations, hostKeys: window.__hostKeys ?? 0, model: d.model, busy: d.swing !== undefined };`;

async function runEngine(name, hosts) {
  const s = await Session.start(ENGINES[name]);
  console.log(`-- ${name}: ${s.capabilities.browserName} ${s.capabilities.browserVersion}`);
  try {
    await s.call('POST', '/window/rect', { width: 1100, height: 900 }).catch(() => {});
    await s.navigate(`${hosts.H}/control.html`);
    const control = await waitFor(s, 'return window.__violations?.length > 0 && window.__violations;', 10000, 'the control page\'s violation');
    check(name, control.value.length > 0, `the host's listener reports what the CSP blocks (control page: ${control.value[0]})`);
    for (const [where, url, mode] of [['another origin', `${hosts.H}/cross.html`, 'main'], ['the same origin', `${hosts.D}/same.html`, 'worker']]) {
      await s.navigate(url);
      const ready = await waitFor(s, `const e = document.querySelector('ik-demo');
        return e && (e.dataset.state === 'ready' || e.dataset.state === 'error') && e.dataset.state;`, 60000, 'data-state');
      check(name, ready.value === 'ready', `host on ${where}: element ${ready.value}`);
      if (ready.value !== 'ready') {
        console.log(`   status: ${await s.run("return document.querySelector('ik-demo').shadowRoot.querySelector('.status').textContent")}`);
        continue;
      }
      const heat = await waitFor(s, `return Number(document.querySelector('ik-demo').dataset.heatmapCount ?? 0) >= 1;`, 30000, 'the heat map');
      check(name, heat.value, `host on ${where}: heat map drawn after ${heat.ms} ms`);
      await s.run(`window.__hostKeys = 0; document.addEventListener('keydown', () => (window.__hostKeys += 1));`);
      const before = await settled(s, STATE);
      const canvas = await s.shadowElement('ik-demo', 'canvas');
      await s.sendKeys(canvas, KEYS.ArrowLeft.repeat(3)); // returns once the keys reached the canvas and a frame was drawn
      const after = await settled(s, STATE);
      check(name, before.mode === mode, `host on ${where}: heat map computed ${before.mode === 'worker' ? 'in a worker' : 'on the main thread'} (expected ${mode})`);
      check(name, Math.abs(before.goalX - after.goalX - 0.06) < 1e-4 && after.hostKeys === 0,
        `host on ${where}: 3 arrow keys move the target ${(before.goalX - after.goalX).toFixed(4)} m; the host saw ${after.hostKeys} of them`);
      check(name, Array.isArray(after.violations) && after.violations.length === 0,
        `host on ${where}: ${after.violations?.length} CSP violation report(s)${after.violations?.length ? ': ' + after.violations.slice(0, 3).join('; ') : ''}`);
    }
  } finally {
    await s.close();
  }
}

async function main() {
  const wanted = process.argv.slice(2).length ? process.argv.slice(2) : Object.keys(ENGINES);
  const hosts = await startHosts();
  console.log(`dist origin ${hosts.D}, host origin ${hosts.H}; CSP: ${hosts.policy}`);
  try {
    for (const name of wanted) {
      if (!ENGINES[name]) throw new Error(`unknown engine ${name}; known: ${Object.keys(ENGINES).join(', ')}`);
      try {
        await runEngine(name, hosts);
      } catch (e) {
        check(name, false, `the run failed: ${e.message}`);
      }
    }
  } finally {
    hosts.close();
  }
  console.log(failures === 0 ? 'embed engines: every check passed' : `embed engines: ${failures} check(s) FAILED`);
  process.exit(failures === 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
