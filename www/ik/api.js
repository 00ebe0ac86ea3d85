// The element's public API as data: each attribute with its property, type, default and how it
// reflects; the events and their `detail`; the CSS custom properties and `::part()` names; the
// test-only hooks. One definition: ik-demo.js makes its properties from ATTRIBUTES, scripts/dist.sh
// writes dist/custom-elements.json and dist/ik-demo.d.ts from all of it (ik/manifest.js), and the book's API table (docs/book/src/embedding.md)
// is checked against it (scripts/doc-facts.mjs). Pure data: no DOM, no wasm.
import { DEFAULT_GOAL, DEFAULT_ORIGIN, DEFAULT_TASK, ORIGINS, TASKS } from './names.js';

const union = (ids) => ids.map((id) => `'${id}'`).join(' | ');
const TASK_TYPE = union(TASKS.map((t) => t.id));
const ORIGIN_TYPE = union(ORIGINS.map((o) => o.id));

/**
 * Every attribute, each with a property of the same name. `kind` says how the two relate:
 * `string` (the property is the attribute's text, validated), `boolean` (presence means true),
 * `list` (a space-separated attribute, an array property), `goal` and `obstacles` (metres:
 * "x,y" ↔ [x, y], "x,y,r;…" ↔ [[x, y, r], …]), `url` (any text; the embedder's choice).
 */
export const ATTRIBUTES = [
  { name: 'task', kind: 'string', type: TASK_TYPE, default: DEFAULT_TASK, description: 'The task: which constraints the arm must keep, and which models are offered.' },
  { name: 'model', kind: 'string', type: ORIGIN_TYPE, default: DEFAULT_ORIGIN, description: "Which model of the task moves the arm: ours, compact (a fast start for refinement), paper-recipe, or paper-checkpoints (only where the server provides them)." },
  { name: 'compare', kind: 'string', type: `${ORIGIN_TYPE} | 'none'`, default: 'none', description: 'A second model of the task, drawn as a dashed purple arm.' },
  { name: 'origins', kind: 'list', type: `Array<${ORIGIN_TYPE}>`, default: 'ours compact paper-recipe (dist/: ours compact)', description: 'The models the panel offers, space-separated in the attribute.' },
  { name: 'heatmap', kind: 'boolean', type: 'boolean', default: false, description: 'The error heat map over the workspace. Presence means on; the values false, 0, off and no are refused with a notice.' },
  { name: 'refine', kind: 'boolean', type: 'boolean', default: false, description: "Refine the network's answer numerically (the network-alone arm is drawn too). Presence means on; false, 0, off and no are refused." },
  { name: 'path', kind: 'string', type: "'circle' | 'eight' | 'line' | 'none' | 'drawn'", default: 'none', description: "The target follows a path, solved in one call. The property reads 'drawn' after the user draws one; it cannot be set to 'drawn'." },
  { name: 'controls', kind: 'string', type: "'none' | null", default: null, description: "'none' hides the panel (the canvas only)." },
  { name: 'goal', kind: 'goal', type: '[number, number]', default: DEFAULT_GOAL, description: 'The target, metres, clamped to the drawn workspace (±3.3 m). The property reads the goal as it is now, after drags.' },
  { name: 'obstacles', kind: 'obstacles', type: 'Array<[number, number, number]>', default: "the task's", description: 'The movable obstacles, x, y and radius in metres (radius 0.05–1 m), at most as many as the task takes.' },
  { name: 'models', kind: 'url', type: 'string | null', default: 'models/ next to ik-demo.js', description: 'The base URL of the model folders (<models>/<origin>/<task>.safetensors). Never taken from a URL parameter.' },
  { name: 'wasm', kind: 'url', type: 'string | null', default: 'next to ik-demo.js', description: 'The URL of a .wasm file; the first element on a page decides for all. Never taken from a URL parameter.' },
];

/** The attribute names, as `observedAttributes`. */
export const ATTRIBUTE_NAMES = ATTRIBUTES.map((a) => a.name);

/** Read-only properties and the methods a host may call. */
export const MEMBERS = [
  { name: 'state', kind: 'field', readonly: true, type: "'loading' | 'ready' | 'error'", description: 'Whether a model is loaded and drawn; the same as the data-state hook.' },
];

/** The events, each a CustomEvent that bubbles and is composed, with a plain JSON-safe detail. */
export const EVENTS = [
  { name: 'ik-ready', detail: '{ task: string, model: string }', description: 'A model is loaded and its first frame drawn (again after each change of task or model).' },
  { name: 'ik-solve', detail: '{ theta: number[], error: number | null, feasible: boolean, violations: string[], goal: [number, number], obstacles: Array<[number, number, number]>, refined: boolean }', description: 'Each new answer: joint angles (radians, each relative to the link before), the hand\'s distance from the goal (m), whether every constraint of the model holds, and every broken one in words.' },
  { name: 'ik-error', detail: '{ message: string }', description: 'A refused value (attribute or property), a model that did not load, or a failed solve; the same text is shown in the notice and the element keeps its last good state.' },
];

/** CSS custom properties, set on the element (e.g. `ik-demo { --ik-panel-background: #fff }`). */
export const CSS_PROPERTIES = [
  { name: '--ik-panel-background', default: '#f8fafc (dark scheme: #0f172a)', description: "The panel's background." },
  { name: '--ik-ok', default: '#15803d (dark: #4ade80)', description: 'The colour of a readout that is within its target.' },
  { name: '--ik-bad', default: '#dc2626 (dark: #f87171)', description: 'The colour of a readout that misses, and of an error status.' },
  { name: '--ik-focus', default: '#2563eb', description: 'The focus ring of the canvas and the controls.' },
  { name: '--ik-radius', default: '10px', description: 'The corner radius of the canvas and the panel.' },
];

/** `::part()` names. */
export const PARTS = [
  { name: 'canvas', description: 'The workspace canvas.' },
  { name: 'panel', description: 'The panel of controls and readouts.' },
  { name: 'readout', description: 'The live readout inside the panel.' },
  { name: 'legend', description: 'The colour legend under the canvas.' },
  { name: 'notice', description: 'The notice under the canvas (refused values, load failures).' },
  { name: 'status', description: 'The loading or error status over the canvas.' },
];

/** Test hooks: data-* attributes the element writes on itself, and methods. Not an API: they may change. */
export const TEST_HOOKS = [
  'data-state', 'data-model', 'data-task', 'data-heads', 'data-ee-x', 'data-ee-y', 'data-goal-x', 'data-goal-y', 'data-error',
  'data-feasible', 'data-collision', 'data-link-collision', 'data-whole-arm-free', 'data-obstacle-hits', 'data-theta',
  'data-obstacles', 'data-selected', 'data-refined', 'data-head', 'data-pick', 'data-change', 'data-branch-ended',
  'data-swing', 'data-start', 'data-network-ee-x', 'data-network-ee-y', 'data-network-error', 'data-network-pick',
  'data-compare-ee-x', 'data-compare-ee-y', 'data-heatmap-count', 'data-heat-mode', 'data-notice', 'data-load-error',
  'data-solve-us', 'data-refine-steps', 'data-step-error', 'data-path', 'data-path-waypoints', 'data-path-at',
  'data-path-jumps', 'data-path-unavoidable', 'data-path-violated', 'data-path-largest', 'data-path-ms',
  'data-path-solves', 'data-path-plotted', 'data-path-playing', 'data-hypotheses',
  'toClient(x, y)', 'frameTimes()', 'frameMoves(since)',
];
