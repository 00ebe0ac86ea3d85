#!/usr/bin/env bash
# The demo command: builds the page's wasm and serves www/ on 127.0.0.1.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "The page is not built yet (issue 4); nothing to serve." >&2
exit 1
