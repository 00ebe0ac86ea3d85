// The explanation's sentences that depend on the shown model, built from that model's facts:
// its collision model and task from the core (the wasm Solver), its recipe (penalty, multiplier
// rule, position loss, margins) from the training settings its file records. No sentence about a
// mechanism is written for a view: the main page (index.html) and the book's lessons mark a slot
// `data-explain="collision|loss|penalty|multipliers|compare"` and get the text of the model shown
// by the <ik-demo> the slot names (`data-for="id"`, else the first on the page), as text.
import { offers } from './names.js';

/**
 * The recipe in the training settings a model file records (`settings`: the JSON text the wasm
 * Solver's `trainingSettings` gives), or null where the file records none (a paper checkpoint):
 * `{ penalty, dual, positionLoss, marginJoint, marginObstacle }`.
 */
export function recipeOf(settings) {
  try {
    if (typeof settings !== 'string') return null;
    const s = JSON.parse(settings);
    if (!s || typeof s !== 'object') return null;
    return { penalty: s.penalty ?? null, dual: s.dual ?? null, positionLoss: s.position_loss ?? null, marginJoint: s.margin_joint ?? null, marginObstacle: s.margin_obstacle ?? null };
  } catch {
    return null;
  }
}

/** The facts the sentences are built from, of a loaded model (`solver` from wasm). */
export function factsOf(solver) {
  return {
    task: solver.task,
    origin: solver.origin,
    taskLabel: solver.taskLabel,
    collision: solver.collisionModel,
    linkRadius: solver.linkRadius,
    obstacles: solver.staticObstacles.length + solver.maxDynamicObstacles + solver.scene.length > 0,
    jointLimit: solver.jointLimit ?? null,
    recipe: recipeOf(solver.trainingSettings),
  };
}

const cm = (m) => `${+(m * 100).toFixed(1)} cm`;
const rad = (m) => `${+m.toFixed(3)} rad`;

const COLLISION = {
  joints: (f) =>
    `This model (${f.taskLabel}) was trained on the paper's check: only the joints and the hand are kept out of the obstacles, ` +
    'so a link may cross an obstacle while every rule it was trained on holds. The panel still names such a crossing, and draws the link in red.',
  arm: (f) =>
    `This model (${f.taskLabel}) was trained to keep every link out of the obstacles (${f.linkRadius > 0 ? `each link a capsule ${cm(f.linkRadius)} in radius` : 'each link the segment between its joints'}), ` +
    'so no part of the arm may cross one.',
};

const LOSS = {
  distance: 'This model lowered the distance from the hand to the target itself, whose pull stays as strong close to the target.',
  squared: "This model lowered half the square of the hand's distance to the target (the paper's loss), whose pull fades near the target.",
};

const PENALTY = {
  hinge: (r, f) => {
    const margins = [f.jointLimit !== null && `${rad(r.marginJoint)} for a joint limit`, f.obstacles && `${cm(r.marginObstacle)} for an obstacle`].filter(Boolean).join(', ');
    return `This model's penalties are hinges: zero while a rule is kept with a margin to spare (${margins}), rising as it is broken; keeping further clear earns nothing.`;
  },
  paper: () =>
    "This model's penalties are the paper's bent line: steep where a rule is broken, and a gentle slope on the safe side, a small reward for keeping clear.",
};

const DUAL = {
  rate: 'In this model’s training each λ grew by the fraction of fresh examples breaking its rule, so it never fell.',
  violation: 'In this model’s training each λ grew by how far, on average, fresh examples broke its rule, so it never fell.',
  signed:
    "In this model's training each λ followed the paper's signed ascent: the reward for keeping clear counted against it, so λ could fall back to zero for rules that are easily kept (and then stopped protecting them).",
  fixed: 'In this model’s training each λ stayed at its starting value.',
};

const UNRECORDED = "This model's file does not record how it was trained, so this part is not told for it.";

/** The slot texts for a model's facts `f`; `origins`: the models the element offers (for `compare`). */
export function explanation(f, origins = []) {
  const r = f.recipe;
  const rules = f.jointLimit !== null || f.obstacles;
  const collision = !f.obstacles
    ? `This task (${f.taskLabel}) has no obstacles${f.jointLimit === null ? ' and no joint limits: only reaching the target counts' : ': only the joint limits are rules to keep'}.`
    : (COLLISION[f.collision]?.(f) ?? `This model's collision check (${f.collision}) is not one this page describes.`);
  const loss = r ? (LOSS[r.positionLoss] ?? UNRECORDED) : UNRECORDED;
  const penalty = !rules ? `This task (${f.taskLabel}) has no rule besides reaching the target, so there is no penalty.` : r ? (PENALTY[r.penalty]?.(r, f) ?? UNRECORDED) : UNRECORDED;
  const multipliers = !rules ? 'With no rule to keep, there is no rule’s multiplier to learn.' : r ? (DUAL[r.dual] ?? UNRECORDED) : UNRECORDED;
  const paper = offers(f.task, 'paper-recipe') && origins.includes('paper-recipe');
  const compare = f.origin === 'paper-recipe'
    ? 'Compare this model with ours for the same task (“Compare with”): the purple dashed arm is the other network.'
    : paper
    ? "Compare this model with the paper's recipe for the same task (“Compare with”): the purple dashed arm is the other network."
    : "The models offered here for this task are our recipes only (no paper's recipe to compare with); “Compare with” draws another of them as the purple dashed arm.";
  return { collision, loss, penalty, multipliers, compare };
}

/** Fills every `[data-explain]` slot of `root` from its element's model, again on each `ik-ready`. */
export function explainAll(root = document) {
  const slots = [...root.querySelectorAll('[data-explain]')];
  const elements = new Set(slots.map((s) => figureOf(root, s)).filter(Boolean));
  for (const el of elements) {
    const fill = () => {
      const p = el.primary; // { solver, name }: the model the element shows now (name: its data-model)
      if (!p?.solver) return;
      const text = explanation(factsOf(p.solver), el.origins ?? []);
      for (const s of slots) {
        if (figureOf(root, s) !== el || !text[s.dataset.explain]) continue;
        s.textContent = text[s.dataset.explain];
        s.dataset.shown = p.name; // which model the sentence is of (a test hook)
      }
    };
    el.addEventListener('ik-ready', fill);
    if (el.state === 'ready') fill();
  }
}

/** The <ik-demo> a slot explains: `data-for` names its id, else the first on the page. */
function figureOf(root, slot) {
  const id = slot.dataset.for;
  return id ? root.querySelector(`ik-demo#${CSS.escape(id)}`) : root.querySelector('ik-demo');
}
