// The element's shadow DOM, built with createElement: labels and options are text nodes, so no
// value (attribute, URL parameter, file, error message) is ever parsed as markup.
import { h } from './dom.js';
import { MAX_R, MIN_R } from './names.js';
import { buildSelfMotion } from './selfmotion.js';
import { buildSteps } from './steps.js';

// readout.js and pathmode.js build their parts with h() from here.
export { h };

const swatch = (kind, ...text) => h('span', {}, h('i', { className: `sw ${kind}` }), ...text);
const kbd = (k) => h('kbd', {}, k);

/** Builds the stage and the panel into `root`; returns the parts the element updates. */
export function buildPanel(root) {
  const ui = {};
  ui.canvas = h('canvas', {
    tabIndex: 0,
    attrs: {
      role: 'application',
      part: 'canvas',
      'aria-label': 'Robot arm workspace. Drag the orange target or a blue obstacle. Keys: Tab selects, arrows move, plus and minus resize, Delete removes.',
    },
  });
  ui.status = h('div', { className: 'status', attrs: { role: 'status', part: 'status' } });
  ui.notice = h('p', { className: 'notice', hidden: true, attrs: { role: 'alert', part: 'notice' } });
  ui.verdict = h('p', { className: 'verdict', hidden: true });
  // What a screen reader hears: one polite sentence, rewritten only when feasibility, the error's
  // band or the verdict changes (the element compares before writing), never every frame.
  ui.live = h('p', { className: 'sr-only', attrs: { 'aria-live': 'polite', 'aria-atomic': 'true' } });
  ui.ghostName = h('b');
  ui.ghostKey = h('span', { hidden: true }, h('i', { className: 'sw ghost' }), ui.ghostName);
  ui.netKey = swatch('network', 'network alone (before refinement)');
  ui.netKey.hidden = true;
  ui.heatKey = swatch('ramp', 'error 1 mm → 10 cm+ (goal placed there)');
  ui.heatKey.hidden = true;
  const legend = (ui.legend = h(
    'div',
    { className: 'legend', attrs: { part: 'legend' } },
    swatch('target', 'target (drag it)'),
    swatch('movable', 'movable obstacle'),
    swatch('fixed', 'fixed obstacle'),
    swatch('range', 'allowed joint range'),
    swatch('broken', 'constraint broken'),
    ui.ghostKey,
    ui.netKey,
    ui.heatKey,
  ));
  const stage = h('div', { className: 'stage' }, ui.canvas, ui.status, ui.verdict, legend, ui.notice, ui.live);

  const select = (name) => h('select', { name });
  ui.task = select('task');
  ui.model = select('model');
  ui.compare = select('compare');
  ui.heatmap = h('input', { type: 'checkbox', name: 'heatmap' });
  ui.refine = h('input', { type: 'checkbox', name: 'refine' });
  ui.refineRow = h('label', { className: 'check' }, ui.refine, ' refine numerically');
  ui.add = h('button', { type: 'button', name: 'add' }, 'Add obstacle');
  ui.remove = h('button', { type: 'button', name: 'remove' }, 'Remove selected');
  ui.radius = h('input', { type: 'range', name: 'radius', min: String(MIN_R), max: String(MAX_R), step: '0.01' });
  ui.radiusOut = h('output', { name: 'radius-out' });
  const row = (...c) => h('div', { className: 'row' }, ...c);

  ui.r = {};
  const readouts = h('dl', { className: 'readouts', attrs: { 'aria-live': 'off' } });
  const rows = {};
  for (const [key, title] of [
    ['model', 'Model'],
    ['error', 'End-effector error'],
    ['violations', 'Constraints'],
    ['time', 'Solve time'],
    ['head', 'Hypothesis'],
    ['net', 'Network alone'],
    ['ghost', 'Compared arm'],
  ]) {
    const dt = h('dt', {}, title);
    ui.r[key] = h('dd', { attrs: { 'data-r': key } }, '–');
    rows[key] = [dt, ui.r[key]];
    readouts.append(dt, ui.r[key]);
  }
  ui.headRows = rows.head;
  ui.netRows = rows.net;
  ui.ghostRows = rows.ghost;
  ui.mult = h('div', { className: 'mult' });

  const panel = h(
    'div',
    { className: 'panel', attrs: { part: 'panel' } },
    row(h('label', {}, 'Task ', ui.task)),
    row(h('label', {}, 'Model ', ui.model)),
    row(h('label', {}, 'Compare with (dashed purple arm) ', ui.compare)),
    (ui.checksRow = row(h('label', { className: 'check' }, ui.heatmap, ' error heat map'), ui.refineRow)),
    (ui.steps = buildSteps()).root,
    (ui.self = buildSelfMotion()).root,
    row(ui.add, ui.remove),
    row(h('label', {}, 'Radius of the selected obstacle: ', ui.radiusOut, ui.radius)),
    h(
      'div',
      { className: 'readout-box', attrs: { part: 'readout' } },
      h('p', { className: 'sub' }, 'Live readout'),
      readouts,
      (ui.hint = h('p', { className: 'hint', hidden: true }, 'The compact model is a fast start for refinement: alone it misses by centimetres. Turn on “refine numerically”.')),
    ),
    (ui.multBox = h('details', { className: 'fold mult-box' }, h('summary', { className: 'sub' }, 'Multipliers λ of this model'), ui.mult)),
    (ui.helpBox = h(
      'details',
      { className: 'fold help-box' },
      h('summary', { className: 'sub' }, 'How to use it'),
      h(
        'p',
        { className: 'help' },
        'Drag the target or an obstacle; drag an obstacle’s rim to resize it; click anywhere to move the target. Keys on the canvas: ',
        kbd('Tab'), ' selects, arrows move (', kbd('Shift'), ' faster), ', kbd('+'), '/', kbd('−'), ' resize, ',
        kbd('Delete'), ' removes, ', kbd('A'), ' adds. Self-motion turns the base, the hand held on the target.',
      ),
    )),
  );
  root.append(h('div', { className: 'wrap' }, h('div', { className: 'grid' }, stage, panel)));
  return ui;
}

/** Replaces a select's options with `[{ id, label }]`, as text. */
export function fillSelect(select, list, value) {
  select.replaceChildren(...list.map((o) => new Option(o.label, o.id)));
  select.value = value;
}
