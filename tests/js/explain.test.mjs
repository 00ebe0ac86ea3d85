// The explanation names only the mechanisms of the model shown. For every task × origin the page
// offers (www/ik/names.js), the sentences www/ik/explain.js builds from that model's file (its
// training settings) and the core's task facts (target/tasks.json, written by 05-js-unit.sh) name
// its own recipe (penalty, multiplier rule, position loss) and collision check and no other; the
// fixed text around the slots (index.html's explanation, the lessons) names none at all.
import assert from 'node:assert/strict';
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { test } from 'node:test';
import { explanation, recipeOf } from '../../www/ik/explain.js';
import { ORIGINS, TASKS, offers } from '../../www/ik/names.js';

const ROOT = new URL('../../', import.meta.url);
const TASKS_JSON = new URL('target/tasks.json', ROOT);

// Each mechanism and the words that name it; `uses(facts)` says whether the model uses it.
const MECHANISMS = [
  { name: "the paper's signed penalty", words: /reward|bent line|bonus/i, uses: (f) => f.rules && f.s.penalty === 'paper' },
  { name: 'the hinge penalty', words: /hinge|margin to spare/i, uses: (f) => f.rules && f.s.penalty === 'hinge' },
  { name: 'signed dual ascent', words: /signed ascent|fall back|can fall|could fall/i, uses: (f) => f.rules && f.s.dual === 'signed' },
  { name: 'multipliers raised by the violation rate', words: /fraction of fresh examples/i, uses: (f) => f.rules && f.s.dual === 'rate' },
  { name: 'multipliers that never fall', words: /never f[ae]ll/i, uses: (f) => f.rules && ['rate', 'violation'].includes(f.s.dual) },
  { name: 'the squared position loss', words: /half the square|square of/i, uses: (f) => f.s.position_loss === 'squared' },
  { name: 'the distance position loss', words: /distance from the hand to the target itself/i, uses: (f) => f.s.position_loss === 'distance' },
  { name: "the paper's joints-and-hand check", words: /only the joints and the hand|joints and (the )?hand only/i, uses: (f) => f.obstacles && f.collision === 'joints' },
  { name: 'the whole-arm check', words: /every link|capsule|whole arm|no part of the arm/i, uses: (f) => f.obstacles && f.collision === 'arm' },
  { name: "a paper's-recipe model to compare with", words: /paper's recipe for the same task/i, uses: (f) => offers(f.task, 'paper-recipe') },
];

/** The model file's `ldl_ik` metadata, read here apart from the module under test. */
function metaOf(bytes) {
  const n = Number(Buffer.from(bytes).readBigUInt64LE(0));
  return JSON.parse(JSON.parse(Buffer.from(bytes.subarray(8, 8 + n)).toString('utf8')).__metadata__.ldl_ik);
}

/** Every model the page offers: [{ task, origin, bytes }]; the optional origins are not shipped in www/models. */
function offered() {
  const out = [];
  for (const t of TASKS) {
    for (const o of ORIGINS) {
      if (o.optional || !offers(t.id, o.id)) continue;
      const file = new URL(`www/models/${o.id}/${t.id}.safetensors`, ROOT);
      assert.ok(existsSync(file), `the page offers ${o.id}/${t.id} and www/models has no such file`);
      out.push({ task: t.id, origin: o.id, bytes: new Uint8Array(readFileSync(file)) });
    }
  }
  return out;
}

/** The core's task facts (target/tasks.json) by task id. */
const coreTasks = () => new Map(JSON.parse(readFileSync(TASKS_JSON, 'utf8')).map((t) => [t.id, t]));

/**
 * A model's facts as www/ik/explain.js takes them (`facts`: the file's collision check and the
 * core's task, read here; its recipe by recipeOf), and as the mechanisms' `uses` read them (`f`).
 */
function factsFor(core, task, origin, bytes = new Uint8Array(readFileSync(new URL(`www/models/${origin}/${task}.safetensors`, ROOT)))) {
  const meta = metaOf(bytes);
  const s = meta.training.settings;
  const t = core.get(task);
  const facts = {
    task,
    taskLabel: t.label,
    collision: meta.collision ?? 'joints', // the core's default when a file names none
    linkRadius: meta.link_radius ?? 0,
    obstacles: t.static_obstacles + t.dynamic_obstacles + t.scene_circles > 0,
    jointLimit: t.joint_limit,
    recipe: recipeOf(bytes),
  };
  return { facts, s, f: { ...facts, s, rules: t.joint_limit !== null || facts.obstacles } };
}

const named = (text) => MECHANISMS.filter((m) => m.words.test(text)).map((m) => m.name);

test('every offered model: its sentences name its own recipe and collision check, and no other', () => {
  assert.ok(existsSync(TASKS_JSON), 'target/tasks.json is missing (05-js-unit.sh writes it)');
  const core = coreTasks();
  const models = offered();
  assert.ok(models.length >= 20, `${models.length} models offered`);
  const seen = new Set();
  for (const { task, origin, bytes } of models) {
    const { facts, f, s } = factsFor(core, task, origin, bytes);
    assert.deepEqual([facts.recipe.penalty, facts.recipe.dual, facts.recipe.positionLoss], [s.penalty, s.dual, s.position_loss], `${origin}/${task}: recipeOf reads the file's settings`);
    const text = Object.values(explanation(facts, ORIGINS.filter((o) => !o.optional).map((o) => o.id))).join(' ');
    for (const m of MECHANISMS) {
      assert.equal(m.words.test(text), m.uses(f), `${origin}/${task}: ${m.uses(f) ? 'does not name' : 'names'} ${m.name}, which it ${m.uses(f) ? 'uses' : 'does not use'}: ${text}`);
      if (m.uses(f)) seen.add(m.name);
    }
  }
  // Between them the offered models use every mechanism, so each one's words are tried both ways.
  assert.deepEqual([...seen].sort(), MECHANISMS.map((m) => m.name).sort());
});

test('a file without recorded settings gets no recipe sentence, only that it is not recorded', () => {
  assert.equal(recipeOf(new Uint8Array([1, 2, 3])), null);
  const facts = { task: 'p-jl-4d', taskLabel: 'P + JL + 4D', collision: 'joints', linkRadius: 0, obstacles: true, jointLimit: 2.09, recipe: null };
  const e = explanation(facts, ['ours']);
  for (const k of ['loss', 'penalty', 'multipliers']) assert.match(e[k], /does not record/);
  assert.deepEqual(named(`${e.loss} ${e.penalty} ${e.multipliers}`), []);
});

/** The text of an HTML fragment, tags dropped. */
const text = (html) => html.replace(/<[^>]*>/g, ' ').replace(/\s+/g, ' ');

test("the fixed text of the page names no mechanism; a lesson's names only those of its figures (the slots name them)", () => {
  const page = readFileSync(new URL('www/index.html', ROOT), 'utf8');
  const explain = page.slice(page.indexOf('<header>'), page.indexOf('</main>'));
  assert.ok(explain.includes('data-explain="collision"') && explain.includes('data-explain="penalty"'), 'index.html has the slots');
  assert.deepEqual(named(text(explain)), [], 'index.html names a mechanism in fixed text');
  const core = coreTasks();
  const dir = new URL('docs/book/src/lessons/', ROOT);
  const lessons = readdirSync(dir).filter((f) => f.endsWith('.md'));
  assert.ok(lessons.length >= 8, `${lessons.length} lessons`);
  for (const file of lessons) {
    const md = readFileSync(new URL(file, dir), 'utf8');
    // Each <ik-demo> figure's model (the element's defaults where an attribute is absent).
    const figures = [...md.matchAll(/<ik-demo\b([^>]*)>/g)].map((m) => ({
      task: m[1].match(/\btask="([^"]+)"/)?.[1] ?? 'p-jl-4d-arm',
      origin: m[1].match(/\bmodel="([^"]+)"/)?.[1] ?? 'ours',
      compare: m[1].match(/\bcompare="([^"]+)"/)?.[1],
    }));
    const shown = figures.flatMap((g) => [[g.task, g.origin], ...(g.compare && g.compare !== 'none' ? [[g.task, g.compare]] : [])]);
    const allowed = new Set(shown.flatMap(([t, o]) => MECHANISMS.filter((m) => m.uses(factsFor(core, t, o).f)).map((m) => m.name)));
    const extra = named(text(md)).filter((n) => !allowed.has(n));
    assert.deepEqual(extra, [], `lessons/${file} names in fixed text what none of its figures' models (${shown.map((x) => x.join('/')).join(', ') || 'none'}) uses`);
  }
});
