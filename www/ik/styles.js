// The element's CSS, adopted by each shadow root as one shared constructable stylesheet: no
// <style> element and no style="" attribute, so a page with a strict CSP (style-src 'self',
// no 'unsafe-inline') shows it as designed, and no extra request or bundler is needed.
const CSS = `
[hidden] { display: none !important; }
:host { display: block; font: 14px/1.4 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: inherit;
  --accent: #ea580c; --ok: var(--ik-ok, #15803d); --bad: var(--ik-bad, #dc2626); --arm: #1e293b; --ghost: #7c3aed;
  --panel: var(--ik-panel-background, #f8fafc); --focus: var(--ik-focus, #2563eb); --radius: var(--ik-radius, 10px); }
/* The custom properties a host sets (ik/api.js CSS_PROPERTIES): --ik-panel-background, --ik-ok, --ik-bad, --ik-focus, --ik-radius. */
* { box-sizing: border-box; }
.wrap { container-type: inline-size; }
.grid { display: grid; grid-template-columns: 1fr; gap: 12px; }
/* Narrow (a phone, a book's column): the panel goes under the canvas with the readout first, so
   what the arm does is read right below it; wide: the panel beside the canvas. */
.readout-box { order: -1; display: flex; flex-direction: column; gap: 6px; }
@container (min-width: 760px) { .grid { grid-template-columns: minmax(0, 1fr) 320px; } .readout-box { order: 0; } }
/* Medium (a book's 750 px column): the panel beside the canvas, narrower, the readout first, so
   the element is about as tall as its panel rather than canvas + panel. */
@container (min-width: 640px) and (max-width: 759.98px) {
  .grid { grid-template-columns: minmax(0, 1fr) 300px; gap: 10px; }
  .wrap .panel { gap: 6px; }
  .readouts, .row > button { font-size: 12px; }
  /* Each readout's name above its value, which then has the panel's whole width. */
  .wrap .readouts { grid-template-columns: 1fr; row-gap: 0; }
  .wrap .readouts dd { margin-bottom: 4px; }
}
/* Between phone and medium: the panel under the canvas, its controls in two columns. */
@container (min-width: 540px) and (max-width: 639.98px) {
  .wrap .panel { display: grid; grid-template-columns: 1fr 1fr; column-gap: 14px; align-content: start; }
  .wrap .panel > .readout-box, .wrap .panel > .fold, .wrap .panel > .steps-part { grid-column: 1 / -1; }
  .wrap .mult { grid-template-columns: repeat(2, auto 1fr auto); column-gap: 10px; }
}
.stage { position: relative; min-width: 0; }
/* touch-action: one finger pans the page; a touch that starts on a handle is taken by the
   element (its touchstart cancels the pan), so a swipe elsewhere scrolls and does not drag. */
canvas { display: block; width: min(100%, 70vh, 70svh); height: auto; aspect-ratio: 1; margin: 0 auto; touch-action: pan-x pan-y pinch-zoom;
  border-radius: var(--radius); background: #fff; box-shadow: 0 0 0 1px #cbd5e1; cursor: crosshair; }
/* Drawing a path: every touch on the canvas is the stroke's, none scrolls the page. */
canvas[data-drawing] { touch-action: none; }
canvas[data-cursor=grab] { cursor: grab; }
canvas[data-cursor=resize] { cursor: nwse-resize; }
canvas:focus-visible { outline: 3px solid var(--focus); outline-offset: 2px; }
/* The path mode's plot, as wide as the canvas above it. */
.plot { display: block; width: min(100%, 70vh, 70svh); height: 120px; margin: 8px auto 0; border-radius: 8px; background: #fff;
  box-shadow: 0 0 0 1px #cbd5e1; }
.path-summary { margin: 4px 0 0; font-size: 12px; text-align: center; }
.row > label.grow { flex: 3 1 160px; }
.path-controls > label.check { flex: 1 1 100%; }
.status { position: absolute; inset: 0; display: none; place-items: center; text-align: center; padding: 24px;
  background: rgba(255,255,255,.85); border-radius: var(--radius); font-weight: 600; }
.status.show { display: grid; }
.status.error { color: var(--bad); }
/* On its own background: it sits outside the panel, on whatever the host page's colour is. */
.verdict { margin: 6px 0 0; font-size: 13px; font-weight: 600; color: #b91c1c; background: #fef2f2; border: 1px solid #fecaca;
  border-radius: 6px; padding: 4px 8px; text-align: center; }
.hint { margin: 0; font-size: 12px; color: #92400e; background: #fffbeb; border: 1px solid #fde68a; border-radius: 6px; padding: 4px 8px; }
.sr-only { position: absolute; width: 1px; height: 1px; padding: 0; margin: -1px; overflow: hidden; clip: rect(0 0 0 0); white-space: nowrap; border: 0; }
.notice { margin: 6px 0 0; font-size: 12px; color: #92400e; background: #fffbeb; border: 1px solid #fde68a;
  border-radius: 6px; padding: 4px 8px; overflow-wrap: anywhere; }
.panel { background: var(--panel); border: 1px solid #e2e8f0; border-radius: var(--radius); padding: 12px; display: flex;
  flex-direction: column; gap: 10px; min-width: 0; }
:host([controls="none"]) .panel { display: none; }
:host([controls="none"]) .grid { grid-template-columns: 1fr; }
label { display: flex; flex-direction: column; gap: 2px; font-size: 12px; font-weight: 600; color: #475569; }
select { width: 100%; min-width: 0; }
/* Touch targets at least 44 px tall (a checkbox's target is its whole label row). */
select, button { font: inherit; font-size: 13px; padding: 5px 8px; min-height: 44px; border-radius: 6px; border: 1px solid #cbd5e1;
  background: #fff; color: #0f172a; }
button { cursor: pointer; font-weight: 600; }
button:disabled, select:disabled { opacity: .45; cursor: not-allowed; }
button:focus-visible, select:focus-visible, input:focus-visible { outline: 2px solid var(--focus); outline-offset: 1px; }
.row { display: flex; flex-wrap: wrap; gap: 8px; align-items: end; }
.row > label { flex: 1 1 120px; }
.row > label.check { flex: 1 1 100px; }
.row > button { flex: 1 1 auto; padding: 5px 6px; }
.check { flex-direction: row; align-items: center; gap: 8px; font-size: 13px; color: #0f172a; min-height: 44px; cursor: pointer; }
input[type=range] { width: 100%; min-height: 44px; margin: 0; }
input[type=checkbox] { width: 24px; height: 24px; margin: 0; flex: none; }
.readouts { display: grid; grid-template-columns: auto 1fr; gap: 3px 10px; margin: 0; font-size: 13px; }
.readouts dt { color: #64748b; }
.readouts dd { margin: 0; font-variant-numeric: tabular-nums; font-weight: 600; }
.ok { color: var(--ok); } .bad { color: var(--bad); }
/* Group titles are not headings: the element must not break the host page's outline. */
.sub { margin: 0; font-size: 12px; font-weight: 700; text-transform: uppercase; letter-spacing: .04em; color: #64748b; }
.mult { display: grid; grid-template-columns: auto 1fr auto; gap: 2px 6px; font-size: 12px; align-items: center; }
.mult .bar { height: 8px; border-radius: 4px; background: #e2e8f0; overflow: hidden; }
.mult .bar i { display: block; height: 100%; background: #6366f1; }
.mult .none { grid-column: 1 / -1; color: #64748b; }
/* The multipliers fold away (unfolded from the start where the element is wide: ik-demo.js). */
details.fold > summary { cursor: pointer; padding: 12px 0; min-height: 44px; box-sizing: border-box; }
details.mult-box > .mult { margin-top: 4px; }
.help { margin: 0; font-size: 12px; color: #64748b; }
.steps input[type=range] { width: 100%; }
.step-text { margin: 2px 0; font-variant-numeric: tabular-nums; }
kbd { font: 11px ui-monospace, monospace; border: 1px solid #cbd5e1; border-bottom-width: 2px; border-radius: 4px;
  padding: 0 3px; background: #fff; }
.legend { display: flex; flex-wrap: wrap; gap: 4px 14px; font-size: 12px; color: inherit; margin-top: 6px; justify-content: center; }
.legend span { display: inline-flex; align-items: center; gap: 5px; }
.sw { width: 14px; height: 10px; border-radius: 3px; display: inline-block; }
.sw.target { background: #ea580c; }
.sw.movable { background: rgba(59,130,246,.45); }
.sw.fixed { background: rgba(100,116,139,.45); }
.sw.range { background: rgba(22,163,74,.3); }
.sw.broken { background: #dc2626; }
.sw.ghost { background: #7c3aed; }
.sw.network { background: #94a3b8; }
.sw.j1 { background: #2563eb; } .sw.j2 { background: #db2777; } .sw.j3 { background: #0d9488; }
.sw.now { background: #0f172a; width: 3px; }
.sw.hyp { background: rgba(71,85,105,.45); }
.sw.ramp { width: 70px; background: linear-gradient(90deg, #2b7a8e, #6cc56a, #fde725); }
/* The panel keeps its own light card in a light scheme and turns dark in a dark one; the canvas
   stays a light sheet (its drawing colours are chosen for white). Text outside the panel (the
   legend) inherits the host page's colour, so it reads on the host's background either way. */
.panel { color: #1e293b; }
@media (prefers-color-scheme: dark) {
  :host { --ok: var(--ik-ok, #4ade80); --bad: var(--ik-bad, #f87171); --panel: var(--ik-panel-background, #0f172a); }
  .panel { color: #e2e8f0; border-color: #334155; }
  label, .check { color: #cbd5e1; }
  .readouts dt, .sub, .help, .mult .none { color: #94a3b8; }
  select, button, kbd { background: #1e293b; color: #e2e8f0; border-color: #475569; }
  .mult .bar { background: #334155; }
  .status { background: rgba(15,23,42,.85); color: #e2e8f0; }
  .hint, .notice { background: #422006; color: #fde68a; border-color: #92400e; }
  .verdict { color: #fecaca; background: #450a0a; border-color: #7f1d1d; }
}
`;

let sheet = null;

/** The shared stylesheet (made on first use, so importing this module needs no DOM). */
export function stylesheet() {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(CSS);
  }
  return sheet;
}

export { CSS };
