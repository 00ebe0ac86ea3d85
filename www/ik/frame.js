// One frame of <ik-demo>: solve (or take the path's waypoint), draw, write the readout and the
// test hooks, and tell the host (ik-ready once a model's first frame is drawn, ik-solve when the
// answer changed). What it reads and writes of the element `el`: its model (`primary`, `ghost`),
// scene, path mode, settings, panel (`ui`) and the last frame's solutions (`sol`, `netSol`,
// `ghostSol`), which carry over so the arm moves continuously.
import { drawFrame } from './draw.js';
import { emit, errorDetail, readyDetail, solveDetail, solveKey } from './events.js';
import { solveFrame } from './models.js';
import { drawOverlay } from './overlay.js';
import { renderFrame, writeHooks } from './readout.js';
import { selfMotionPose, selfMotionText } from './selfmotion.js';
import { renderSteps, stepsOf } from './steps.js';

const WORK_KEPT = 2000; // frame times and moves kept for the test hooks

/** A model's fixed facts, read once rather than through wasm getters every frame. */
export function factsOf(solver) {
  return {
    reach: solver.reach,
    statics: solver.staticObstacles,
    sceneCircles: solver.scene,
    collisionModel: solver.collisionModel,
    jointLimit: solver.jointLimit,
    heads: solver.heads,
  };
}

/** Solves the frame's arms into `el.sol`, `el.netSol`, `el.ghostSol`; returns the scene shown and the path's view (or null). */
function solve(el, t0) {
  const { primary, ghost, pathMode: path } = el;
  let { scene } = el;
  let view = null;
  // Path mode: the whole path solved in one call when it changed, the arm at its waypoint.
  if (path.active) {
    path.update(primary, el.refining, scene);
    if (path.advance(t0)) el.schedule();
    view = path.view(primary.solver, scene);
  }
  if (view) {
    scene = Object.create(scene, { goal: { value: view.goal }, dynamic: { value: view.dynamic } });
    Object.assign(el, { sol: view.sol, netSol: null, ghostSol: null });
    el.lastModels = '';
  } else {
    // The last frame's poses carry over while the models and the refine setting stay; step by
    // step the refined arm is the refinement from scratch whose iterates are shown (not a warm
    // start from the last frame's pose), so the arm and its steps agree.
    const models = `${primary.key}|${ghost?.key ?? ''}|${el.refining}`;
    const last = el.lastModels === models ? el : {};
    const carried = el.stepping() ? { netSol: last.netSol, ghostSol: last.ghostSol } : last;
    Object.assign(el, solveFrame(primary.solver, ghost?.solver, scene.goal, scene.obstacles(), el.refining, carried));
    if (el.sol.change !== undefined) {
      el.moves.push(el.sol.change);
      el.movesSeen += 1;
    }
    if (el.moves.length > WORK_KEPT) el.moves.splice(0, WORK_KEPT / 2);
    // Self-motion: the slider holds the base joint, the hand stays on the goal.
    el.selfReached = null;
    if (el.selfAngle != null && !el.stepping()) {
      const held = selfMotionPose(primary.solver, scene.goal, scene.obstacles(), el.sol, el.selfAngle);
      el.selfReached = !!held;
      if (held) el.sol = held;
    }
    // An arm on its way to another branch goes on over the next frames (`solveDrag`).
    if ([el.sol, el.netSol, el.ghostSol].some((s) => s?.swing !== undefined)) el.schedule();
    el.lastModels = models;
  }
  // Step by step (refining, not in path mode): the same refinement from scratch, every iterate.
  el.steps = !view && el.stepping() ? stepsOf(primary.solver, scene.goal, scene.obstacles()) : null;
  return { scene, view };
}

/** Draws and reads out one frame of `el` (its model loaded, its canvas sized). */
export function frame(el) {
  const t0 = performance.now();
  const { primary, ghost, pathMode: path, ui } = el;
  let shown;
  try {
    shown = solve(el, t0);
  } catch (err) {
    const message = `solve failed: ${err?.message ?? err}`;
    el.showStatus(message, true);
    emit(el, 'ik-error', errorDetail(message));
    return;
  }
  const { scene, view } = shown;
  const { facts } = primary;
  const vp = el.viewport();
  const stepIndex = renderSteps(ui.steps, el.steps, el.stepIndex);
  ui.steps.row.hidden = !el.refining; // steps exist only when refining
  const overlay = path.overlay(primary.solver, scene.goal, new Float32Array(scene.dynamic.flat()), view ? -1 : el.sol.head);
  drawFrame(el.ctx, vp, ui.canvas.width / vp.size, {
    steps: el.steps,
    stepIndex,
    ...facts,
    scene,
    sol: el.sol,
    netSol: el.netSol,
    ghostSol: el.ghostSol,
    // The heat map is for the obstacles where they were placed: not while they move along a path.
    heatImage: el.settings.heatmap && !view?.moving ? el.heatImage : null,
    focused: el.shadowRoot.activeElement === ui.canvas,
    overlay: (ctx, v) => drawOverlay(ctx, v, overlay),
  });
  const nStatic = facts.statics.length / 3;
  const said = renderFrame(ui, {
    sol: el.sol,
    netSol: el.netSol,
    ghostSol: el.ghostSol,
    ghostLabel: ghost?.label,
    heads: facts.heads,
    timed: el.timed,
    scene,
    reach: facts.reach,
    nStatic,
    collisionModel: facts.collisionModel,
    compactAlone: primary.origin === 'compact' && !el.refining,
    radiusFocused: el.shadowRoot.activeElement === ui.radius,
  });
  if (el.selfReached !== null) {
    ui.headRows.forEach((e) => (e.hidden = false));
    ui.r.head.textContent = selfMotionText(el.selfAngle, el.selfReached);
  } else if (ui.self.range !== el.shadowRoot.activeElement) {
    ui.self.range.value = String(el.sol.theta[0]); // the slider follows the arm
  }
  ui.self.root.hidden = !!view;
  path.render(ui);
  if (said !== el.said) ui.live.textContent = el.said = said; // polite, and only on a change
  writeHooks(el.dataset, { sol: el.sol, netSol: el.netSol, ghostSol: el.ghostSol, scene, timed: el.timed });
  if (el.steps) {
    el.dataset.refineSteps = String(el.steps.n);
    el.dataset.stepError = el.steps.errors[stepIndex].toFixed(6);
  } else {
    delete el.dataset.refineSteps;
    delete el.dataset.stepError;
  }
  path.writeFrameHooks();
  if (el.readyPending) {
    el.readyPending = false;
    el.dataset.state = 'ready';
    emit(el, 'ik-ready', readyDetail(primary.solver.task, primary.origin));
  }
  const detail = solveDetail(el.sol, { goal: scene.goal, dynamic: scene.dynamic, refined: el.refining, nStatic });
  const key = solveKey(detail);
  if (key !== el.solvedKey) {
    el.solvedKey = key;
    emit(el, 'ik-solve', detail);
  }
  el.work.push(performance.now() - t0);
  if (el.work.length > WORK_KEPT) el.work.splice(0, WORK_KEPT / 2);
}
