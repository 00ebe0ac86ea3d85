// The element's properties, checked (pure: no DOM). A host's value for a property becomes the
// attribute's text, or is refused with a sentence that names it; ik-demo.js then sets the
// attribute (so attribute and property never disagree) or shows the sentence and fires ik-error,
// keeping what it shows. The values are untrusted: only their types are inspected (no
// toString() of a host object is called) and a long array is refused by its length, unread.
import { ATTRIBUTES } from './api.js';
import { MAX_R, MIN_R, ORIGINS, TASKS, VIEW, offers, originById, taskById } from './names.js';
import { quote } from './params.js';
import { PATH_SHAPES } from './path.js';

const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));
const KIND = Object.fromEntries(ATTRIBUTES.map((a) => [a.name, a.kind]));
const SHAPES = [...PATH_SHAPES.map((s) => s.id).filter((id) => id !== 'drawn' && id !== 'none'), 'none'];

/** A host value in a notice, by its type only: `“p-jl”`, `[NaN, 1]`, `an array of 1000000 items`, `an object`. */
export function describe(v, depth = 0) {
  if (typeof v === 'string') return quote(v);
  if (typeof v === 'number' || typeof v === 'boolean' || v === null || v === undefined) return String(v);
  if (typeof v === 'bigint') return `${v}n`;
  if (typeof v === 'symbol' || typeof v === 'function') return `a ${typeof v}`;
  if (Array.isArray(v) || ArrayBuffer.isView(v)) {
    if (v.length > 4 || depth > 1) return `an array of ${v.length} item${v.length === 1 ? '' : 's'}`;
    return `[${Array.from(v, (x) => describe(x, depth + 1)).join(', ')}]`;
  }
  return 'an object';
}

const isList = (v) => Array.isArray(v) || (ArrayBuffer.isView(v) && !(v instanceof DataView));
const finite = (v, n) => isList(v) && v.length === n && Array.from(v).every((x) => typeof x === 'number' && Number.isFinite(x));
const num = (x) => String(x);

/**
 * What setting property `name` to `value` does: `{ attr }`, the attribute's new text (`null`:
 * remove it), or `{ error }`, why the value is refused. `ctx`: `{ task, maxObstacles }`, the
 * task shown and how many movable obstacles it takes (4 until its model has loaded).
 */
export function propertyToAttribute(name, value, { task = null, maxObstacles = 4 } = {}) {
  const refuse = (why) => ({ error: `${name} = ${describe(value)} is refused: ${why}` });
  switch (KIND[name]) {
    case 'boolean':
      return typeof value === 'boolean' ? { attr: value ? '' : null } : refuse('it takes true or false');
    case 'goal': {
      if (!finite(value, 2)) return refuse('it takes [x, y], two finite numbers (metres)');
      return { attr: Array.from(value, (c) => num(clamp(c, -VIEW, VIEW))).join(',') };
    }
    case 'obstacles': {
      if (!isList(value)) return refuse('it takes [[x, y, r], …] (metres)');
      if (value.length > maxObstacles) return refuse(`${task ?? 'this task'} takes at most ${maxObstacles} movable obstacle${maxObstacles === 1 ? '' : 's'}`);
      const list = Array.from(value);
      if (!list.every((o) => finite(o, 3) && o[2] > 0)) return refuse('each obstacle is [x, y, r], finite numbers (metres), r > 0');
      return { attr: list.map((o) => [clamp(o[0], -VIEW, VIEW), clamp(o[1], -VIEW, VIEW), clamp(o[2], MIN_R, MAX_R)].map(num).join(',')).join(';') };
    }
    case 'list': {
      if (!isList(value) || value.length === 0 || value.length > ORIGINS.length) return refuse(`it takes an array of 1 to ${ORIGINS.length} of ${ORIGINS.map((o) => o.id).join(', ')}`);
      const list = Array.from(value);
      if (!list.every((o) => typeof o === 'string' && originById(o))) return refuse(`each is one of ${ORIGINS.map((o) => o.id).join(', ')}`);
      return { attr: list.join(' ') };
    }
    case 'url':
      if (value === null || value === undefined) return { attr: null };
      if (value instanceof URL) return { attr: value.href };
      return typeof value === 'string' && value !== '' ? { attr: value } : refuse('it takes a URL (a string) or null');
    default:
      break;
  }
  if (name === 'task') return typeof value === 'string' && taskById(value) ? { attr: value } : refuse(`it is one of ${TASKS.map((t) => t.id).join(', ')}`);
  if (name === 'model' || name === 'compare') {
    if (name === 'compare' && (value === null || value === 'none')) return { attr: value === null ? null : 'none' };
    if (typeof value !== 'string' || !originById(value)) return refuse(`it is one of ${ORIGINS.map((o) => o.id).join(', ')}${name === 'compare' ? ', none or null' : ''}`);
    if (task && !offers(task, value)) return refuse(`${task} has no ${value} model (only our recipes were trained for it)`);
    return { attr: value };
  }
  if (name === 'path') {
    if (value === null) return { attr: null };
    return typeof value === 'string' && SHAPES.includes(value) ? { attr: value } : refuse(`it is one of ${SHAPES.join(', ')} or null`);
  }
  if (name === 'controls') return value === null || value === 'none' ? { attr: value } : refuse("it takes 'none' (the canvas only) or null");
  throw new Error(`invariant: ${name} is not a property of <ik-demo>`);
}

/** The goal property's value from the scene: a fresh `[x, y]`. */
export const goalOf = (scene) => [scene.goal[0], scene.goal[1]];

/** The obstacles property's value from the scene: fresh `[[x, y, r], …]`. */
export const obstaclesOf = (scene) => scene.dynamic.map((o) => [o[0], o[1], o[2]]);
