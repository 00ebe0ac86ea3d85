// The page's path mode in Chromium (Playwright): each path shape is chosen, solved in one
// solvePath call, played, plotted and scrubbed; a path is drawn with the mouse and with a
// finger; the hypotheses toggle draws every head; on p-jl-4d with refine the circle path has no
// jump > 0.5 rad (printed); the element's other hooks keep working; axe-core finds no violation
// in path mode (light and dark). Screenshot: target/browser/path-card.png (the README's
// docs/path.png). The `path` URL parameter chooses a shape.
//
//   node tests/browser/path.test.mjs        (needs www/pkg from scripts/build-wasm.sh)
import { createRequire } from 'node:module';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { OUT, ROOT, checker, run, waitReady, watch } from './common.mjs';

const { check, failures } = checker();
const require = createRequire(import.meta.url);
const AXE = require.resolve('axe-core/axe.min.js');
const EL = 'ik-demo';
const N = 121; // www/ik/path.js WAYPOINTS

const data = (target) => target.evaluate((sel) => ({ ...document.querySelector(sel).dataset }), EL);
const client = (page, x, y) => page.evaluate(([sel, x, y]) => document.querySelector(sel).toClient(x, y), [EL, x, y]);
const frames = (page, n = 2) =>
  page.evaluate((n) => new Promise((r) => { const f = (k) => (k ? requestAnimationFrame(() => f(k - 1)) : r()); f(n); }), n);
const ui = (page, sel) => page.locator(`${EL} ${sel}`);

/** The plot canvas's count of non-blank pixels (it has been drawn when this is large). */
const plotInk = (page) =>
  page.evaluate((sel) => {
    const c = document.querySelector(sel).shadowRoot.querySelector('canvas.plot');
    const px = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let ink = 0;
    for (let k = 3; k < px.length; k += 4) ink += px[k] > 0 ? 1 : 0;
    return { ink, width: c.width, height: c.height, hidden: c.parentElement.hidden };
  }, EL);

async function setRefine(page, on) {
  const box = ui(page, 'input[name=refine]');
  if (on) await box.check();
  else await box.uncheck();
  await page.waitForFunction((on) => document.querySelector('ik-demo').dataset.refined === String(on) || document.querySelector('ik-demo').dataset.path !== 'none', on);
  await frames(page);
}

/** Chooses a path shape; waits for its solve. Returns the hooks then. */
async function choose(page, shape) {
  const before = Number((await data(page)).pathSolves ?? 0);
  await ui(page, 'select[name=path]').selectOption(shape);
  if (shape === 'drawn') {
    await frames(page);
    return data(page);
  }
  await page.waitForFunction(([sel, n]) => Number(document.querySelector(sel).dataset.pathSolves ?? 0) > n && document.querySelector(sel).dataset.pathPlotted, [EL, before], { timeout: 10000 });
  await frames(page);
  return data(page);
}

async function pathMode(browser, url) {
  mkdirSync(OUT, { recursive: true });
  const problems = [];
  const context = await browser.newContext({ viewport: { width: 1280, height: 1000 } });
  const page = await context.newPage();
  watch(page, problems);
  await page.goto(`${url}index.html?task=p-jl-4d`);
  await waitReady(page, EL, 'ours/p-jl-4d');
  const heat0 = await data(page);

  // 1. Each built-in shape: one solvePath call, the plot drawn, play moves along it, scrub.
  for (const shape of ['circle', 'eight', 'line']) {
    const solves0 = Number((await data(page)).pathSolves ?? 0);
    const d = await choose(page, shape);
    await page.waitForTimeout(200);
    const d2 = await data(page);
    check(d.pathWaypoints === String(N) && Number(d2.pathSolves) === solves0 + 1,
      `${shape}: ${d.pathWaypoints} waypoints solved in one solvePath call (calls ${solves0} → ${d2.pathSolves}, none per frame), ${d.pathMs} ms`);
    const ink = await plotInk(page);
    check(!ink.hidden && ink.ink > 0.05 * ink.width * ink.height, `${shape}: the joint-angle plot is drawn (${ink.ink} of ${ink.width}×${ink.height} px inked)`);
    await ui(page, 'button[name=play]').click();
    await page.waitForTimeout(700);
    const playing = await data(page);
    await ui(page, 'button[name=play]').click();
    const paused = await data(page);
    await page.waitForTimeout(300);
    const still = await data(page);
    check(playing.pathPlaying === 'true' && Number(playing.pathAt) > 0 && paused.pathPlaying === 'false' && still.pathAt === paused.pathAt,
      `${shape}: Play moves the arm along the path (waypoint ${playing.pathAt}), Pause stops it (${paused.pathAt} → ${still.pathAt})`);
    // Scrub with the keyboard on the slider: Home, then 10 × ArrowRight.
    const slider = ui(page, 'input[name=path-at]');
    await slider.focus();
    await page.keyboard.press('Home');
    for (let k = 0; k < 10; k++) await page.keyboard.press('ArrowRight');
    await frames(page);
    const s = await data(page);
    const label = await slider.getAttribute('aria-valuetext');
    check(s.pathAt === '10' && label === `waypoint 11 of ${N}`, `${shape}: the slider scrubs by keyboard to waypoint ${s.pathAt} ("${label}")`);
    // A press on the plot seeks there: its middle is the middle waypoint.
    const plot = await ui(page, 'canvas.plot').boundingBox();
    await page.mouse.click(plot.x + 34 + (plot.width - 42) / 2, plot.y + plot.height / 2);
    await frames(page);
    const clicked = await data(page);
    check(clicked.pathAt === String((N - 1) / 2), `${shape}: a click in the plot's middle seeks to waypoint ${clicked.pathAt}`);
    check(s.goalX !== d.goalX || s.goalY !== d.goalY, `${shape}: the target moved along the path (${d.goalX}, ${d.goalY}) → (${s.goalX}, ${s.goalY})`);
    check(s.theta !== undefined && s.error !== undefined && s.state === 'ready', `${shape}: the element's hooks keep working (data-state ${s.state}, data-error ${s.error})`);
  }

  // 2. The circle on p-jl-4d, refined, obstacles moving: no jump along it (printed), drawn
  // obstacles are the waypoint's, the arm at each scrubbed waypoint reaches its goal.
  await setRefine(page, true);
  let c = await choose(page, 'circle');
  if (c.pathWaypoints === undefined || c.refined !== 'true') {
    await page.waitForFunction((sel) => document.querySelector(sel).dataset.refined === 'true', EL);
    c = await data(page);
  }
  console.log(`path: circle (1.6 m across, ${c.pathWaypoints} waypoints) on p-jl-4d, refine on, obstacles moving: ${c.pathJumps} jumps > 0.5 rad (${c.pathUnavoidable} unavoidable), largest step ${c.pathLargest} rad, ${c.pathViolated} waypoints violated, one solvePath call of ${c.pathMs} ms`);
  check(c.pathJumps === '0', `circle on p-jl-4d with refine: ${c.pathJumps} jumps > 0.5 rad`);
  const moved = await page.evaluate(async (sel) => {
    const e = document.querySelector(sel);
    const slider = e.shadowRoot.querySelector('input[name=path-at]');
    const seen = [];
    for (const t of [0, 30, 60]) {
      slider.value = String(t);
      slider.dispatchEvent(new Event('input'));
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      seen.push({ at: e.dataset.pathAt, obstacles: e.dataset.obstacles, error: Number(e.dataset.error), goal: [Number(e.dataset.goalX), Number(e.dataset.goalY)] });
    }
    return seen;
  }, EL);
  check(moved[0].obstacles !== moved[1].obstacles && moved[0].at === '0' && moved[1].at === '30',
    `moving obstacles: drawn where they are at each waypoint (waypoint 0: ${moved[0].obstacles}; waypoint 30: ${moved[1].obstacles})`);
  check(moved.every((m) => m.error < 0.001), `refined, the arm reaches each scrubbed waypoint within 1 mm (${moved.map((m) => (m.error * 1000).toFixed(3)).join(', ')} mm)`);
  const onCircle = moved.every((m) => Math.abs(Math.hypot(m.goal[0] - 1.5, m.goal[1] - 1.0) - 0.8) < 1e-3);
  check(onCircle, 'the target is on the circle at each waypoint');
  // Without moving obstacles the path is solved again, in one call, and they stay put.
  const solves1 = Number((await data(page)).pathSolves);
  await ui(page, 'input[name=path-obstacles]').uncheck();
  await frames(page, 3);
  const fixed = await data(page);
  console.log(`path: circle on p-jl-4d, refine on, obstacles still: ${fixed.pathJumps} jumps > 0.5 rad, largest step ${fixed.pathLargest} rad, ${fixed.pathViolated} waypoints violated`);
  check(Number(fixed.pathSolves) === solves1 + 1 && fixed.obstacles === heat0.obstacles,
    `obstacles still: solved again in one call (${solves1} → ${fixed.pathSolves}), obstacles where placed (${fixed.obstacles})`);
  await ui(page, 'input[name=path-obstacles]').check();
  await frames(page, 3);

  // 3. Every hypothesis drawn faintly.
  await ui(page, 'input[name=hypotheses]').check();
  await frames(page);
  const hyp = await data(page);
  check(hyp.hypotheses === hyp.heads, `the hypotheses toggle draws every head (${hyp.hypotheses} of ${hyp.heads})`);

  // 4. The screenshot for the README, mid-path with the hypotheses shown.
  {
    await page.evaluate((sel) => {
      const s = document.querySelector(sel).shadowRoot.querySelector('input[name=path-at]');
      s.value = '40';
      s.dispatchEvent(new Event('input'));
    }, EL);
    await frames(page, 4);
    const box = await page.locator('.card').first().boundingBox();
    await page.screenshot({ path: path.join(OUT, 'path-card.png'), fullPage: true, clip: box });
    console.log(`screenshot: ${path.relative(ROOT, path.join(OUT, 'path-card.png'))} (the README's docs/path.png)`);
  }

  // 4b. The same circle on the whole-arm task (no link through an obstacle), refined: printed.
  {
    const solves = Number((await data(page)).pathSolves);
    await ui(page, 'select[name=task]').selectOption('p-jl-4d-arm');
    await page.waitForFunction(([sel, n]) => {
      const d = document.querySelector(sel).dataset;
      return d.model === 'ours/p-jl-4d-arm' && Number(d.pathSolves) > n && d.pathPlotted;
    }, [EL, solves], { timeout: 30000 });
    await frames(page);
    const a = await data(page);
    console.log(`path: circle on p-jl-4d-arm (whole arm), refine on, obstacles moving: ${a.pathJumps} jumps > 0.5 rad (${a.pathUnavoidable} unavoidable), largest step ${a.pathLargest} rad, ${a.pathViolated} waypoints violated, ${a.pathMs} ms`);
    check(a.path === 'circle' && a.pathWaypoints === String(N), `p-jl-4d-arm: the path stays chosen across a task change and is solved again (${a.pathWaypoints} waypoints)`);
  }

  // 5. A path drawn with the mouse: resampled to N waypoints, solved, plotted.
  {
    await choose(page, 'drawn');
    const before = await data(page);
    check(before.pathWaypoints === undefined && before.state === 'ready', `drawn: nothing to solve until drawn (data-path-waypoints ${before.pathWaypoints})`);
    const pts = Array.from({ length: 25 }, (_, k) => [-1.5 + (3 * k) / 24, 1.2 + 0.6 * Math.sin((Math.PI * k) / 24)]);
    const p0 = await client(page, ...pts[0]);
    await page.mouse.move(p0.x, p0.y);
    await page.mouse.down();
    for (const p of pts.slice(1)) {
      const q = await client(page, ...p);
      await page.mouse.move(q.x, q.y, { steps: 3 });
    }
    await page.mouse.up();
    await page.waitForFunction((sel) => document.querySelector(sel).dataset.pathWaypoints, EL, { timeout: 10000 });
    await frames(page);
    const d = await data(page);
    const ink = await plotInk(page);
    check(d.pathWaypoints === String(N) && ink.ink > 0, `drawn with the mouse: ${d.pathWaypoints} waypoints, ${d.pathJumps} jumps > 0.5 rad, plot drawn`);
    check(Math.hypot(Number(d.goalX) + 1.5, Number(d.goalY) - 1.2) < 0.02, `drawn: the path starts where the stroke did (${d.goalX}, ${d.goalY})`);
  }
  check(problems.length === 0, `no console errors or failed requests${problems.length ? ':\n  ' + problems.join('\n  ') : ''}`);
  await context.close();

  // 6. A path drawn with a finger, on a phone-sized page: the stroke is the canvas's, not a scroll.
  {
    const phone = await browser.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 3, hasTouch: true, isMobile: true });
    const tp = await phone.newPage();
    watch(tp, problems);
    await tp.goto(`${url}index.html?task=p-jl`);
    await waitReady(tp, EL, 'ours/p-jl');
    await ui(tp, 'select[name=path]').selectOption('drawn');
    // Touch targets: every control (a checkbox by its label row) at least 44 px tall.
    const small = await tp.evaluate((sel) => [...document.querySelector(sel).shadowRoot.querySelectorAll('select, button, input[type=range], label.check, summary')]
      .filter((e) => e.getClientRects().length && e.getBoundingClientRect().height < 44)
      .map((e) => `${e.tagName.toLowerCase()}${e.name ? `[name=${e.name}]` : ''} ${e.getBoundingClientRect().height.toFixed(1)} px`), EL);
    const all = await tp.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelectorAll('select, button, input[type=range], label.check, summary').length, EL);
    check(small.length === 0, `phone: all ${all} controls (selects, buttons, sliders, checkbox rows, the folds' toggles) are at least 44 px tall${small.length ? ': ' + small.join(', ') : ''}`);
    await ui(tp, 'canvas').first().scrollIntoViewIfNeeded();
    const y0 = await tp.evaluate(() => scrollY);
    const a = await client(tp, -1.5, 1.0);
    const b = await client(tp, 1.5, 1.0);
    const cdp = await phone.newCDPSession(tp);
    const touch = (type, p) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: p ? [{ x: p.x, y: p.y }] : [] });
    await touch('touchStart', a);
    for (let k = 1; k <= 16; k++) await touch('touchMove', { x: a.x + ((b.x - a.x) * k) / 16, y: a.y + ((b.y - a.y) * k) / 16 + 20 * Math.sin((Math.PI * k) / 16) });
    await touch('touchEnd');
    await tp.waitForFunction((sel) => document.querySelector(sel).dataset.pathWaypoints, EL, { timeout: 10000 }).catch(() => {});
    const t = await data(tp);
    const y1 = await tp.evaluate(() => scrollY);
    check(t.pathWaypoints === String(N) && y1 === y0, `drawn with a finger: ${t.pathWaypoints} waypoints, the page did not scroll (${y0} → ${y1})`);
    await phone.close();
  }

  // 7. axe-core in path mode (plot, slider, play button, hypotheses), light and dark.
  for (const scheme of ['light', 'dark']) {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 1000 }, colorScheme: scheme });
    const p = await ctx.newPage();
    // The path comes from the URL (the `path` parameter sets the element's attribute).
    await p.goto(`${url}index.html?task=p-jl-4d&path=eight`);
    await waitReady(p, EL, 'ours/p-jl-4d');
    await p.waitForFunction((sel) => document.querySelector(sel).dataset.pathPlotted, EL, { timeout: 10000 });
    const shown = await ui(p, 'select[name=path]').inputValue();
    check(shown === 'eight' && (await data(p)).pathWaypoints === String(N), `?path=eight: the figure 8 is solved and chosen in the panel (${shown})`);
    await ui(p, 'input[name=hypotheses]').check();
    await frames(p, 3);
    await p.addScriptTag({ path: AXE });
    const v = await p.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations.map((x) => `${x.id} (${x.impact}): ${x.nodes.length} node(s), e.g. ${x.nodes[0]?.target.join(' ')}`));
    check(v.length === 0, `axe-core on index.html in path mode (${scheme} scheme): ${v.length} violation(s)${v.length ? '\n    ' + v.join('\n    ') : ''}`);
    await ctx.close();
  }
  check(problems.length === 0, `phone: no console errors or failed requests${problems.length ? ':\n  ' + problems.join('\n  ') : ''}`);
}

run('path test', pathMode, failures);
