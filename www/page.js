// The demo pages' one script (index.html, embed.html): copies the page's URL parameters onto its
// <ik-demo>. It imports the element, so the attributes are set before the element first loads;
// and it is a file, not an inline <script>, so the pages run under script-src 'self'.
import { applyUrlParams } from './ik-demo.js';

applyUrlParams(document.querySelector('ik-demo'));
