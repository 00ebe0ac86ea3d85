// The readout's text, and the heat map's colours.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { circleName, crossingTexts, fmtLambda, fmtLen, hypothesisShown, hypothesisText, modelText, multiplierRows, otherText, timeText, verdictText, violationText } from '../../www/ik/format.js';
import { heatColour, heatPixels } from '../../www/ik/heatmap.js';

test('lengths in mm, cm or m; non-finite as a dash', () => {
  assert.deepEqual([0.0016, 0.094, 0.5, 2.345, NaN, Infinity].map(fmtLen), ['1.6 mm', '9.4 cm', '50.0 cm', '2.35 m', '–', '–']);
});

test('multipliers: two significant figures, whole from 100', () => {
  assert.deepEqual([0, 0.01234, 3.14159, 123.6, NaN].map(fmtLambda), ['0', '0.012', '3.14', '124', '–']);
});

test('violations are named; none reads "all satisfied"', () => {
  const sol = (jointLimit, pointCollision, crossings = []) => ({ jointLimit, pointCollision, crossings });
  assert.deepEqual(violationText(sol([0, 0, 0], [0, 0, 0])), { text: 'all satisfied', ok: true });
  assert.deepEqual(violationText(sol([0, 1, 0], [0, 0, 1])), { text: 'joint 2 past its limit; the hand inside an obstacle', ok: false });
  assert.equal(violationText(sol([0, 0, 0], [1, 1, 0])).text, 'p1 inside an obstacle; p2 inside an obstacle');
});

test('a link through an obstacle is named, never "all satisfied", under either model', () => {
  // One fixed obstacle, two movable ones: link 2 crosses movable obstacle 1.
  const crossings = [0, 0, 0, 0, 1, 0, 0, 0, 0];
  const sol = { jointLimit: [0, 0, 0], pointCollision: [0, 0, 0], crossings };
  const arm = violationText(sol, { nStatic: 1, nDynamic: 2, collision: 'arm' });
  assert.deepEqual(arm, { text: 'link 2 crosses obstacle 1', ok: false });
  const joints = violationText(sol, { nStatic: 1, nDynamic: 2, collision: 'joints' });
  assert.equal(joints.ok, false);
  assert.match(joints.text, /^link 2 crosses obstacle 1; this model was trained on the paper's check of the joints and the hand only$/);
  assert.equal(circleName(0, 1, 2), 'fixed obstacle 1');
  assert.equal(circleName(2, 1, 2), 'obstacle 2');
  assert.equal(circleName(3, 1, 2), 'the shelf');
  // The shelf's circles are one obstacle: its links are merged and named once.
  assert.deepEqual(crossingTexts([1, 0, 0, 0, 1, 0, 0, 1, 0], 0, 1), ['link 1 crosses obstacle 1', 'link 2 crosses the shelf']);
  assert.deepEqual(crossingTexts([1, 1, 0, 0, 0, 1], 0, 0), ['links 1, 2 and 3 cross the shelf']);
});

test('hypothesis row: shown where there is a choice, a refinement start or a jump to name', () => {
  assert.equal(hypothesisShown(4, false, false), true);
  assert.equal(hypothesisShown(1, false, false), false, 'one head, nothing to say');
  assert.equal(hypothesisShown(1, true, false), true, 'refined: where it started');
  // On `p` (one head) the arm jumps where the goal passes the base: the row says so.
  assert.equal(hypothesisShown(1, false, true), true);
});

test('hypothesis: the chosen head of the heads, why it was picked, the refinement start named apart', () => {
  assert.equal(hypothesisText(1, 4), '2 of 4 (the one with the lowest error + violation score)');
  assert.equal(hypothesisText(1, 2, 'mirror of hypothesis 2'), '2 of 2 (the one with the lowest error + violation score); refined from mirror of hypothesis 2');
  assert.equal(hypothesisText(0, 1, undefined), '1 of 1 (the one with the lowest error + violation score)');
  // During a drag the core picks the feasible candidate nearest the last pose, possibly a
  // hypothesis's mirrored pose: the row says so rather than claiming the best score.
  assert.equal(hypothesisText(2, 4, undefined, 'nearest'), '3 of 4 (the feasible one nearest the last pose)');
  assert.equal(hypothesisText(2, 4, undefined, 'nearest', true), '3 of 4, mirrored (the feasible one nearest the last pose)');
  assert.equal(hypothesisText(2, 4, undefined, 'nearest', true, null, 'outer'), '3 of 4, mirrored, links 2–3 folded the other way (the feasible one nearest the last pose)');
  assert.equal(hypothesisText(0, 8, undefined, 'nearest', false, null, 'inner'), '1 of 8, links 1–2 folded the other way (the feasible one nearest the last pose)');
  // An unknown word names no fold rather than printing it.
  assert.equal(hypothesisText(0, 8, undefined, 'best', false, null, '<b>x</b>'), '1 of 8 (the one with the lowest error + violation score)');
  assert.equal(hypothesisText(0, 8, undefined, 'best', false, null, 'constructor'), '1 of 8 (the one with the lowest error + violation score)');
  // A head the network was asked again for, at a goal moved against its miss, says how far.
  assert.equal(hypothesisText(2, 8, undefined, 'nearest', true, null, undefined, 0.0214), '3 of 8, mirrored, asked again 2.1 cm from the goal (the feasible one nearest the last pose)');
  assert.equal(hypothesisText(2, 8, undefined, 'path', false, null, 'inner', 0.0123), '3 of 8, links 1–2 folded the other way, asked again 1.2 cm from the goal (chosen along the path)');
  // A pose with its joints near a limit put at it says so; only `true` counts.
  assert.equal(hypothesisText(4, 8, undefined, 'path', true, null, 'outer', 0.015, true), '5 of 8, mirrored, links 2–3 folded the other way, asked again 1.5 cm from the goal, joints near a limit put at it (chosen along the path)');
  for (const bad of [false, undefined, 1, 'true', {}]) {
    assert.equal(hypothesisText(0, 8, undefined, 'path', false, null, undefined, undefined, bad), '1 of 8 (chosen along the path)', String(bad));
  }
  // A pose turned so its first joint leaves an obstacle says so; only `true` counts.
  assert.equal(hypothesisText(1, 8, undefined, 'path', true, null, undefined, undefined, false, true), '2 of 8, mirrored, turned so its first joint is out of an obstacle (chosen along the path)');
  for (const bad of [false, undefined, 1, 'true', {}]) {
    assert.equal(hypothesisText(0, 8, undefined, 'path', false, null, undefined, undefined, false, bad), '1 of 8 (chosen along the path)', String(bad));
  }
  for (const bad of [undefined, null, 0, -0.01, NaN, Infinity, '0.02', {}]) {
    assert.equal(hypothesisText(0, 8, undefined, 'nearest', false, null, undefined, bad), '1 of 8 (the feasible one nearest the last pose)', String(bad));
  }
  assert.equal(hypothesisText(0, 4, 'the previous pose', 'nearest'), '1 of 4 (the feasible one nearest the last pose); refined from the previous pose');
  assert.equal(hypothesisText(1, 4, undefined, 'best', false), '2 of 4 (the one with the lowest error + violation score)');
  assert.equal(hypothesisText(1, 4, undefined, 'given'), '2 of 4', 'no pick: no reason claimed');
  // On its way to another branch (solveDrag), the row names where the arm swings to and how far it has to go.
  assert.equal(
    hypothesisText(2, 8, undefined, 'swing', true, { swing: 1.834, nearest: 2.13, ended: true }),
    '3 of 8, mirrored (the arm swings to it, a jump from the last pose); 1.83 rad to go; the branch ends here: the nearest pose of the arm that reaches the goal is 2.13 rad away',
  );
  for (const bad of [NaN, -1, Infinity, '1.2', null]) {
    assert.equal(hypothesisText(0, 8, undefined, 'swing', false, { swing: bad }), '1 of 8 (the arm swings to it, a jump from the last pose); on its way', String(bad));
  }
  assert.equal(
    hypothesisText(2, 4, undefined, 'nearest', false, { rad: 2.097, pick: 'nearest' }),
    '3 of 4 (the feasible one nearest the last pose); the arm jumped 2.10 rad: no feasible candidate was nearer the last pose',
  );
  assert.equal(
    hypothesisText(0, 4, 'hypothesis 3', 'nearest', false, { rad: 0.61, pick: 'nearest' }),
    '1 of 4 (the feasible one nearest the last pose); refined from hypothesis 3; the arm jumped 0.61 rad: no feasible candidate was nearer the last pose',
  );
  assert.equal(
    hypothesisText(1, 4, undefined, 'best', false, { rad: 1.5, pick: 'best' }),
    '2 of 4 (the one with the lowest error + violation score); the arm jumped 1.50 rad: no candidate was feasible',
  );
  // Whose the jump was, from the core's witness: the goal's (the branch ended) or the network's.
  assert.equal(
    hypothesisText(1, 8, undefined, 'nearest', false, { rad: 2.158, pick: 'nearest', nearest: 2.127, ended: true }),
    '2 of 8 (the feasible one nearest the last pose); the arm jumped 2.16 rad: no feasible candidate was nearer the last pose; the branch ends here: the nearest pose of the arm that reaches the goal is 2.13 rad away',
  );
  assert.equal(
    hypothesisText(1, 8, undefined, 'nearest', false, { rad: 0.93, pick: 'nearest', nearest: 0.071, ended: false }),
    '2 of 8 (the feasible one nearest the last pose); the arm jumped 0.93 rad: no feasible candidate was nearer the last pose, though a pose 0.07 rad away reaches the goal',
  );
  assert.equal(
    hypothesisText(1, 4, undefined, 'best', false, { rad: 1.5, pick: 'best', nearest: undefined, ended: true }),
    '2 of 4 (the one with the lowest error + violation score); the arm jumped 1.50 rad: no candidate was feasible; no pose of the arm reaches the goal feasibly',
  );
  // Without a boolean verdict the row claims nothing about whose the jump was.
  for (const ended of [undefined, null, 'true', 1]) {
    assert.equal(
      hypothesisText(1, 4, undefined, 'nearest', false, { rad: 0.7, pick: 'nearest', nearest: 0.1, ended }),
      '2 of 4 (the feasible one nearest the last pose); the arm jumped 0.70 rad: no feasible candidate was nearer the last pose',
      String(ended),
    );
  }
  assert.equal(
    hypothesisText(1, 4, undefined, 'nearest', false, { rad: 0.7, pick: 'nearest', nearest: NaN, ended: false }),
    '2 of 4 (the feasible one nearest the last pose); the arm jumped 0.70 rad: no feasible candidate was nearer the last pose',
  );
});

test('time, other arms and the model line', () => {
  assert.equal(timeText(null, false), 'measuring…');
  assert.equal(timeText({ us: 12.94, n: 640, ms: 8.28 }, false), '12.9 µs per solve: 640 solves timed in 8 ms');
  assert.equal(timeText({ us: 140.2, n: 64, ms: 8.97 }, true), '140 µs per solve (network + refinement): 64 solves timed in 9 ms');
  // What a drag's next frame runs: solveNear from the arm's pose.
  assert.equal(timeText({ us: 14.1, n: 576, ms: 8.1, near: true }, false), '14.1 µs per solve (from the last pose): 576 solves timed in 8 ms');
  assert.equal(timeText({ us: 40.2, n: 208, ms: 8.4, near: true }, true), '40.2 µs per solve (network + refinement, from the last pose): 208 solves timed in 8 ms');
  assert.equal(timeText(null, true), 'measuring… (network + refinement)');
  assert.equal(otherText({ error: 0.0942, feasible: false }), '9.4 cm, breaks a constraint');
  assert.equal(otherText({ error: 0.0002, feasible: true }), '0.2 mm');
  assert.equal(modelText({ taskLabel: 'P + JL', depth: 8, width: 100, heads: 4, parameters: 74012 }), 'P + JL · 8×100, 4 heads, 74,012 weights');
  assert.equal(modelText({ taskLabel: 'P', depth: 3, width: 16, heads: 1, parameters: 931 }), 'P · 3×16, 1 head, 931 weights');
  // The count of heads relative to the goal comes from the core (`goalRelativeHeads`).
  assert.equal(modelText({ taskLabel: 'P', depth: 8, width: 100, heads: 1, parameters: 73103, goalRelativeHeads: 1 }), 'P · 8×100, 1 head, base angle relative to the goal, 73,103 weights');
  assert.equal(modelText({ taskLabel: 'P', depth: 3, width: 16, heads: 1, parameters: 931, goalRelativeHeads: 0 }), 'P · 3×16, 1 head, 931 weights');
  assert.equal(modelText({ taskLabel: 'P', depth: 8, width: 100, heads: 2, parameters: 73406, goalRelativeHeads: 1 }), 'P · 8×100, 2 heads, 1 of them with the base angle relative to the goal, 73,406 weights');
  assert.equal(modelText({ taskLabel: 'P', depth: 8, width: 100, heads: 4, parameters: 74012, goalRelativeHeads: 4 }), 'P · 8×100, 4 heads, base angle relative to the goal, 74,012 weights');
  // A count that is not a whole positive number names no frame.
  for (const goalRelativeHeads of [undefined, -1, 0.5, NaN, '1']) {
    assert.equal(modelText({ taskLabel: 'P', depth: 3, width: 16, heads: 1, parameters: 931, goalRelativeHeads }), 'P · 3×16, 1 head, 931 weights', String(goalRelativeHeads));
  }
  const arm = { taskLabel: 'P + JL + shelf', depth: 3, width: 16, heads: 1, parameters: 931, collisionModel: 'arm', staticObstacles: [], maxDynamicObstacles: 0, scene: [1, 1, 0.2] };
  assert.equal(modelText(arm), 'P + JL + shelf · 3×16, 1 head, 931 weights · collisions checked along every link');
  assert.match(modelText({ ...arm, collisionModel: 'joints' }), /the paper's check\)$/);
  assert.equal(modelText({ ...arm, scene: [] }), 'P + JL + shelf · 3×16, 1 head, 931 weights', 'no obstacles, no collision model');
});

test('multiplier bars: the core’s names, shares of the largest', () => {
  const rows = multiplierRows([2, 1, 0], ['position', 'joint 1 limit', 'joint 2 limit']);
  assert.deepEqual(rows.map((r) => r.label), ['position', 'joint 1 limit', 'joint 2 limit']);
  assert.deepEqual(rows.map((r) => r.share), [100, 50, 0]);
  assert.deepEqual(rows.map((r) => r.text), ['2.00', '1.00', '0']);
  assert.deepEqual(multiplierRows([1, 1], ['position']).map((r) => r.label), ['position', '#2'], 'a count the names do not cover is numbered');
  assert.equal(multiplierRows([NaN], ['position'])[0].share, 0);
});

test('heat colours: a log ramp from 1 mm to 10 cm, red where violated, blank out of reach', () => {
  assert.equal(heatColour(0.001, 0, 0), null);
  assert.deepEqual(heatColour(0.5, 1, 1), [220, 38, 38, 95]);
  assert.deepEqual(heatColour(0.0001, 0, 1), [43, 122, 142, 70]);
  assert.deepEqual(heatColour(0.001, 0, 1), [43, 122, 142, 70]);
  assert.deepEqual(heatColour(0.01, 0, 1), [108, 197, 106, 125]);
  assert.deepEqual(heatColour(0.1, 0, 1), [253, 231, 37, 180]);
  assert.deepEqual(heatColour(5, 0, 1), [253, 231, 37, 180]);
  const px = heatPixels({ nx: 2, ny: 2, errors: [0.1, 0.1, 0.001, 0.1], violated: [0, 1, 0, 0], reachable: [1, 1, 1, 0] });
  // Grid row 0 (bottom) becomes image row 1; the unreachable cell stays transparent.
  assert.deepEqual(Array.from(px), [43, 122, 142, 70, 0, 0, 0, 0, 253, 231, 37, 180, 220, 38, 38, 95]);
});

test('verdict: out of reach from the solver\'s reach, no pose from the refined solution\'s flags', () => {
  const ok = { feasible: true, obstacleHits: [0, 0] };
  assert.equal(verdictText([3.5, 0], 3, ok, false), 'out of reach: the target is 3.50 m from the base, the arm reaches 3.00 m');
  assert.equal(verdictText([3, 0], 3, ok, true), null);
  assert.equal(verdictText([1, 1], 3, { feasible: false, obstacleHits: [0, 1] }, false), null, 'the network alone may fail where a pose exists');
  assert.match(verdictText([1, 1], 3, { feasible: false, obstacleHits: [0, 1] }, true), /^no pose avoids obstacle 2 here/);
  assert.match(verdictText([1, 1], 3, { feasible: false, obstacleHits: [1, 0] }, true, 1), /^no pose avoids fixed obstacle 1 here/);
  assert.equal(verdictText([1, 1], 3, { feasible: false, obstacleHits: [] }, true), 'no pose within the joint limits reaches the target here');
  // Whole arm: a link through movable obstacle 2 while every point is outside.
  const crossed = { feasible: false, obstacleHits: [0, 0], crossings: [0, 0, 0, 0, 1, 0] };
  assert.match(verdictText([1, 1], 3, crossed, true), /^no pose avoids obstacle 2 here/);
});
