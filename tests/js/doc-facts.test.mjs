// scripts/doc-facts.mjs can fail: a document naming a path, an attribute, a property, a task, a
// hook or a trainer subcommand that does not exist is reported, line by line; the real README and
// book pass (that run is scripts/check.d/05-js-unit.sh's and 38-book.sh's).
import assert from 'node:assert/strict';
import test from 'node:test';
import { apiTable, checkText, context } from '../../scripts/doc-facts.mjs';

const ctx = context();

test('doc-facts: a clean document has no problem', () => {
  const good = [
    'Run `bash scripts/dist.sh`, then read `www/ik/api.js` and `docs/training/README.md#eight-heads`.',
    '<ik-demo task="p-jl-4d-arm" heatmap model="compact"></ik-demo>',
    'el.goal = [1, 2]; el.heatmap = true; `cargo run -p trainer --release -- path-bench`',
    'The hook `data-state`, the task `p-jl-shelf-arm`, `--task p-jl`, a placeholder `www/models/ours/<task>.safetensors`.',
    'Not a repository path: ../shared/reference/paper-checkpoints, https://example.com/www/nope.js',
  ].join('\n');
  assert.deepEqual(checkText('docs/book/src/x.md', good, ctx), []);
});

test('doc-facts: each kind of wrong fact is reported with its line', () => {
  const bad = [
    'Run `bash scripts/nope.sh`.', // 1: a missing script
    '<ik-demo task="p-jl-99" colour="red"></ik-demo>', // 2: an unknown task and attribute
    'el.speed = 3; el.state = "x";', // 3: no such property; a read-only one
    'The task `p-jl-4x` and --task q.', // 4: unknown tasks
    'The hook `data-nowhere-at-all`.', // 5: a hook the page never writes
    '`cargo run -p trainer --release -- fly`', // 6: no such subcommand
    'See [the chapter](missing.md).', // 7: a broken link
  ].join('\n');
  const problems = checkText('docs/book/src/x.md', bad, ctx);
  const at = (n) => problems.filter((p) => p.startsWith(`docs/book/src/x.md:${n}:`));
  assert.match(at(1).join(), /scripts\/nope\.sh does not exist/);
  assert.match(at(2).join(), /unknown task p-jl-99/);
  assert.match(at(2).join(), /no attribute colour/);
  assert.match(at(3).join(), /el\.speed is not a settable property/);
  assert.match(at(3).join(), /el\.state .* read-only/);
  assert.match(at(4).join(), /unknown task p-jl-4x/);
  assert.match(at(4).join(), /unknown task q\b/);
  assert.match(at(5).join(), /data-nowhere-at-all/);
  if (ctx.trainer) assert.match(at(6).join(), /no subcommand fly/);
  assert.match(at(7).join(), /missing\.md leads nowhere/);
});

test('doc-facts: an API table that differs from api.js is reported', () => {
  const table = (body) => `<!-- api-table:start -->\n${body}<!-- api-table:end -->`;
  assert.deepEqual(checkText('e.md', table(apiTable()), ctx), []);
  assert.match(checkText('e.md', table(apiTable().replace('`heatmap`', '`heat`')), ctx).join(), /API table differs/);
});
