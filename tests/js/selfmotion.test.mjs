// The self-motion readout's words (www/ik/selfmotion.js): what the slider's pose is, in degrees.
import test from 'node:test';
import assert from 'node:assert/strict';
import { selfMotionText } from '../../www/ik/selfmotion.js';

test('the row names the base angle and says the pose is not the network answer', () => {
  const t = selfMotionText(Math.PI / 4, true);
  assert.match(t, /^self-motion: base joint at 45°/);
  assert.match(t, /re-closed on the target/);
  assert.match(t, /not the network's answer/);
});

test('out of reach, the row says the arm stays where it was', () => {
  const t = selfMotionText(-Math.PI, false);
  assert.match(t, /base joint at -180°/);
  assert.match(t, /cannot reach the target; the arm stays where it was/);
  assert.doesNotMatch(t, /re-closed/);
});
