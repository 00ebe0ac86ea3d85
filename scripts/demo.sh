#!/usr/bin/env bash
# The demo command: sets up, builds the page's wasm (release, simd128) into www/pkg/, and serves
# www/ (with the committed models in www/models/) on 127.0.0.1. PORT=8001 bash scripts/demo.sh
# picks another port; extra arguments go to scripts/serve.py (e.g. --models DIR).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh --demo-only
bash scripts/build-wasm.sh
if ! compgen -G "www/models/ours/*.safetensors" >/dev/null; then
  echo "note: www/models/ours/ has no model files yet; the page will say so when it loads" >&2
fi
port=${PORT:-8000}
echo "demo: open http://127.0.0.1:${port}/ (embedding test page: http://127.0.0.1:${port}/embed-test.html); Ctrl-C stops"
exec python3 scripts/serve.py --port "$port" "$@"
