// The book's lessons (docs/book/src/lessons/, built into target/book/lessons/ by
// scripts/check.d/38-book.sh). First each lesson's facts (scripts/doc-facts.mjs checkText, which
// the doc-facts step runs on the book's top folder only). Then in Chromium, each lesson at 390 px
// wide (a phone): every figure ready (its time from navigation printed against the 2 s target),
// the page no wider than the window, every model-dependent sentence filled from the model its
// figure shows, axe-core 0 violations on the whole page, mdBook's chrome included (light and navy themes), no console
// error, Tab reaches the figure; then the lesson's "try this", driven as a reader would, and its
// outcome checked (a picture of each: target/browser/lesson-<name>.png). Then the demo page
// (www/index.html): for every task × origin it offers, the explanation shown names that model's
// recipe and collision check and no other mechanism, and so it does for a network the page's
// Train panel is training with the paper's recipe. Engines named after the folder (firefox,
// webkit: through WebDriver, tests/browser/webdriver.mjs) load each lesson too: every figure
// ready there as well, timed the same way.
//
//   node tests/browser/lessons.test.mjs target/book [firefox webkit]
import { existsSync, mkdirSync, readFileSync, readdirSync } from 'node:fs';
import os, { loadavg } from 'node:os';
import { createRequire } from 'node:module';
import path from 'node:path';
import { coreTasks, factsFor, named, offeredPairs, used } from '../js/explain-mechanisms.mjs';
import { OUT, checker, finish, launch, serve, watch } from './common.mjs';
import { checkText, context } from '../../scripts/doc-facts.mjs';
import { serveDir } from './hosts.mjs';
import { ENGINES, Session, waitFor } from './webdriver.mjs';

const { check, failures } = checker();
const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
// The target (the issue's): each lesson ready within 2 s of navigation. Times are printed and
// summed up against it, as the project reports speed (not asserted: a loaded 2-core machine
// doubles them); the check is that each figure is ready at all, within READY_CEILING_MS.
const READY_MS = 2000;
const READY_CEILING_MS = 10000;
const times = []; // [engine, lesson, ms]

/** Records a lesson's time to ready; checks it against the ceiling and says how it compares with the target. */
function readyCheck(engine, f, states, ms) {
  times.push([engine, f, ms]);
  check(states.every((x) => / ready( |$)/.test(x)) && ms <= READY_CEILING_MS,
    `[${engine}] ${f}: ${states.join(', ')} after ${ms.toFixed(0)} ms from navigation (${ms <= READY_MS ? 'within' : 'OVER'} the ${READY_MS} ms target)`);
}

/** One line per engine: how many lessons met the target, the slowest, and the machine's load. */
function readySummary() {
  for (const e of [...new Set(times.map((t) => t[0]))]) {
    const ts = times.filter((t) => t[0] === e);
    const slow = ts.reduce((a, b) => (b[2] > a[2] ? b : a));
    console.log(`ready: [${e}] ${ts.filter((t) => t[2] <= READY_MS).length} of ${ts.length} lessons within ${READY_MS} ms; slowest ${slow[1]} ${slow[2].toFixed(0)} ms; load average ${loadavg()[0].toFixed(1)} on ${os.availableParallelism()} cores`);
  }
}
const FIGURES = 'ik-demo, ik-forward, ik-family, ik-penalty, ik-lambda, ik-paths';

const data = (page, sel) => page.evaluate((s) => ({ ...document.querySelector(s).dataset }), sel);
const dist = (x, y, gx, gy) => Math.hypot(Number(x) - Number(gx), Number(y) - Number(gy));

// Each lesson's "try this", as a reader does it, and the outcome the lesson promises.
/**
 * Presses Start in the lesson's <ik-train>, trains until `enough(history)` holds in the page (or
 * `ms`), pauses, and returns the panel's history (plain arrays) and the seconds it trained.
 */
async function trainInLesson(page, enough, ms) {
  const press = (text) => page.evaluate((t) => [...document.querySelector('ik-train').shadowRoot.querySelectorAll('button')].find((b) => b.textContent === t).click(), text);
  const t0 = Date.now();
  await press('Start');
  await page.waitForFunction(enough, null, { timeout: ms, polling: 500 }).catch(() => {});
  await press('Pause');
  return { h: await page.evaluate(() => document.querySelector('ik-train').history()), seconds: (Date.now() - t0) / 1000 };
}

/** Lesson 2's second figure, <ik-family>: its slider walked across θ1's range. */
async function familyWalk(page) {
  // The slider walks θ1 across its range: every pose the core gives keeps the hand on the
  // target; the limits keep some poses and not others; somewhere no pose reaches.
  const seen = await page.evaluate(() => {
    const el = document.querySelector('ik-family');
    const input = el.querySelector('input[name=theta1]');
    const out = [];
    for (let a = -3.1; a <= 3.1; a += 0.1) {
      input.value = a.toFixed(2);
      input.dispatchEvent(new Event('input'));
      out.push({ a, poses: Number(el.dataset.poses), within: Number(el.dataset.within), miss: Number(el.dataset.miss) });
    }
    return out;
  });
  const reach = seen.filter((s) => s.poses > 0);
  const count = (f) => seen.filter(f).length;
  check(reach.length > 0 && reach.every((s) => s.miss < 1e-3) && count((s) => s.poses === 0) > 0 && count((s) => s.within > 0) > 0 && count((s) => s.poses > s.within) > 0,
    `many poses, the family: over ${seen.length} angles of θ1, ${reach.length} reach the target (hand within ${(Math.max(...reach.map((s) => s.miss)) * 1000).toFixed(2)} mm), ${count((s) => s.poses === 0)} reach none, ${count((s) => s.within > 0)} have a pose within the limits, ${count((s) => s.poses > s.within)} one past a limit`);
}

const TRY = {
  async 'kinematics.html'(page) {
    const before = (await data(page, 'ik-forward')).hand.split(',').map(Number);
    await page.locator('input[name=theta1]').focus();
    for (let k = 0; k < 40; k++) await page.keyboard.press('ArrowRight');
    const after = (await data(page, 'ik-forward')).hand.split(',').map(Number);
    const moved = Math.hypot(after[0] - before[0], after[1] - before[1]);
    const r = [Math.hypot(...before), Math.hypot(...after)];
    check(moved > 0.1 && Math.abs(r[0] - r[1]) < 1e-3, `kinematics: θ1 +0.4 rad moves the hand ${moved.toFixed(3)} m and keeps its distance from the base (${r[0].toFixed(4)} → ${r[1].toFixed(4)} m)`);
    // Drag the hand with the mouse a quarter turn about the third joint: only θ3 turns, the hand
    // stays 1 m (the last link) from that joint, and the slider follows.
    const f = await data(page, 'ik-forward');
    const pts = f.points.split(',').map(Number);
    const [px, py, hx, hy] = pts.slice(4);
    const a0 = Math.atan2(hy - py, hx - px);
    const theta = () => page.evaluate(() => [...document.querySelectorAll('ik-forward input[type=range]')].map((i) => Number(i.value)));
    const t0 = await theta();
    const at = (a) => page.evaluate(([x, y]) => document.querySelector('ik-forward').toClient(x, y), [px + Math.cos(a), py + Math.sin(a)]);
    const start = await at(a0);
    await page.mouse.move(start.x, start.y);
    await page.mouse.down();
    for (let k = 1; k <= 20; k++) {
      const q = await at(a0 + (k / 20) * (Math.PI / 2));
      await page.mouse.move(q.x, q.y);
    }
    await page.mouse.up();
    const g = await data(page, 'ik-forward');
    const t1 = await theta();
    const [qx, qy, nx, ny] = g.points.split(',').map(Number).slice(4);
    const turned = t1[2] - t0[2];
    check(Math.abs(turned - Math.PI / 2) < 0.05 && t1[0] === t0[0] && t1[1] === t0[1] && qx === px && qy === py && Math.abs(Math.hypot(nx - qx, ny - qy) - 1) < 1e-3 && g.dragging === undefined,
      `kinematics: dragging the hand a quarter turn about joint 3 turns θ3 by ${turned.toFixed(3)} rad (θ1, θ2 unchanged), the hand now ${Math.hypot(nx - qx, ny - qy).toFixed(4)} m from that joint`);
  },
  async 'many-poses.html'(page) {
    await page.locator('ik-demo input[name=hypotheses]').check();
    await page.waitForFunction(() => document.querySelector('ik-demo').dataset.hypotheses !== undefined, null, { timeout: 5000 });
    const d = await data(page, 'ik-demo');
    // The drawn hypotheses' joint points, from the shown model (wasm), at the lesson's target.
    const h = await page.evaluate(([x, y]) => Array.from(document.querySelector('ik-demo').primary.solver.hypothesisPoints(x, y, new Float32Array())), [Number(d.goalX), Number(d.goalY)]);
    const arms = [];
    for (let i = 0; i < h.length; i += 6) arms.push({ p1: [h[i], h[i + 1]], miss: Math.hypot(h[i + 4] - d.goalX, h[i + 5] - d.goalY) });
    const apart = Math.max(...arms.flatMap((a) => arms.map((b) => Math.hypot(a.p1[0] - b.p1[0], a.p1[1] - b.p1[1]))));
    check(Number(d.hypotheses) === arms.length && arms.length >= 2 && arms.every((a) => a.miss < 0.01) && apart > 0.5,
      `many poses: “every hypothesis” draws ${d.hypotheses} arms, each within ${(Math.max(...arms.map((a) => a.miss)) * 1000).toFixed(1)} mm of the target, their first joints up to ${apart.toFixed(2)} m apart (elbow up and down)`);
    await familyWalk(page);
  },
  async 'distal-loss.html'(page) {
    // Start: a fresh network learns task P in the page; its mean error on fresh targets falls,
    // and the arm shows the network being trained.
    const task = await page.evaluate(() => document.querySelector('ik-train').task());
    // Waits for both outcomes: the worker sends the arm a model file every few chunks, so the
    // error can fall 4x before the arm shows the trained network.
    const { h, seconds } = await trainInLesson(page, () => {
      const e = document.querySelector('ik-train').history().errCm;
      return e.length >= 3 && e[e.length - 1] < e[0] / 4 && document.querySelector('#learner').dataset.model === 'trained/p';
    }, 30000);
    const e = h.errCm;
    const model = (await data(page, '#learner')).model;
    check(task === 'p' && e.length >= 3 && e[e.length - 1] < e[0] / 4 && model === 'trained/p',
      `distal loss: training ${task} in the page, the mean error falls ${e[0]?.toFixed(1)} → ${e[e.length - 1]?.toFixed(2)} cm in ${seconds.toFixed(0)} s (${e.length} records; at least 4× down), the arm showing ${model}`);
  },
  async 'penalties.html'(page) {
    const before = await data(page, 'ik-penalty');
    await dragGoal(page, 'ik-demo', [0.25, 0.15]);
    const d = await data(page, 'ik-demo');
    const said = await page.locator('ik-demo dd[data-r=violations]').textContent();
    check(d.feasible === 'true' && said === 'all satisfied' && Number(d.error) < 0.01, `penalties: with the target dragged to (${Number(d.goalX).toFixed(2)}, ${Number(d.goalY).toFixed(2)}) the arm folds within its limits: “${said}”, error ${(Number(d.error) * 1000).toFixed(1)} mm`);
    // The plot: the paper's line dips below 0 (its reward), the hinge never does; the dot, the
    // joint nearest its limit, moved toward the limit and stays on the hinge's zero, where the
    // core's penalty of the model's recipe puts it.
    await page.waitForFunction((v) => document.querySelector('ik-penalty').dataset.v !== v, before.v, { timeout: 5000 }).catch(() => {});
    const p = await data(page, 'ik-penalty');
    const hinge = await page.evaluate(([v, name]) => {
      const s = document.querySelector('ik-demo').primary.solver;
      return s.penaltyCurve('ours', s.constraintNames.indexOf(name), new Float32Array([Number(v)]))[0];
    }, [p.v, p.constraint]);
    check(Number(p.paperMin) < 0 && Number(p.hingeMin) === 0 && p.recipe === 'hinge', `penalties: the paper's bent line reaches ${p.paperMin} (a reward on the safe side), the hinge ${p.hingeMin}; the model shown trained with the ${p.recipe}`);
    check(Number(p.v) > Number(before.v) && Number(p.v) < 0 && Number(p.y) === 0 && Math.abs(hinge - Number(p.y)) < 1e-6,
      `penalties: the dot (${p.constraint}) moved toward its limit, v ${Number(before.v).toFixed(3)} → ${Number(p.v).toFixed(3)} rad, and sits on the hinge's zero (${p.y}; the core's hinge there ${hinge})`);
  },
  async 'multipliers.html'(page) {
    // Start: within 20 s a violated constraint's λ rises while its violation rate falls.
    const rising = (h) => h.names.map((name, j) => ({ name, j, lam: h.multipliers[j], v: h.violationPct[j] }))
      .filter((r) => r.j > 0 && r.lam.length >= 2)
      .map((r) => ({ name: r.name, rise: r.lam[r.lam.length - 1] - r.lam[0], peak: Math.max(...r.v), last: r.v[r.v.length - 1] }))
      .filter((r) => r.rise > 0 && r.peak > 0 && r.last < r.peak);
    // Trained for 12 s (the lesson's reader watches the plots), then judged on the history.
    const { h, seconds } = await trainInLesson(page, () => false, 12000);
    const r = rising(h);
    const fell = h.multipliers.slice(1).some((lam) => lam.some((x, i) => i > 0 && x < lam[i - 1]));
    check(!fell, 'multipliers: no λ fell while training (the recipe raises λ by the violation rate)');
    check(r.length > 0 && seconds <= 20, `multipliers: in ${seconds.toFixed(0)} s of training ${r.map((x) => `${x.name}'s λ +${x.rise.toFixed(3)} while its violations fell ${x.peak.toFixed(1)} → ${x.last.toFixed(1)} %`).join('; ') || 'no λ rose with its violations falling'}`);
    await page.locator('ik-demo summary', { hasText: 'Multipliers λ of this model' }).click();
    const bars = await page.locator('ik-demo .mult .bar').evaluateAll((els) => els.map((e) => e.getBoundingClientRect().width));
    const labels = await page.locator('ik-demo .mult > span:not(.bar)').allTextContents();
    check(bars.length >= 4 && bars.every((w) => w > 0) && labels.includes('joint 1 limit'), `multipliers: ${bars.length} bars shown once opened, labelled (${labels.filter((_, i) => i % 2 === 0).slice(0, 3).join(', ')}, …)`);
    // The paper's signed ascent on the replay of its committed run: the slider to the end, where
    // the λ of the rule it let fall furthest is ~0 while ours of the same rule only rose.
    const slider = page.locator('ik-lambda input[name=iteration]');
    await slider.focus();
    await page.keyboard.press('End');
    const l = await data(page, 'ik-lambda');
    const ours = await page.evaluate(async (rule) => {
      const el = document.querySelector('ik-lambda');
      const j = el.solver.constraintNames.indexOf(rule);
      const lam = (await el.logs)[1].multipliers[j];
      return { first: lam[0], last: lam[lam.length - 1], fell: lam.some((x, i) => i > 0 && x < lam[i - 1]) };
    }, l.rule);
    const said = await page.locator('ik-lambda p[aria-live]').textContent();
    check(Number(l.iteration) >= 400 && Number(l.paperLambda) < 0.01 && Number(l.paperViolationPct) > 0 && Number(l.oursLambda) > 0.5 && !ours.fell,
      `multipliers, the paper's replay: at iteration ${l.iteration} the paper's λ of ${l.rule} is ${Number(l.paperLambda).toFixed(4)} while ${l.paperViolationPct} % still break it; ours ${ours.first.toFixed(3)} → ${Number(l.oursLambda).toFixed(3)}, never falling (“${said.slice(0, 90)}…”)`);
  },
  async 'whole-arm.html'(page) {
    const p = await data(page, '#points');
    const a = await data(page, '#arm');
    const said = await page.locator('#points dd[data-r=violations]').textContent();
    check(p.feasible === 'true' && p.wholeArmFree === 'false' && p.collision.split(',').every((c) => c === '0') && /^link 2 crosses obstacle/.test(said) && Number(p.error) < 0.01,
      `whole arm: the joints-only model keeps every rule it was trained on (feasible) while a link crosses: “${said}”`);
    const clear = await page.locator('#arm dd[data-r=violations]').textContent();
    check(a.feasible === 'true' && a.wholeArmFree === 'true' && clear === 'all satisfied' && Number(a.error) < 0.01, `whole arm: the whole-arm model reaches the same target (${(Number(a.error) * 1000).toFixed(1)} mm) with every link clear: “${clear}”`);
  },
  async 'refinement.html'(page) {
    await page.locator('ik-demo input[name=steps]').check();
    await page.waitForFunction(() => document.querySelector('ik-demo').dataset.refineSteps !== undefined, null, { timeout: 5000 });
    const last = await data(page, 'ik-demo');
    const range = page.locator('ik-demo input[name=step]');
    await range.focus();
    await page.keyboard.press('Home');
    await page.waitForFunction((e) => document.querySelector('ik-demo').dataset.stepError !== e, last.stepError, { timeout: 5000 });
    const first = await data(page, 'ik-demo');
    const text = await page.locator('ik-demo .step-text').textContent();
    check(Number(last.refineSteps) >= 2 && Number(first.stepError) > Number(last.stepError) && Number(last.stepError) < 0.001,
      `refinement: ${last.refineSteps} iterates; the first misses by ${(Number(first.stepError) * 1000).toFixed(1)} mm, the last by ${(Number(last.stepError) * 1000).toFixed(3)} mm (“${text.slice(0, 70)}…”)`);
  },
  async 'paths.html'(page) {
    // Goal by goal the circle jumps, as a path it does not: the core's counts, and the slider
    // walked round finds a waypoint the goal-by-goal arm jumps onto.
    const p = await data(page, 'ik-paths');
    const slider = page.locator('ik-paths input[name=waypoint]');
    await slider.focus();
    let onto = -1;
    for (let k = 0; k < 120 && onto < 0; k++) {
      await page.keyboard.press('ArrowRight');
      if ((await data(page, 'ik-paths')).eachJumpHere === 'true') onto = k + 1;
    }
    const caption = await page.locator('ik-paths figcaption').allTextContents();
    check(Number(p.eachJumps) > 0 && p.pathJumps === '0' && onto > 0, `paths: goal by goal ${p.eachJumps} jumps, as a path ${p.pathJumps}; the first jump met at waypoint ${onto + 1} (“${caption.join('” / “')}”)`);
    await page.waitForFunction(() => document.querySelector('ik-demo').dataset.pathJumps !== undefined, null, { timeout: 10000 });
    const at = (await data(page, 'ik-demo')).pathAt;
    await page.locator('ik-demo button[name=play]').click();
    await page.waitForFunction((a) => document.querySelector('ik-demo').dataset.pathAt !== a, at, { timeout: 5000 });
    const d = await data(page, 'ik-demo');
    const summary = await page.locator('ik-demo').evaluate((e) => e.shadowRoot.textContent.match(/\d+ jumps?[^.·]*/)?.[0] ?? '');
    check(d.pathPlaying === 'true' && d.pathJumps === '0' && d.pathViolated === '0', `paths: Play moves the target (waypoint ${at} → ${d.pathAt}); ${d.pathJumps} jumps, ${d.pathViolated} waypoints violated (“${summary}”)`);
  },
};

/** Drags an element's target to the workspace point `to` (metres) with the mouse. */
async function dragGoal(page, sel, to) {
  const d = await data(page, sel);
  const [from, dest] = await page.evaluate(([s, g, t]) => {
    const e = document.querySelector(s);
    return [e.toClient(g[0], g[1]), e.toClient(t[0], t[1])];
  }, [sel, [Number(d.goalX), Number(d.goalY)], to]);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(dest.x, dest.y, { steps: 15 });
  await page.mouse.up();
  await page.waitForTimeout(400);
}

async function lessons(browser, dir) {
  // In reading order (the book's), as a reader meets them: the first one loads the wasm cold.
  const built = readdirSync(path.join(dir, 'lessons')).filter((f) => f.endsWith('.html')).sort();
  const files = Object.keys(TRY);
  check(built.length >= 8 && JSON.stringify(built) === JSON.stringify([...files].sort()), `${built.length} lessons, each with its try-this driven here (${files.join(', ')})`);
  mkdirSync(OUT, { recursive: true });
  const { origin, close } = await serveDir(dir);
  const context = await browser.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 2 });
  try {
    for (const f of files) {
      const page = await context.newPage();
      const problems = [];
      watch(page, problems);
      await page.goto(`${origin}/lessons/${f}`);
      await page.waitForFunction((sel) => [...document.querySelectorAll(sel)].every((e) => ['ready', 'error'].includes(e.dataset.state)) && document.querySelector(sel), FIGURES, { timeout: 30000, polling: 20 });
      const ms = await page.evaluate(() => performance.now());
      const states = await page.evaluate((sel) => [...document.querySelectorAll(sel)].map((e) => `${e.localName} ${e.dataset.state}${e.dataset.model ? ` ${e.dataset.model}` : ''}`), FIGURES);
      readyCheck('chromium', f, states, ms);
      const width = await page.evaluate(() => [document.documentElement.scrollWidth, innerWidth]);
      check(width[0] <= width[1], `${f}: at 390 px the page is ${width[0]} px wide (no sideways scrolling)`);
      // Each slot holds its figure's sentence, written for the model that figure shows.
      const slots = await page.evaluate(() => [...document.querySelectorAll('[data-explain]')].map((s) => {
        const el = s.dataset.for ? document.getElementById(s.dataset.for) : document.querySelector('ik-demo');
        return { key: s.dataset.explain, text: s.textContent.trim(), shown: s.dataset.shown, model: el.dataset.model };
      }));
      check(slots.every((s) => s.text && s.shown === s.model), `${f}: ${slots.length} model-dependent sentence(s) filled from the figure's model (${slots.map((s) => `${s.key}: ${s.model}`).join(', ') || 'none'})`);
      // Keyboard: Tab from the top of the page reaches the figure (its canvas or its first control).
      let tabs = 0;
      for (; tabs < 80; tabs++) {
        await page.keyboard.press('Tab');
        if (await page.evaluate((sel) => !!document.activeElement?.closest(sel), FIGURES)) break;
      }
      check(tabs < 80, `${f}: Tab reaches the figure (${tabs + 1} presses)`);
      await TRY[f](page);
      await page.screenshot({ path: path.join(OUT, `lesson-${f.replace('.html', '')}.png`), fullPage: true });
      await page.addScriptTag({ path: AXE });
      const v = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations.map((x) => `${x.id}: ${x.nodes.length} node(s), e.g. ${x.nodes[0]?.target.join(' ')}`));
      check(v.length === 0, `${f}: axe-core on the whole page (mdBook's chrome and the lesson): ${v.length} violation(s)${v.length ? ': ' + v.join('; ') : ''}`);
      const real = problems.filter((p) => !/favicon[^ ]*\.(png|svg) net::ERR_ABORTED$/.test(p));
      check(real.length === 0, `${f}: ${real.length} console error(s) or failed request(s)${real.length ? ': ' + real.slice(0, 3).join('; ') : ''}`);
      await page.close();
    }
    // The navy (dark) theme: the lessons' text and figures keep their contrast there too.
    const navy = await browser.newContext({ viewport: { width: 390, height: 844 } });
    await navy.addInitScript(() => localStorage.setItem('mdbook-theme', 'navy'));
    for (const f of files) {
      const page = await navy.newPage();
      await page.goto(`${origin}/lessons/${f}`);
      await page.waitForFunction((sel) => [...document.querySelectorAll(sel)].every((e) => ['ready', 'error'].includes(e.dataset.state)) && document.querySelector(sel), FIGURES, { timeout: 30000 });
      await page.addScriptTag({ path: AXE });
      const v = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations.map((x) => `${x.id}: ${x.nodes.length} node(s), e.g. ${x.nodes[0]?.target.join(' ')}`));
      check(v.length === 0, `${f}, navy theme: axe-core on the whole page: ${v.length} violation(s)${v.length ? ': ' + v.join('; ') : ''}`);
      await page.close();
    }
    await navy.close();
  } finally {
    await context.close();
    close();
  }
}

/** The demo page: for each task × origin it offers, the explanation shown names only that model's mechanisms. */
async function demoPage(browser) {
  const { child, url } = await serve();
  const core = coreTasks();
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  try {
    await page.goto(`${url}/index.html`);
    for (const { task, origin } of offeredPairs()) {
      await page.evaluate(([t, o]) => {
        const el = document.querySelector('ik-demo');
        el.setAttribute('task', t);
        el.setAttribute('model', o);
      }, [task, origin]);
      await page.waitForFunction((want) => [...document.querySelectorAll('[data-explain]')].every((s) => s.dataset.shown === want), `${origin}/${task}`, { timeout: 30000 });
      const text = await page.locator('.explain').textContent();
      const want = used(factsFor(core, task, origin).f);
      const got = named(text);
      check(JSON.stringify(got) === JSON.stringify(want), `index.html, ${origin}/${task}: the explanation names ${got.join(', ') || 'no mechanism'}${JSON.stringify(got) === JSON.stringify(want) ? '' : ` (the model uses ${want.join(', ')})`}`);
    }
    // A network trained in the page with the paper's recipe: the explanation follows it (its file's settings).
    const train = (f) => page.evaluate(f);
    await train(() => {
      const fields = document.querySelector('ik-train').shadowRoot.querySelectorAll('select, input');
      for (const [i, v] of [[0, 'p-jl-1s'], [1, 'paper']]) {
        fields[i].value = v;
        fields[i].dispatchEvent(new Event('change'));
      }
      [...document.querySelector('ik-train').shadowRoot.querySelectorAll('button')].find((b) => b.textContent === 'Start').click();
    });
    await page.waitForFunction(() => [...document.querySelectorAll('[data-explain]')].every((s) => s.dataset.shown === 'trained/p-jl-1s'), null, { timeout: 60000 });
    const [text, bytes] = await train(() => [document.querySelector('.explain').textContent, Array.from(document.querySelector('ik-demo').primary.bytes)]);
    await train(() => [...document.querySelector('ik-train').shadowRoot.querySelectorAll('button')].find((b) => b.textContent === 'Pause').click());
    const want = used(factsFor(core, 'p-jl-1s', 'trained', Uint8Array.from(bytes)).f);
    const got = named(text);
    check(JSON.stringify(got) === JSON.stringify(want) && want.includes('signed dual ascent'), `index.html, a p-jl-1s network training now with the paper's recipe: the explanation names ${got.join(', ')}`);
  } finally {
    await page.close();
    child.kill();
  }
}

/** In another engine: each lesson's figures ready (and answering), timed from navigation. */
async function otherEngine(name, dir) {
  const { origin, close } = await serveDir(dir);
  const s = await Session.start(ENGINES[name]);
  try {
    await s.call('POST', '/window/rect', { width: 390, height: 844 }).catch(() => {});
    for (const f of Object.keys(TRY)) {
      await s.navigate(`${origin}/lessons/${f}`);
      const r = await waitFor(s, `const all = [...document.querySelectorAll('${FIGURES}')];
        const done = all.length > 0 && all.every((e) => e.dataset.state === 'error' || (e.dataset.state === 'ready' && (e.dataset.eeX !== undefined || e.dataset.hand !== undefined || e.dataset.v !== undefined || e.dataset.iteration !== undefined || e.dataset.pathJumps !== undefined)));
        return done && { states: all.map((e) => e.localName + ' ' + e.dataset.state), ms: performance.now() };`, 30000, `the figures of ${f}`);
      const { states, ms } = r.value;
      readyCheck(`${name} ${s.capabilities.browserVersion}, polled every 100 ms`, f, states, ms);
    }
  } finally {
    await s.close();
    close();
  }
}

async function main() {
  const [dirArg, ...engines] = process.argv.slice(2);
  const dir = path.resolve(dirArg ?? 'target/book');
  for (const e of engines) if (!ENGINES[e]) throw new Error(`unknown engine ${e}; known: ${Object.keys(ENGINES).join(', ')}`);
  if (!existsSync(path.join(dir, 'lessons'))) throw new Error(`${dir}/lessons is missing: build the book (bash scripts/check.d/38-book.sh)`);
  // The lessons' facts (paths, attributes, task names, hooks), as scripts/doc-facts.mjs checks
  // the book's top folder.
  const ctx = context();
  const src = 'docs/book/src/lessons';
  for (const f of readdirSync(path.join(ctx.root, src)).filter((x) => x.endsWith('.md')).sort()) {
    const problems = checkText(`${src}/${f}`, readFileSync(path.join(ctx.root, src, f), 'utf8'), ctx);
    check(problems.length === 0, `${src}/${f}: doc-facts finds ${problems.length} problem(s)${problems.length ? ': ' + problems.join('; ') : ''}`);
  }
  const browser = await launch();
  try {
    await lessons(browser, dir);
    await demoPage(browser);
  } finally {
    await browser.close();
  }
  for (const e of engines) await otherEngine(e, dir);
  readySummary();
}

finish('lessons test', main(), failures);
