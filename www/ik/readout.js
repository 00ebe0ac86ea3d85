// The live readout (panel text) and the test hooks (data-* attributes on the element, in metres):
// both written from one frame's solutions, every value as text.
import { fmtLen, hypothesisShown, hypothesisText, modelText, multiplierRows, otherText, timeText, verdictText, violationText } from './format.js';
import { h } from './panel.js';

/** The panel's per-model facts: the model line, which rows show, the multipliers. */
export function renderModel(ui, solver, ghost) {
  ui.r.model.textContent = modelText(solver);
  ui.headRows.forEach((e) => (e.hidden = !hypothesisShown(solver.heads, false, false)));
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
 * One frame's readout. `f`: `{ sol, netSol, ghostSol, ghostLabel, heads, timed, scene, reach,
 * nStatic, collisionModel, radiusFocused, compactAlone }`; `sol.head` is the network's hypothesis and `sol.start`
 * the refinement's start (when refined). Returns the announcement for the live region: what a
 * screen reader should hear when it changes (feasible or not, the error's band, a verdict).
 */
export function renderFrame(ui, f) {
  const { sol, netSol, ghostSol, scene } = f;
  ui.r.error.textContent = fmtLen(sol.error);
  ui.r.error.className = sol.error < 0.01 ? 'ok' : 'bad';
  const v = violationText(sol, { nStatic: f.nStatic, nDynamic: scene.dynamic.length, collision: f.collisionModel });
  ui.r.violations.textContent = v.text;
  ui.r.violations.className = v.ok ? 'ok' : 'bad';
  const verdict = verdictText(scene.goal, f.reach, sol, !!netSol, f.nStatic, scene.dynamic.length);
  ui.verdict.textContent = verdict ?? '';
  ui.verdict.hidden = !verdict;
  ui.hint.hidden = !f.compactAlone;
  ui.r.time.textContent = timeText(f.timed, !!netSol);
  // The hypothesis is the network's (netSol), not the refinement's start index.
  const swinging = sol.swing !== undefined;
  ui.headRows.forEach((e) => (e.hidden = !hypothesisShown(f.heads, !!netSol, !!sol.jumped || swinging)));
  const network = netSol ?? sol;
  const moved = swinging
    ? { swing: sol.swing, nearest: sol.nearestPoseChange, ended: sol.branchEnded }
    : sol.jumped ? { rad: sol.change, pick: sol.pick, nearest: sol.nearestPoseChange, ended: sol.branchEnded } : null;
  ui.r.head.textContent = hypothesisText(network.head, f.heads, sol.start, network.pick, network.mirror, moved, network.fold, network.aimOffset, network.atLimit, network.cleared);
  ui.netRows.forEach((e) => (e.hidden = !netSol));
  ui.netKey.hidden = !netSol;
  if (netSol) ui.r.net.textContent = otherText(netSol);
  if (ghostSol) ui.r.ghost.textContent = `${f.ghostLabel}: ${otherText(ghostSol)}`;
  const sel = scene.selectedObstacle;
  ui.add.disabled = scene.dynamic.length >= scene.maxDynamic;
  ui.add.title = scene.maxDynamic ? `up to ${scene.maxDynamic} obstacles` : 'this task was trained with fixed obstacles only';
  ui.remove.disabled = !sel;
  ui.radius.disabled = !sel;
  if (sel && !f.radiusFocused) ui.radius.value = String(sel[2]);
  ui.radiusOut.textContent = sel ? `${sel[2].toFixed(2)} m` : '(select a movable obstacle)';
  return announcement(sol, v, verdict);
}

/** The live region's text: changes only with feasibility, the error band or the verdict, not every frame. */
export function announcement(sol, v, verdict) {
  const band = sol.error < 0.001 ? 'under 1 mm' : sol.error < 0.01 ? 'under 1 cm' : sol.error < 0.1 ? 'under 10 cm' : 'over 10 cm';
  return `${v.ok ? 'All constraints satisfied' : `Constraint broken: ${v.text}`}; hand ${band} from the target${verdict ? `; ${verdict}` : ''}.`;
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
export function writeHooks(d, { sol, netSol, ghostSol, scene, timed }) {
  d.eeX = sol.points[4].toFixed(4);
  d.eeY = sol.points[5].toFixed(4);
  d.goalX = scene.goal[0].toFixed(4);
  d.goalY = scene.goal[1].toFixed(4);
  d.error = sol.error.toFixed(5);
  d.feasible = String(sol.feasible);
  d.collision = Array.from(sol.collision).join(',');
  d.linkCollision = Array.from(sol.linkCollision).join(',');
  d.wholeArmFree = String(sol.wholeArmFree);
  d.obstacleHits = Array.from(sol.obstacleHits).join(',');
  d.theta = Array.from(sol.theta, (t) => t.toFixed(4)).join(',');
  d.obstacles = scene.dynamic.map((o) => o.map((v) => v.toFixed(3)).join(',')).join(';');
  if (timed) d.solveUs = timed.us.toFixed(2);
  else delete d.solveUs;
  d.selected = String(scene.selected);
  d.refined = String(!!netSol);
  d.head = String(sol.head);
  d.pick = String(sol.pick);
  if (sol.change !== undefined) d.change = sol.change.toFixed(4);
  else delete d.change;
  if (sol.branchEnded !== undefined) d.branchEnded = String(sol.branchEnded);
  else delete d.branchEnded;
  if (sol.swing !== undefined) d.swing = sol.swing.toFixed(4);
  else delete d.swing;
  if (netSol) {
    d.start = String(sol.start);
    d.networkEeX = netSol.points[4].toFixed(4);
    d.networkEeY = netSol.points[5].toFixed(4);
    d.networkError = netSol.error.toFixed(5);
    d.networkPick = String(netSol.pick);
  } else {
    delete d.start;
    delete d.networkEeX;
    delete d.networkEeY;
    delete d.networkError;
    delete d.networkPick;
  }
  pair(d, 'compare', ghostSol);
}
