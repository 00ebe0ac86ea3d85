// A picture of each lesson: its figure as a reader sees it after the lesson's "try this" has begun,
// taken in headless Chromium (playwright-core, as the browser tests) from the built book and saved
// as docs/book/src/lessons/img/<lesson>.png (the lesson's figure only, 600 px wide, at most
// MAX_BYTES each: the command fails on a larger one).
//
//   bash scripts/check.d/38-book.sh   (or its build steps), then
//   node scripts/lesson-pictures.mjs target/book
import { mkdirSync, statSync } from 'node:fs';
import path from 'node:path';
import { ROOT, launch } from '../tests/browser/common.mjs';
import { serveDir } from '../tests/browser/hosts.mjs';

const OUT = path.join(ROOT, 'docs/book/src/lessons/img');
const MAX_BYTES = 80 * 1024;
const FIGURES = 'ik-demo, ik-forward, ik-family, ik-penalty, ik-lambda, ik-paths';
const WIDTH = 600;

/** Puts a range input at `value` as a reader's drag would (an input event). */
const slide = (page, sel, value) => page.evaluate(([s, v]) => {
  const i = document.querySelector(s);
  i.value = String(v);
  i.dispatchEvent(new Event('input'));
}, [sel, value]);

// Per lesson: the element pictured (an <ik-demo>'s canvas only: its panel would double the
// bytes), and what is done first.
const LESSONS = [
  { file: 'kinematics', shot: 'ik-forward' },
  { file: 'many-poses', shot: 'ik-family', before: (p) => slide(p, 'ik-family input[name=theta1]', 0.6) },
  { file: 'distal-loss', shot: '#learner canvas' },
  { file: 'penalties', shot: 'ik-penalty' },
  { file: 'multipliers', shot: 'ik-lambda', before: (p) => slide(p, 'ik-lambda input[name=iteration]', 400) },
  { file: 'whole-arm', shot: '#points canvas' },
  { file: 'refinement', shot: 'ik-demo canvas', before: async (p) => { await p.locator('ik-demo input[name=steps]').check(); await p.waitForTimeout(300); } },
  { file: 'paths', shot: 'ik-paths', before: (p) => slide(p, 'ik-paths input[name=waypoint]', 30) },
];

async function main() {
  const dir = path.resolve(process.argv[2] ?? 'target/book');
  mkdirSync(OUT, { recursive: true });
  const { origin, close } = await serveDir(dir);
  const browser = await launch();
  let failed = 0;
  try {
    const context = await browser.newContext({ viewport: { width: WIDTH, height: 900 }, deviceScaleFactor: 1 });
    for (const l of LESSONS) {
      const page = await context.newPage();
      await page.goto(`${origin}/lessons/${l.file}.html`);
      await page.waitForFunction((sel) => [...document.querySelectorAll(sel)].every((e) => e.dataset.state === 'ready') && document.querySelector(sel), FIGURES, { timeout: 30000 });
      await l.before?.(page);
      await page.waitForTimeout(200);
      const file = path.join(OUT, `${l.file}.png`);
      await page.locator(l.shot).first().screenshot({ path: file });
      const bytes = statSync(file).size;
      const ok = bytes <= MAX_BYTES;
      if (!ok) failed += 1;
      console.log(`${ok ? 'ok  ' : 'FAIL'} ${path.relative(ROOT, file)}: ${(bytes / 1024).toFixed(1)} KB (at most ${MAX_BYTES / 1024} KB)`);
      await page.close();
    }
  } finally {
    await browser.close();
    close();
  }
  if (failed) process.exit(1);
}

main().catch((err) => {
  console.error(err);
  process.exit(1);
});
