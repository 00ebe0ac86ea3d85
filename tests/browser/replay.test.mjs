// Real-browser test of the replay of a committed run (Playwright + Debian's Chromium):
//
//   node tests/browser/replay.test.mjs       (needs www/pkg from scripts/build-wasm.sh and the
//                                             replay index of REPLAY_TASK, default p-jl, in
//                                             www/models/ours/replay/, or IK_MODELS_DIR's)
//
// Opens "Replay the committed run" in the Train panel of index.html for REPLAY_TASK, moves the
// slider (by keyboard and by value) to iteration 0 (the first snapshot) and to the end, and
// checks: the text says which snapshot drives the arm and what comes next; the arm's reach
// error for one fixed goal is large with the untrained network and < 1 cm with the committed
// one (printed); the numbers follow the log's line at the cursor; the heat map follows the
// snapshot; leaving the replay gives the arm back to the selected model; axe-core finds no
// violation with the replay open, light and dark; no console error, page error or failed request.
// Then, with answers made up by the test (page.route): a task without an index says "no
// snapshots for this task" and plots its log; an index naming files on another origin or
// outside the models folder is refused before any request.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { ROOT, OUT, checker, run, waitReady, watch } from './common.mjs';

const require = createRequire(import.meta.url);
const AXE = require.resolve('axe-core/axe.min.js');
const TASK = process.env.REPLAY_TASK ?? 'p-jl';
const MODELS = process.env.IK_MODELS_DIR ?? path.join(ROOT, 'www/models');
const { check, failures } = checker();

const panel = (page) => page.evaluate(() => {
  const t = document.querySelector('ik-train');
  const r = t.shadowRoot;
  const d = document.querySelector('ik-demo');
  return {
    ...t.dataset,
    head: r.querySelector('.replay-head').textContent,
    snap: r.querySelector('.replay-snap').textContent,
    lambda: r.querySelectorAll('.replay-line')[1].textContent,
    slider: r.querySelector('.replay input[type=range]').value,
    max: r.querySelector('.replay input[type=range]').max,
    demo: { ...d.dataset },
    selected: d.shadowRoot.querySelector('select[name=model]').selectedOptions[0]?.textContent,
  };
});
const settledAt = (page, snapshot) => page.waitForFunction((snapshot) => {
  const t = document.querySelector('ik-train');
  const d = document.querySelector('ik-demo');
  return t.dataset.replaySnapshot === snapshot && d.dataset.model === `replay@${snapshot}/${d.dataset.task}` && d.dataset.state === 'ready';
}, snapshot, { timeout: 30000 }).then(() => page.waitForTimeout(400));

run('replay', async (browser, url) => {
  const index = JSON.parse(readFileSync(path.join(MODELS, 'ours/replay', `${TASK}.json`), 'utf8'));
  const log = readFileSync(path.join(MODELS, 'ours', `${TASK}.metrics.jsonl`), 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  const first = index.snapshots[0].iteration;
  const page = await browser.newPage({ viewport: { width: 1280, height: 1800 } });
  const problems = [];
  watch(page, problems);
  await page.goto(`${url}/index.html`);
  await waitReady(page, 'ik-demo');
  await page.evaluate((task) => {
    const s = document.querySelector('ik-train').shadowRoot.querySelector('select');
    s.value = task;
    s.dispatchEvent(new Event('change'));
    document.querySelector('ik-demo').toggleAttribute('heatmap', true);
  }, TASK);
  await waitReady(page, 'ik-demo');
  const before = (await panel(page)).demo.model;
  await page.evaluate(() => [...document.querySelector('ik-train').shadowRoot.querySelectorAll('button')].find((b) => b.textContent === 'Replay the committed run').click());
  await page.waitForFunction(() => ['on', 'error'].includes(document.querySelector('ik-train').dataset.replay), null, { timeout: 30000 });
  const opened = await panel(page);
  check(opened.replay === 'on', `replay of ${TASK} opens (${opened.replay}${opened.replayError ? `: ${opened.replayError}` : ''})`);
  check(Number(opened.max) === log.length, `the slider runs over iterations 0..${opened.max} (the log has ${log.length} lines)`);

  // Iteration 0 (the first snapshot), reached by keyboard: Home on the focused slider.
  const slider = page.locator('ik-train .replay input[type=range]');
  await slider.focus();
  await page.keyboard.press('End');
  await page.keyboard.press('Home');
  await settledAt(page, String(first));
  const heat0 = Number((await panel(page)).demo.heatmapCount ?? 0);
  const a = await panel(page);
  const next = index.snapshots[1]?.iteration;
  check(a.slider === '0' && a.replayIteration === '0', `Home puts the slider at iteration 0 (${a.head})`);
  check(a.snap === `network at iteration ${first} of ${log.length}; the next snapshot is at ${next}`, `the text says which network drives the arm: “${a.snap}”`);
  check(a.selected === `replay of ours: ${TASK} at iteration ${first}`, `the model selector says so too: “${a.selected}”`);
  // One step right: iteration 1's logged numbers, the same snapshot while below the next.
  await page.keyboard.press('ArrowRight');
  await page.waitForFunction(() => document.querySelector('ik-train').dataset.replayIteration === '1');
  const b = await panel(page);
  check(b.head.startsWith(`iteration 1 of ${log.length} (step ${log[0].step.toLocaleString('en')}): mean error ${log[0].pos_err_cm_mean.toFixed(2)} cm`), `ArrowRight: iteration 1's logged numbers: ${b.head}`);
  check(b.lambda.includes(log[0].multipliers[1].toPrecision(4)), `and its multipliers: ${b.lambda}`);

  // The end: the committed model.
  await page.keyboard.press('End');
  const last = index.snapshots[index.snapshots.length - 1].iteration;
  await settledAt(page, String(last));
  const c = await panel(page);
  check(c.slider === String(log.length) && c.snap === `network at iteration ${last} of ${log.length}: the committed model`, `End: “${c.snap}”`);
  const rowN = log[log.length - 1];
  check(c.head.includes(`mean error ${rowN.pos_err_cm_mean.toFixed(2)} cm`), `the last line's numbers: ${c.head}`);
  check(a.demo.goalX === c.demo.goalX && a.demo.goalY === c.demo.goalY, `the same goal (${a.demo.goalX}, ${a.demo.goalY})`);
  const e0 = Number(a.demo.error) * 100;
  const eN = Number(c.demo.error) * 100;
  console.log(`     reach error at that goal: ${e0.toFixed(2)} cm with the network at iteration ${first}, ${eN.toFixed(2)} cm at iteration ${last}`);
  check(e0 > 10 && eN < 1, `large at iteration ${first} (${e0.toFixed(2)} cm > 10 cm), small at the end (${eN.toFixed(2)} cm < 1 cm)`);
  check(a.demo.theta !== c.demo.theta, `the arm moved: θ ${a.demo.theta} → ${c.demo.theta}`);
  const redrawn = await page.waitForFunction((n) => Number(document.querySelector('ik-demo').dataset.heatmapCount ?? 0) > n, heat0, { timeout: 30000 }).then(() => true, () => false);
  const heat1 = Number(await page.evaluate(() => document.querySelector('ik-demo').dataset.heatmapCount ?? 0));
  check(redrawn && heat1 > heat0, `the heat map was recomputed for the snapshots (${heat0} → ${heat1} grids)`);

  // A snapshot in between, set by value (a drag ends in an input event like this).
  if (index.snapshots.length > 2) {
    const mid = index.snapshots[1];
    await page.evaluate((v) => {
      const s = document.querySelector('ik-train').shadowRoot.querySelector('.replay input[type=range]');
      s.value = String(v);
      s.dispatchEvent(new Event('input'));
    }, mid.iteration + 1);
    await settledAt(page, String(mid.iteration));
    const m = await panel(page);
    check(m.snap.startsWith(`network at iteration ${mid.iteration} of ${log.length}`), `iteration ${mid.iteration + 1}: “${m.snap}”`);
  }
  // Every snapshot in turn at the same goal: the reach error the readout shows (printed).
  const along = [];
  for (const snap of index.snapshots) {
    await page.evaluate((v) => {
      const s = document.querySelector('ik-train').shadowRoot.querySelector('.replay input[type=range]');
      s.value = String(v);
      s.dispatchEvent(new Event('input'));
    }, snap.iteration);
    await settledAt(page, String(snap.iteration));
    const q = await panel(page);
    along.push(`${snap.iteration}: ${(Number(q.demo.error) * 100).toFixed(2)} cm`);
  }
  console.log(`     reach error at (${a.demo.goalX}, ${a.demo.goalY}) by snapshot iteration: ${along.join(', ')}`);
  await page.locator('.card.train').screenshot({ path: `${OUT}/replay-panel.png` });
  // The README's picture: the replay between two snapshots (the arm on iteration 10's network).
  await page.evaluate(() => {
    const s = document.querySelector('ik-train').shadowRoot.querySelector('.replay input[type=range]');
    s.value = '30';
    s.dispatchEvent(new Event('input'));
  });
  await settledAt(page, '10');
  await page.locator('ik-train section.replay').screenshot({ path: `${OUT}/replay-section.png` });

  // axe-core with the replay open, light and dark.
  await page.addScriptTag({ path: AXE });
  for (const scheme of ['light', 'dark']) {
    await page.emulateMedia({ colorScheme: scheme });
    const v = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations.map((x) => `${x.id} (${x.impact}): ${x.nodes.length} node(s), e.g. ${x.nodes[0]?.target.join(' ')}`));
    check(v.length === 0, `axe-core with the replay open (${scheme} scheme): ${v.length} violation(s)${v.length ? '\n    ' + v.join('\n    ') : ''}`);
  }
  await page.emulateMedia({ colorScheme: 'light' });
  const h = await page.evaluate(() => [...document.querySelector('ik-train').shadowRoot.querySelectorAll('.replay button, .replay input')].map((e) => e.getBoundingClientRect().height));
  check(h.every((x) => x >= 44), `the replay's controls are ≥ 44 px tall (${h.map((x) => x.toFixed(0)).join(', ')} px)`);

  // Leaving: the arm goes back to the model selected before.
  await page.evaluate(() => [...document.querySelector('ik-train').shadowRoot.querySelectorAll('button')].find((b) => b.textContent === 'Leave replay').click());
  await waitReady(page, 'ik-demo', before);
  const z = await panel(page);
  check(z.replay === 'off' && z.demo.model === before, `leaving the replay gives the arm back to ${before} (data-model ${z.demo.model}, selector “${z.selected}”)`);
  check(problems.length === 0, `no console errors or failed requests${problems.length ? `: ${problems.join('; ')}` : ''}`);

  // A task without an index (answered 404 here): said in words, its log still plotted, the arm
  // untouched. A hostile index: files outside the models folder are refused before any request.
  const page2 = await browser.newPage({ viewport: { width: 1280, height: 1800 } });
  const problems2 = [];
  watch(page2, problems2);
  const foreign = [];
  page2.on('request', (r) => !r.url().startsWith(url) && foreign.push(r.url()));
  await page2.route('**/models/ours/replay/p.json', (r) => r.fulfill({ status: 404, body: 'not here' }));
  const hostile = { ...index, task: 'p-jl-1s', log: 'https://evil.example/log.jsonl', snapshots: [{ iteration: 0, step: 0, file: '../../../../etc/passwd.safetensors' }] };
  await page2.route('**/models/ours/replay/p-jl-1s.json', (r) => r.fulfill({ status: 200, contentType: 'application/json', body: JSON.stringify(hostile) }));
  await page2.goto(`${url}/index.html`);
  await waitReady(page2, 'ik-demo');
  const openFor = async (task) => {
    await page2.evaluate((task) => {
      const t = document.querySelector('ik-train');
      const s = t.shadowRoot.querySelector('select');
      s.value = task;
      s.dispatchEvent(new Event('change'));
      [...t.shadowRoot.querySelectorAll('button')].find((b) => /^(Replay the committed run|Leave replay)$/.test(b.textContent)).click();
    }, task);
    await page2.waitForFunction(() => ['on', 'error'].includes(document.querySelector('ik-train').dataset.replay), null, { timeout: 30000 });
    return page2.evaluate(() => {
      const t = document.querySelector('ik-train');
      return { ...t.dataset, status: t.shadowRoot.querySelector('.replay .status').textContent, snap: t.shadowRoot.querySelector('.replay-snap').textContent, model: document.querySelector('ik-demo').dataset.model };
    });
  };
  const none = await openFor('p');
  check(none.replay === 'on' && /no snapshots for this task/.test(none.status) && none.replaySnapshot === 'none' && none.model === 'ours/p-jl-4d-arm', `no index for p: “${none.status}”, the arm stays on ${none.model}`);
  await page2.evaluate(() => [...document.querySelector('ik-train').shadowRoot.querySelectorAll('button')].find((b) => b.textContent === 'Leave replay').click());
  const bad = await openFor('p-jl-1s');
  check(bad.replay === 'error' && /outside the models folder; refused/.test(bad.replayError ?? ''), `a hostile index is refused: ${bad.replayError}`);
  check(foreign.length === 0, `no request left the page's origin (${foreign.length})`);
  // The made-up 404 shows up twice: as the response and as Chromium's console line for it.
  const unexpected = problems2.filter((t) => !t.includes('/models/ours/replay/p.json') && t !== 'console error: Failed to load resource: the server responded with a status of 404 (Not Found)');
  check(problems2.length - unexpected.length === 2, `the made-up 404 seen once (as a response and its console line: ${problems2.length - unexpected.length})`);
  check(unexpected.length === 0, `no other console errors or failed requests${unexpected.length ? `: ${unexpected.join('; ')}` : ''}`);
}, failures);
