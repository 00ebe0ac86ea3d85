// Real-browser test of the demo page: Playwright (playwright-core) driving Debian's Chromium.
//
//   node tests/browser/demo.test.mjs        (needs www/pkg from scripts/build-wasm.sh)
//
// Serves www/ with scripts/serve.py, then: drags the target with the mouse and checks the drawn
// end effector ends within 5 cm of it for the `p` model; drags an obstacle and checks the
// solution changes; switches models; uses the keyboard; turns on the heat map; checks the JS
// API's errors; loads the embedding page (the element twice plus the iframe page); measures
// per-frame times over a 5-second drag; fails on any console error, page error or failed
// request. Screenshots go to target/browser/.
//
// IK_MODEL_ORIGIN / IK_COMPARE_ORIGIN pick the model folders (default ours / paper-recipe);
// IK_MODELS_DIR serves /models/ from another folder (development, before models are committed).
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { OUT, ROOT, checker, run, waitReady, watch } from './common.mjs';

const ORIGIN = process.env.IK_MODEL_ORIGIN ?? 'ours';
const COMPARE = process.env.IK_COMPARE_ORIGIN ?? 'paper-recipe';
const TOLERANCE_M = 0.05;
const DRAG_SECONDS = 5;
const P99_BOUND_MS = 100;

const { check, failures } = checker();
const quantile = (xs, q) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? s[Math.min(s.length - 1, Math.floor(q * s.length))] : NaN;
};
const stats = (xs) =>
  `n ${xs.length}, median ${quantile(xs, 0.5).toFixed(2)} ms, p95 ${quantile(xs, 0.95).toFixed(2)} ms, ` +
  `p99 ${quantile(xs, 0.99).toFixed(2)} ms, max ${Math.max(...xs).toFixed(2)} ms`;

/** Polls `fn` in the page until it is truthy or `ms` pass; returns whether it became truthy. */
async function eventually(page, fn, arg, ms = 30000) {
  try {
    await page.waitForFunction(fn, arg, { timeout: ms });
    return true;
  } catch {
    return false;
  }
}

/** "2 of 4 (…)" → [2, 4] from the hypothesis readout, or null. */
const hypothesis = (page) =>
  page.evaluate(() => {
    const m = document.querySelector('ik-demo').shadowRoot.querySelector('[data-r=head]').textContent.match(/^(\d+) of (\d+)/);
    return m ? [Number(m[1]), Number(m[2])] : null;
  });

const data = (target, sel) => target.evaluate((sel) => ({ ...document.querySelector(sel).dataset }), sel);
const client = (page, sel, x, y) => page.evaluate(([sel, x, y]) => document.querySelector(sel).toClient(x, y), [sel, x, y]);
const frames = (page, n = 2) =>
  page.evaluate((n) => new Promise((r) => { const f = (k) => (k ? requestAnimationFrame(() => f(k - 1)) : r()); f(n); }), n);

/** A mouse drag from `from` to `to`; it ends where every arm that swings to another branch has arrived. */
async function drag(page, from, to, steps = 25) {
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(to.x, to.y, { steps });
  await page.mouse.up();
  await page.waitForFunction(() => !document.querySelector('[data-swing]'), null, { timeout: 10000 });
  await frames(page);
}

async function setRefine(page, on) {
  const box = page.locator('ik-demo input[name=refine]');
  if (on) await box.check();
  else await box.uncheck();
  await page.waitForFunction((on) => document.querySelector('ik-demo').dataset.refined === String(on), on);
}

async function select(page, name, value) {
  await page.locator(`ik-demo select[name=${name}]`).first().selectOption(value);
}

async function timedDrag(page, EL, label) {
  const d = await data(page, EL);
  const [ox, oy] = d.obstacles.split(';')[2].split(',').map(Number);
  const c = await client(page, EL, ox, oy);
  await page.evaluate(() => {
    window.__intervals = [];
    window.__recording = true;
    let last = 0;
    const tick = (t) => {
      if (last) window.__intervals.push(t - last);
      last = t;
      if (window.__recording) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  const before = (await page.evaluate(() => document.querySelector('ik-demo').frameTimes())).length;
  const n0 = Number(d.heatmapCount ?? 0);
  await page.mouse.move(c.x, c.y);
  await page.mouse.down();
  const t0 = Date.now();
  let moves = 0;
  while (Date.now() - t0 < DRAG_SECONDS * 1000) {
    const a = ((Date.now() - t0) / 1000) * Math.PI; // half a turn a second
    const p = await client(page, EL, ox + 0.5 * Math.sin(a), oy + 0.5 * (1 - Math.cos(a)));
    await page.mouse.move(p.x, p.y);
    moves += 1;
  }
  await page.mouse.up();
  const intervals = await page.evaluate(() => { window.__recording = false; return window.__intervals; });
  const work = (await page.evaluate(() => document.querySelector('ik-demo').frameTimes())).slice(before);
  const after = await data(page, EL);
  const grids = Number(after.heatmapCount ?? 0) - n0;
  console.log(`frames (${label}): ${DRAG_SECONDS} s obstacle drag, ${moves} pointer moves, ${grids} heat-map grids computed meanwhile`);
  console.log(`frames (${label}): work per frame (solve + draw): ${stats(work)}`);
  console.log(`frames (${label}): interval between animation frames: ${stats(intervals)}`);
  console.log(`frames (${label}): ${work.filter((t) => t > 16).length} of ${work.length} frames took more than 16 ms of work; ` +
    `${intervals.filter((t) => t > 17.5).length} of ${intervals.length} intervals exceeded one 60 Hz frame`);
  console.log(`frames (${label}): solve-time readout ${after.solveUs} µs per solve (a timed batch)`);
  return { work, intervals, grids };
}

async function demo(browser, url) {
  mkdirSync(OUT, { recursive: true });
  const context = await browser.newContext({ viewport: { width: 1280, height: 1000 }, deviceScaleFactor: 2 });
  const page = await context.newPage();
  const problems = [];
  watch(page, problems);
  const EL = 'ik-demo';

  await page.goto(`${url}index.html`);
  await waitReady(page, EL, `${ORIGIN}/p-jl-4d-arm`);
  check(await page.evaluate(() => crossOriginIsolated), 'page is cross-origin isolated (fine-grained timers)');

  // 0. Whole arm. The default is the whole-arm p-jl-4d-arm; its model says so and its default
  // view has no link through an obstacle. On the paper's p-jl-4d (joints only) the same view
  // draws a link through an obstacle: the panel names it and never says "all satisfied".
  {
    const readout = () => page.evaluate(() => {
      const e = document.querySelector('ik-demo');
      const t = (k) => e.shadowRoot.querySelector(`[data-r=${k}]`).textContent;
      return { model: t('model'), violations: t('violations'), free: e.dataset.wholeArmFree, links: e.dataset.linkCollision };
    });
    const arm = await readout();
    check(/collisions checked along every link/.test(arm.model), `p-jl-4d-arm: the model line says how collisions are checked ("${arm.model}")`);
    check(arm.free === 'true' && arm.violations === 'all satisfied', `p-jl-4d-arm default view: whole arm free (${arm.free}), "${arm.violations}"`);
    await select(page, 'task', 'p-jl-4d');
    await waitReady(page, EL, `${ORIGIN}/p-jl-4d`);
    const paper = await readout();
    check(/the paper's check/.test(paper.model), `p-jl-4d: the model line names the paper's check ("${paper.model}")`);
    check(paper.free === 'false' ? /^link \d crosses obstacle \d.*trained on the paper's check/.test(paper.violations) : paper.violations === 'all satisfied',
      `p-jl-4d default view: links crossing ${paper.links}, panel "${paper.violations}"`);
    check(paper.free === 'true' || paper.violations !== 'all satisfied', 'never "all satisfied" while a link crosses an obstacle');
    await select(page, 'task', 'p-jl-shelf-arm');
    await waitReady(page, EL, `${ORIGIN}/p-jl-shelf-arm`);
    const shelf = await readout();
    check(shelf.free === 'true' || /crosses the shelf/.test(shelf.violations), `p-jl-shelf-arm: "${shelf.violations}" (whole arm free ${shelf.free})`);
    const models = await page.evaluate(() => [...document.querySelector('ik-demo').shadowRoot.querySelector('select[name=model]').options].map((o) => o.value));
    check(models.join() === 'ours,compact', `a whole-arm task offers only the models trained for it: ${models.join(', ')}`);
  }

  // 1. Task p: drag the target, the drawn end effector must end within 5 cm of it.
  await select(page, 'task', 'p');
  await waitReady(page, EL, `${ORIGIN}/p`);
  {
    // The model line counts p's heads in the goal's frame by the core's rule (goalRelativeHeads).
    const line = await page.evaluate(() => document.querySelector('ik-demo').shadowRoot.querySelector('[data-r=model]').textContent);
    check(/2 heads, 1 of them with the base angle relative to the goal/.test(line), `p: the model line names its frames ("${line}")`);
  }
  for (const target of [[1.4, 1.1], [-0.9, 1.7], [0.5, -2.1]]) {
    const here = await data(page, EL);
    const a = await client(page, EL, Number(here.goalX), Number(here.goalY));
    const b = await client(page, EL, target[0], target[1]);
    await drag(page, a, b);
    const d = await data(page, EL);
    const goalMiss = Math.hypot(d.goalX - target[0], d.goalY - target[1]);
    const eeMiss = Math.hypot(d.eeX - d.goalX, d.eeY - d.goalY);
    check(goalMiss < 0.02, `target dragged to (${target}) lands at (${d.goalX}, ${d.goalY})`);
    check(eeMiss < TOLERANCE_M, `p: drawn end effector (${d.eeX}, ${d.eeY}) within 5 cm of the target: ${(eeMiss * 100).toFixed(2)} cm`);
  }

  // 1b. A click on the far side of the base: the goal opposite the hand, which no pose within a
  // jump of the arm's reaches, so the arm swings there (the base turning about π), no frame
  // moving a joint more than swingRad, the row saying how far it has to go; then it is on the goal.
  {
    const swingRad = await page.evaluate(async () => (await import('./pkg/ldl_ik.js')).swingRad());
    const here = await data(page, EL);
    const opposite = [-Number(here.goalX), -Number(here.goalY)];
    const { seen } = await page.evaluate(() => document.querySelector('ik-demo').frameMoves());
    const at = await client(page, EL, ...opposite);
    await page.mouse.click(at.x, at.y);
    let said = '';
    const swinging = await eventually(page, () => document.querySelector('ik-demo').dataset.swing !== undefined, undefined, 5000);
    if (swinging) said = await page.evaluate(() => document.querySelector('ik-demo').shadowRoot.querySelector('[data-r=head]').textContent);
    const arrived = await eventually(page, () => document.querySelector('ik-demo').dataset.swing === undefined);
    await frames(page);
    const d = await data(page, EL);
    const { moves } = await page.evaluate((since) => document.querySelector('ik-demo').frameMoves(since), seen);
    const largest = Math.max(...moves);
    const miss = Math.hypot(d.eeX - d.goalX, d.eeY - d.goalY);
    console.log(`swing: a click opposite the hand on p, ${moves.length} frames to arrive, largest ${largest.toFixed(3)} rad (swingRad ${swingRad}), then ${(miss * 100).toFixed(2)} cm off the goal; the row on the way: "${said}"`);
    check(swinging && /rad to go/.test(said) && /the arm swings to it/.test(said), `the arm swings to the goal opposite, and the row says so: "${said}"`);
    check(moves.length >= 10 && largest <= swingRad + 1e-3, `no frame of the swing moves a joint more than ${swingRad} rad: ${moves.length} frames, largest ${largest.toFixed(3)}`);
    check(arrived && miss < TOLERANCE_M, `the swing ends on the goal: ${(miss * 100).toFixed(2)} cm`);
  }

  // 2. Keyboard: arrows move the target by 2 cm, Tab moves on to the next handle.
  {
    const before = await data(page, EL);
    await page.locator('ik-demo canvas').focus();
    for (let i = 0; i < 5; i++) await page.keyboard.press('ArrowRight');
    await frames(page);
    const after = await data(page, EL);
    check(Math.abs(after.goalX - before.goalX - 0.1) < 1e-3, `arrow keys move the target: x ${before.goalX} → ${after.goalX}`);
  }

  // 2b. Self-motion: the slider turns the base joint through its whole range while the hand stays
  // on the target (wasm `project`), each pose checked; a moved target gives the network's answer.
  {
    const goal = await data(page, EL);
    let reached = 0, checked = 0, off = 0, untrue = 0;
    for (let k = 0; k <= 36; k++) {
      const angle = -Math.PI + (2 * Math.PI * k) / 36;
      await page.evaluate((a) => {
        const r = document.querySelector('ik-demo').shadowRoot.querySelector('input[name=self-motion]');
        r.value = String(a);
        r.dispatchEvent(new Event('input'));
      }, angle);
      await frames(page);
      const d = await data(page, EL);
      const row = await page.evaluate(() => document.querySelector('ik-demo').shadowRoot.querySelector('[data-r=head]').textContent);
      const value = Number(await page.evaluate(() => document.querySelector('ik-demo').shadowRoot.querySelector('input[name=self-motion]').value));
      if (!/^self-motion: /.test(row)) untrue += 1;
      if (/re-closed on the target/.test(row)) {
        reached += 1;
        if (Math.abs(Number(d.theta.split(',')[0]) - value) > 1e-3 || Number(d.error) > 1e-3) off += 1;
        if (d.feasible === 'true' || d.feasible === 'false') checked += 1;
      }
    }
    check(reached >= 10 && off === 0, `self-motion: across the base's range the hand stays within 1 mm of the target (${reached} of 37 angles reach it, ${off} off)`);
    check(checked === reached && untrue === 0, `self-motion: every pose shown is checked and the hypothesis row says what it is (${untrue} rows say otherwise)`);
    await page.locator('ik-demo canvas').focus();
    await page.keyboard.press('ArrowLeft');
    await frames(page);
    const row = await page.evaluate(() => document.querySelector('ik-demo').shadowRoot.querySelector('[data-r=head]').textContent);
    check(!/^self-motion/.test(row), `a moved target ends self-motion: "${row}" (target ${goal.goalX}, ${goal.goalY})`);
  }

  // 3. Task p-jl-4d: dragging an obstacle changes the solution; the keyboard moves an obstacle.
  await select(page, 'task', 'p-jl-4d');
  await waitReady(page, EL, `${ORIGIN}/p-jl-4d`);
  {
    const before = await data(page, EL);
    const [ox, oy] = before.obstacles.split(';')[0].split(',').map(Number);
    const th = before.theta.split(',').map(Number);
    // Onto the arm's elbow p2 (a checked point), so the old answer would collide.
    const p1 = [Math.cos(th[0]), Math.sin(th[0])];
    const dest = [p1[0] + Math.cos(th[0] + th[1]), p1[1] + Math.sin(th[0] + th[1])];
    await drag(page, await client(page, EL, ox, oy), await client(page, EL, dest[0], dest[1]));
    const after = await data(page, EL);
    const [nx, ny] = after.obstacles.split(';')[0].split(',').map(Number);
    check(Math.hypot(nx - dest[0], ny - dest[1]) < 0.02, `obstacle 1 dragged from (${ox}, ${oy}) to (${nx}, ${ny})`);
    const dTheta = Math.max(...after.theta.split(',').map((t, j) => Math.abs(t - th[j])));
    check(dTheta > 0.01, `the solution changes when the obstacle moves: max |Δθ| ${dTheta.toFixed(3)} rad`);

    // The drag selected obstacle 1; Shift+Tab goes back to the target, Tab on to obstacle 1 again.
    await page.locator('ik-demo canvas').focus();
    await page.keyboard.press('Shift+Tab');
    await frames(page);
    const atGoal = (await data(page, EL)).selected;
    await page.keyboard.press('Tab');
    await page.keyboard.press('Shift+ArrowUp');
    await page.keyboard.press('+');
    await frames(page);
    const keyed = await data(page, EL);
    const o = keyed.obstacles.split(';')[0].split(',').map(Number);
    check(atGoal === '0' && keyed.selected === '1', `Shift+Tab selects the target, Tab obstacle 1 (selected ${atGoal} → ${keyed.selected})`);
    check(Math.abs(o[1] - ny - 0.1) < 1e-3 && Math.abs(o[2] - 0.42) < 1e-3, `Shift+↑ moves obstacle 1 by 10 cm, + grows it by 2 cm: ${keyed.obstacles.split(';')[0]}`);
  }

  // 3b. Continuity: drag the target around a 2 m circle in 60 steps; the arm must not flip
  // between solution branches (a joint moving more than 0.5 rad from one frame to the next),
  // refine off and on. Where its branch ends it swings to another over several frames.
  const moves = (since) => page.evaluate((since) => document.querySelector('ik-demo').frameMoves(since), since);
  const swingRad = await page.evaluate(async () => (await import('./pkg/ldl_ik.js')).swingRad());
  for (const refine of [false, true]) {
    await setRefine(page, refine);
    const centre = [0.9, 0.9];
    const at = (k) => [centre[0] + Math.cos((2 * Math.PI * k) / 60), centre[1] + Math.sin((2 * Math.PI * k) / 60)];
    const here = await data(page, EL);
    await drag(page, await client(page, EL, Number(here.goalX), Number(here.goalY)), await client(page, EL, ...at(0)));
    const start = await client(page, EL, ...at(0));
    await page.mouse.move(start.x, start.y);
    await page.mouse.down();
    const { seen: first } = await moves(0);
    let prev = (await data(page, EL)).theta.split(',').map(Number);
    let largest = 0;
    let picked = 0;
    let untrue = 0;
    let unsaid = 0;
    let swung = 0;
    let largestSaid = '';
    let seen = first;
    for (let k = 1; k <= 60; k += 1) {
      const c = await client(page, EL, ...at(k));
      await page.mouse.move(c.x, c.y);
      await frames(page);
      // One read of the hooks, the row and the frame count: a swing goes on from frame to frame.
      const { d, headText, now } = await page.evaluate((sel) => {
        const e = document.querySelector(sel);
        return { d: { ...e.dataset }, headText: e.shadowRoot.querySelector('[data-r=head]').textContent, now: e.frameMoves().seen };
      }, EL);
      const ran = now - seen;
      seen = now;
      const theta = d.theta.split(',').map(Number);
      // The hypothesis row says how the arm was picked: nearest the last pose while dragging,
      // or on its way to another branch where that was a jump away.
      picked += d.pick === 'nearest' || d.pick === 'swing' ? 1 : 0;
      swung += d.swing !== undefined ? 1 : 0;
      const says = headText.includes('the arm swings to it') ? 'swing' : headText.includes('nearest the last pose') ? 'nearest' : headText.includes('lowest error') ? 'best' : '?';
      untrue += says === (refine ? d.networkPick : d.pick) ? 0 : 1; // the row names the network's pick
      const toGo = Number(/([\d.]+) rad to go/.exec(headText)?.[1]);
      untrue += d.swing === undefined || Math.abs(toGo - Number(d.swing)) < 0.006 ? 0 : 1;
      const change = Math.max(...theta.map((t, j) => { const d = Math.abs(t - prev[j]) % (2 * Math.PI); return Math.min(d, 2 * Math.PI - d); }));
      if (change > largest) [largest, largestSaid] = [change, headText];
      // The page says how far its arm moved since the last frame, and says so in words where
      // that is a jump; here one frame ran since the last step, so that is this step's move.
      const said = Number(d.change);
      if (ran === 1) unsaid += Math.abs(said - change) < 1e-3 && headText.includes('the arm jumped') === said > 0.5 ? 0 : 1;
      prev = theta;
    }
    await page.mouse.up();
    // Let go mid-swing, the arm goes on to the branch it swings to, and there reaches the goal.
    const arrived = await eventually(page, () => document.querySelector('ik-demo').dataset.swing === undefined);
    const end = await data(page, EL);
    const { moves: all } = await moves(first);
    const flips = all.filter((m) => m > 0.5).length;
    const largestFrame = Math.max(...all);
    // Once the drag rests, the solve-time row times what its frames ran: solveDrag from the pose.
    const timeRow = () => document.querySelector('ik-demo').shadowRoot.querySelector('[data-r=time]').textContent;
    const timedNear = await eventually(page, () => /µs per solve \(.*from the last pose\)/.test(document.querySelector('ik-demo').shadowRoot.querySelector('[data-r=time]').textContent));
    check(timedNear, `the solve-time row times the drag's solve, from the last pose: "${await page.evaluate(timeRow)}"`);
    console.log(`continuity: 60-step circle drag (2 m across) on p-jl-4d, refine ${refine ? 'on' : 'off'}: ${flips} flips > 0.5 rad in ${all.length} frames (largest frame ${largestFrame.toFixed(3)} rad, largest step ${largest.toFixed(3)} rad); ${swung} of 60 steps swinging to another branch; the row at the largest step: "${largestSaid}"`);
    check(picked >= 50, `while dragging the arm is the feasible pose nearest the last one, or on its way to another (${picked} of 60 frames)`);
    check(untrue === 0, `the hypothesis row says how each frame's arm was picked, and how far a swing has to go (${untrue} of 60 frames say otherwise)`);
    check(unsaid === 0, `data-change is the arm's move from the last frame, and the hypothesis row says where it jumped (${unsaid} frames say otherwise)`);
    // No frame moves a joint more than a jump, refined or not (the issue measured 35 flips of
    // 60 before continuity; the network alone then flipped once where its branch ends, at step
    // 23, tests/path.rs a_drag_swings_where_its_branch_ends): a swing turns each joint at most
    // swingRad a frame.
    check(flips === 0, `the arm follows the circle without flipping branch: ${flips} flips in ${all.length} frames`);
    check(largestFrame <= 0.5, `no frame moved a joint more than 0.5 rad (largest ${largestFrame.toFixed(3)}; a swing moves at most ${swingRad.toFixed(2)})`);
    check(arrived && Number(end.error) < 0.01, `let go, the arm ends its swing on the goal: error ${(Number(end.error) * 100).toFixed(2)} cm`);
  }
  await setRefine(page, false);
  {
    // The path mode's jump threshold and count are the core's: the page keeps no copy.
    const [copy, core] = await page.evaluate(async () => {
      const [path, glue] = await Promise.all([import('./ik/path.js'), import('./pkg/ldl_ik.js')]);
      return ['JUMP_RAD' in path || 'countJumps' in path, glue.jumpRad()];
    });
    check(!copy && core === 0.5, `ik/path.js keeps no jump threshold of its own (the core's is ${core} rad)`);
  }

  // 4. Switch models, then overlay the other one.
  {
    const ours = await data(page, EL);
    await select(page, 'model', COMPARE);
    await waitReady(page, EL, `${COMPARE}/p-jl-4d`);
    const other = await data(page, EL);
    check(other.goalX === ours.goalX && other.obstacles === ours.obstacles, 'switching models keeps the target and obstacles');
    check(other.theta !== ours.theta, `the ${COMPARE} model answers differently: θ ${ours.theta} → ${other.theta}`);
    await select(page, 'compare', ORIGIN);
    await page.waitForFunction(() => document.querySelector('ik-demo').dataset.compareEeX !== undefined);
    const both = await data(page, EL);
    // The overlay's first frame is a fresh solve (its own last pose starts it from then on); the
    // primary arm got where it is by continuity, so compare with the model solved afresh.
    const fresh = await page.evaluate(async ({ origin, d }) => {
      const { Solver } = await import('./pkg/ldl_ik.js');
      const bytes = new Uint8Array(await (await fetch(`models/${origin}/p-jl-4d.safetensors`)).arrayBuffer());
      const s = Solver.fromBytes(bytes, 'p-jl-4d');
      const obstacles = new Float32Array(d.obstacles.split(';').flatMap((o) => o.split(',').map(Number)));
      const sol = s.solve(Number(d.goalX), Number(d.goalY), obstacles);
      const x = sol.points[4];
      sol.free();
      s.free();
      return x;
    }, { origin: ORIGIN, d: both });
    check(Math.abs(both.compareEeX - fresh) < 1e-3, `compare overlay draws the ${ORIGIN} arm: its end effector ${both.compareEeX} = ${fresh.toFixed(4)} (solved afresh)`);
    await select(page, 'model', ORIGIN);
    await select(page, 'compare', COMPARE);
    await waitReady(page, EL, `${ORIGIN}/p-jl-4d`);
  }

  // 4b. Refinement: the toggle is offered, the refined and network-only arms are drawn together,
  // and the hypothesis readout names the network's head (never more than the heads) apart from
  // the refinement's start.
  {
    const refineRow = page.locator('ik-demo label:has(input[name=refine])');
    check(await refineRow.isVisible(), 'the refine toggle is offered');
    await page.locator('ik-demo input[name=refine]').check();
    check(await eventually(page, () => document.querySelector('ik-demo').dataset.refined === 'true'), 'refine on: the element reports refined frames');
    await frames(page);
    const r = await data(page, EL);
    check(r.networkEeX !== undefined, `refine on: network-only arm drawn too (hand at ${r.networkEeX}, ${r.networkEeY})`);
    check(Number(r.error) <= Number(r.networkError) + 1e-6, `refined error ${(r.error * 1000).toFixed(3)} mm ≤ network alone ${(r.networkError * 1000).toFixed(3)} mm`);
    check(Number(r.error) < 1e-3 && r.feasible === 'true', `refined ${ORIGIN} answer is within 1 mm and feasible (${(r.error * 1000).toFixed(4)} mm, feasible ${r.feasible})`);
    const hyp = await hypothesis(page);
    check(hyp && hyp[1] === Number(r.heads) && hyp[0] >= 1 && hyp[0] <= hyp[1] && Number(r.head) === hyp[0] - 1,
      `hypothesis readout ${hyp?.join(' of ')} (data-head ${r.head}, ${r.heads} heads)`);
    const START = /^((hypothesis|mirror of hypothesis|restart) \d+|the previous pose)$/;
    const headText = await page.evaluate(() => document.querySelector('ik-demo').shadowRoot.querySelector('[data-r=head]').textContent);
    check(START.test(r.start) && headText.endsWith(`refined from ${r.start}`), `the refinement start is named apart: "${headText}"`);
    // Refinement step by step: the iterates of the same refinement, the last one the answer.
    await page.locator('ik-demo input[name=steps]').check();
    check(await eventually(page, () => Number(document.querySelector('ik-demo').dataset.refineSteps) >= 1), 'steps on: the element reports the refinement\'s iterates');
    const st = await data(page, EL);
    check(Math.abs(Number(st.stepError) - Number(st.error)) < 1e-5, `the last iterate is the answer: error ${st.stepError} m = ${st.error} m (${st.refineSteps} iterates)`);
    // Moved by the keyboard (frames that would warm-start from the last pose), the arm is still
    // the refinement whose steps are shown: its last iterate, angle for angle.
    await page.locator('ik-demo canvas').focus();
    for (let i = 0; i < 8; i++) await page.keyboard.press('Shift+ArrowLeft');
    await frames(page);
    const moved = await page.evaluate(() => {
      const d = document.querySelector('ik-demo');
      const { steps } = d;
      const k = steps.n - 1;
      return {
        start: d.dataset.start, chosen: steps.chosen, ee: [Number(d.dataset.eeX), Number(d.dataset.eeY)],
        last: [steps.points[6 * k + 4], steps.points[6 * k + 5]], error: d.dataset.error, stepError: d.dataset.stepError,
      };
    });
    const apart = Math.hypot(moved.ee[0] - moved.last[0], moved.ee[1] - moved.last[1]);
    check(moved.start === moved.chosen && apart < 2e-4 && Math.abs(Number(moved.stepError) - Number(moved.error)) < 1e-5,
      `after moving the target the arm is the refinement shown: refined from "${moved.start}" (steps kept "${moved.chosen}"), hand ${(apart * 1000).toFixed(3)} mm from the last iterate's, error ${moved.error} m = ${moved.stepError} m`);
    await page.locator('ik-demo input[name=step]').fill('0');
    check(await eventually(page, () => document.querySelector('ik-demo').dataset.stepError !== undefined && Number(document.querySelector('ik-demo').shadowRoot.querySelector('input[name=step]').value) === 0), 'the slider shows the first iterate');
    // The text is redrawn on the next frame: wait for it (it never says so if the first iterate is not the start).
    const saysStart = await eventually(page, () => /before any step: error/.test(document.querySelector('ik-demo').shadowRoot.querySelector('.step-text').textContent));
    const first = await data(page, EL);
    const stepWords = await page.evaluate(() => document.querySelector('ik-demo').shadowRoot.querySelector('.step-text').textContent);
    check(saysStart, `the first iterate is the start before any step: "${stepWords}" (error ${first.stepError} m)`);
    await page.locator('ik-demo input[name=steps]').uncheck();
    check(await eventually(page, () => document.querySelector('ik-demo').dataset.refineSteps === undefined), 'steps off: no iterates reported');
    // The compact model (the fast refinement start): a cruder network answer, refined the same way.
    await select(page, 'model', 'compact');
    await waitReady(page, EL, 'compact/p-jl-4d');
    await frames(page);
    const c = await data(page, EL);
    check(c.networkEeX !== undefined && Number(c.error) <= Number(c.networkError) + 1e-6 && Number(c.error) < 1e-3,
      `compact model + refine: ${(c.error * 1000).toFixed(3)} mm, its network alone ${(c.networkError * 1000).toFixed(1)} mm`);
    check(START.test(c.start) && Number(c.head) < Number(c.heads), `compact: head ${c.head} < ${c.heads} heads, refined from ${c.start}`);
    await select(page, 'model', ORIGIN);
    await waitReady(page, EL, `${ORIGIN}/p-jl-4d`);
    await page.locator('ik-demo input[name=refine]').uncheck();
    check(await eventually(page, () => document.querySelector('ik-demo').dataset.refined === 'false'), 'refine off: network-only frames again');
    check((await data(page, EL)).start === undefined, 'refine off: no refinement start reported');
  }

  // 4c. Obstacles the arm touches come from wasm (Solution.obstacleHits): one flag per obstacle,
  // and one set exactly when a checked point collides.
  {
    const d = await data(page, EL);
    const hits = d.obstacleHits.split(',').map(Number);
    const count = d.obstacles.split(';').length;
    check(hits.length === count, `obstacle hits: one per obstacle (${hits.length} for ${count})`);
    check(hits.some(Boolean) === (d.collision.split(',').map(Number).some(Boolean)), `obstacle hits ${d.obstacleHits} agree with the collision flags ${d.collision}`);
  }

  // 5. Heat map: computed in the worker, recomputed when an obstacle moves.
  {
    await page.locator('ik-demo input[name=heatmap]').check();
    check(await eventually(page, () => Number(document.querySelector('ik-demo').dataset.heatmapCount) >= 1), 'heat map: a first grid arrives');
    const n0 = Number((await data(page, EL)).heatmapCount);
    const d = await data(page, EL);
    const [ox, oy] = d.obstacles.split(';')[1].split(',').map(Number);
    await drag(page, await client(page, EL, ox, oy), await client(page, EL, ox - 0.3, oy + 0.2));
    const again = await eventually(page, (n) => Number(document.querySelector('ik-demo').dataset.heatmapCount) > n, n0);
    check(again, `heat map recomputed after the obstacle moved (${n0} → ${(await data(page, EL)).heatmapCount} grids)`);
  }

  // 6. The JS API rejects bad input with clear errors.
  {
    const errs = await page.evaluate(async (origin) => {
      const { Solver } = await import('./pkg/ldl_ik.js');
      const bytes = new Uint8Array(await (await fetch(`models/${origin}/p-jl-4d.safetensors`)).arrayBuffer());
      const s = Solver.fromBytes(bytes, 'p-jl-4d');
      const tryIt = (f) => { try { f(); return 'no error'; } catch (e) { return `${e.constructor.name}: ${e.message}`; } };
      const ok = s.forward(new Float32Array(40)).length;
      return {
        forwardOk: ok,
        malformed: tryIt(() => Solver.fromBytes(new Uint8Array([1, 2, 3]), 'p')),
        task: tryIt(() => Solver.fromBytes(bytes, 'q')),
        rows: tryIt(() => s.forward(new Float32Array(21))),
        nan: tryIt(() => s.solve(NaN, 0, new Float32Array())),
        five: tryIt(() => s.solve(1, 1, new Float32Array(15).fill(0.5))),
        radius: tryIt(() => s.solve(1, 1, new Float32Array([1, 1, -0.2]))),
        triples: tryIt(() => s.solve(1, 1, new Float32Array([1, 1]))),
      };
    }, ORIGIN);
    check(errs.forwardOk === 6, `forward on 2 rows gives 6 angles`);
    for (const [k, v] of Object.entries(errs)) {
      if (k === 'forwardOk') continue;
      check(v.startsWith('Error: '), `bad input (${k}) → ${v}`);
    }
  }

  await page.locator('ik-demo canvas').blur();
  await frames(page, 4);
  await page.screenshot({ path: path.join(OUT, 'demo.png'), fullPage: false });
  console.log(`screenshot: ${path.relative(ROOT, path.join(OUT, 'demo.png'))}`);

  // 7. Frame times during a scripted 5-second obstacle drag, heat map off, then on.
  {
    await page.locator('ik-demo input[name=heatmap]').uncheck();
    const off = await timedDrag(page, EL, 'heat map off');
    await page.locator('ik-demo input[name=heatmap]').check();
    const on = await timedDrag(page, EL, 'heat map on');
    // The whole-arm default: every link checked against every obstacle in the solve and the panel.
    const task = (await data(page, EL)).model.split('/')[1];
    await select(page, 'task', 'p-jl-4d-arm');
    await waitReady(page, EL, `${ORIGIN}/p-jl-4d-arm`);
    const arm = await timedDrag(page, EL, 'p-jl-4d-arm, heat map on');
    console.log(`frames: work per frame while dragging on p-jl-4d-arm: median ${quantile(arm.work, 0.5).toFixed(2)} ms (issue 13's target: under 2 ms)`);
    await select(page, 'task', task);
    await waitReady(page, EL, `${ORIGIN}/${task}`);
    for (const [what, r] of [['heat map off', off], ['heat map on', on], ['p-jl-4d-arm, heat map on', arm]]) {
      check(r.work.length > 50, `${what}: at least 50 frames drawn during the drag (${r.work.length})`);
      check(quantile(r.work, 0.99) < P99_BOUND_MS, `${what}: p99 work per frame < ${P99_BOUND_MS} ms`);
      check(quantile(r.intervals, 0.99) < 2 * P99_BOUND_MS, `${what}: p99 frame interval < ${2 * P99_BOUND_MS} ms`);
    }
    check(on.grids > 5, `heat map recomputed while the obstacle moved (${on.grids} grids)`);
  }

  // 7b. Touch: a finger drags the target (pointer events from touch), on a phone-sized page.
  {
    const phone = await browser.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 3, hasTouch: true, isMobile: true });
    const tp = await phone.newPage();
    watch(tp, problems);
    await tp.goto(`${url}index.html?task=p-jl`);
    await waitReady(tp, EL, `${ORIGIN}/p-jl`);
    await tp.locator('ik-demo canvas').scrollIntoViewIfNeeded();
    const d = await data(tp, EL);
    const a = await client(tp, EL, Number(d.goalX), Number(d.goalY));
    const b = await client(tp, EL, -1.0, 1.2);
    const cdp = await phone.newCDPSession(tp);
    const touch = (type, p) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: p ? [{ x: p.x, y: p.y }] : [] });
    await touch('touchStart', a);
    for (let k = 1; k <= 12; k++) await touch('touchMove', { x: a.x + ((b.x - a.x) * k) / 12, y: a.y + ((b.y - a.y) * k) / 12 });
    await touch('touchEnd');
    await frames(tp);
    const t = await data(tp, EL);
    check(Math.hypot(Number(t.goalX) + 1.0, Number(t.goalY) - 1.2) < 0.03, `touch drag moves the target to (${t.goalX}, ${t.goalY})`);
    await tp.screenshot({ path: path.join(OUT, 'phone.png') });
    console.log(`screenshot: ${path.relative(ROOT, path.join(OUT, 'phone.png'))}`);
    await phone.close();
  }

  // 8. Embedding: the element twice on one page, and the iframe page.
  {
    const embed = await context.newPage();
    watch(embed, problems);
    await embed.setViewportSize({ width: 1280, height: 1300 });
    await embed.goto(`${url}embed-test.html`);
    await waitReady(embed, '#first', `${ORIGIN}/p-jl-4d`);
    await waitReady(embed, '#second', `${COMPARE}/p-jl`);
    const frame = embed.frames().find((f) => f.url().includes('embed.html'));
    await waitReady(frame, 'ik-demo', `${ORIGIN}/p-jl-4s`);
    const second0 = await data(embed, '#second');
    const first0 = await data(embed, '#first');
    const from = await client(embed, '#first', Number(first0.goalX), Number(first0.goalY));
    const to = await client(embed, '#first', -1.0, -1.5);
    await drag(embed, from, to);
    const first1 = await data(embed, '#first');
    const second1 = await data(embed, '#second');
    check(Math.hypot(Number(first1.goalX) + 1.0, Number(first1.goalY) + 1.5) < 0.02, `first element: target dragged to (${first1.goalX}, ${first1.goalY})`);
    check(second1.goalX === second0.goalX && second0.goalX === '-1.2000', 'second element keeps its own target (goal attribute)');
    check(second1.compareEeX !== undefined, 'second element overlays the compared model');
    const f = await data(frame, 'ik-demo');
    check(f.goalX === '0.2000' && f.goalY === '2.2000', 'iframe page reads its URL parameters');
    await frames(embed, 4);
    await embed.screenshot({ path: path.join(OUT, 'embed-test.png'), fullPage: true });
    console.log(`screenshot: ${path.relative(ROOT, path.join(OUT, 'embed-test.png'))}`);
  }

  // 9. The README's screenshot (docs/demo.png is a copy of this file).
  {
    const shot = await browser.newContext({ viewport: { width: 1240, height: 1000 }, deviceScaleFactor: 1 });
    const sp = await shot.newPage();
    watch(sp, problems);
    await sp.goto(`${url}index.html?task=p-jl-4d&compare=${COMPARE}&heatmap=1&goal=0.45,2.1`);
    await waitReady(sp, EL, `${ORIGIN}/p-jl-4d`);
    await sp.waitForFunction(() => Number(document.querySelector('ik-demo').dataset.heatmapCount) >= 1, null, { timeout: 30000 });
    await frames(sp, 4);
    const box = await sp.locator('.card').first().boundingBox();
    await sp.screenshot({ path: path.join(OUT, 'demo-card.png'), fullPage: true, clip: box });
    console.log(`screenshot: ${path.relative(ROOT, path.join(OUT, 'demo-card.png'))} (the README's docs/demo.png)`);
    await shot.close();
  }

  check(problems.length === 0, `no console errors, page errors or failed requests${problems.length ? ':\n  ' + problems.join('\n  ') : ''}`);
}

run('browser test', demo, failures);
