// The explanation names only the mechanisms of the model shown. For every task × origin the page
// offers (www/ik/names.js), the sentences www/ik/explain.js builds from that model's file (its
// training settings) and the core's task facts (target/tasks.json, written by 05-js-unit.sh) name
// its own recipe (penalty, multiplier rule, position loss) and collision check and no other; the
// fixed text around the slots names none on the page (index.html), and in a lesson only those of
// its figures' models. (tests/browser/lessons.test.mjs checks the text shown in a browser.)
import assert from 'node:assert/strict';
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { test } from 'node:test';
import { explanation, recipeOf } from '../../www/ik/explain.js';
import { ORIGINS } from '../../www/ik/names.js';
import { MECHANISMS, ROOT, TASKS_JSON, coreTasks, factsFor, modelBytes, named, offeredPairs, used } from './explain-mechanisms.mjs';

test('every offered model: its sentences name its own recipe and collision check, and no other', () => {
  assert.ok(existsSync(TASKS_JSON), 'target/tasks.json is missing (05-js-unit.sh writes it)');
  const core = coreTasks();
  const pairs = offeredPairs();
  assert.ok(pairs.length >= 20, `${pairs.length} models offered`);
  const seen = new Set();
  for (const { task, origin } of pairs) {
    assert.ok(existsSync(new URL(`www/models/${origin}/${task}.safetensors`, ROOT)), `the page offers ${origin}/${task} and www/models has no such file`);
    const { facts, f, s } = factsFor(core, task, origin, modelBytes(task, origin));
    assert.deepEqual([facts.recipe.penalty, facts.recipe.dual, facts.recipe.positionLoss], [s.penalty, s.dual, s.position_loss], `${origin}/${task}: recipeOf reads the file's settings`);
    const text = Object.values(explanation(facts, ORIGINS.filter((o) => !o.optional).map((o) => o.id))).join(' ');
    assert.deepEqual(named(text), used(f), `${origin}/${task}: the sentences name exactly the mechanisms it uses: ${text}`);
    used(f).forEach((n) => seen.add(n));
  }
  // Between them the offered models use every mechanism, so each one's words are tried both ways.
  assert.deepEqual([...seen].sort(), MECHANISMS.map((m) => m.name).sort());
});

test("a hinge's margins are those of the task's rules", () => {
  const core = coreTasks();
  const jl = explanation(factsFor(core, 'p-jl', 'ours').facts).penalty;
  const obst = explanation(factsFor(core, 'p-jl-4d', 'ours').facts).penalty;
  assert.match(jl, /rad for a joint limit\)/);
  assert.doesNotMatch(jl, /obstacle/);
  assert.match(obst, /rad for a joint limit, [\d.]+ cm for an obstacle\)/);
});

test('a file without recorded settings gets no recipe sentence, only that it is not recorded', () => {
  for (const none of [undefined, null, '', 'null', '{', '3']) assert.equal(recipeOf(none), null, `recipeOf(${JSON.stringify(none)})`);
  const facts = { task: 'p-jl-4d', origin: 'paper-checkpoint', taskLabel: 'P + JL + 4D', collision: 'joints', linkRadius: 0, obstacles: true, jointLimit: 2.09, recipe: null };
  const e = explanation(facts, ['ours']);
  for (const k of ['loss', 'penalty', 'multipliers']) assert.match(e[k], /does not record/);
  assert.deepEqual(named(`${e.loss} ${e.penalty} ${e.multipliers}`), []);
});

/** The text of an HTML fragment, tags dropped. */
const text = (html) => html.replace(/<[^>]*>/g, ' ').replace(/\s+/g, ' ');

/**
 * The models a lesson's figures show ([task, origin]): each <ik-demo>'s (the element's defaults
 * where an attribute is absent); and the two recipes side by side of an <ik-penalty> (the paper's
 * and ours, for the task of the <ik-demo> it is `for`) and of an <ik-lambda> (the committed
 * paper-recipe and ours runs of its `task`).
 */
function figureModels(md) {
  const demos = new Map([...md.matchAll(/<ik-demo\b([^>]*)>/g)].map((m) => [m[1].match(/\bid="([^"]+)"/)?.[1], m[1].match(/\btask="([^"]+)"/)?.[1] ?? 'p-jl-4d-arm']));
  const both = (task) => [[task, 'paper-recipe'], [task, 'ours']];
  const penalty = [...md.matchAll(/<ik-penalty\b[^>]*\bfor="([^"]+)"/g)].flatMap((m) => both(demos.get(m[1])));
  const lambda = [...md.matchAll(/<ik-lambda\b[^>]*\btask="([^"]+)"/g)].flatMap((m) => both(m[1]));
  return [...demoModels(md), ...penalty, ...lambda];
}

/** The models a lesson's <ik-demo> figures show ([task, origin], the element's defaults where an attribute is absent). */
function demoModels(md) {
  return [...md.matchAll(/<ik-demo\b([^>]*)>/g)].flatMap((m) => {
    const task = m[1].match(/\btask="([^"]+)"/)?.[1] ?? 'p-jl-4d-arm';
    const compare = m[1].match(/\bcompare="([^"]+)"/)?.[1];
    return [[task, m[1].match(/\bmodel="([^"]+)"/)?.[1] ?? 'ours'], ...(compare && compare !== 'none' ? [[task, compare]] : [])];
  });
}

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
    const shown = figureModels(md);
    const allowed = new Set(shown.flatMap(([t, o]) => used(factsFor(core, t, o).f)));
    const extra = named(text(md)).filter((n) => !allowed.has(n));
    assert.deepEqual(extra, [], `lessons/${file} names in fixed text what none of its figures' models (${shown.map((x) => x.join('/')).join(', ') || 'none'}) uses`);
  }
});
