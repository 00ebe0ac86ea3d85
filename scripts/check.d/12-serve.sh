#!/usr/bin/env bash
# The demo server under abuse (scripts/serve_test.py): malformed paths, symlinks out of the
# served folder, directory listings, oversized requests, idle connections.
set -euo pipefail
cd "$(dirname "$0")/../.."
timeout 120 python3 scripts/serve_test.py
