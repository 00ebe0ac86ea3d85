#!/usr/bin/env bash
# Unit tests of the page's pure modules (www/ik/: URL and attribute validation, scene hit tests
# and keys, the viewport, the readout's text and test hooks, the heat map's colours, the path
# mode's shapes, resampling and moving obstacles, the page's tasks against the core's, and a guard
# that no page file parses markup or inlines scripts or styles) with node:test: no browser, no
# wasm build needed (the trainer binary prints the core's tasks). Then the docs' facts
# (scripts/doc-facts.mjs): every path, attribute, task, hook and command README.md and the book
# name exists, and the book's API table is api.js's.
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v node >/dev/null || { echo "js unit tests: node is missing (scripts/setup.sh installs it)" >&2; exit 1; }
# The core's task list, which the page's must match (tests/js/import.test.mjs).
mkdir -p target
cargo build --release -p trainer --quiet  # the build 10-train-tiny.sh uses, done once
target/release/trainer tasks --json > target/tasks.json
# The page's task module is generated from the core; a stale copy fails here.
if ! target/release/trainer tasks --js | diff -u www/ik/tasks.js - ; then
  echo "error: www/ik/tasks.js is not the core's: run \`target/release/trainer tasks --js > www/ik/tasks.js\`" >&2
  exit 1
fi
if ! target/release/trainer tasks --recipes-js | diff -u www/ik/recipes.js - ; then
  echo "error: www/ik/recipes.js is not the core's: run \`target/release/trainer tasks --recipes-js > www/ik/recipes.js\`" >&2
  exit 1
fi
node --test tests/js/
node scripts/doc-facts.mjs
