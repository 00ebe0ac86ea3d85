#!/usr/bin/env node
// The docs' facts, checked against the repository, so README.md and the book (docs/book/src/)
// cannot drift from what is there:
//   - every repository path they name (`www/ik/api.js`, `scripts/dist.sh`, `docs/training/`, …)
//     exists; `dist/…` and `www/pkg/…` only once built (they are build output);
//   - every relative link of a chapter leads to a file (images/… to docs/…);
//   - every attribute on an `<ik-demo …>` tag and every `el.x = …` property is one of the
//     element's (www/ik/api.js), and `task=`/`model=` values are known names;
//   - every task name (`p-jl…`, `--task X`, `task=X`) is one of www/ik/names.js;
//   - every `data-…` hook is one the page's code writes or reads;
//   - every `trainer` subcommand (`cargo run -p trainer --release -- X`) is one trainer defines;
//   - the Embedding chapter's API table is the one made from www/ik/api.js.
//
//   node scripts/doc-facts.mjs            check README.md and docs/book/src/*.md
//   node scripts/doc-facts.mjs --write    rewrite the API table, then check
//   node scripts/doc-facts.mjs FILE…      check these files only
import { existsSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const BOOK = 'docs/book/src';
const TABLE = /(<!-- api-table:start -->\n)[\s\S]*?(<!-- api-table:end -->)/;

const api = await import(pathToFileURL(path.join(ROOT, 'www/ik/api.js')).href);
const names = await import(pathToFileURL(path.join(ROOT, 'www/ik/names.js')).href);

const bar = (s) => String(s ?? '–').replace(/\|/g, '\\|').replace(/\n/g, ' ');
// Prose cells: `<models>` and the like are text, not tags.
const cell = (s) => bar(s).replace(/</g, '&lt;').replace(/>/g, '&gt;');
const code = (s) => (s === null || s === undefined || s === '' ? '–' : `\`${bar(typeof s === 'string' ? s : JSON.stringify(s))}\``);

/** The Embedding chapter's API table, from www/ik/api.js (markdown). */
export function apiTable() {
  const rows = (head, list) => [`| ${head.join(' | ')} |`, `|${head.map(() => '---').join('|')}|`, ...list.map((r) => `| ${r.join(' | ')} |`)].join('\n');
  const reflect = (a) => ({ boolean: 'yes (present = `true`)', goal: 'yes (`"x,y"` ↔ `[x, y]`)', obstacles: 'yes (`"x,y,r;…"` ↔ `[[x, y, r], …]`)', list: 'yes (space-separated ↔ array)' })[a.kind] ?? 'yes';
  return [
    '### Attributes and properties',
    '',
    'Each attribute has a property of the same name.',
    '',
    rows(['attribute / property', 'type', 'default', 'reflected', 'what it does'], api.ATTRIBUTES.map((a) => [`\`${a.name}\``, code(a.type), code(a.default), reflect(a), cell(a.description)])),
    '',
    rows(['read-only property', 'type', 'what it says'], api.MEMBERS.map((m) => [`\`${m.name}\``, code(m.type), cell(m.description)])),
    '',
    '### Events',
    '',
    'Each is a `CustomEvent` on the element that bubbles and is composed; `detail` is a plain, JSON-safe object.',
    '',
    rows(['event', 'detail', 'when'], api.EVENTS.map((e) => [`\`${e.name}\``, code(e.detail), cell(e.description)])),
    '',
    '### CSS custom properties and parts',
    '',
    rows(['custom property', 'default', 'what it sets'], api.CSS_PROPERTIES.map((c) => [`\`${c.name}\``, cell(c.default), cell(c.description)])),
    '',
    rows(['`::part()`', 'what it is'], api.PARTS.map((p) => [`\`${p.name}\``, cell(p.description)])),
    '',
    '### Test hooks (test-only)',
    '',
    'Not an API: the browser tests read these, and they may change in any version.',
    `The element writes ${api.TEST_HOOKS.filter((h) => h.startsWith('data-')).map((h) => `\`${h}\``).join(', ')} on itself,`,
    `and has the methods ${api.TEST_HOOKS.filter((h) => !h.startsWith('data-')).map((h) => `\`${h}\``).join(', ')}.`,
    '',
  ].join('\n');
}

/** trainer's subcommands, from its clap enum (kebab-case), or null where it cannot be read. */
function trainerCommands(root) {
  const file = path.join(root, 'trainer/src/main.rs');
  if (!existsSync(file)) return null;
  const m = readFileSync(file, 'utf8').match(/enum Command\s*\{([\s\S]*?)\n\}/);
  if (!m) return null;
  const variants = [...m[1].matchAll(/^\s*([A-Z][A-Za-z]*)\s*[({,]/gm)].map((v) => v[1].replace(/([a-z])([A-Z])/g, '$1-$2').toLowerCase());
  return variants.length ? new Set(variants) : null;
}

/** The page's code as one text (www/*.js, www/ik/*.js), for the data-* hooks. */
function pageCode(root) {
  const files = [
    ...readdirSync(path.join(root, 'www')).filter((f) => f.endsWith('.js')).map((f) => `www/${f}`),
    ...readdirSync(path.join(root, 'www/ik')).filter((f) => f.endsWith('.js')).map((f) => `www/ik/${f}`),
  ];
  return files.map((f) => readFileSync(path.join(root, f), 'utf8')).join('\n');
}

/** What the checks compare with, read from the repository at `root`. */
export function context(root = ROOT) {
  return {
    root,
    attributes: new Set(api.ATTRIBUTE_NAMES),
    members: new Set(api.MEMBERS.map((m) => m.name)),
    tasks: new Set(names.TASKS.map((t) => t.id)),
    origins: new Set(names.ORIGINS.map((o) => o.id)),
    trainer: trainerCommands(root),
    code: pageCode(root),
    built: { dist: existsSync(path.join(root, 'dist/ik-demo.js')), pkg: existsSync(path.join(root, 'www/pkg/ldl_ik.js')) },
  };
}

// A path runs on over placeholders (`<task>`, `*`, `{a,b}`, `…`, `$x`), and one with any is not checked.
const PATH = /(?<![\w./~-])((?:src|www|tests|scripts|docs|trainer|measure|benches|dist|\.ci|\.cargo)\/[\w./@<>*{},…$-]*|(?:README|CHANGELOG)\.md|LICENSE-(?:MIT|APACHE)|Cargo\.(?:toml|lock)|rust-toolchain\.toml)/g;
const PLACEHOLDER = /[<>*{}…$]/;
const HTML_ATTRS = new Set(['id', 'class', 'style', 'hidden', 'title', 'lang', 'slot', 'part', 'tabindex']);
const camel = (s) => s.replace(/-(\w)/g, (_, c) => c.toUpperCase());

/** The problems of one document `text` (named `file`, relative to the root), as sentences. */
export function checkText(file, text, ctx) {
  const problems = [];
  const say = (line, what) => problems.push(`${file}:${line}: ${what}`);
  const lines = text.split('\n');
  lines.forEach((l, i) => {
    const n = i + 1;
    const noUrls = l.replace(/\bhttps?:\/\/\S+/g, '');
    // Repository paths.
    for (const m of noUrls.matchAll(PATH)) {
      const p = m[1].replace(/[.,;:]+$/, '').replace(/#.*$/, '');
      if (PLACEHOLDER.test(p)) continue;
      if ((p.startsWith('dist/') && !ctx.built.dist) || (p.startsWith('www/pkg/') && !ctx.built.pkg)) continue;
      if (!existsSync(path.join(ctx.root, p))) say(n, `the path ${p} does not exist`);
    }
    // Relative links of a chapter (the README's are paths, checked above).
    if (file.startsWith(`${BOOK}/`)) {
      for (const m of l.matchAll(/\]\(([^)\s]+)\)/g)) {
        const target = m[1].replace(/#.*$/, '');
        if (!target || /^[a-z]+:/.test(target)) continue;
        const onDisk = target.startsWith('images/') ? path.join(ctx.root, 'docs', target.slice('images/'.length)) : path.join(ctx.root, path.dirname(file), target);
        if (!existsSync(onDisk)) say(n, `the link ${m[1]} leads nowhere`);
      }
    }
    // Attributes of <ik-demo> tags, and their values where they are names.
    for (const tag of l.matchAll(/<ik-demo\b([^>]*)>/g)) {
      for (const a of tag[1].matchAll(/([\w-]+)(?:="([^"]*)")?/g)) {
        const [, name, value] = a;
        if (!ctx.attributes.has(name) && !HTML_ATTRS.has(name) && !name.startsWith('data-')) say(n, `<ik-demo> has no attribute ${name}`);
        if (name === 'task' && value !== undefined && !ctx.tasks.has(value)) say(n, `unknown task ${value} in task="${value}"`);
        if ((name === 'model' || name === 'compare') && value !== undefined && value !== 'none' && !ctx.origins.has(value)) say(n, `unknown model ${value}`);
      }
    }
    // Properties a snippet sets.
    for (const m of l.matchAll(/\bel\.([A-Za-z]+)\s*=(?!=)/g)) {
      if (!ctx.attributes.has(m[1])) say(n, `el.${m[1]} is not a settable property of <ik-demo>${ctx.members.has(m[1]) ? ' (it is read-only)' : ''}`);
    }
    // Task names.
    const tasks = [...l.matchAll(/\bp-jl[a-z0-9-]*/g)].map((m) => m[0].replace(/-+$/, ''));
    tasks.push(...[...l.matchAll(/(?:--task[ =]|[?&\s`]task=["']?)([a-z][a-z0-9-]*)/g)].map((m) => m[1]));
    for (const t of tasks) if (!ctx.tasks.has(t)) say(n, `unknown task ${t} (www/ik/names.js has ${[...ctx.tasks].join(', ')})`);
    // data-* hooks the page's code writes or reads.
    for (const m of l.matchAll(/`(data-[a-z][a-z0-9-]*)/g)) {
      const h = m[1];
      if (!ctx.code.includes(h) && !new RegExp(`\\b${camel(h.slice(5))}\\b`).test(ctx.code)) say(n, `the hook ${h} is not in the page's code`);
    }
    // trainer subcommands.
    if (ctx.trainer) {
      for (const m of l.matchAll(/-p trainer(?: --release)? -- ([a-z][a-z-]*)/g)) {
        if (!ctx.trainer.has(m[1])) say(n, `trainer has no subcommand ${m[1]} (it has ${[...ctx.trainer].join(', ')})`);
      }
    }
  });
  // The API table, where a document has one.
  const t = text.match(TABLE);
  if (t && t[0] !== `${'<!-- api-table:start -->\n'}${apiTable()}${'<!-- api-table:end -->'}`) {
    problems.push(`${file}: the API table differs from www/ik/api.js (node scripts/doc-facts.mjs --write rewrites it)`);
  }
  return problems;
}

/** README.md and every chapter of the book, relative to the root. */
export function documents(root = ROOT) {
  return ['README.md', ...readdirSync(path.join(root, BOOK)).filter((f) => f.endsWith('.md')).sort().map((f) => `${BOOK}/${f}`)];
}

async function main(args) {
  const write = args.includes('--write');
  const files = args.filter((a) => !a.startsWith('--'));
  const docs = files.length ? files : documents();
  if (write) {
    for (const f of docs) {
      const full = path.join(ROOT, f);
      const text = readFileSync(full, 'utf8');
      if (TABLE.test(text)) writeFileSync(full, text.replace(TABLE, (_, start, end) => `${start}${apiTable()}${end}`));
    }
  }
  const ctx = context();
  const problems = docs.flatMap((f) => checkText(f, readFileSync(path.join(ROOT, f), 'utf8'), ctx));
  const skipped = [!ctx.built.dist && 'dist/ (not built)', !ctx.built.pkg && 'www/pkg/ (not built)', !ctx.trainer && 'trainer subcommands (trainer/src/main.rs unreadable)'].filter(Boolean);
  for (const p of problems) console.error(`doc-facts: ${p}`);
  console.log(`doc-facts: ${docs.length} documents, ${problems.length} problem(s)${skipped.length ? `; not checked: ${skipped.join(', ')}` : ''}`);
  return problems.length ? 1 : 0;
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) process.exitCode = await main(process.argv.slice(2));
