#!/usr/bin/env bash
# The docs site: docs/book/ (an mdBook whose chapters embed <ik-demo>) built into target/book
# with dist/ copied in as ldl-ik/ and the screenshots as images/, its facts checked against the
# repository and dist/ (scripts/doc-facts.mjs), then checked in Chromium
# (tests/browser/book.test.mjs: every live element ready, arrow keys stay in the element, fits
# the column, axe-core on the element in the light and navy themes and on every chapter), and every live element
# ready in Chromium, Firefox and WebKit (tests/browser/book-engines.test.mjs).
#   bash scripts/check.d/38-book.sh    then: python3 scripts/serve.py --www target/book
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v mdbook >/dev/null || { echo "book: mdbook not found (scripts/setup.sh installs it)" >&2; exit 1; }
bash scripts/dist.sh
rm -rf target/book
mdbook build docs/book -d "$PWD/target/book"
cp -r dist target/book/ldl-ik
# The Train panel (<ik-train>, its worker and the trainer's wasm) for the lessons that train in
# the page: not in dist/ (a host embeds the demo, not the trainer), so the book adds it, with the
# replay snapshots of our committed runs. Only files dist/ lacks are copied.
for f in ik-train.js trainer-worker.js ik/train-history.js ik/train-plot.js ik/train-replay.js \
         ik/replay.js ik/recipes.js ik/params.js ik/models.js ik/names.js pkg/ldl_ik_train.js pkg/ldl_ik_train_bg.wasm; do
  [ -e "target/book/ldl-ik/$f" ] || cp "www/$f" "target/book/ldl-ik/$f"
done
cp -r www/models/ours/replay www/models/ours/*.metrics.jsonl target/book/ldl-ik/models/ours/
# Lesson 5 replays the paper-recipe run beside ours from its training log (<ik-lambda>): the
# paper-recipe models stay out of dist/, their logs come here.
mkdir -p target/book/ldl-ik/models/paper-recipe
cp www/models/paper-recipe/*.metrics.jsonl target/book/ldl-ik/models/paper-recipe/
mkdir -p target/book/images
cp docs/*.png target/book/images/
node scripts/doc-facts.mjs
if [ ! -d tests/browser/node_modules/playwright-core ] || [ ! -d tests/browser/node_modules/axe-core ]; then
  (cd tests/browser && npm ci --no-audit --no-fund)
fi
node tests/browser/book.test.mjs target/book
node tests/browser/lessons.test.mjs target/book firefox webkit  # each lesson ready (timed against 2 s) in 3 engines; at 390 px its try-this, axe; the demo page's explanation per model
# Every live element of the book ready in Chromium, Firefox ESR and WebKitGTK through WebDriver.
node tests/browser/book-engines.test.mjs target/book chromium firefox webkit
