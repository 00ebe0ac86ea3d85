// The names a page may choose among, and the fixed sizes of the drawn workspace. A URL parameter or
// attribute selects one of these by id; nothing else picks a task, a model folder or a file.

import { CORE_TASKS } from './tasks.js';

const WHOLE_ARM_ORIGINS = ['ours', 'compact'];

/**
 * The tasks, as the core lists them (tasks.js is generated from it): id and menu label
 * (the paper's label and what the task asks). Only our recipes were trained for the whole-arm
 * tasks (no link may cross an obstacle; the paper checks only the joints and the hand), so only
 * `ours` and `compact` are offered there.
 */
export const TASKS = Object.freeze(
  CORE_TASKS.map((t) =>
    Object.freeze({
      id: t.id,
      label: `${t.label} — ${t.summary}`,
      ...(t.collision === 'arm' ? { origins: WHOLE_ARM_ORIGINS } : {}),
    }),
  ),
);

/** Model folders under `models/`; `optional` ones are offered only when asked for (`origins`). */
export const ORIGINS = [
  { id: 'ours', label: 'ours' },
  { id: 'compact', label: 'compact 3×16 (refine it)' },
  { id: 'paper-recipe', label: "paper's recipe" },
  { id: 'paper-checkpoints', label: "paper's own checkpoint", optional: true },
];

export const DEFAULT_TASK = 'p-jl-4d-arm';
export const DEFAULT_ORIGIN = 'ours';
export { DEFAULT_ORIGINS } from './build.js';

export const taskById = (id) => TASKS.find((t) => t.id === id) ?? null;
/** Whether models of `origin` exist for `task` (the whole-arm tasks have only our recipes). */
export const offers = (task, origin) => !taskById(task)?.origins || taskById(task).origins.includes(origin);
export const originById = (id) => ORIGINS.find((o) => o.id === id) ?? null;
/** An origin's label without its parenthesised note ("compact 3×16"). */
export const originLabel = (id) => (originById(id)?.label ?? '').replace(/ \(.*\)$/, '');

export const VIEW = 3.3; // half-width of the drawn workspace (m)
export const MIN_R = 0.05; // obstacle radius range the page allows (m)
export const MAX_R = 1.0;
export const DEFAULT_GOAL = [1.55, 1.05];
export const DEFAULT_DYNAMIC = [
  [1.35, -0.25, 0.4],
  [-0.6, 1.45, 0.4],
  [-1.25, -0.7, 0.4],
  [0.35, -1.45, 0.4],
];
