// The mechanisms an explanation may name, the words that name each, and whether a model uses it
// (read from its model file and the core's task facts, apart from www/ik/explain.js, the module
// under test). Shared by tests/js/explain.test.mjs and tests/browser/lessons.test.mjs.
import { readFileSync } from 'node:fs';
import { recipeOf } from '../../www/ik/explain.js';
import { ORIGINS, TASKS, offers } from '../../www/ik/names.js';

export const ROOT = new URL('../../', import.meta.url);
export const TASKS_JSON = new URL('target/tasks.json', ROOT);

export const MECHANISMS = [
  { name: "the paper's signed penalty", words: /reward|bent line|bonus/i, uses: (f) => f.rules && f.s.penalty === 'paper' },
  { name: 'the hinge penalty', words: /hinge|margin to spare/i, uses: (f) => f.rules && f.s.penalty === 'hinge' },
  { name: 'signed dual ascent', words: /signed ascent|fall back|can fall|could fall/i, uses: (f) => f.rules && f.s.dual === 'signed' },
  { name: 'multipliers raised by the violation rate', words: /fraction of fresh examples/i, uses: (f) => f.rules && f.s.dual === 'rate' },
  { name: 'multipliers that never fall', words: /never f[ae]ll/i, uses: (f) => f.rules && ['rate', 'violation'].includes(f.s.dual) },
  { name: 'the squared position loss', words: /half the square|square of/i, uses: (f) => f.s.position_loss === 'squared' },
  { name: 'the distance position loss', words: /distance from the hand to the target itself/i, uses: (f) => f.s.position_loss === 'distance' },
  { name: "the paper's joints-and-hand check", words: /only the joints and the hand|joints and (the )?hand only/i, uses: (f) => f.obstacles && f.collision === 'joints' },
  { name: 'the whole-arm check', words: /every link|capsule|whole arm|no part of the arm/i, uses: (f) => f.obstacles && f.collision === 'arm' },
  { name: "a paper's-recipe model to compare with", words: /paper's recipe for the same task/i, uses: (f) => offers(f.task, 'paper-recipe') && f.origin !== 'paper-recipe' },
];

/** The mechanisms a text names. */
export const named = (text) => MECHANISMS.filter((m) => m.words.test(text)).map((m) => m.name);

/** The mechanisms the model with facts `f` (from `factsFor`) uses. */
export const used = (f) => MECHANISMS.filter((m) => m.uses(f)).map((m) => m.name);

/** The model file's `ldl_ik` metadata. */
export function metaOf(bytes) {
  const n = Number(Buffer.from(bytes).readBigUInt64LE(0));
  return JSON.parse(JSON.parse(Buffer.from(bytes.subarray(8, 8 + n)).toString('utf8')).__metadata__.ldl_ik);
}

/** The core's task facts (target/tasks.json, written by scripts/check.d/05-js-unit.sh) by task id. */
export const coreTasks = () => new Map(JSON.parse(readFileSync(TASKS_JSON, 'utf8')).map((t) => [t.id, t]));

/** The bytes of www/models/<origin>/<task>.safetensors. */
export const modelBytes = (task, origin) => new Uint8Array(readFileSync(new URL(`www/models/${origin}/${task}.safetensors`, ROOT)));

/**
 * A model's facts as www/ik/explain.js takes them (`facts`: the file's collision check and the
 * core's task read here, the recipe by recipeOf), its recorded settings `s`, and `f` for `uses`.
 */
export function factsFor(core, task, origin, bytes = modelBytes(task, origin)) {
  const meta = metaOf(bytes);
  const s = meta.training.settings;
  const t = core.get(task);
  const facts = {
    task,
    origin: meta.origin,
    taskLabel: t.label,
    collision: meta.collision ?? 'joints', // the core's default when a file names none
    linkRadius: meta.link_radius ?? 0,
    obstacles: t.static_obstacles.length + (t.dynamic_obstacles?.count ?? 0) + t.scene.length > 0,
    jointLimit: t.limits_enforced ? t.chain.upper[0] : null,
    // As the wasm Solver's trainingSettings gives it: the recorded settings as JSON text.
    recipe: recipeOf(s === undefined ? undefined : JSON.stringify(s)),
  };
  return { facts, s, f: { ...facts, s, rules: t.limits_enforced || facts.obstacles } };
}

/** Every task × origin the page offers (the optional origins are not shipped in www/models). */
export const offeredPairs = () => TASKS.flatMap((t) => ORIGINS.filter((o) => !o.optional && offers(t.id, o.id)).map((o) => ({ task: t.id, origin: o.id })));
