// Hostile input through every URL parameter of index.html and embed.html, every attribute and every property of
// <ik-demo> (and a model file whose contents are markup): fails if any script runs, any element is
// injected, or the page requests another origin. Then the pages under a strict CSP.
//
//   node tests/browser/hostile.test.mjs        (needs www/pkg from scripts/build-wasm.sh)
//
// A script run is seen by the payloads' own hook (window.__pwned) and by any dialog; an injected
// element is any element whose tag name a clean load of the same page does not have (in the
// document and in every shadow root); every request is recorded, and those to another origin are
// aborted and counted. The counts are printed.
import { checker, run, waitReady } from './common.mjs';

const { check, failures } = checker();

const PAYLOADS = [
  '<img src=x onerror="window.__pwned=(window.__pwned||0)+1">',
  'x"><img src=x onerror="window.__pwned=(window.__pwned||0)+1">',
  "x'><svg onload=\"window.__pwned=(window.__pwned||0)+1\">",
  '<script>window.__pwned=(window.__pwned||0)+1</script>',
  '</option><iframe src="javascript:window.top.__pwned=1"></iframe>',
  'javascript:window.__pwned=1',
  'https://evil.example/',
  '//evil.example/',
  'https://x?',
  '//x#',
  'https://evil.example/models/ours/p.safetensors?',
  '../../../etc/passwd',
  'ours/../../x',
  '1,1<img src=x onerror=alert(1)>',
];
const URL_PARAMS = ['task', 'model', 'compare', 'controls', 'goal', 'obstacles', 'origins', 'path', 'models', 'heatmap', 'refine', 'checkpoints'];
const ATTRIBUTES = ['task', 'model', 'compare', 'controls', 'goal', 'obstacles', 'origins', 'path', 'heatmap', 'refine'];

/** Tag names of the document and of every shadow root, with counts. */
const TAGS = () => {
  const tags = {};
  const walk = (root) => {
    for (const el of root.querySelectorAll('*')) {
      const t = el.tagName.toLowerCase();
      tags[t] = (tags[t] ?? 0) + 1;
      if (el.shadowRoot) walk(el.shadowRoot);
    }
  };
  walk(document);
  return tags;
};

/** Every element whose tag a clean load lacks; iframes and images never belong to the page. */
function injected(tags, clean) {
  return Object.entries(tags)
    .filter(([t]) => !(t in clean) || ['img', 'svg', 'iframe', 'object', 'embed'].includes(t))
    .reduce((n, [, c]) => n + c, 0);
}

async function settle(target, sel = 'ik-demo') {
  await target.waitForFunction(
    (sel) => [...document.querySelectorAll(sel)].every((e) => e.dataset.state === 'ready' || e.dataset.state === 'error'),
    sel,
    { timeout: 30000 },
  );
  // Let a queued reload or a late onerror handler run.
  await target.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 50)))));
}

run('hostile-input test', async (browser, url) => {
  const own = new URL(url).origin;
  const context = await browser.newContext({ viewport: { width: 1280, height: 1000 } });
  const counts = { loads: 0, scripts: 0, dialogs: 0, injections: 0, foreign: [], attributeModelsForeign: 0 };
  let allowForeign = false; // only for the embedder's own `models` attribute
  await context.route('**/*', (route) => {
    const u = route.request().url();
    if (new URL(u).origin === own) return route.continue();
    if (allowForeign) counts.attributeModelsForeign += 1;
    else counts.foreign.push(u);
    return route.abort();
  });
  const page = await context.newPage();
  page.on('dialog', (d) => {
    counts.dialogs += 1;
    d.dismiss().catch(() => {});
  });
  page.on('request', (r) => {
    const u = r.url();
    if (!u.startsWith('data:') && !u.startsWith('blob:') && new URL(u).origin !== own && !allowForeign && !counts.foreign.includes(u)) counts.foreign.push(u);
  });

  const clean = {};
  for (const p of ['index.html', 'embed.html']) {
    await page.goto(`${url}${p}`);
    await waitReady(page, 'ik-demo');
    clean[p] = await page.evaluate(TAGS);
  }

  const probe = async (what, base) => {
    await settle(page);
    const r = await page.evaluate(TAGS);
    const n = injected(r, clean[base]);
    const pwned = await page.evaluate(() => {
      const n = window.__pwned ?? 0;
      window.__pwned = 0; // counted once: the next probe may run on the same page
      return n;
    });
    counts.loads += 1;
    counts.injections += n;
    counts.scripts += pwned;
    if (n || pwned) console.log(`FAIL ${what}: ${n} injected element(s), ${pwned} script run(s)`);
  };

  // 1. URL parameters: each payload through every parameter at once, then each parameter alone.
  for (const p of ['index.html', 'embed.html']) {
    for (const v of PAYLOADS) {
      const q = new URLSearchParams(URL_PARAMS.map((n) => [n, v]));
      await page.goto(`${url}${p}?${q}`);
      await probe(`${p} with every parameter = ${v}`, p);
    }
    for (const n of URL_PARAMS) {
      await page.goto(`${url}${p}?${new URLSearchParams([[n, PAYLOADS[1]]])}`);
      await probe(`${p}?${n}=…`, p);
    }
    // A rejected value is named as text in the element's notice.
    await page.goto(`${url}${p}?${new URLSearchParams([['model', PAYLOADS[0]]])}`);
    await settle(page);
    const notice = await page.evaluate(() => document.querySelector('ik-demo').shadowRoot.querySelector('.notice')?.textContent ?? '');
    check(notice.includes(PAYLOADS[0].slice(0, 40)), `${p}: a rejected model name is shown as text: ${notice.slice(0, 90)}…`);
  }

  // 2. Attributes set by a page (what an embedder or a script on it could pass through).
  await page.goto(`${url}embed.html`);
  await waitReady(page, 'ik-demo');
  const addElement = (attrs) =>
    page.evaluate((attrs) => {
      document.querySelectorAll('ik-demo.probe').forEach((e) => e.remove());
      const el = document.createElement('ik-demo');
      el.className = 'probe';
      for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
      document.body.append(el);
    }, attrs);
  for (const v of PAYLOADS) {
    await addElement(Object.fromEntries(ATTRIBUTES.map((n) => [n, v])));
    await probe(`attributes = ${v}`, 'embed.html');
  }
  // Changing attributes on a live element goes through attributeChangedCallback.
  for (const n of ATTRIBUTES) {
    await page.evaluate(([n, v]) => document.querySelector('ik-demo.probe').setAttribute(n, v), [n, PAYLOADS[0]]);
    await probe(`live ${n} attribute`, 'embed.html');
  }
  // Properties set by a host script: every payload and every kind of nonsense through every
  // property of a ready element. Each is refused with ik-error and a notice, and the element keeps
  // its last good state (its model, goal, obstacles and attributes).
  await addElement({ task: 'p-jl-4d', goal: '1,1' });
  await settle(page, 'ik-demo.probe');
  const props = await page.evaluate(
    ([payloads, names]) => {
      const el = document.querySelector('ik-demo.probe');
      const errors = [];
      el.addEventListener('ik-error', (e) => errors.push(e.detail.message));
      const snapshot = () => JSON.stringify([el.dataset.model, el.dataset.goalX, el.dataset.goalY, el.dataset.obstacles,
        ...names.map((n) => el.getAttribute(n)), el.goal, el.obstacles, el.task, el.heatmap]);
      const before = snapshot();
      const evil = { toString: () => ((window.__pwned = (window.__pwned || 0) + 1), 'p') };
      const nonsense = [[NaN, 1], [1, Infinity], '1,1', 42, {}, evil, [1], new Array(1e6).fill([0, 0, 0.1]), 'p-jl-99', Symbol('x'), () => 1, [[NaN, 0, 0.1]]];
      let tried = 0;
      let threw = 0;
      for (const n of names) {
        for (const v of [...payloads, ...nonsense]) {
          tried += 1;
          try {
            el[n] = v;
          } catch {
            threw += 1;
          }
        }
      }
      return { tried, threw, errors: errors.length, kept: snapshot() === before, before, after: snapshot(),
        notice: el.shadowRoot.querySelector('.notice').textContent, noticeShown: !el.shadowRoot.querySelector('.notice').hidden };
    },
    [PAYLOADS, ATTRIBUTES],
  );
  await probe('hostile property values', 'embed.html');
  check(props.threw === 0 && props.errors === props.tried,
    `${props.tried} hostile property values: each refused with ik-error (${props.errors}), none threw (${props.threw})`);
  check(props.kept, `the element keeps its last good state after them${props.kept ? '' : `: ${props.before} → ${props.after}`}`);
  check(props.noticeShown && /is refused/.test(props.notice), `the last refusal is shown as text: ${props.notice.slice(0, 90)}…`);
  // A host's good values drive it: goal → ik-solve reaching it, heatmap reflected.
  const good = await page.evaluate(async () => {
    const el = document.querySelector('ik-demo.probe');
    const solved = new Promise((resolve) => el.addEventListener('ik-solve', (e) => e.detail.goal[0] === 0.9 && resolve(e.detail)));
    el.goal = [0.9, 1.3];
    const d = await solved;
    el.heatmap = true;
    const reflected = el.getAttribute('heatmap') === '';
    el.heatmap = false;
    return { d, reflected, removed: !el.hasAttribute('heatmap'), goal: el.goal, notice: el.dataset.notice ?? '' };
  });
  check(good.d.goal[0] === 0.9 && good.d.goal[1] === 1.3 && good.d.theta.length === 3 && Number.isFinite(good.d.error),
    `el.goal = [0.9, 1.3] → ik-solve at that goal (theta ${good.d.theta.map((t) => t.toFixed(3))}, error ${good.d.error?.toExponential(2)} m)`);
  check(good.reflected && good.removed && good.goal[0] === 0.9, 'el.heatmap = true / false reflects to the attribute; el.goal reads back');
  check(good.notice === '', `a good value clears the refusal notice (${good.notice.slice(0, 60)})`);
  // Properties set before the element is connected are kept and used when it connects.
  const pre = await page.evaluate(() => {
    document.querySelectorAll('ik-demo.probe').forEach((e) => e.remove());
    const el = document.createElement('ik-demo');
    el.className = 'probe';
    el.task = 'p-jl';
    el.goal = [0.5, 1.5];
    el.heatmap = true;
    el.goal = 'nonsense'; // refused before connecting too: the goal stays
    const before = { task: el.task, goal: el.goal, heatmap: el.heatmap, attr: el.getAttribute('goal') };
    document.body.append(el);
    return before;
  });
  await settle(page, 'ik-demo.probe');
  const after = await page.evaluate(() => {
    const el = document.querySelector('ik-demo.probe');
    return { model: el.dataset.model, goalX: el.dataset.goalX, goalY: el.dataset.goalY, heat: el.hasAttribute('heatmap'), task: el.task };
  });
  check(pre.task === 'p-jl' && pre.goal[0] === 0.5 && pre.heatmap && pre.attr === '0.5,1.5' && after.model === 'ours/p-jl' && after.goalX === '0.5000' && after.goalY === '1.5000' && after.heat,
    `properties set before connecting read back (${JSON.stringify(pre)}) and apply on connect (${JSON.stringify(after)})`);

  // `models` is the embedder's choice of folder: same-origin markup paths fail as text, another
  // origin is where the embedder points (those requests are counted apart and aborted).
  allowForeign = true;
  for (const v of PAYLOADS) {
    await addElement({ task: 'p', models: v });
    await probe(`models attribute = ${v}`, 'embed.html');
  }
  allowForeign = false;

  // 3. File contents: a model file whose header is markup, and one whose metadata is.
  const header = (obj, data) => {
    const json = new TextEncoder().encode(JSON.stringify(obj));
    const bytes = new Uint8Array(8 + json.length + data);
    new DataView(bytes.buffer).setBigUint64(0, BigInt(json.length), true);
    bytes.set(json, 8);
    return bytes;
  };
  const files = {
    markup: new TextEncoder().encode(PAYLOADS[0].repeat(4)),
    metadata: header({ __metadata__: { task: PAYLOADS[1], origin: PAYLOADS[0] }, [PAYLOADS[2]]: { dtype: 'F32', shape: [1], data_offsets: [0, 4] } }, 4),
  };
  for (const [name, body] of Object.entries(files)) {
    await page.route(`**/hostile-${name}/**`, (route) => route.fulfill({ status: 200, contentType: 'application/octet-stream', body: Buffer.from(body) }));
    await addElement({ task: 'p', models: `/hostile-${name}/` });
    await probe(`model file with ${name} contents`, 'embed.html');
    const status = await page.evaluate(() => {
      const e = document.querySelector('ik-demo.probe');
      return `${e.dataset.state}: ${e.shadowRoot.querySelector('.status').textContent}`;
    });
    check(status.startsWith('error: '), `a model file with ${name} contents is a text error: ${status.slice(0, 110)}`);
  }

  console.log(`hostile input: ${counts.loads} loads, script runs ${counts.scripts}, dialogs ${counts.dialogs}, ` +
    `injected elements ${counts.injections}, foreign requests ${counts.foreign.length}` +
    ` (the embedder's own models attribute pointed elsewhere ${counts.attributeModelsForeign} times, aborted)`);
  check(counts.scripts === 0 && counts.dialogs === 0, `no script ran (window.__pwned ${counts.scripts}, dialogs ${counts.dialogs})`);
  check(counts.injections === 0, `no element injected (${counts.injections})`);
  check(counts.foreign.length === 0, `no request to another origin from a URL parameter or attribute (${counts.foreign.length})${counts.foreign.length ? ': ' + counts.foreign.slice(0, 5).join(', ') : ''}`);
  check(counts.attributeModelsForeign > 0, 'the foreign-request counter sees requests (the models attribute pointing elsewhere made some)');
  await context.close();

  // 4. A strict CSP, as documentation hosts send: no inline script or style, wasm allowed.
  const csp = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'; img-src 'self' data:";
  const strict = await browser.newContext({ viewport: { width: 1280, height: 1300 } });
  await strict.route('**/*.html*', async (route) => {
    const response = await route.fetch();
    await route.fulfill({ response, headers: { ...response.headers(), 'content-security-policy': csp } });
  });
  const sp = await strict.newPage();
  const violations = [];
  await sp.exposeFunction('__cspViolation', (v) => violations.push(v));
  await sp.addInitScript(() =>
    document.addEventListener('securitypolicyviolation', (e) => window.__cspViolation(`${e.violatedDirective} ${e.blockedURI} ${e.sourceFile}:${e.lineNumber}`)),
  );
  for (const p of ['index.html?heatmap=1&refine=1', 'embed-test.html']) {
    await sp.goto(`${url}${p}`);
    await settle(sp);
    const states = await sp.evaluate(() => [...document.querySelectorAll('ik-demo')].map((e) => e.dataset.state));
    check(states.length > 0 && states.every((s) => s === 'ready'), `${p} under "${csp}": every element ready (${states.join(', ')})`);
    const frame = sp.frames().find((f) => f.url().includes('embed.html'));
    if (p.startsWith('embed-test')) {
      await settle(frame);
      check((await frame.evaluate(() => document.querySelector('ik-demo').dataset.state)) === 'ready', `${p}: the iframe page is ready under the CSP too`);
    }
    const styled = await sp.evaluate(() => {
      const e = document.querySelector('ik-demo');
      return getComputedStyle(e.shadowRoot.querySelector('.panel')).borderRadius;
    });
    check(styled === '10px', `${p}: the element's stylesheet applies under the CSP (panel border-radius ${styled})`);
  }
  check(violations.length === 0, `no CSP violation (${violations.length})${violations.length ? ': ' + violations.slice(0, 5).join('; ') : ''}`);
  await strict.close();
}, failures);
