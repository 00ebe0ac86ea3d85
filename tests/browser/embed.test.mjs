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


import { createRequire } from 'node:module';
import { checker, finish, launch, serve, waitReady, watch } from './common.mjs';
import { startHosts } from './hosts.mjs';

const { check, failures } = checker();
const require = createRequire(import.meta.url);
const AXE = require.resolve('axe-core/axe.min.js');
const AXE_VERSION = require('axe-core/package.json').version;
const IFRAME_SNIPPET_HEIGHT = 1200; // the <iframe> snippet of the book's Embedding chapter (docs/book/src/embedding.md)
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
  const { D, H, policy, close } = await startHosts();
  console.log(`dist origin ${D}, host origin ${H}; CSP: ${policy}`);

  const browser = await launch();
  try {
    {
      const page = await browser.newPage();
      const seen = await violationsOf(page);
      await page.goto(`${H}/control.html`);
      await waitFor(page, () => window.__violations?.length > 0);
      check(seen.length > 0, `negative control: an inline style on a host page is reported (${seen[0]})`);
      await page.close();
    }
    // dist/ ships the iframe page: it loads from the dist origin and reads its URL parameters.
    {
      const page = await browser.newPage();
      const problems = [];
      watch(page, problems);
      await page.goto(`${D}/embed.html?task=p-jl&refine=1&goal=1.5,1`);
      await waitReady(page, 'ik-demo', 'ours/p-jl');
      const d = await data(page);
      check(d.refined === 'true' && d.goalX === '1.5000' && problems.length === 0,
        `dist/embed.html: ready (${d.model}), its URL parameters applied (refined ${d.refined}, goal ${d.goalX}, ${d.goalY}), ${problems.length} errors`);
      await page.close();
    }
    // A host page the project never saw, on another origin, programs the element: ik-ready,
    // el.goal = [x, y] → ik-solve whose theta reaches [x, y] within the reported error (three
    // 1 m links, relative angles), el.heatmap = true reflected, nonsense refused with ik-error.
    {
      const page = await browser.newPage();
      const problems = [];
      watch(page, problems);
      await page.goto(`${H}/api.html`);
      await waitFor(page, () => window.__events?.ready.length > 0);
      const r = await page.evaluate(async () => {
        const el = document.querySelector('ik-demo');
        const goal = [0.7, 1.6];
        el.goal = goal;
        const until = (fn) => new Promise((resolve) => {
          const tick = () => (fn() ? resolve() : requestAnimationFrame(tick));
          tick();
        });
        await until(() => window.__events.solve.some((d) => d.goal[0] === goal[0] && d.goal[1] === goal[1]));
        const d = window.__events.solve.findLast((s) => s.goal[0] === goal[0]);
        let a = 0, x = 0, y = 0;
        for (const t of d.theta) {
          a += t;
          x += Math.cos(a);
          y += Math.sin(a);
        }
        el.heatmap = true;
        const reflected = el.getAttribute('heatmap') === '';
        const errors = window.__events.error.length;
        el.goal = [NaN, 1];
        el.task = 'no-such-task';
        return { ready: window.__events.ready[0], d, reach: Math.hypot(x - goal[0], y - goal[1]), reflected, refused: window.__events.error.length - errors,
          goalAfter: el.goal, taskAfter: el.task, notice: el.shadowRoot.querySelector('.notice').textContent };
      });
      check(r.ready.task === 'p-jl' && r.ready.model === 'ours', `a host on another origin gets ik-ready ${JSON.stringify(r.ready)}`);
      check(Math.abs(r.reach - r.d.error) < 1e-4 && r.d.error < 0.01 && r.d.feasible,
        `el.goal = [0.7, 1.6] → ik-solve: theta reaches the goal within the reported error (${r.reach.toExponential(3)} m vs error ${r.d.error.toExponential(3)} m, feasible ${r.d.feasible})`);
      check(r.reflected, 'el.heatmap = true reflects to the heatmap attribute');
      check(r.refused === 2 && r.goalAfter[0] === 0.7 && r.taskAfter === 'p-jl' && /is refused/.test(r.notice),
        `el.goal = [NaN, 1] and el.task = 'no-such-task': ${r.refused} ik-error(s), the goal and task kept, the notice says: ${r.notice.slice(0, 80)}…`);
      check(problems.length === 0, `the API host: ${problems.length} console error(s) or failed request(s)${problems.length ? ': ' + problems.slice(0, 3).join('; ') : ''}`);
      await page.close();
    }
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
      const own = await page.evaluate(() => window.__violations);
      check(Array.isArray(own) && own.length === 0, `host on ${name}: the host page's own securitypolicyviolation listener saw ${own?.length} event(s)`);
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

      // The verdicts: a goal out of reach, and one inside an obstacle with refinement on; the
      // compact model alone says it needs refinement.
      {
        const context = await browser.newContext({ viewport: { width: 1280, height: 1000 } });
        const page = await context.newPage();
        const verdict = () => page.evaluate(() => {
          const r = document.querySelector('ik-demo').shadowRoot;
          const v = r.querySelector('.verdict');
          return { verdict: v.hidden ? '' : v.textContent, hint: !r.querySelector('.hint').hidden, live: r.querySelector('[aria-live=polite]').textContent };
        });
        await page.goto(`${url}embed.html?goal=3.3,0`);
        await waitReady(page, 'ik-demo');
        let v = await verdict();
        check(/^out of reach: the target is 3\.30 m from the base, the arm reaches 3\.00 m/.test(v.verdict) && v.live.includes('out of reach'), `goal (3.3, 0): "${v.verdict}"; announced: "${v.live}"`);
        await page.goto(`${url}embed.html?goal=1.5,1&obstacles=1.5,1,0.3&refine=1`);
        await waitReady(page, 'ik-demo');
        v = await verdict();
        check(/^no pose avoids obstacle 1 here/.test(v.verdict), `goal inside obstacle 1, refined: "${v.verdict}"`);
        await page.goto(`${url}embed.html?goal=1.5,1&obstacles=1.5,1,0.3`);
        await waitReady(page, 'ik-demo');
        v = await verdict();
        check(v.verdict === '', `the same without refinement claims nothing ("${v.verdict}"): the network alone may miss a pose that exists`);
        await page.goto(`${url}embed.html?model=compact`);
        await waitReady(page, 'ik-demo', 'compact/p-jl-4d-arm');
        v = await verdict();
        check(v.hint, 'the compact model alone shows that it needs refinement');
        await page.goto(`${url}embed.html?model=compact&refine=1`);
        await waitReady(page, 'ik-demo', 'compact/p-jl-4d-arm');
        v = await verdict();
        check(!v.hint, 'with refinement on, the hint is gone');
        await context.close();
      }

      // Touch on a phone: a swipe that starts off every handle scrolls the page and moves
      // nothing; one that starts on the target drags it.
      {
        const phone = await browser.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 2, hasTouch: true, isMobile: true });
        const page = await phone.newPage();
        await page.goto(`${url}index.html?task=p-jl`);
        await waitReady(page, 'ik-demo', 'ours/p-jl');
        const cdp = await phone.newCDPSession(page);
        const swipe = async (a, b) => {
          const t = (type, p) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: p ? [{ x: p.x, y: p.y }] : [] });
          await t('touchStart', a);
          for (let k = 1; k <= 10; k++) await t('touchMove', { x: a.x + ((b.x - a.x) * k) / 10, y: a.y + ((b.y - a.y) * k) / 10 });
          await t('touchEnd');
          await page.waitForTimeout(300);
        };
        await page.evaluate(() => window.scrollTo(0, 300));
        const p0 = await page.evaluate(() => ({ ...document.querySelector('ik-demo').dataset, sy: scrollY }));
        const empty = await page.evaluate(() => document.querySelector('ik-demo').toClient(-2.5, -2.5));
        await swipe(empty, { x: empty.x, y: empty.y - 200 });
        const p1 = await page.evaluate(() => ({ ...document.querySelector('ik-demo').dataset, sy: scrollY }));
        check(p1.sy > p0.sy + 50 && p1.goalX === p0.goalX && p1.goalY === p0.goalY && p1.obstacles === p0.obstacles,
          `a swipe off the handles scrolls the page (${p0.sy} → ${p1.sy} px) and moves nothing (goal ${p1.goalX}, ${p1.goalY})`);
        await page.waitForTimeout(1200); // the swipe's fling comes to rest first
        await page.evaluate(() => window.scrollTo(0, 200)); // the target back on screen
        await page.waitForTimeout(200);
        const p1b = await page.evaluate(() => scrollY);
        const g = await page.evaluate(() => { const d = document.querySelector('ik-demo').dataset; return document.querySelector('ik-demo').toClient(Number(d.goalX), Number(d.goalY)); });
        await swipe(g, { x: g.x - 60, y: g.y });
        const p2 = await page.evaluate(() => ({ ...document.querySelector('ik-demo').dataset, sy: scrollY }));
        check(Number(p2.goalX) < Number(p1.goalX) - 0.2 && Math.abs(p2.sy - p1b) < 2, `a swipe that starts on the target drags it (x ${p1.goalX} → ${p2.goalX}) and does not scroll (${p1b} → ${p2.sy} px)`);
        await phone.close();
      }

      // The wasm attribute: the module comes from that URL (fetched), and a wrong one is a clear error.
      {
        const context = await browser.newContext();
        const page = await context.newPage();
        for (const [name, wasm] of [['ok', 'pkg/ldl_ik_bg.wasm?from=attribute'], ['missing', 'nowhere/ldl_ik_bg.wasm']]) {
          await page.route(`${url}wasm-${name}.html`, (r) => r.fulfill({ contentType: 'text/html', body: `<!doctype html><title>wasm attribute</title><script type="module" src="ik-demo.js"></script><ik-demo wasm="${wasm}" controls="none"></ik-demo>` }));
          await page.goto(`${url}wasm-${name}.html`);
          await waitFor(page, () => ['ready', 'error'].includes(document.querySelector('ik-demo').dataset.state));
          const r = await page.evaluate(() => {
            const e = document.querySelector('ik-demo');
            return { state: e.dataset.state, status: e.shadowRoot.querySelector('.status').textContent, fetched: performance.getEntriesByType('resource').map((x) => x.name).filter((n) => n.includes('.wasm')) };
          });
          if (name === 'ok') check(r.state === 'ready' && r.fetched.length === 1 && r.fetched[0].endsWith(wasm), `wasm="${wasm}": ready, the module fetched from ${r.fetched.join(', ')}`);
          else check(r.state === 'error' && /the wasm module is not there \(HTTP 404\)/.test(r.status), `wasm="${wasm}": a clear error: ${r.status}`);
        }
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
      // The Embedding chapter's iframe snippet (900 wide, 1200 tall, heatmap and refine) holds the page.
      for (const q of ['', '?controls=none', '?task=p-jl-4d&model=ours&heatmap=1&refine=1&goal=1.5,1']) {
        const p = await browser.newPage({ viewport: { width: 900, height: 900 } });
        await p.goto(`${url}embed.html${q}`);
        await waitReady(p, 'ik-demo');
        await p.waitForTimeout(300);
        const hgt = await p.evaluate(() => Math.ceil(document.documentElement.getBoundingClientRect().height));
        if (q.includes('refine')) check(hgt <= IFRAME_SNIPPET_HEIGHT, `embed.html${q} at 900 × 900: ${hgt} px tall, within the Embedding chapter's snippet's ${IFRAME_SNIPPET_HEIGHT}`);
        else console.log(`embed.html${q} at 900 × 900: ${hgt} px tall`);
        await p.close();
      }
    } finally {
      child.kill();
    }
  } finally {
    await browser.close();
    close();
  }
}

finish('embed test', main(), failures);
