#!/usr/bin/env bash
# `trainer path` end to end: a 60-waypoint circle of goals (2 m across) with four obstacles on
# p-jl-4d (radius 0.4, as trained), one theta line per waypoint out, and refined along the path
# no jump and every waypoint reached; a bad line is reported by number and nothing is
# written; then a short run of `trainer path-bench`.
set -euo pipefail
cd "$(dirname "$0")/../.."
export RAYON_NUM_THREADS=1
cargo build --release -p trainer --quiet
bin=target/release/trainer
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 - "$tmp/circle.jsonl" <<'PY'
import json, math, sys
with open(sys.argv[1], "w") as f:
    for k in range(60):
        a = 2 * math.pi * k / 60
        obstacles = [[1.1, -1.0, 0.4], [-1.1, -1.0, 0.4], [0.0, -1.2, 0.4], [-1.2, 0.0, 0.4]]
        f.write(json.dumps({"goal": [1.0 * math.cos(a), 1.0 * math.sin(a) + 1.3], "obstacles": obstacles}) + "\n")
PY
for refine in "" --refine; do
  $bin path --model www/models/ours/p-jl-4d.safetensors $refine --input "$tmp/circle.jsonl" --output "$tmp/out.jsonl" 2>"$tmp/summary"
  cat "$tmp/summary"
  test "$(wc -l < "$tmp/out.jsonl")" -eq 60
  python3 -c 'import json,sys; [json.loads(l)["theta"][2] for l in open(sys.argv[1])]' "$tmp/out.jsonl"
done
# Refined along the path, this circle has a continuous feasible answer: no jump, every waypoint.
grep -q ", 0 unavoidable jump(s) above 0.5 rad, 0 waypoint(s) not reached" "$tmp/summary"
rm "$tmp/out.jsonl"
sed -i '7s/.*/{"goal":[1.0,NaN]}/' "$tmp/circle.jsonl"
if $bin path --model www/models/ours/p-jl-4d.safetensors --input "$tmp/circle.jsonl" --output "$tmp/out.jsonl" 2>"$tmp/err"; then
  echo "a bad line was accepted" >&2; exit 1
fi
grep -q "line 7" "$tmp/err"
test ! -e "$tmp/out.jsonl"
$bin path-bench --paths 2 --waypoints 40 --task p-jl-4d > /dev/null
echo "trainer path (circle, bad line) and path-bench: ok"
