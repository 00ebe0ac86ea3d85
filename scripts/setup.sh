#!/usr/bin/env bash
# Installs everything the demo and the tests need on a fresh machine; cheap when already done.
set -euo pipefail
cd "$(dirname "$0")/.."

log() { printf '\n== setup: %s\n' "$*"; }

rustup target list --installed | grep -qx wasm32-unknown-unknown || {
  log "rustup target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
}

# wasm-bindgen-cli must match the wasm-bindgen in Cargo.lock exactly.
want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
have=$(wasm-bindgen --version 2>/dev/null | awk '{ print $2 }' || true)
if [ "$have" != "$want" ]; then
  log "wasm-bindgen-cli $want (found '${have:-none}'; takes a few minutes)"
  cargo install wasm-bindgen-cli --version "$want"
fi

if [ "${1:-}" = "--demo-only" ]; then exit 0; fi

# The three browser engines the wasm and page tests run in, with their WebDriver servers:
# Chromium (chromedriver), Firefox ESR (geckodriver, from crates.io: Debian has none) and
# WebKitGTK, Safari's engine (WebKitWebDriver + MiniBrowser, under Xvfb).
missing=()
command -v chromium >/dev/null || missing+=(chromium)
command -v chromedriver >/dev/null || missing+=(chromium-driver)
command -v firefox-esr >/dev/null || missing+=(firefox-esr)
command -v WebKitWebDriver >/dev/null || missing+=(webkit2gtk-driver)
command -v xvfb-run >/dev/null || missing+=(xvfb xauth)
if [ ${#missing[@]} -gt 0 ]; then
  log "Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  if [ "$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

geckodriver_version=0.37.0
if [ "$(geckodriver --version 2>/dev/null | awk 'NR == 1 { print $2 }')" != "$geckodriver_version" ]; then
  log "geckodriver $geckodriver_version (takes a few minutes)"
  cargo install geckodriver --version "$geckodriver_version"
fi

# mdBook builds the docs-site example (docs/book/) that CI checks in a browser.
mdbook_version=0.5.4
if [ "$(mdbook --version 2>/dev/null)" != "mdbook v$mdbook_version" ]; then
  log "mdbook $mdbook_version (takes a few minutes)"
  cargo install mdbook --version "$mdbook_version" --locked
fi

if [ -f tests/browser/package.json ] && { [ ! -d tests/browser/node_modules/playwright-core ] ||
     [ ! -d tests/browser/node_modules/axe-core ]; }; then
  log "npm packages for the browser tests"
  (cd tests/browser && npm ci --no-audit --no-fund)
fi
