// The page in every engine, through WebDriver: Chromium (chromedriver), Firefox ESR
// (geckodriver) and WebKitGTK, Safari's engine (WebKitWebDriver + MiniBrowser under Xvfb).
//
//   node tests/browser/engines.test.mjs [chromium firefox webkit]   (needs www/pkg)
//
// In each engine: the embedding page becomes ready and draws the heat map; a real mouse drag
// (WebDriver pointer actions) moves the target and the `p` model's hand follows it; arrow keys
// move it; touch is tried and reported; the wasm API gives the same angles as in Chromium; the
// cost of one solve() plus reading its angles and points is printed; a circle path on p-jl-4d
// (?path=circle, refined) is solved in one call with no jump. The test hooks used are the
// element's data-* attributes only. Screenshots go to target/browser/<engine>.png.
import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { OUT, serve } from './common.mjs';
import { ENGINES, KEYS, Session, settled, waitFor } from './webdriver.mjs';

const HAND_TOLERANCE_M = 0.05;
const PARITY = 1e-5;

let failures = 0;
const check = (engine, ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} [${engine}] ${what}`);
  if (!ok) failures += 1;
};

const STATE = `const d = document.querySelector('ik-demo').dataset;
  return { state: d.state, goal: [Number(d.goalX), Number(d.goalY)], ee: [Number(d.eeX), Number(d.eeY)],
           heatmap: Number(d.heatmapCount ?? 0), model: d.model, busy: d.swing !== undefined };`;

// Problems for the parity check: goal, then x, y, r per obstacle (p-jl-4d).
const PROBLEMS = [
  [1.2, 0.8, [1.0, -0.5, 0.4]],
  [-1.5, 1.1, [0.3, 1.2, 0.35, -1.0, -0.2, 0.3]],
  [0.4, -2.2, []],
  [2.6, 0.9, [1.1, 1.1, 0.4, -1.1, 1.1, 0.4, 1.1, -1.1, 0.4, -1.1, -1.1, 0.4]],
  [-0.2, 0.3, [0.9, 0.0, 0.2]],
];

// In the page: load the wasm API next to the page, solve PROBLEMS, time solve() + getters.
const API = `const [problems] = arguments;
  const mod = await import(new URL('pkg/ldl_ik.js', location.href).href);
  await mod.default();
  const bytes = new Uint8Array(await (await fetch(new URL('models/ours/p-jl-4d.safetensors', location.href))).arrayBuffer());
  const solver = mod.Solver.fromBytes(bytes);
  const thetas = problems.map(([x, y, o]) => { const s = solver.solve(x, y, new Float32Array(o)); const t = Array.from(s.theta); s.free(); return t; });
  const obstacles = new Float32Array(problems[0][2]);
  const out = new Float32Array(solver.intoLength);
  const none = new Float32Array(0);
  const row = new Float32Array(20);
  row.set([1.2, 0.8, -2.094395, 2.094395, 1.0, -0.5, 0.4, 0]);
  const ways = {
    getters: () => { const s = solver.solve(1.2, 0.8, obstacles); const t = s.theta; const p = s.points; s.free(); return t[0] + p[0]; },
    into: () => { solver.solveInto(1.2, 0.8, obstacles, none, false, out); return out[0] + out[3]; },
    forward: () => solver.forward(row)[0],
  };
  const median = (f) => {
    for (let i = 0; i < 2000; i += 1) f();
    const times = [];
    for (let round = 0; round < 7; round += 1) {
      const t0 = performance.now();
      for (let i = 0; i < 2000; i += 1) f();
      times.push((performance.now() - t0) * 1000 / 2000);
    }
    return times.sort((a, b) => a - b)[3];
  };
  // Interleaved rounds, so a burst of load on the machine hits every way alike.
  const us = { getters: [], into: [], forward: [] };
  for (let pass = 0; pass < 3; pass += 1) for (const k of Object.keys(ways)) us[k].push(median(ways[k]));
  const mid = (xs) => xs.sort((a, b) => a - b)[1];
  solver.free();
  return { thetas, perGoalUs: mid(us.getters), intoUs: mid(us.into), forwardUs: mid(us.forward) };`;

async function runEngine(name, url, reference) {
  const cfg = ENGINES[name];
  const t0 = Date.now();
  const s = await Session.start(cfg);
  const browser = `${s.capabilities.browserName} ${s.capabilities.browserVersion}`;
  console.log(`-- ${name}: ${browser}`);
  const result = { name, browser };
  try {
    await s.call('POST', '/window/rect', { width: 1280, height: 1000 }).catch(() => {});
    await s.navigate(`${url}/embed.html?task=p&model=ours&heatmap=1`);
    const ready = await waitFor(s, `const e = document.querySelector('ik-demo');
      return e && (e.dataset.state === 'ready' || e.dataset.state === 'error') && e.dataset.state;`, 60000, 'data-state');
    check(name, ready.value === 'ready', `element ready (${ready.value}) ${Date.now() - t0} ms after the driver started`);
    if (ready.value !== 'ready') return result;
    const heat = await waitFor(s, `return Number(document.querySelector('ik-demo').dataset.heatmapCount ?? 0) >= 1;`, 30000, 'the heat map');
    check(name, heat.value, `heat map drawn (data-heatmap-count >= 1, after ${heat.ms} ms)`);

    const canvas = await s.shadowElement('ik-demo', 'canvas');
    // Calibrate pixels to metres with two clicks on empty space (a click there moves the target).
    await s.pointer(canvas, 'mouse', [[60, 20, 'down'], [60, 20, 'up']]);
    const a = await settled(s, STATE);
    await s.pointer(canvas, 'mouse', [[-60, -40, 'down'], [-60, -40, 'up']]);
    const b = await settled(s, STATE);
    const scale = [(a.goal[0] - b.goal[0]) / 120, (a.goal[1] - b.goal[1]) / 60];
    const centre = [a.goal[0] - 60 * scale[0], a.goal[1] - 20 * scale[1]];
    const px = (w) => [(w[0] - centre[0]) / scale[0], (w[1] - centre[1]) / scale[1]];
    check(name, scale[0] > 0 && scale[1] < 0, `a click moves the target (x ${scale[0].toFixed(4)}, y ${scale[1].toFixed(4)} m/px)`);

    // A mouse drag from the target along an arc to (1.2, 0.8).
    const from = px(b.goal);
    const to = [1.2, 0.8];
    const steps = [[...from, 'down']];
    for (let i = 1; i <= 20; i += 1) {
      const t = i / 20;
      const w = [b.goal[0] + (to[0] - b.goal[0]) * t, b.goal[1] + (to[1] - b.goal[1]) * t + 0.4 * Math.sin(Math.PI * t)];
      steps.push([...px(w), 'move']);
    }
    steps.push([...px(to), 'up']);
    await s.pointer(canvas, 'mouse', steps);
    const dragged = await settled(s, STATE);
    const goalOff = Math.hypot(dragged.goal[0] - to[0], dragged.goal[1] - to[1]);
    const hand = Math.hypot(dragged.ee[0] - dragged.goal[0], dragged.ee[1] - dragged.goal[1]);
    check(name, goalOff < 0.03, `mouse drag put the target at (${dragged.goal.map((v) => v.toFixed(3))}), ${(goalOff * 100).toFixed(2)} cm from (1.2, 0.8)`);
    check(name, hand < HAND_TOLERANCE_M, `the hand follows: ${(hand * 100).toFixed(2)} cm from the target (model ${dragged.model})`);

    await s.sendKeys(canvas, KEYS.ArrowRight.repeat(5));
    const keyed = await settled(s, STATE);
    const dx = keyed.goal[0] - dragged.goal[0];
    check(name, Math.abs(dx - 0.1) < 1e-4, `five arrow-right presses move the target ${dx.toFixed(4)} m (0.1 expected)`);
    const scrolled = await s.run('return [window.scrollX, window.scrollY];');
    check(name, scrolled[0] === 0 && scrolled[1] === 0, `the keys did not scroll the page (${scrolled})`);

    try {
      const before = await settled(s, STATE);
      const start = px(before.goal);
      await s.pointer(canvas, 'touch', [[...start, 'down'], [start[0] + 20, start[1], 'move'], [start[0] + 40, start[1], 'up']]);
      const after = await settled(s, STATE);
      const moved = after.goal[0] - before.goal[0];
      check(name, moved > 0.5 * 40 * scale[0], `touch drag on the target moves it ${moved.toFixed(3)} m`);
      result.touch = 'tested';
    } catch (e) {
      if (!e.webdriver) throw e;
      console.log(`note [${name}] touch emulation: not available through this driver (${e.webdriver}: ${e.message.split('\n')[0]}); not tested in ${name}`);
      result.touch = `not available (${e.webdriver})`;
    }

    const api = await s.runAsync(API, PROBLEMS);
    result.perGoalUs = api.perGoalUs;
    result.thetas = api.thetas;
    result.intoUs = api.intoUs;
    result.forwardUs = api.forwardUs;
    console.log(`time [${name}] per goal: solve() + theta + points ${api.perGoalUs.toFixed(2)} µs, solveInto() ${api.intoUs.toFixed(2)} µs, network forward of one row ${api.forwardUs.toFixed(2)} µs (median of 7 rounds of 2,000, middle of 3 interleaved passes)`);
    if (reference) {
      let worst = 0;
      api.thetas.forEach((t, i) => t.forEach((v, j) => {
        const r = reference.thetas[i][j];
        worst = Math.max(worst, Math.abs(v - r) / Math.max(1, Math.abs(r)));
      }));
      check(name, worst <= PARITY, `angles match Chromium's: max |diff| ${worst.toExponential(3)} (bound ${PARITY}, relative above 1)`);
    } else {
      check(name, api.thetas.every((t) => t.length === 3 && t.every(Number.isFinite)), 'the wasm API gives finite angles');
    }
    // The path mode: a circle on p-jl-4d from the URL, refined, solved in one solvePath call.
    await s.navigate(`${url}/embed.html?task=p-jl-4d&model=ours&path=circle&refine=1`);
    const plotted = await waitFor(s, `const d = document.querySelector('ik-demo')?.dataset;
      return d && d.state === 'ready' && d.pathPlotted && [d.pathWaypoints, d.pathJumps, d.pathSolves, d.pathViolated];`, 60000, 'the path plot');
    const [waypoints, jumps, solves, violated] = plotted.value;
    result.pathJumps = jumps;
    check(name, waypoints === '121' && jumps === '0' && solves === '1',
      `path mode: a circle of ${waypoints} waypoints on p-jl-4d, refined, in ${solves} solvePath call: ${jumps} jumps > 0.5 rad, ${violated} waypoints violated`);
    const final = await settled(s, STATE);
    check(name, final.state === 'ready', `still ready at the end (${final.state})`);
    mkdirSync(OUT, { recursive: true });
    writeFileSync(path.join(OUT, `${name}.png`), await s.screenshot());
  } finally {
    await s.close();
  }
  return result;
}

async function main() {
  const wanted = process.argv.slice(2).length ? process.argv.slice(2) : Object.keys(ENGINES);
  const order = ['chromium', ...wanted.filter((e) => e !== 'chromium')]; // Chromium is the reference
  const { child, url } = await serve();
  const results = [];
  try {
    let reference = null;
    for (const name of order) {
      if (!ENGINES[name]) throw new Error(`unknown engine ${name}; known: ${Object.keys(ENGINES).join(', ')}`);
      try {
        const r = await runEngine(name, url, reference);
        if (name === 'chromium') reference = r;
        results.push(r);
      } catch (e) {
        check(name, false, `the run failed: ${e.message}`);
      }
    }
  } finally {
    child.kill();
  }
  const chrome = results.find((r) => r.name === 'chromium')?.perGoalUs;
  const f = (v, d = 2) => (v === undefined ? '–' : v.toFixed(d));
  console.log('\n| engine | browser | solve() + getters, µs | × Chromium | solveInto(), µs | forward of one row, µs | solveInto ÷ forward | touch |');
  console.log('|---|---|---:|---:|---:|---:|---:|---|');
  for (const r of results) {
    const us = r.perGoalUs;
    console.log(`| ${r.name} | ${r.browser} | ${f(us)} | ${us && chrome ? f(us / chrome) : '–'} | ${f(r.intoUs)} | ${f(r.forwardUs)} | ${r.intoUs ? f(r.intoUs / r.forwardUs) : '–'} | ${r.touch ?? '–'} |`);
  }
  console.log(`\n${failures === 0 ? 'engines: every check passed' : `engines: ${failures} check(s) FAILED`}`);
  process.exit(failures === 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
