// Every lesson's one script: the element, and the lesson's sentences that depend on the model
// shown (its recipe and collision check), filled from that model's facts by the same module as
// the demo page's explanation (ik/explain.js), as text.
import '../ldl-ik/ik-demo.js';
import { explainAll } from '../ldl-ik/ik/explain.js';

explainAll(document);
