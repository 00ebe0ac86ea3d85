// Pointer, touch and keys on the canvas: the scene decides what moves, the viewport converts
// client pixels to metres, the element (`el`) redraws. A finger on a handle drags it; anywhere
// else it scrolls the page (the canvas's touch-action allows panning, and only a touch that
// starts on a handle cancels it).

const HIT_PX = 12; // pointer hit tolerance (CSS px); touch: HIT_PX_TOUCH
const HIT_PX_TOUCH = 24;

/** Listens on `el.ui.canvas` for the element `el` (its scene, viewport(), changed(), schedule()). */
export function wireCanvas(el) {
  const { scene } = el;
  const c = el.ui.canvas;
  c.addEventListener('pointerdown', (e) => pointerDown(el, e));
  c.addEventListener('touchstart', (e) => touchStart(el, e), { passive: false });
  c.addEventListener('pointermove', (e) => pointerMove(el, e));
  c.addEventListener('pointerup', (e) => {
    el.pathMode.pointerUp(e);
    scene.release(e.pointerId);
  });
  c.addEventListener('pointercancel', (e) => {
    el.pathMode.pointerCancel(e);
    scene.release(e.pointerId);
  });
  c.addEventListener('keydown', (e) => keyDown(el, e));
  c.addEventListener('focus', () => el.schedule());
  c.addEventListener('blur', () => el.schedule());
}

/** The handle under a client point, for a touch (wider tolerance), or null. */
function touchHit(el, clientX, clientY) {
  const vp = el.viewport();
  return el.scene.hit(vp.toWorld(clientX, clientY), HIT_PX_TOUCH / vp.scale);
}

function touchStart(el, e) {
  const t = e.changedTouches[0];
  if (el.primary && e.touches.length === 1 && t && (el.pathMode.takesTouch() || touchHit(el, t.clientX, t.clientY))) e.preventDefault();
}

function pointerDown(el, e) {
  if (!el.primary || e.button > 0) return;
  if (el.pathMode.pointerDown(e)) return; // path mode: a stroke, or the target follows the path
  // A finger away from every handle is the page's (it scrolls): it does not move the target.
  if (e.pointerType === 'touch' && !touchHit(el, e.clientX, e.clientY)) return;
  const vp = el.viewport();
  const tol = (e.pointerType === 'mouse' ? HIT_PX : HIT_PX_TOUCH) / vp.scale;
  const moved = el.scene.press(vp.toWorld(e.clientX, e.clientY), tol, e.pointerId);
  el.ui.canvas.setPointerCapture(e.pointerId);
  if (e.pointerType === 'mouse') el.ui.canvas.focus({ preventScroll: true });
  e.preventDefault();
  el.changed(moved);
}

function pointerMove(el, e) {
  if (el.pathMode.pointerMove(e)) return;
  const vp = el.viewport();
  const w = vp.toWorld(e.clientX, e.clientY);
  const what = el.scene.dragTo(w, e.pointerId);
  if (what) el.changed(what === 'obstacles');
  else if (e.pointerType === 'mouse') {
    const h = el.scene.hit(w, HIT_PX / vp.scale);
    el.ui.canvas.dataset.cursor = !h ? '' : h.mode === 'radius' ? 'resize' : 'grab';
  }
}

function keyDown(el, e) {
  const what = el.pathMode.key(e) ? 'path' : el.scene.key(e);
  if (!what) return;
  e.preventDefault();
  e.stopPropagation(); // a used key is the canvas's: a host page (e.g. a book) must not act on it too
  if (what !== 'path') el.changed(what === 'obstacles');
}
