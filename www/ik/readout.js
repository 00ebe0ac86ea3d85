// The live readout (panel text) and the test hooks (data-* attributes on the element, in metres):
// both written from one frame's solutions, every value as text.
import { fmtLen, hypothesisText, modelText, multiplierRows, otherText, timeText, violationText } from './format.js';
import { h } from './panel.js';

/** The panel's per-model facts: the model line, which rows show, the multipliers. */
export function renderModel(ui, solver, ghost) {
  ui.r.model.textContent = modelText(solver);
  ui.headRows.forEach((e) => (e.hidden = solver.heads < 2));
  ui.ghostRows.forEach((e) => (e.hidden = !ghost));
  ui.ghostKey.hidden = !ghost;
  ui.ghostName.textContent = ghost ? `compared: ${ghost.label}` : '';
  const lambda = [...solver.multipliers];
  if (!lambda.length) {
    ui.mult.replaceChildren(h('span', { className: 'none' }, 'This file stores no multipliers.'));
    return;
  }
  const rows = multiplierRows(lambda, solver.constraintNames);
  ui.mult.replaceChildren(
    ...rows.flatMap(({ label, share, text }) => {
      const fill = h('i');
      fill.style.width = `${share.toFixed(1)}%`; // CSSOM, not a style="" attribute: allowed under a strict CSP
      return [h('span', {}, label), h('span', { className: 'bar' }, fill), h('span', {}, text)];
    }),
  );
}

/**
 * One frame's readout. `f`: `{ sol, netSol, ghostSol, ghostLabel, heads, times, scene, radiusFocused }`;
 * `sol.head` is the network's hypothesis and `sol.start` the refinement's start (when refined).
 */
export function renderFrame(ui, f) {
  const { sol, netSol, ghostSol, scene } = f;
  ui.r.error.textContent = fmtLen(sol.error);
  ui.r.error.className = sol.error < 0.01 ? 'ok' : 'bad';
  const v = violationText(sol.jointLimit, sol.collision);
  ui.r.violations.textContent = v.text;
  ui.r.violations.className = v.ok ? 'ok' : 'bad';
  const t = timeText(f.times, !!netSol);
  ui.r.time.textContent = t.text;
  // One head has nothing to choose; with refinement the row says where it started.
  ui.headRows.forEach((e) => (e.hidden = f.heads < 2 && !netSol));
  ui.r.head.textContent = hypothesisText(sol.head, f.heads, sol.start);
  ui.netRows.forEach((e) => (e.hidden = !netSol));
  ui.netKey.hidden = !netSol;
  if (netSol) ui.r.net.textContent = `${otherText(netSol)}, ${netSol.us.toFixed(0)} µs`;
  if (ghostSol) ui.r.ghost.textContent = `${f.ghostLabel}: ${otherText(ghostSol)}`;
  const sel = scene.selectedObstacle;
  ui.add.disabled = scene.dynamic.length >= scene.maxDynamic;
  ui.add.title = scene.maxDynamic ? `up to ${scene.maxDynamic} obstacles` : 'this task was trained with fixed obstacles only';
  ui.remove.disabled = !sel;
  ui.radius.disabled = !sel;
  if (sel && !f.radiusFocused) ui.radius.value = String(sel[2]);
  ui.radiusOut.textContent = sel ? `${sel[2].toFixed(2)} m` : '(select a movable obstacle)';
  return t.mean;
}

const pair = (d, prefix, s) => {
  if (s) {
    d[`${prefix}EeX`] = s.points[4].toFixed(4);
    d[`${prefix}EeY`] = s.points[5].toFixed(4);
  } else {
    delete d[`${prefix}EeX`];
    delete d[`${prefix}EeY`];
  }
};

/** Test hooks: what is drawn, in metres (data-ee-x, data-error, data-theta, …), and the flags from wasm. */
export function writeHooks(d, { sol, netSol, ghostSol, scene, meanUs }) {
  d.eeX = sol.points[4].toFixed(4);
  d.eeY = sol.points[5].toFixed(4);
  d.goalX = scene.goal[0].toFixed(4);
  d.goalY = scene.goal[1].toFixed(4);
  d.error = sol.error.toFixed(5);
  d.feasible = String(sol.feasible);
  d.collision = Array.from(sol.collision).join(',');
  d.obstacleHits = Array.from(sol.obstacleHits).join(',');
  d.theta = Array.from(sol.theta, (t) => t.toFixed(4)).join(',');
  d.obstacles = scene.dynamic.map((o) => o.map((v) => v.toFixed(3)).join(',')).join(';');
  d.solveUs = meanUs.toFixed(1);
  d.selected = String(scene.selected);
  d.refined = String(!!netSol);
  d.head = String(sol.head);
  if (netSol) {
    d.start = String(sol.start);
    d.networkEeX = netSol.points[4].toFixed(4);
    d.networkEeY = netSol.points[5].toFixed(4);
    d.networkError = netSol.error.toFixed(5);
  } else {
    delete d.start;
    delete d.networkEeX;
    delete d.networkEeY;
    delete d.networkError;
  }
  pair(d, 'compare', ghostSol);
}
