// <ik-lambda task="p-jl-1s">: lesson 5's replay of two committed runs side by side, the paper's
// recipe (signed ascent) and ours, from their training logs (www/models/<origin>/<task>.metrics.jsonl,
// read and checked by ik/replay.js): each run's λ per rule over its iterations, plotted by the
// Train panel's plot (ik/train-plot.js), and a slider over the iterations that reads both runs'
// λ of the rule the paper's run lets fall furthest. The constraint names are the core's (the
// wasm Solver of our model of the task). Every number shown is a logged one; nothing is computed.
import { fetchBytes } from '../ldl-ik/ik/models.js';
import { parseLog } from '../ldl-ik/ik/replay.js';
import { drawPlot, seriesColour } from '../ldl-ik/ik/train-plot.js';
import { loadFigure, make } from './canvas.js';
import { collapsed } from './choose.js';

const MODELS = new URL('../ldl-ik/models/', import.meta.url);
const RUNS = [
  { origin: 'paper-recipe', label: "The paper's recipe (signed ascent)" },
  { origin: 'ours', label: 'Ours (raised by the violation rate)' },
];
const lam = (v) => (Math.abs(v) >= 100 ? v.toFixed(1) : v.toFixed(3));

class IkLambda extends (globalThis.HTMLElement ?? class {}) {
  connectedCallback() {
    if (this.solver !== undefined) return;
    this.solver = null;
    const task = /^[a-z0-9-]+$/.test(this.getAttribute('task') ?? '') ? this.getAttribute('task') : 'p-jl-1s';
    this.task = task;
    this.plots = RUNS.map((r) => {
      const canvas = make('canvas', { width: 320, height: 160 });
      canvas.setAttribute('aria-hidden', 'true'); // the numbers at the slider are the text below
      Object.assign(canvas.style, { width: '100%', maxWidth: '320px', display: 'block' });
      const figure = make('figure', {}, make('figcaption', {}, `${r.label}: λ per rule`), canvas);
      figure.style.margin = '0.5em 0';
      return { ...r, canvas, figure };
    });
    this.slider = make('input', { type: 'range', min: '0', max: '0', step: '1', value: '0', name: 'iteration' });
    this.slider.setAttribute('aria-label', 'Iteration of the two committed runs');
    Object.assign(this.slider.style, { flex: '1', minHeight: '44px', margin: '0 0.5em' });
    this.slider.addEventListener('input', () => this.draw());
    const label = make('label', {}, 'Iteration', this.slider);
    Object.assign(label.style, { display: 'flex', alignItems: 'center', maxWidth: '640px' });
    this.legend = make('p');
    this.text = make('p');
    this.text.setAttribute('aria-live', 'polite');
    const row = make('div', {}, ...this.plots.map((p) => p.figure));
    Object.assign(row.style, { display: 'flex', flexWrap: 'wrap', gap: '0 1em' });
    this.append(row, make('div', {}, label), this.legend, this.text);
    this.logs = Promise.all(RUNS.map(async (r) => parseLog(new TextDecoder().decode(await fetchBytes(new URL(`${r.origin}/${task}.metrics.jsonl`, MODELS).href, `the ${r.origin} training log`)))));
    // The figure is ready once the core's constraint names and both logs are in.
    this.logs.then((logs) => {
      this.runs = logs;
      this.slider.max = String(Math.max(...logs.map((l) => l.rows.length)));
      this.slider.value = '0';
      loadFigure(this, new URL(`ours/${task}.safetensors`, MODELS).href);
    }).catch((err) => {
      this.dataset.state = 'error';
      this.text.textContent = `The figure could not load: ${err?.message ?? err}`;
    });
    this.dataset.state = 'loading';
  }

  draw() {
    if (!this.solver || !this.runs) return;
    const names = this.solver.constraintNames;
    const at = Number(this.slider.value);
    const j = collapsed(this.runs[0].multipliers);
    this.plots.forEach((p, k) => {
      const log = this.runs[k];
      drawPlot(p.canvas, log.iterations, log.multipliers.slice(1), { fromZero: true, cursor: Math.max(1, Math.min(at, log.rows.length)) });
    });
    if (this.legend.childElementCount === 0) {
      this.legend.append(...names.slice(1).flatMap((n, k) => {
        const sw = make('span');
        Object.assign(sw.style, { display: 'inline-block', width: '1.5em', verticalAlign: 'middle', borderTop: `3px solid ${seriesColour(k)}` });
        return [k ? ' · ' : '', sw, ` ${n}`];
      }));
    }
    const values = this.runs.map((log) => (at < 1 ? null : log.multipliers[j][Math.min(at, log.rows.length) - 1]));
    const rates = this.runs.map((log) => (at < 1 ? null : log.violationPct[j][Math.min(at, log.rows.length) - 1]));
    const runText = (k) => {
      const log = this.runs[k];
      if (at < 1) return `${RUNS[k].label}: before training, every λ at its start`;
      const i = Math.min(at, log.rows.length);
      return `${RUNS[k].label}, iteration ${i} of ${log.rows.length}: λ ${lam(values[k])}, broken by ${rates[k].toFixed(2)} % of fresh examples`;
    };
    this.text.textContent = `The rule “${names[j]}”. ${runText(0)}. ${runText(1)}.`;
    this.slider.setAttribute('aria-valuetext', `iteration ${at}`);
    Object.assign(this.dataset, {
      rule: names[j],
      iteration: String(at),
      paperLambda: values[0] === null ? '' : String(values[0]),
      oursLambda: values[1] === null ? '' : String(values[1]),
      paperViolationPct: rates[0] === null ? '' : String(rates[0]),
    });
  }
}

if (globalThis.customElements && !customElements.get('ik-lambda')) customElements.define('ik-lambda', IkLambda);
