// Model loading: one wasm instance per page, one load and parse per model file, shared by every
// <ik-demo> on the page. Where a file lives is decided by params.js (modelUrl), never here. The
// wasm glue is imported on first use, so importing the element (in Node, or in a static-site
// build) loads no wasm and touches no DOM.
import { PACKED } from './build.js';
import { unpack } from './packed.js';

const GLUE = new URL('../pkg/ldl_ik.js', import.meta.url).href;
const PACKED_WASM = new URL('../pkg/ldl_ik_bg.wasm.js', import.meta.url).href;
const RAW_WASM = new URL('../pkg/ldl_ik_bg.wasm', import.meta.url).href;

let wasm = null; // Promise<{ glue, module }>
const cache = new Map(); // url -> Promise<{ solver, bytes }>

/** The bytes of a packed twin (`<url>.js`, written by scripts/dist.sh). */
async function importPacked(url) {
  return unpack((await import(url)).default);
}

/**
 * The wasm module, compiled and initialised once per page: from `wasmUrl` (the `wasm` attribute,
 * fetched), else from the copy next to this file. `{ glue, module }`: `module` (a compiled
 * WebAssembly.Module) is what the heat-map worker is started with, so it fetches nothing.
 */
export function ensureWasm(wasmUrl) {
  wasm ??= (async () => {
    const glue = await import(GLUE);
    let module;
    if (wasmUrl) module = await WebAssembly.compile(await fetchBytes(wasmUrl, 'the wasm module'));
    else if (PACKED) module = await WebAssembly.compile(await importPacked(PACKED_WASM));
    else module = await WebAssembly.compile(await fetchBytes(RAW_WASM, 'the wasm module'));
    await glue.default({ module_or_path: module });
    return { glue, module };
  })();
  wasm.catch(() => (wasm = null));
  return wasm;
}

/** The bytes at `url`; a failure says whether `what` is missing (HTTP 404) or unreachable. */
export async function fetchBytes(url, what) {
  let res;
  try {
    res = await fetch(url);
  } catch (err) {
    throw new Error(`could not load ${what} from ${url}: ${err?.message ?? err}`);
  }
  if (res.status === 404) throw Object.assign(new Error(`${what} is not there (HTTP 404): ${url}`), { status: 404 });
  if (!res.ok) throw new Error(`could not load ${what} (HTTP ${res.status}): ${url}`);
  return new Uint8Array(await res.arrayBuffer());
}

/**
 * The solver for the model file at `url` (a paper checkpoint needs `task`); `packed`: load the
 * file's `.js` twin instead of fetching it. A failure is not cached; its message says whether
 * the file is missing or is not a model.
 */
export function loadModel(url, task, { packed = false, wasmUrl } = {}) {
  const key = `${packed ? 'packed:' : ''}${url}`;
  if (!cache.has(key)) {
    const p = (async () => {
      const { glue } = await ensureWasm(wasmUrl);
      let bytes;
      if (packed) {
        try {
          bytes = await importPacked(`${url}.js`);
        } catch (err) {
          throw new Error(`could not load the model ${url}.js: ${err?.message ?? err}`);
        }
      } else bytes = await fetchBytes(url, 'the model file');
      try {
        return { solver: glue.Solver.fromBytes(bytes, task), bytes };
      } catch (err) {
        throw new Error(`${url} is not a usable model file: ${err?.message ?? err}`);
      }
    })();
    p.catch(() => cache.delete(key));
    cache.set(key, p);
  }
  return cache.get(key);
}

/**
 * One solve as plain values; the wasm Solution is freed at once. With a previous pose (the
 * last frame's, same model) the core takes the feasible answer nearest to it, so the arm does
 * not flip between solution branches (elbow up / down), and where that answer is a jump away
 * the arm swings to it over the next frames instead (`solveDrag`, `swing` set until it
 * arrives; `swinging`: the last frame's answer swung, so this one keeps its pace): it moves
 * continuously whatever moved the target, a pointer, the keys or the host.
 */
export function solveWith(solver, goal, obstacles, refined, previous = null, swinging = false) {
  const s = previous
    ? solver.solveDrag(goal[0], goal[1], obstacles, previous, refined, swinging)
    : refined ? solver.solveRefined(goal[0], goal[1], obstacles) : solver.solve(goal[0], goal[1], obstacles);
  return plainSolution(s);
}

/** A wasm class's getters (named once, in Rust). */
const gettersOf = new WeakMap();
function getters(proto) {
  let names = gettersOf.get(proto);
  if (!names) {
    names = Object.entries(Object.getOwnPropertyDescriptors(proto)).filter(([, d]) => d.get).map(([name]) => name);
    gettersOf.set(proto, names);
  }
  return names;
}

/** A wasm Solution's getters as a plain object, `head` as given (a path's: -1); frees it. */
export function plainSolution(s, head = s.head) {
  const out = {};
  for (const name of getters(Object.getPrototypeOf(s))) out[name] = s[name];
  out.head = head;
  s.free();
  return out;
}

/**
 * One frame's solutions: `sol` (refined when `refining`), `netSol` (the network alone, when
 * refining) and `ghostSol` (the compared model's network, if any). `sol.head` is the network's
 * hypothesis, `sol.start` (refined only) the refinement's start in the core's words. `last` is
 * the previous frame's `{ sol, netSol, ghostSol }` for the same models (or `{}`): each arm then
 * moves to the feasible pose nearest to where it was, swinging there where that is a jump away.
 */
export function solveFrame(solver, ghost, goal, obstacles, refining, last = {}) {
  const swung = (s) => s?.swing !== undefined;
  const sol = solveWith(solver, goal, obstacles, refining, last.sol?.theta, swung(last.sol));
  const netSol = refining ? solveWith(solver, goal, obstacles, false, last.netSol?.theta, swung(last.netSol)) : null;
  const ghostSol = ghost ? solveWith(ghost, goal, obstacles, false, last.ghostSol?.theta, swung(last.ghostSol)) : null;
  return { sol, netSol, ghostSol };
}
