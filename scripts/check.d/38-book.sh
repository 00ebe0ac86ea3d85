#!/usr/bin/env bash
# The docs-site example: docs/book/ (an mdBook whose chapter embeds <ik-demo>) built into
# target/book with dist/ copied in as ldl-ik/, then checked in Chromium
# (tests/browser/book.test.mjs: ready, arrow keys stay in the element, fits the column, axe-core
# in the light and navy themes).
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v mdbook >/dev/null || { echo "book: mdbook not found (scripts/setup.sh installs it)" >&2; exit 1; }
bash scripts/dist.sh
rm -rf target/book
mdbook build docs/book -d "$PWD/target/book"
cp -r dist target/book/ldl-ik
if [ ! -d tests/browser/node_modules/playwright-core ] || [ ! -d tests/browser/node_modules/axe-core ]; then
  (cd tests/browser && npm ci --no-audit --no-fund)
fi
node tests/browser/book.test.mjs target/book
