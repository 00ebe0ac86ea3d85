// Self-motion: the hand held on the target while the base joint turns, so the arm moves through
// the goal's family of exact poses (a 3-link arm reaching a point has one free joint). wasm's
// `project` re-closes the last two joints on the goal, the bend nearer the arm's last pose, and
// scores each pose, so the readout shows which poses break a limit or touch an obstacle. This
// module builds its part of the panel and gives the frame's pose; `selfMotionText` is pure.
import { h } from './dom.js';
import { plainSolution } from './models.js';

/** The panel's part: one row, a slider over the base joint's angle (radians). */
export function buildSelfMotion() {
  const range = h('input', {
    type: 'range',
    name: 'self-motion',
    min: String(-Math.PI),
    max: String(Math.PI),
    step: '0.01',
    value: '0',
    attrs: { 'aria-label': 'self-motion: the base joint angle, the hand held on the target' },
  });
  const root = h('div', { className: 'row' }, h('label', { title: 'turn the base joint; the hand stays on the target' }, 'Self-motion ', range));
  return { root, range };
}

/**
 * The arm of `sol` with its base joint at `angle` (radians) and its hand on `goal`: a plain
 * solution, or null where the last two links cannot reach the goal from there.
 */
export function selfMotionPose(solver, goal, obstacles, sol, angle) {
  const theta = new Float32Array([angle, sol.theta[1], sol.theta[2]]);
  const s = solver.project(goal[0], goal[1], obstacles, theta);
  return s ? plainSolution(s) : null;
}

/** The hypothesis row's words while the slider holds the arm: what the pose is, and that it is checked. */
export function selfMotionText(angle, reached) {
  const deg = `${Math.round((angle * 180) / Math.PI)}°`;
  return reached
    ? `self-motion: base joint at ${deg}, the last two joints re-closed on the target (not the network's answer)`
    : `self-motion: with the base joint at ${deg} the last two links cannot reach the target; the arm stays where it was`;
}
