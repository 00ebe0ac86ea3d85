// What the element tells its host, as CustomEvents (ik-ready, ik-solve, ik-error; api.js lists
// them). Each `detail` is a plain object of numbers, booleans, strings and arrays of them
// (JSON-safe: no typed arrays, no wasm objects, no NaN), made by the pure functions here.
import { brokenConstraints } from './format.js';

const round = (v) => (Number.isFinite(v) ? v : null);

/** `ik-solve`'s detail for the arm shown (`sol`, a plain solution) at `goal` among `dynamic` obstacles. */
export function solveDetail(sol, { goal, dynamic, refined, nStatic = 0 }) {
  return {
    theta: Array.from(sol.theta, Number),
    error: round(sol.error),
    feasible: !!sol.feasible,
    violations: brokenConstraints(sol, nStatic, dynamic.length),
    goal: [goal[0], goal[1]],
    obstacles: dynamic.map((o) => [o[0], o[1], o[2]]),
    refined: !!refined,
  };
}

/** A key that changes when an ik-solve detail says something new (the same answer redrawn is not). */
export const solveKey = (d) => JSON.stringify([d.theta, d.goal, d.obstacles, d.refined]);

/** `ik-ready`'s detail: the task and the model shown (`ours`, `compact`, …, `trained`, a kept id). */
export const readyDetail = (task, model) => ({ task: String(task), model: String(model) });

/** `ik-error`'s detail. */
export const errorDetail = (message) => ({ message: String(message) });

/** Dispatches `name` on `el` with `detail`: it bubbles and crosses shadow roots, as a native event would. */
export function emit(el, name, detail) {
  el.dispatchEvent(new CustomEvent(name, { detail, bubbles: true, composed: true }));
}
