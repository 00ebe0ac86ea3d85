// Attributes and URL parameters, read and validated (pure: no DOM). Values from a link or an
// attribute are untrusted: they select among known names (names.js) or parse as numbers, and any
// value that does not is reported as text (a notice), never used. Model locations come only from
// the embedder's `models` attribute or the element's own folder, never from a URL parameter.
import { DEFAULT_ORIGIN, DEFAULT_ORIGINS, DEFAULT_TASK, MAX_R, MIN_R, VIEW, offers, originById, taskById } from './names.js';
import { PATH_SHAPES } from './path.js';

/** A path an attribute or link may choose: a built-in shape, or none (a drawn one is drawn). */
const pathById = (id) => id !== 'drawn' && PATH_SHAPES.some((s) => s.id === id);

const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));
const NUMBER = /^\s*[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?\s*$/i;
const numbers = (text, n) => {
  const parts = text.split(',');
  return parts.length === n && parts.every((p) => NUMBER.test(p)) ? parts.map(Number) : null;
};

/** "x,y" (metres) → [x, y] clamped to the workspace, or null if it is not two numbers. */
export function parseGoal(text) {
  const v = numbers(text ?? '', 2);
  return v && v.map((c) => clamp(c, -VIEW, VIEW));
}

/** "x,y,r;x,y,r" (metres) → [[x, y, r], …] clamped to the workspace and radius range, or null. */
export function parseObstacles(text) {
  if (text === null || text === undefined) return null;
  if (text.trim() === '') return [];
  const out = [];
  for (const part of text.split(';')) {
    const v = numbers(part, 3);
    if (!v || !(v[2] > 0)) return null;
    out.push([clamp(v[0], -VIEW, VIEW), clamp(v[1], -VIEW, VIEW), clamp(v[2], MIN_R, MAX_R)]);
  }
  return out;
}

/** A present boolean parameter is on unless it says 0, false or off. */
export const parseFlag = (text) => !['0', 'false', 'off'].includes(String(text).trim().toLowerCase());

/** Quotes an untrusted value for a text notice, shortened so a long one cannot flood the panel. */
export const quote = (v) => `“${String(v).length > 40 ? `${String(v).slice(0, 40)}…` : String(v)}”`;

/** Values of a boolean attribute that read as "off" to a person but "on" to HTML: refused. */
const REFUSED_FLAGS = ['false', '0', 'off', 'no'];

/**
 * A boolean attribute's text (`null` when absent): presence means on, as in HTML (`""`, `"true"`,
 * the attribute's own name, anything else); `false`, `0`, `off` and `no` are refused (`null`
 * is returned for them, so the caller keeps the setting it had and says so).
 */
export function parseBooleanAttribute(text) {
  if (text === null || text === undefined) return false;
  return REFUSED_FLAGS.includes(String(text).trim().toLowerCase()) ? null : true;
}

const FLAG_WORDS = { heatmap: 'the heat map', refine: 'refinement' };

/**
 * The element's settings from its attributes (`get(name)` returns the attribute or null):
 * `{ task, origin, compare, origins, goal, obstacles, path, heatmap, refine, notices }`, every
 * value valid, every rejected one named in `notices` (text). A rejected value leaves the setting
 * as it was in `previous` (the settings read before, on a live element), else at its default;
 * `goal` and `obstacles` are null where the attribute is absent or rejected (the scene keeps its own).
 */
export function readAttributes(get, previous = null) {
  const notices = [];
  const t = get('task');
  const fallbackTask = previous?.task ?? DEFAULT_TASK;
  const task = taskById(t) ? t : t === null ? DEFAULT_TASK : fallbackTask;
  if (t !== null && task !== t) notices.push(`unknown task ${quote(t)}, showing ${task}`);
  const listed = (get('origins') ?? DEFAULT_ORIGINS.join(' ')).split(/\s+/).filter(Boolean);
  const unknown = listed.filter((o) => !originById(o));
  if (unknown.length) notices.push(`unknown model origin ${unknown.map(quote).join(', ')} ignored`);
  // Only the origins that have a model for this task (the whole-arm tasks: ours and compact).
  const origins = listed.filter((o) => originById(o) && offers(task, o));
  const m = get('model');
  const kept = previous && offers(task, previous.origin) ? previous.origin : DEFAULT_ORIGIN;
  let origin = originById(m) ? m : m === null ? DEFAULT_ORIGIN : kept;
  if (m !== null && origin !== m) notices.push(`unknown model ${quote(m)}, showing ${origin}`);
  else if (!offers(task, origin)) {
    notices.push(`${task} has no ${origin} model (only our recipes were trained for it), showing ${DEFAULT_ORIGIN}`);
    origin = DEFAULT_ORIGIN;
  }
  const c = get('compare');
  const known = c === null || c === 'none' || !!originById(c);
  const asked = known ? c : previous?.compare ?? null;
  const compare = originById(asked) && asked !== origin && offers(task, asked) ? asked : null;
  if (!known) notices.push(`unknown model to compare ${quote(c)}, comparing ${compare ?? 'nothing'}`);
  const g = get('goal');
  const goal = g === null ? null : parseGoal(g);
  if (g !== null && !goal) notices.push(`goal ${quote(g)} is not "x,y" in metres`);
  const o = get('obstacles');
  const obstacles = o === null ? null : parseObstacles(o);
  if (o !== null && !obstacles) notices.push(`obstacles ${quote(o)} are not "x,y,r;…" in metres`);
  const pa = get('path');
  const path = pa === null ? null : pathById(pa) ? pa : previous?.path ?? 'none';
  if (pa !== null && path !== pa) notices.push(`unknown path ${quote(pa)}, ${path === 'none' ? 'the target is dragged' : `the target stays on the ${path}`}`);
  const co = get('controls');
  if (co !== null && co !== 'none') notices.push(`controls ${quote(co)} is not "none"; the panel is shown`);
  const flags = {};
  for (const name of ['heatmap', 'refine']) {
    const text = get(name);
    const on = parseBooleanAttribute(text);
    flags[name] = on ?? previous?.[name] ?? false;
    if (on === null) {
      notices.push(`${name}=${quote(text)} is refused: a boolean attribute is on when present, so remove it to turn ${FLAG_WORDS[name]} off (${FLAG_WORDS[name]} stays ${flags[name] ? 'on' : 'off'})`);
    }
  }
  return { task, origin, compare, origins: origins.includes(origin) ? origins : [...origins, origin], goal, obstacles, path, ...flags, notices };
}

/**
 * Where a model file is: `models` is the embedder's base URL (an attribute, never a URL
 * parameter), else `fallback` (the element's own `models/` folder). Only known names form the path.
 */
export function modelUrl(models, fallback, origin, task, baseURI) {
  if (!originById(origin)) throw new Error(`unknown model origin ${quote(origin)}`);
  if (!taskById(task)) throw new Error(`unknown task ${quote(task)}`);
  return new URL(`${origin}/${task}.safetensors`, modelsBase(models, fallback, baseURI)).href;
}

/** The folder every model file comes from (see modelUrl), as a URL ending in `/`. */
export function modelsBase(models, fallback, baseURI) {
  const base = new URL(models || fallback, baseURI);
  if (!base.pathname.endsWith('/')) base.pathname += '/';
  base.search = '';
  base.hash = '';
  return base;
}

/** Where the replay index of our committed `task` model is (www/models/ours/replay/<task>.json). */
export function replayIndexUrl(base, task) {
  if (!taskById(task)) throw new Error(`unknown task ${quote(task)}`);
  return new URL(`ours/replay/${task}.json`, base).href;
}

/**
 * A file named inside a replay index (untrusted text), resolved against the index's URL: only
 * a `.safetensors` or `.jsonl` file in the same folder tree as the models (same origin, under
 * `base`); anything else throws, naming the value.
 */
export function replayFileUrl(file, indexUrl, base) {
  if (typeof file !== 'string' || file === '') throw new Error(`a replay file name must be a non-empty string, found ${quote(file)}`);
  let url;
  try {
    url = new URL(file, indexUrl);
  } catch {
    throw new Error(`replay file ${quote(file)} is not a URL`);
  }
  const b = new URL(base);
  if (url.origin !== b.origin || !url.pathname.startsWith(b.pathname) || url.search || url.hash) {
    throw new Error(`replay file ${quote(file)} is outside the models folder; refused`);
  }
  if (!/\.(safetensors|jsonl)$/.test(url.pathname)) throw new Error(`replay file ${quote(file)} is not a .safetensors or .jsonl file; refused`);
  return url.href;
}

const URL_VALUES = {
  task: (v) => !!taskById(v),
  model: (v) => !!originById(v),
  compare: (v) => v === 'none' || !!originById(v),
  controls: (v) => v === 'none',
  origins: (v) => {
    const list = v.split(/\s+/).filter(Boolean);
    return list.length > 0 && list.every((o) => originById(o));
  },
  goal: (v) => parseGoal(v) !== null,
  obstacles: (v) => parseObstacles(v) !== null,
  path: pathById,
};
const URL_FLAGS = ['heatmap', 'refine'];

/**
 * What a page URL's query asks for: `{ set: [[attr, value]], toggle: [[attr, on]], rejected: [text] }`.
 * Only the names above are read; `models` (and any other parameter) is never applied.
 */
export function readUrlParams(search) {
  const q = new URLSearchParams(search);
  const set = [];
  const toggle = [];
  const rejected = [];
  for (const [name, ok] of Object.entries(URL_VALUES)) {
    if (!q.has(name)) continue;
    if (ok(q.get(name))) set.push([name, q.get(name)]);
    else rejected.push(`URL parameter ${name}=${quote(q.get(name))} is not a known value; ignored`);
  }
  for (const name of URL_FLAGS) if (q.has(name)) toggle.push([name, parseFlag(q.get(name))]);
  // The paper's own checkpoints are offered when the server provides them (scripts/serve.py does,
  // from ../shared/reference/paper-checkpoints; they are never committed).
  if (q.has('checkpoints') && !q.has('origins')) set.push(['origins', [...DEFAULT_ORIGINS, 'paper-checkpoints'].join(' ')]);
  if (q.has('models')) rejected.push('URL parameter models is ignored: only the embedding page chooses where models come from');
  return { set, toggle, rejected };
}

/** Copies a page URL's valid parameters onto an element; rejected ones become its text notice. */
export function applyUrlParams(el, search = globalThis.location?.search ?? '') {
  const { set, toggle, rejected } = readUrlParams(search);
  for (const [name, value] of set) el.setAttribute(name, value);
  for (const [name, on] of toggle) el.toggleAttribute(name, on);
  if (rejected.length) el.setNotice?.('url', rejected.join('; '));
  return { set, toggle, rejected };
}
