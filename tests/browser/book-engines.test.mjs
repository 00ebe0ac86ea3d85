// The book (target/book, built by scripts/check.d/38-book.sh) in every engine through WebDriver:
// Chromium, Firefox ESR and WebKitGTK (Safari's engine). On each chapter that has live
// <ik-demo> elements, every one becomes ready and answers (data-ee-x is written).
//
//   node tests/browser/book-engines.test.mjs target/book [chromium firefox webkit]
import { readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { serveDir } from './hosts.mjs';
import { ENGINES, Session, waitFor } from './webdriver.mjs';

let failures = 0;
const check = (engine, ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} [${engine}] ${what}`);
  if (!ok) failures += 1;
};

const READY = `const all = [...document.querySelectorAll('ik-demo')];
  return all.length > 0 && all.every((e) => e.dataset.state === 'error' || (e.dataset.state === 'ready' && e.dataset.eeX !== undefined))
    && all.map((e) => e.dataset.state + ' ' + e.dataset.model);`;

async function runEngine(name, origin, chapters) {
  const s = await Session.start(ENGINES[name]);
  console.log(`-- ${name}: ${s.capabilities.browserName} ${s.capabilities.browserVersion}`);
  try {
    await s.call('POST', '/window/rect', { width: 1280, height: 900 }).catch(() => {});
    for (const f of chapters) {
      await s.navigate(`${origin}/${f}`);
      const r = await waitFor(s, READY, 60000, `the elements of ${f}`);
      check(name, r.value.every((v) => v.startsWith('ready')), `${f}: ${r.value.length} element(s) ${r.value.join(', ')} after ${r.ms} ms`);
    }
  } finally {
    await s.close();
  }
}

async function main() {
  const [dirArg, ...engines] = process.argv.slice(2);
  const dir = path.resolve(dirArg ?? 'target/book');
  const wanted = engines.length ? engines : Object.keys(ENGINES);
  const chapters = readdirSync(dir).filter((f) => f.endsWith('.html') && !['print.html', 'toc.html', '404.html'].includes(f) && readFileSync(path.join(dir, f), 'utf8').includes('<ik-demo')).sort();
  if (!chapters.length) throw new Error(`no chapter of ${dir} has an <ik-demo>`);
  const { origin, close } = await serveDir(dir);
  try {
    for (const name of wanted) {
      if (!ENGINES[name]) throw new Error(`unknown engine ${name}; known: ${Object.keys(ENGINES).join(', ')}`);
      try {
        await runEngine(name, origin, chapters);
      } catch (e) {
        check(name, false, `the run failed: ${e.message}`);
      }
    }
  } finally {
    close();
  }
  console.log(failures === 0 ? `book engines: every check passed (${chapters.length} chapters with live elements)` : `book engines: ${failures} check(s) FAILED`);
  process.exit(failures === 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
