// Real-browser test of training in the page (Playwright + Debian's Chromium):
//
//   node tests/browser/train.test.mjs        (needs www/pkg from scripts/build-wasm.sh)
//
// Loads index.html, starts the Train panel (<ik-train>, the wasm Trainer in a worker) on p-jl
// with our recipe for TRAIN_SECONDS, and checks: records arrive; a violated constraint's
// multiplier rises while its violation rate falls; the arm shows the network being trained
// (data-model "trained/p-jl") and moves; the main thread's work per frame stays small while
// the worker trains (p99 printed); pause stops the steps; "use this model" keeps the network in
// the demo's model selector, selectable again after a committed model; then the paper's signed
// ascent on p-jl-1s (the page's dual step for it, 1e-2): a violated constraint's λ rises while
// others collapse to exactly 0 with their constraint still violated (printed), and at learning
// rate 5e-4 a joint limit's λ rises and then falls back; bad settings give a text notice, not a run. Fails on any console error, page error or failed request.
import { OUT, checker, run, waitReady, watch } from './common.mjs';

const TRAIN_SECONDS = Number(process.env.TRAIN_SECONDS ?? 20);
const { check, failures } = checker();
const quantile = (xs, q) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? s[Math.min(s.length - 1, Math.floor(q * s.length))] : NaN;
};
const history = (page) => page.evaluate(() => document.querySelector('ik-train').history());
const state = (page) => page.evaluate(() => ({ ...document.querySelector('ik-train').dataset }));
const click = (page, text) =>
  page.evaluate((text) => [...document.querySelector('ik-train').shadowRoot.querySelectorAll('button')].find((b) => b.textContent === text).click(), text);
const setField = (page, index, value) =>
  page.evaluate(([index, value]) => {
    const f = document.querySelector('ik-train').shadowRoot.querySelectorAll('select, input')[index];
    f.value = value;
    f.dispatchEvent(new Event('change'));
  }, [index, value]);

/**
 * A fresh run with the panel's settings, trained until `predicate` holds in the page (or
 * `timeout` ms), then paused: `{ h (its history), seconds }`. The checks judge `h`, not the wait.
 */
async function trainUntil(page, predicate, timeout) {
  await click(page, 'Reset');
  await page.waitForFunction(() => document.querySelector('ik-train').dataset.state === 'ready', null, { timeout: 60000 });
  const t0 = Date.now();
  await click(page, 'Start');
  await page.waitForFunction(predicate, null, { timeout, polling: 500 }).catch(() => {});
  await click(page, 'Pause');
  return { h: await history(page), seconds: (Date.now() - t0) / 1000 };
}

run('train', async (browser, url) => {
  const page = await browser.newPage({ viewport: { width: 1280, height: 1800 } });
  const problems = [];
  watch(page, problems);
  await page.goto(`${url}/index.html`);
  await waitReady(page, 'ik-demo');
  await setField(page, 0, 'p-jl');
  await page.evaluate(() => document.querySelector('ik-demo').toggleAttribute('heatmap', true));
  await click(page, 'Start');
  await page.waitForFunction(() => Number(document.querySelector('ik-train').dataset.records ?? 0) >= 2, null, { timeout: 60000 });
  const work0 = (await page.evaluate(() => document.querySelector('ik-demo').frameTimes())).length;
  // The pose, not the hand: a network that reaches the goal early and late puts the hand at the
  // same x to 0.1 mm (CI once saw 1.5503 both times), while its joint angles still differ.
  const theta0 = await page.evaluate(() => document.querySelector('ik-demo').dataset.theta);
  const heat0 = Number(await page.evaluate(() => document.querySelector('ik-demo').dataset.heatmapCount ?? 0));
  await page.waitForTimeout(TRAIN_SECONDS * 1000);
  const h = await history(page);
  const n = h.steps.length;
  check(n >= 10, `${n} records over ${h.steps[n - 1]} steps in ~${TRAIN_SECONDS} s`);
  check(h.errCm[n - 1] < h.errCm[0], `mean error falls: ${h.errCm[0].toFixed(1)} → ${h.errCm[n - 1].toFixed(2)} cm`);
  // A constraint (not the position) that was violated, whose multiplier rose and whose
  // violation rate fell from its peak.
  const rows = h.names.map((name, j) => {
    const lam = h.multipliers[j];
    const v = h.violationPct[j];
    const peak = Math.max(...v);
    return { name, j, rise: lam[n - 1] - lam[0], peak, last: v[n - 1] };
  }).filter((r) => r.j > 0 && r.peak > 0);
  for (const r of rows) console.log(`     ${r.name}: λ +${r.rise.toFixed(4)}, violations peak ${r.peak.toFixed(2)} % → ${r.last.toFixed(2)} %`);
  check(rows.some((r) => r.rise > 0 && r.last < r.peak), 'a violated constraint: its λ rises and its violation rate falls');
  check(rows.every((r) => r.rise >= 0), 'our rule never lowers a multiplier');
  const demo = await page.evaluate(() => ({ ...document.querySelector('ik-demo').dataset }));
  check(demo.model === 'trained/p-jl', `the arm uses the network being trained (data-model ${demo.model})`);
  check(demo.theta !== theta0, `the arm moved as the network trained (θ ${theta0} → ${demo.theta})`);
  check(Number(demo.heatmapCount ?? 0) > heat0, `the heat map was recomputed for the new networks (${heat0} → ${demo.heatmapCount} grids)`);
  const work = (await page.evaluate(() => document.querySelector('ik-demo').frameTimes())).slice(work0);
  console.log(`     main-thread work per frame while training: n ${work.length}, p99 ${quantile(work, 0.99).toFixed(2)} ms, max ${Math.max(...work).toFixed(2)} ms`);
  // The target (p99 ≤ 16 ms) is reported above, not asserted: this machine is shared and one slow
  // frame is the p99 of ~50. What is asserted is that training never runs on the main thread:
  // one chunk of 25 steps there would block a frame for ≥ 100 ms.
  check(work.length > 0 && quantile(work, 0.99) <= 60, `frames were drawn while training and none waited for a training chunk (p99 ${quantile(work, 0.99).toFixed(1)} ms ≤ 60)`);
  await click(page, 'Pause');
  await page.waitForTimeout(800);
  const s1 = Number((await state(page)).steps);
  await page.waitForTimeout(1000);
  check(Number((await state(page)).steps) === s1, `pause stops the steps (at ${s1})`);
  await click(page, 'Single step');
  await page.waitForFunction((s) => Number(document.querySelector('ik-train').dataset.steps) > s, s1, { timeout: 20000 });
  await page.waitForTimeout(800);
  const s2 = Number((await state(page)).steps);
  check(s2 - s1 === 25, `single step takes one chunk of 25 steps and stops (${s1} → ${s2})`);

  // "Use this model": the paused network joins the demo's model selector; a committed model can
  // be selected again, and the kept one after it; the arm follows each (same goal, other angles).
  const demoState = () => page.evaluate(() => {
    const d = document.querySelector('ik-demo');
    const sel = d.shadowRoot.querySelector('select[name=model]');
    return { ...d.dataset, selected: sel.selectedOptions[0]?.textContent, value: sel.value, options: [...sel.options].map((o) => o.textContent) };
  });
  const choose = (value) => page.evaluate((value) => {
    const sel = document.querySelector('ik-demo').shadowRoot.querySelector('select[name=model]');
    sel.value = value;
    sel.dispatchEvent(new Event('change'));
  }, value);
  const settled = (model) => page.waitForFunction((model) => {
    const d = document.querySelector('ik-demo');
    return d.dataset.state === 'ready' && d.dataset.model === model;
  }, model, { timeout: 30000 }).then(() => page.waitForTimeout(300));
  await click(page, 'Use this model');
  await page.waitForFunction(() => /^kept-/.test(document.querySelector('ik-demo').dataset.model ?? ''), null, { timeout: 30000 });
  await page.waitForTimeout(300);
  const kept = await demoState();
  const label = `trained here: p-jl, ${s2.toLocaleString('en')} steps`;
  check(kept.selected === label && kept.options.includes(label), `"use this model" adds and selects “${kept.selected}” (options: ${kept.options.join(' | ')})`);
  await choose('ours');
  await settled('ours/p-jl');
  const ours = await demoState();
  check(ours.selected === 'ours' && ours.goalX === kept.goalX && ours.goalY === kept.goalY, `a committed model can be selected again (data-model ${ours.model}, same goal ${ours.goalX},${ours.goalY})`);
  check(ours.theta !== kept.theta, `the arm follows the selection: kept θ ${kept.theta} vs ours θ ${ours.theta}`);
  console.log(`     reach error at the same goal: kept network ${(Number(kept.error) * 100).toFixed(2)} cm, ours ${(Number(ours.error) * 100).toFixed(2)} cm`);
  await choose(kept.value);
  await settled(kept.model);
  const back = await demoState();
  check(back.theta === kept.theta && back.selected === label, `and back to the kept network (θ ${back.theta})`);
  await page.screenshot({ path: `${OUT}/train.png`, fullPage: true });
  await page.locator('.card.train').screenshot({ path: `${OUT}/train-panel.png` });

  // The paper's signed ascent on P + JL + 1S, with the page's defaults for that recipe: a
  // violated constraint's λ rises, and others collapse to 0 while some instances still break
  // them (the satisfied majority's bonuses outweigh the violations in the signed sum).
  await setField(page, 0, 'p-jl-1s');
  await setField(page, 1, 'paper');
  const fields = await page.evaluate(() => [...document.querySelector('ik-train').shadowRoot.querySelectorAll('input')].slice(0, 2).map((f) => f.value));
  console.log(`     paper's recipe in the page: learning rate ${fields[0]}, dual step ${fields[1]}`);
  // Until a multiplier that started at λ0 = 1 is at 0 and another has risen past 2 (or 40 s).
  const { h: p, seconds } = await trainUntil(page, () => {
    const h = document.querySelector('ik-train').history();
    const n = h.steps.length;
    return n > 0 && h.multipliers.some((s) => s[n - 1] === 0) && h.multipliers.some((s) => s[n - 1] >= 2);
  }, 40000);
  const pn = p.steps.length;
  const rowsP = p.names.map((name, j) => {
    const lam = p.multipliers[j];
    const v = p.violationPct[j];
    return { name, max: Math.max(...lam), last: lam[pn - 1], violatedAtEnd: Math.max(...v.slice(-8)) };
  });
  console.log(`     paper's recipe, ${p.steps[pn - 1]} steps in ${seconds.toFixed(1)} s:`);
  for (const r of rowsP) console.log(`       ${r.name}: λ max ${r.max.toFixed(3)}, final ${r.last.toFixed(3)}; violations in the last 8 records up to ${r.violatedAtEnd.toFixed(2)} %`);
  const collapsed = rowsP.filter((r) => r.max >= 1 && r.last === 0);
  check(collapsed.length > 0, `with the signed sum, multipliers collapse to exactly 0: ${collapsed.map((r) => `${r.name} (max ${r.max.toFixed(2)})`).join(', ') || 'none'}`);
  check(collapsed.some((r) => r.violatedAtEnd > 0), 'and one of them while its constraint is still violated on the validation set');
  check(rowsP.slice(1).some((r) => r.max >= 2), `while a violated constraint's λ rises (${rowsP.slice(1).filter((r) => r.max >= 2).map((r) => r.name).join(', ')})`);
  await page.locator('.card.train').screenshot({ path: `${OUT}/train-paper.png` });

  // The same with the learning rate at 5e-4 (typed into its field): the network learns fast
  // enough that a violated joint limit's λ rises and then falls back as its violations shrink.
  await setField(page, 2, '5e-4');
  const { h: q, seconds: qs } = await trainUntil(page, () => {
    const h = document.querySelector('ik-train').history();
    return h.multipliers.some((s, j) => j > 0 && s.length > 0 && Math.max(...s) >= 2 && s[s.length - 1] <= 0.9 * Math.max(...s));
  }, 45000);
  const qn = q.steps.length;
  console.log(`     paper's recipe at learning rate 5e-4, ${q.steps[qn - 1]} steps in ${qs.toFixed(1)} s:`);
  const risen = q.names.map((name, j) => {
    const lam = q.multipliers[j];
    const max = Math.max(...lam);
    return { name, j, max, at: q.steps[lam.indexOf(max)], last: lam[qn - 1] };
  }).filter((r) => r.j > 0);
  for (const r of risen) console.log(`       ${r.name}: λ max ${r.max.toFixed(3)} (step ${r.at}), final ${r.last.toFixed(3)}`);
  const fell = risen.filter((r) => r.max >= 2 && r.last <= 0.9 * r.max);
  check(fell.length > 0, `a violated constraint's λ rises, then falls back (≥ 10 % below its peak): ${fell.map((r) => `${r.name} ${r.max.toFixed(2)} → ${r.last.toFixed(2)}`).join(', ') || 'none'}`);
  check(risen.some((r) => r.max >= 1 && r.last === 0), `and multipliers collapse to 0 (${risen.filter((r) => r.last === 0).map((r) => r.name).join(', ')})`);

  // Bad settings: a text notice, no run.
  await setField(page, 2, '-1');
  await click(page, 'Reset');
  // The wasm Trainer checks the settings (the page keeps no second copy of its rules).
  await page.waitForFunction(() => document.querySelector('ik-train').dataset.state === 'error', null, { timeout: 30000 }).catch(() => {});
  const bad = await state(page);
  check(bad.state === 'error' && /learningRate must be positive/.test(bad.error ?? ''), `a negative learning rate is refused: ${bad.error}`);
  check(problems.length === 0, `no console errors or failed requests${problems.length ? `: ${problems.join('; ')}` : ''}`);
}, failures);
