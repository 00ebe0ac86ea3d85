// The demo pages' one script (index.html, embed.html): copies the page's URL parameters onto its
// <ik-demo>. It imports the element, so the attributes are set before the element first loads;
// and it is a file, not an inline <script>, so the pages run under script-src 'self'.
// Inside an iframe it also tells the host page its height, whenever it changes:
//   { type: 'ldl-ik:height', height } (CSS px), posted to the parent (the README has the host's side).
import { applyUrlParams } from './ik-demo.js';
import { explainAll } from './ik/explain.js';

applyUrlParams(document.querySelector('ik-demo'));
explainAll(document); // index.html's explanation: the shown model's recipe and collision check

if (window.parent !== window) {
  let last = 0;
  const report = () => {
    const height = Math.ceil(document.documentElement.getBoundingClientRect().height);
    if (height !== last) window.parent.postMessage({ type: 'ldl-ik:height', height: (last = height) }, '*');
  };
  new ResizeObserver(report).observe(document.documentElement);
}
