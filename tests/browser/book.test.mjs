// The mdBook example (docs/book/, built by scripts/check.d/38-book.sh into target/book with
// dist/ copied in as ldl-ik/) in Chromium: the chapter's element becomes ready; arrow keys on
// its canvas move the target and do not turn the book's page (mdBook turns pages on ArrowLeft /
// ArrowRight at the document); the element fits the book's text column (no horizontal overflow);
// in the light and the navy theme axe-core finds no violation in the element (colour contrast
// included); it is at most 1,000 px tall there. Prints the element's size in the column, also in
// path mode. Then every chapter: each live element ready, and axe-core on the whole page (mdBook's
// chrome included); the sidebar toggle opens and closes the sidebar.
//
//   node tests/browser/book.test.mjs target/book
import { readdirSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { checker, finish, launch, waitReady, watch } from './common.mjs';
import { serveDir } from './hosts.mjs';

const { check, failures } = checker();
const require = createRequire(import.meta.url);
const AXE = require.resolve('axe-core/axe.min.js');
const MAX_HEIGHT_PX = 1000; // the element's height in the book's column, at a 900 px tall window

async function main() {
  const dir = path.resolve(process.argv[2] ?? 'target/book');
  const { origin, close } = await serveDir(dir);
  const browser = await launch();
  try {
    for (const theme of ['light', 'navy']) {
      const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
      await context.addInitScript((t) => localStorage.setItem('mdbook-theme', t), theme);
      const page = await context.newPage();
      const problems = [];
      watch(page, problems);
      await page.goto(`${origin}/arm.html`);
      await waitReady(page, 'ik-demo', 'ours/p-jl-4d');
      const layout = await page.evaluate(() => {
        const e = document.querySelector('ik-demo').getBoundingClientRect();
        const col = document.querySelector('main').getBoundingClientRect();
        return { w: e.width, h: e.height, left: e.left, right: e.right, colLeft: col.left, colRight: col.right, colW: col.width, scrollW: document.documentElement.scrollWidth, innerW: innerWidth, parent: document.querySelector('ik-demo').parentElement.tagName };
      });
      check(layout.left >= layout.colLeft - 0.5 && layout.right <= layout.colRight + 0.5 && layout.scrollW <= layout.innerW,
        `${theme}: the element fits the ${layout.colW.toFixed(0)} px column: ${layout.w.toFixed(0)} × ${layout.h.toFixed(0)} px (in a <${layout.parent.toLowerCase()}>), page ${layout.scrollW} px wide in a ${layout.innerW} px window`);
      // Compact enough for a book: the panel beside the canvas in the 750 px column.
      check(layout.h <= MAX_HEIGHT_PX, `${theme}: the element is ${layout.h.toFixed(0)} px tall in the ${layout.colW.toFixed(0)} px column (at most ${MAX_HEIGHT_PX})`);
      if (theme === 'light') {
        await page.locator('ik-demo select[name=path]').selectOption('circle');
        await page.waitForFunction(() => document.querySelector('ik-demo').dataset.pathPlotted);
        const hp = await page.evaluate(() => document.querySelector('ik-demo').getBoundingClientRect().height);
        console.log(`book: in path mode (circle, plot shown) the element is ${hp.toFixed(0)} px tall`);
        await page.locator('ik-demo select[name=path]').selectOption('none');
      }
      check(layout.parent !== 'P', `${theme}: mdBook did not wrap the element in a paragraph (its parent is a <${layout.parent.toLowerCase()}>)`);
      const canvas = page.locator('ik-demo canvas[role=application]');
      await canvas.click({ position: { x: 20, y: 20 } }); // focuses the canvas (and moves the target there)
      await page.waitForTimeout(300);
      const before = await page.evaluate(() => document.querySelector('ik-demo').dataset.goalX);
      for (let k = 0; k < 3; k++) await page.keyboard.press('ArrowRight');
      await page.waitForTimeout(300);
      const after = await page.evaluate(() => ({ url: location.pathname, goalX: document.querySelector('ik-demo')?.dataset.goalX }));
      check(after.url === '/arm.html' && Number(after.goalX) > Number(before),
        `${theme}: ArrowRight ×3 on the canvas moves the target (x ${before} → ${after.goalX}) and the book stays on ${after.url}`);
      await page.addScriptTag({ path: AXE });
      const v = await page.evaluate(async () => (await window.axe.run({ include: [['ik-demo']] }, { resultTypes: ['violations'] })).violations.map((x) => `${x.id}: ${x.nodes.length} node(s), e.g. ${x.nodes[0]?.target.join(' ')}`));
      check(v.length === 0, `${theme}: axe-core in the element: ${v.length} violation(s)${v.length ? ': ' + v.join('; ') : ''}`);
      // The control: outside the canvas, the book's own arrow-key navigation still works.
      const next = new URL(await page.evaluate(() => document.querySelector('a[rel~="next"]')?.getAttribute('href') ?? 'none'), page.url()).pathname;
      await page.locator('main h1').click();
      await page.keyboard.press('ArrowRight');
      await page.waitForURL(`**${next}`, { timeout: 5000 }).catch(() => {});
      check(new URL(page.url()).pathname === next, `${theme}: outside the canvas ArrowRight turns the page to ${next} (now ${new URL(page.url()).pathname})`);
      // The book's favicon may still be loading when ArrowRight turns the page: that abort is the navigation's.
      const real = problems.filter((p) => !/favicon[^ ]*\.(png|svg) net::ERR_ABORTED$/.test(p));
      check(real.length === 0, `${theme}: ${real.length} console error(s) or failed request(s)${real.length ? ': ' + real.slice(0, 3).join('; ') : ''}`);
      await context.close();
    }
    // Every chapter: each live element ready (in every chapter that has one), no console error,
    // and axe-core on the whole page (the book's theme and the elements) finds no violation.
    const chapters = readdirSync(dir).filter((f) => f.endsWith('.html') && !['print.html', '404.html', 'toc.html', 'index.html'].includes(f)).sort();
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    let live = 0;
    for (const f of chapters) {
      const page = await context.newPage();
      const problems = [];
      watch(page, problems);
      await page.goto(`${origin}/${f}`);
      const n = await page.evaluate(() => document.querySelectorAll('ik-demo').length);
      if (n) {
        await page.waitForFunction(() => [...document.querySelectorAll('ik-demo')].every((e) => e.dataset.state === 'ready' || e.dataset.state === 'error'), null, { timeout: 30000 });
        const states = await page.evaluate(() => [...document.querySelectorAll('ik-demo')].map((e) => `${e.dataset.state} ${e.dataset.model}`));
        check(states.every((s) => s.startsWith('ready')), `${f}: ${n} live element(s) ready (${states.join(', ')})`);
        live += n;
      }
      await page.addScriptTag({ path: AXE });
      // The whole page: the chapter and mdBook's chrome around it (whose sidebar toggle and menu
      // bar the book's theme/ldl-ik.js makes a button and a banner).
      const v = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations.map((x) => `${x.id}: ${x.nodes.length} node(s), e.g. ${x.nodes[0]?.target.join(' ')}`));
      check(v.length === 0, `${f}: axe-core on the whole page: ${v.length} violation(s)${v.length ? ': ' + v.join('; ') : ''}`);
      if (f === chapters[0]) {
        // The sidebar toggle is a button that opens and closes the sidebar, and says which.
        const toggle = page.locator('#mdbook-sidebar-toggle');
        const seen = [];
        for (let k = 0; k < 2; k++) {
          await toggle.click();
          await page.waitForTimeout(400);
          seen.push(await page.evaluate(() => `${document.documentElement.classList.contains('sidebar-visible')}/${document.getElementById('mdbook-sidebar-toggle').getAttribute('aria-expanded')}`));
        }
        const tag = await toggle.evaluate((e) => e.tagName);
        check(tag === 'BUTTON' && seen[0] !== seen[1] && seen.every((s) => s.split('/')[0] === s.split('/')[1]),
          `${f}: the sidebar toggle is a <${tag.toLowerCase()}>; two clicks give visible/aria-expanded ${seen.join(' then ')}`);
      }
      const real = problems.filter((p) => !/favicon[^ ]*\.(png|svg) net::ERR_ABORTED$/.test(p));
      check(real.length === 0, `${f}: ${real.length} console error(s) or failed request(s)${real.length ? ': ' + real.slice(0, 3).join('; ') : ''}`);
      await page.close();
    }
    check(live >= 4, `the book has ${live} live elements over ${chapters.length} chapters`);
    await context.close();
  } finally {
    await browser.close();
    close();
  }
}

finish('book test', main(), failures);
