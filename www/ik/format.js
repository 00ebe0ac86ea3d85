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
 * The name of circle `k` in a solution's `crossings` order: the task's fixed obstacles, the
 * movable ones (as passed), then the circles of the task's scene (the shelf of `p-jl-shelf-arm`).
 */
export function circleName(k, nStatic = 0, nDynamic = Infinity) {
  if (k < nStatic) return `fixed obstacle ${k + 1}`;
  if (k < nStatic + nDynamic) return `obstacle ${k - nStatic + 1}`;
  return 'the shelf';
}

const and = (items) => (items.length < 2 ? items.join('') : `${items.slice(0, -1).join(', ')} and ${items.at(-1)}`);

/**
 * Which links cross which obstacle, from `crossings` (circles × 3 flags from wasm, row `k` for
 * circle `k`): ["link 2 crosses obstacle 1", "links 1 and 2 cross the shelf"]. The shelf's
 * circles are one obstacle, named once.
 */
export function crossingTexts(crossings, nStatic = 0, nDynamic = Infinity) {
  const byName = new Map();
  for (let k = 0; 3 * k < crossings.length; k++) {
    const links = [0, 1, 2].filter((j) => crossings[3 * k + j]);
    if (!links.length) continue;
    const name = circleName(k, nStatic, nDynamic);
    byName.set(name, [...new Set([...(byName.get(name) ?? []), ...links])].sort());
  }
  return [...byName].map(([name, links]) =>
    links.length > 1 ? `links ${and(links.map((j) => j + 1))} cross ${name}` : `link ${links[0] + 1} crosses ${name}`,
  );
}

/** Every broken constraint of `sol` in words ("joint 2 past its limit", "the hand inside an obstacle", "link 3 crosses obstacle 1"). */
export function brokenConstraints(sol, nStatic = 0, nDynamic = Infinity) {
  const v = [];
  Array.from(sol.jointLimit ?? []).forEach((b, j) => b && v.push(`joint ${j + 1} past its limit`));
  Array.from(sol.pointCollision ?? []).forEach((b, j) => b && v.push(`${POINTS[j]} inside an obstacle`));
  v.push(...crossingTexts(sol.crossings ?? [], nStatic, nDynamic));
  return v;
}

/**
 * The broken constraints of a solution, every check whatever the model was trained on:
 * `sol.jointLimit` (per joint), `sol.pointCollision` (p1, p2, the hand inside an obstacle: the
 * paper's check) and `sol.crossings` (a link through an obstacle: the whole-arm check), numbered
 * from 1 as the core's constraint names are ("joint 1 limit"). `collision` is the model's own
 * check (`solver.collisionModel`): under `joints`, a crossing is also said to be one the model
 * was not trained to avoid. Never "all satisfied" while a link crosses an obstacle.
 */
export function violationText(sol, { nStatic = 0, nDynamic = Infinity, collision = 'joints' } = {}) {
  const v = brokenConstraints(sol, nStatic, nDynamic);
  const crossed = crossingTexts(sol.crossings ?? [], nStatic, nDynamic);
  if (crossed.length && collision === 'joints') v.push("this model was trained on the paper's check of the joints and the hand only");
  return { text: v.length ? v.join('; ') : 'all satisfied', ok: v.length === 0 };
}

/** Which links a folded candidate folds the other way, by its `Solution.fold`. */
const FOLDED = {
  inner: 'links 1–2 folded the other way',
  outer: 'links 2–3 folded the other way',
};

/** Why the core picked a candidate, by its `Solution.pick`. */
const PICKED = {
  best: 'the one with the lowest error + violation score',
  nearest: 'the feasible one nearest the last pose',
  path: 'chosen along the path',
  swing: 'the arm swings to it, a jump from the last pose',
};

/**
 * The hypothesis readout: `head` is the network's chosen hypothesis (0-based, below `heads`);
 * `start` the refinement's start as the core words it ("mirror of hypothesis 2"), when refined;
 * `pick` how the core picked it (`Solution.pick`: best score, or nearest the last pose during a
 * drag) and `mirror` whether the network alone's answer is that hypothesis's mirrored pose.
 * `jump`: where the arm shown jumped from the last pose (the core's `Solution.jumped`), `{ rad,
 * pick, nearest, ended }` (its `change`, `pick`, `nearestPoseChange` and `branchEnded`); where
 * it swings to another branch instead (`solveDrag`), `{ swing, nearest, ended }` (`swing`: the
 * radians still to go); else null. The row then says so, and why: whose the jump was, the network's (a pose of the arm
 * `nearest` radians from the last one reaches the goal) or the goal's (`ended`: none is within
 * a jump, the branch ends there; any choice made frame by frame jumps). `fold`: the
 * core's `Solution.fold`, `inner` or `outer` when the answer is that pose with two links folded
 * the other way, else undefined. `aimOffset`: the core's `Solution.aimOffset`, how far from the
 * goal (metres) the network was asked again for that head because it missed; a positive finite
 * number, else the network was asked for the goal itself. `atLimit`: the core's
 * `Solution.atLimit`, `true` when the answer is that pose with its joints near a limit put at
 * it (anything else: not). `cleared`: the core's `Solution.cleared`, `true` when the answer is
 * that pose with its base turned until its first joint is out of an obstacle (anything else:
 * not).
 */
export function hypothesisText(head, heads, start, pick = 'best', mirror = false, jump = null, fold = undefined, aimOffset = undefined, atLimit = false, cleared = false) {
  const folded = Object.hasOwn(FOLDED, fold) ? FOLDED[fold] : null;
  const aimed = Number.isFinite(aimOffset) && aimOffset > 0 ? `, asked again ${fmtLen(aimOffset)} from the goal` : '';
  const limited = atLimit === true ? ', joints near a limit put at it' : '';
  const turned = cleared === true ? ', turned so its first joint is out of an obstacle' : '';
  const which = `${head + 1} of ${heads}${mirror ? ', mirrored' : ''}${folded ? `, ${folded}` : ''}${aimed}${limited}${turned}`;
  const why = PICKED[pick];
  const chosen = why ? `${which} (${why})` : which;
  const from = start === undefined ? chosen : `${chosen}; refined from ${start}`;
  if (jump === null) return from;
  if (jump.swing !== undefined) {
    const left = Number.isFinite(jump.swing) && jump.swing >= 0 ? `${jump.swing.toFixed(2)} rad to go` : 'on its way';
    return `${from}; ${left}${witnessText(jump.nearest, jump.ended)}`;
  }
  const cause = jump.pick === 'nearest' ? 'no feasible candidate was nearer the last pose' : 'no candidate was feasible';
  return `${from}; the arm jumped ${jump.rad.toFixed(2)} rad: ${cause}${witnessText(jump.nearest, jump.ended)}`;
}

/**
 * Whose a jump was, from the core's witness (`Solution.nearestPoseChange`, `branchEnded`): the
 * goal's where the branch ended (the nearest pose that reaches the goal is `nearest` radians
 * away, or there is none), the network's where a pose within a jump reached it. Anything but a
 * boolean `ended` says nothing.
 */
function witnessText(nearest, ended) {
  const away = Number.isFinite(nearest) && nearest >= 0 ? nearest.toFixed(2) : null;
  if (ended === true) {
    return away === null ? '; no pose of the arm reaches the goal feasibly' : `; the branch ends here: the nearest pose of the arm that reaches the goal is ${away} rad away`;
  }
  if (ended === false && away !== null) return `, though a pose ${away} rad away reaches the goal`;
  return '';
}

/**
 * Whether the hypothesis row is shown: with two heads or more (there is a choice to name), when
 * refined (the row says where refinement started), or when the arm just jumped (the row says by
 * how much and why, one head too).
 */
export function hypothesisShown(heads, refined, jumped) {
  return heads >= 2 || refined || jumped;
}

/**
 * The solve time: `timed` is `{ us, n, ms, near }` from a batch of repeated solves (timing.js
 * timeSolves; `near`: `solveDrag` from the arm's pose, what the next frame runs), or null
 * before the first batch (then no number is shown).
 */
export function timeText(timed, refined) {
  const parts = [refined && 'network + refinement', timed?.near && 'from the last pose'].filter(Boolean);
  const what = parts.length ? ` (${parts.join(', ')})` : '';
  if (!timed) return `measuring…${what}`;
  const us = timed.us >= 100 ? timed.us.toFixed(0) : timed.us.toFixed(1);
  return `${us} µs per solve${what}: ${timed.n} solves timed in ${timed.ms.toFixed(0)} ms`;
}

/**
 * Why no valid pose is shown, or null: the goal is beyond the arm's reach (`goal`, `reach` in
 * metres, from wasm `Solver.reach`), or, after refinement, the best pose still hits an obstacle
 * (`sol.obstacleHits`: a checked point inside obstacle k, static ones first; `sol.crossings`: a
 * link through circle k) or breaks a joint limit.
 */
export function verdictText(goal, reach, sol, refined, nStatic = 0, nDynamic = Infinity) {
  const d = Math.hypot(goal[0], goal[1]);
  if (d > reach + 1e-4) return `out of reach: the target is ${d.toFixed(2)} m from the base, the arm reaches ${reach.toFixed(2)} m`;
  if (!refined || sol.feasible) return null;
  const hits = Array.from(sol.obstacleHits ?? []);
  const crossings = Array.from(sol.crossings ?? []);
  const circles = Math.max(hits.length, crossings.length / 3);
  for (let k = 0; k < circles; k++) {
    if (hits[k] || crossings.slice(3 * k, 3 * k + 3).some(Boolean)) {
      return `no pose avoids ${circleName(k, nStatic, nDynamic)} here: refinement found none that reaches the target`;
    }
  }
  return 'no pose within the joint limits reaches the target here';
}

/** One line about a second solution (network alone, or the compared model). */
export const otherText = (s) =>
  `${fmtLen(s.error)}${s.feasible ? '' : ', breaks a constraint'}${s.feasible && s.wholeArmFree === false ? ', a link crosses an obstacle' : ''}`;

const CHECKED = { joints: "collisions checked at the joints and hand (the paper's check)", arm: 'collisions checked along every link' };

/**
 * The model line: "P + JL + 4D + arm · 8×99, 8 heads, 73,779 weights · collisions checked along every link";
 * a network with heads whose base angle is relative to the goal's direction
 * (`goalRelativeHeads`, counted by the core) says how many.
 */
export const modelText = ({ taskLabel, depth, width, heads, parameters, goalRelativeHeads, collisionModel, staticObstacles, maxDynamicObstacles, scene }) => {
  const relative = Number.isInteger(goalRelativeHeads) && goalRelativeHeads > 0 ? goalRelativeHeads : 0;
  const frame = relative === 0 ? '' : relative >= heads ? ', base angle relative to the goal' : `, ${relative} of them with the base angle relative to the goal`;
  const line = `${taskLabel} · ${depth}×${width}, ${heads} head${heads > 1 ? 's' : ''}${frame}, ${parameters.toLocaleString('en')} weights`;
  // A task without obstacles has no collision model to speak of.
  const obstacles = (staticObstacles?.length ?? 0) + (maxDynamicObstacles ?? 0) + (scene?.length ?? 0) > 0;
  return obstacles && CHECKED[collisionModel] ? `${line} · ${CHECKED[collisionModel]}` : line;
};

/**
 * Bars for the multipliers: `[{ label, share (0–100 % of the largest), text }]`; `names` are the
 * core's constraint names in multiplier order (`solver.constraintNames`).
 */
export function multiplierRows(lambda, names) {
  const max = Math.max(...lambda, 1e-9);
  return lambda.map((v, i) => ({ label: names[i] ?? `#${i + 1}`, share: Number.isFinite(v) ? Math.max(0, (100 * v) / max) : 0, text: fmtLambda(v) }));
}
