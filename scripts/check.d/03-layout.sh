#!/usr/bin/env bash
# The layout's rules: no import circle between the Rust files or between a crate's folders
# (scripts/circles.py, its self-test first, so the check is seen to fail on a circle), none
# between the page's modules (tests/js/cycles.test.mjs, with the JS unit tests), and a crate
# root that re-exports the public API only: at most 50 names (modules included).
set -euo pipefail
cd "$(dirname "$0")/../.."
python3 scripts/circles.py --self-test
python3 scripts/circles.py
python3 - <<'PY'
import re, sys
text = re.sub(r"//.*", "", open("src/lib.rs", encoding="utf-8").read())
names = []
for m in re.finditer(r"\bpub use [\w:]+::\{([^}]*)\}|\bpub use [\w:]+::(\w+)\s*;", text):
    names += [n.strip() for n in (m.group(1) or m.group(2)).split(",") if n.strip()]
names += re.findall(r"\bpub mod (\w+)", text)
print(f"layout: {len(names)} names at the crate root (at most 50)")
sys.exit(0 if 0 < len(names) <= 50 else 1)
PY
