// The element's CSS, adopted by each shadow root as one shared constructable stylesheet: no
// <style> element and no style="" attribute, so a page with a strict CSP (style-src 'self',
// no 'unsafe-inline') shows it as designed, and no extra request or bundler is needed.
const CSS = `
[hidden] { display: none !important; }
:host { display: block; font: 14px/1.4 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #1e293b;
  --accent: #ea580c; --ok: #15803d; --bad: #dc2626; --arm: #1e293b; --ghost: #7c3aed; --panel: #f8fafc; }
* { box-sizing: border-box; }
.wrap { container-type: inline-size; }
.grid { display: grid; grid-template-columns: 1fr; gap: 12px; }
@container (min-width: 760px) { .grid { grid-template-columns: minmax(0, 1fr) 320px; } }
.stage { position: relative; min-width: 0; }
canvas { display: block; width: min(100%, 78vh); height: auto; aspect-ratio: 1; margin: 0 auto; touch-action: none;
  border-radius: 10px; background: #fff; box-shadow: 0 0 0 1px #cbd5e1; cursor: crosshair; }
canvas[data-cursor=grab] { cursor: grab; }
canvas[data-cursor=resize] { cursor: nwse-resize; }
canvas:focus-visible { outline: 3px solid #2563eb; outline-offset: 2px; }
.status { position: absolute; inset: 0; display: none; place-items: center; text-align: center; padding: 24px;
  background: rgba(255,255,255,.85); border-radius: 10px; font-weight: 600; }
.status.show { display: grid; }
.status.error { color: var(--bad); }
.notice { margin: 6px 0 0; font-size: 12px; color: #92400e; background: #fffbeb; border: 1px solid #fde68a;
  border-radius: 6px; padding: 4px 8px; overflow-wrap: anywhere; }
.panel { background: var(--panel); border: 1px solid #e2e8f0; border-radius: 10px; padding: 12px; display: flex;
  flex-direction: column; gap: 10px; min-width: 0; }
:host([controls="none"]) .panel { display: none; }
:host([controls="none"]) .grid { grid-template-columns: 1fr; }
label { display: flex; flex-direction: column; gap: 2px; font-size: 12px; font-weight: 600; color: #475569; }
select { width: 100%; min-width: 0; }
select, button { font: inherit; font-size: 13px; padding: 5px 8px; border-radius: 6px; border: 1px solid #cbd5e1;
  background: #fff; color: #0f172a; }
button { cursor: pointer; font-weight: 600; }
button:disabled, select:disabled { opacity: .45; cursor: not-allowed; }
button:focus-visible, select:focus-visible, input:focus-visible { outline: 2px solid #2563eb; outline-offset: 1px; }
.row { display: flex; flex-wrap: wrap; gap: 8px; align-items: end; }
.row > label { flex: 1 1 120px; }
.check { flex-direction: row; align-items: center; gap: 6px; font-size: 13px; color: #0f172a; }
input[type=range] { width: 100%; }
.readouts { display: grid; grid-template-columns: auto 1fr; gap: 3px 10px; margin: 0; font-size: 13px; }
.readouts dt { color: #64748b; }
.readouts dd { margin: 0; font-variant-numeric: tabular-nums; font-weight: 600; }
.ok { color: var(--ok); } .bad { color: var(--bad); }
h3 { margin: 0; font-size: 12px; text-transform: uppercase; letter-spacing: .04em; color: #64748b; }
.mult { display: grid; grid-template-columns: auto 1fr auto; gap: 2px 6px; font-size: 12px; align-items: center; }
.mult .bar { height: 8px; border-radius: 4px; background: #e2e8f0; overflow: hidden; }
.mult .bar i { display: block; height: 100%; background: #6366f1; }
.mult .none { grid-column: 1 / -1; color: #64748b; }
.help { margin: 0; font-size: 12px; color: #64748b; }
kbd { font: 11px ui-monospace, monospace; border: 1px solid #cbd5e1; border-bottom-width: 2px; border-radius: 4px;
  padding: 0 3px; background: #fff; }
.legend { display: flex; flex-wrap: wrap; gap: 4px 14px; font-size: 12px; color: #475569; margin-top: 6px; justify-content: center; }
.legend span { display: inline-flex; align-items: center; gap: 5px; }
.sw { width: 14px; height: 10px; border-radius: 3px; display: inline-block; }
.sw.target { background: #ea580c; }
.sw.movable { background: rgba(59,130,246,.45); }
.sw.fixed { background: rgba(100,116,139,.45); }
.sw.range { background: rgba(22,163,74,.3); }
.sw.broken { background: #dc2626; }
.sw.ghost { background: #7c3aed; }
.sw.network { background: #94a3b8; }
.sw.ramp { width: 70px; background: linear-gradient(90deg, #2b7a8e, #6cc56a, #fde725); }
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
