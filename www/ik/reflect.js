// A property for every attribute of <ik-demo> (api.js ATTRIBUTES), defined on its prototype.
// Reading one works before the element connects (it reads the attributes then) and after (the
// state shown); setting one goes through `el.setProperty`, which checks the value (props.js)
// and sets the attribute, so a property and its attribute never disagree. No DOM here.
import { ATTRIBUTES } from './api.js';
import { goalOf, obstaclesOf } from './props.js';

/** How each property reads the element `el` (`el.current()`: its validated settings). */
const READ = {
  task: (el) => el.current().task,
  model: (el) => el.current().origin,
  compare: (el) => el.current().compare ?? 'none',
  origins: (el) => [...el.current().origins],
  heatmap: (el) => el.current().heatmap,
  refine: (el) => el.current().refine,
  // The path on show ('drawn' after the user drew one) once connected; before, the attribute's.
  path: (el) => (el.settings ? el.pathMode.shape : el.current().path ?? 'none'),
  controls: (el) => (el.getAttribute('controls') === 'none' ? 'none' : null),
  // The goal and obstacles as they are now (after drags) once connected; before, the attributes'.
  goal: (el) => (el.settings ? goalOf(el.scene) : el.current().goal ?? goalOf(el.scene)),
  obstacles: (el) => (el.settings ? obstaclesOf(el.scene) : el.current().obstacles ?? obstaclesOf(el.scene)),
  models: (el) => el.getAttribute('models'),
  wasm: (el) => el.getAttribute('wasm'),
};

/** Defines the attributes' properties on `cls.prototype`. */
export function defineProperties(cls) {
  for (const { name } of ATTRIBUTES) {
    if (!READ[name]) throw new Error(`invariant: api.js names attribute ${name}, which has no property`);
    Object.defineProperty(cls.prototype, name, {
      get() {
        return READ[name](this);
      },
      set(value) {
        this.setProperty(name, value);
      },
      configurable: true,
      enumerable: true,
    });
  }
}

/**
 * Properties a page set on the element before its class was defined are own data properties
 * that hide the accessors: each is taken off and set again through its setter.
 */
export function upgradeProperties(el) {
  for (const { name } of ATTRIBUTES) {
    if (!Object.hasOwn(el, name)) continue;
    const value = el[name];
    delete el[name];
    el[name] = value;
  }
}
