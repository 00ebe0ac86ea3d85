// What the lessons' figures choose to show, as pure functions (no DOM, no wasm, no fetch;
// tests/js/lessons.test.mjs): the violation amounts a penalty is plotted over, the joint of an
// answer nearest its limit (lesson 4), and the rule a logged run let λ fall furthest (lesson 5).

/** `n` evenly spaced violation amounts from `lo` to `hi` (radians), both included. */
export function span(lo, hi, n = 241) {
  return Float32Array.from({ length: n }, (_, i) => lo + ((hi - lo) * i) / (n - 1));
}

/**
 * The joint rule whose violation amount is largest (the joint nearest its limit, or furthest
 * past it): its index in `names` (the core's constraint names, `joint <k> limit`), or -1 for none.
 */
export function nearestLimit(names, amounts) {
  let best = -1;
  names.forEach((n, j) => {
    if (/^joint \d+ limit$/.test(n) && (best < 0 || amounts[j] > amounts[best])) best = j;
  });
  return best;
}

/** The rule (index ≥ 1; 0 is the position term) whose λ ends lowest in a parsed log's `multipliers`, the first of equals. */
export function collapsed(multipliers) {
  let j = 1;
  const last = (k) => multipliers[k][multipliers[k].length - 1];
  for (let k = 2; k < multipliers.length; k++) if (last(k) < last(j)) j = k;
  return j;
}
