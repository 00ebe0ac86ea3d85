// The panel's words and numbers, as pure functions of what the solver returned (tested with
// node:test). Every value becomes text; nothing here builds markup.

/** A length (m) in the unit that reads best: mm under 1 cm, cm under 1 m. */
export const fmtLen = (m) =>
  !Number.isFinite(m) ? '–' : m < 0.01 ? `${(m * 1000).toFixed(1)} mm` : m < 1 ? `${(m * 100).toFixed(1)} cm` : `${m.toFixed(2)} m`;

/** A multiplier with two significant figures, whole numbers from 100. */
export const fmtLambda = (v) =>
  !Number.isFinite(v) ? '–' : v === 0 ? '0' : Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 1 ? v.toFixed(2) : v.toPrecision(2);

const POINTS = ['p1', 'p2', 'the hand'];

/**
 * The broken constraints of a solution (`jointLimit`, `collision`: one 0/1 per joint / checked
 * point), numbered from 1 as the core's constraint names are ("joint 1 limit").
 */
export function violationText(jointLimit, collision) {
  const v = [];
  jointLimit.forEach((b, j) => b && v.push(`joint ${j + 1} past its limit`));
  collision.forEach((b, j) => b && v.push(`${POINTS[j]} inside an obstacle`));
  return { text: v.length ? v.join('; ') : 'all satisfied', ok: v.length === 0 };
}

/**
 * The hypothesis readout: `head` is the network's chosen hypothesis (0-based, below `heads`);
 * `start` the refinement's start as the core words it ("mirror of hypothesis 2"), when refined.
 */
export function hypothesisText(head, heads, start) {
  const chosen = `${head + 1} of ${heads} (the one with the lowest error + violation score)`;
  return start === undefined ? chosen : `${chosen}; refined from ${start}`;
}

/**
 * The solve time: `timed` is `{ us, n, ms }` from a batch of repeated solves (models.js
 * timeSolves), or null before the first batch (then no number is shown).
 */
export function timeText(timed, refined) {
  const what = refined ? ' (network + refinement)' : '';
  if (!timed) return `measuring…${what}`;
  const us = timed.us >= 100 ? timed.us.toFixed(0) : timed.us.toFixed(1);
  return `${us} µs per solve${what}: ${timed.n} solves timed in ${timed.ms.toFixed(0)} ms`;
}

/**
 * Why no valid pose is shown, or null: the goal is beyond the arm's reach (`goal`, `reach` in
 * metres, from wasm `Solver.reach`), or, after refinement, the best pose still hits an obstacle
 * (`sol.obstacleHits`, one 0/1 per obstacle, static ones first) or breaks a joint limit.
 */
export function verdictText(goal, reach, sol, refined, nStatic = 0) {
  const d = Math.hypot(goal[0], goal[1]);
  if (d > reach + 1e-4) return `out of reach: the target is ${d.toFixed(2)} m from the base, the arm reaches ${reach.toFixed(2)} m`;
  if (!refined || sol.feasible) return null;
  const hit = Array.from(sol.obstacleHits).findIndex((b) => b);
  if (hit >= 0) {
    const name = hit < nStatic ? `fixed obstacle ${hit + 1}` : `obstacle ${hit - nStatic + 1}`;
    return `no pose avoids ${name} here: refinement found none that reaches the target`;
  }
  return 'no pose within the joint limits reaches the target here';
}

/** One line about a second solution (network alone, or the compared model). */
export const otherText = (s) => `${fmtLen(s.error)}${s.feasible ? '' : ', breaks a constraint'}`;

/** The model line: "P + JL + 4D · 8×100, 4 heads, 74,012 weights". */
export const modelText = ({ taskLabel, depth, width, heads, parameters }) =>
  `${taskLabel} · ${depth}×${width}, ${heads} head${heads > 1 ? 's' : ''}, ${parameters.toLocaleString('en')} weights`;

/**
 * Bars for the multipliers: `[{ label, share (0–100 % of the largest), text }]`; `names` are the
 * core's constraint names in multiplier order (`solver.constraintNames`).
 */
export function multiplierRows(lambda, names) {
  const max = Math.max(...lambda, 1e-9);
  return lambda.map((v, i) => ({ label: names[i] ?? `#${i + 1}`, share: Number.isFinite(v) ? Math.max(0, (100 * v) / max) : 0, text: fmtLambda(v) }));
}
