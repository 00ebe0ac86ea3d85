#!/usr/bin/env bash
# A tiny training run end to end (seconds): train, checkpoint, resume, and check that the
# resumed run gives exactly the weights of an uninterrupted one, after a clean stop and after
# a real SIGKILL; then eval and report.
set -euo pipefail
cd "$(dirname "$0")/../.."
export RAYON_NUM_THREADS=1
cargo build --release -p trainer --quiet
bin=target/release/trainer
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
tiny=(--task p-jl-1s --depth 2 --width 16 --heads 2 --batch 32 --steps-per-iteration 20
      --train-instances 640 --validation-instances 200 --eval-instances 300 --checkpoint-every 1 --quiet)

# Uninterrupted: 6 iterations.
$bin train "${tiny[@]}" --iterations 6 --out "$tmp/full" --checkpoint-dir "$tmp/full-ck"
# Stopped after 3 of 6 iterations (as if killed right after a checkpoint), then resumed.
$bin train "${tiny[@]}" --iterations 6 --stop-after 3 --out "$tmp/part" --checkpoint-dir "$tmp/part-ck"
test ! -e "$tmp/part/p-jl-1s.safetensors"
$bin train "${tiny[@]}" --iterations 6 --out "$tmp/part" --checkpoint-dir "$tmp/part-ck" --resume
# A resume with other settings must be refused.
if $bin train "${tiny[@]}" --iterations 6 --batch 16 --out "$tmp/bad" --checkpoint-dir "$tmp/part-ck" --resume 2>/dev/null; then
  echo "resume with different settings was accepted" >&2; exit 1
fi
test "$(wc -l < "$tmp/part/p-jl-1s.metrics.jsonl")" -eq 6
test -s "$tmp/full/p-jl-1s.training.svg"

# The resumed log is the uninterrupted one byte for byte, but for the wall time of each record.
no_time() { sed -E 's/"elapsed_s":[^,]*,//' "$1"; }
cmp <(no_time "$tmp/full/p-jl-1s.metrics.jsonl") <(no_time "$tmp/part/p-jl-1s.metrics.jsonl")

# A corrupted checkpoint is refused with an error naming it, and left as it was: one flipped
# bit in its last byte (tensor data), then its progress edited from iteration 3 to 9.
$bin train "${tiny[@]}" --iterations 6 --stop-after 3 --out "$tmp/bad" --checkpoint-dir "$tmp/bad-ck"
ck="$tmp/bad-ck/p-jl-1s.ckpt.safetensors"
cp "$ck" "$tmp/pristine"
python3 - "$ck" <<'PY'
import sys
p = sys.argv[1]
b = bytearray(open(p, "rb").read())
b[-1] ^= 1
open(p, "wb").write(bytes(b))
PY
cp "$ck" "$tmp/bad-copy"
if $bin train "${tiny[@]}" --iterations 6 --out "$tmp/bad" --checkpoint-dir "$tmp/bad-ck" --resume 2>"$tmp/err"; then
  echo "a corrupted checkpoint was resumed" >&2; exit 1
fi
grep -q "p-jl-1s.ckpt.safetensors is corrupted" "$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
cmp "$ck" "$tmp/bad-copy"
test "$(wc -l < "$tmp/bad/p-jl-1s.metrics.jsonl")" -eq 3
python3 - "$tmp/pristine" "$ck" <<'PY'
import sys
src, dst = sys.argv[1], sys.argv[2]
b = open(src, "rb").read()
old, new = b'\\"iteration\\":3,', b'\\"iteration\\":9,'
assert b.count(old) == 1
open(dst, "wb").write(b.replace(old, new))
PY
if $bin train "${tiny[@]}" --iterations 6 --out "$tmp/bad" --checkpoint-dir "$tmp/bad-ck" --resume 2>"$tmp/err"; then
  echo "a checkpoint with edited progress was resumed" >&2; exit 1
fi
grep -q "is corrupted" "$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
echo "corrupted checkpoints refused: $(head -c 300 "$tmp/err")"

# Same seed, same machine: the resumed model scores exactly like the uninterrupted one.
full=$($bin eval --model "$tmp/full/p-jl-1s.safetensors" --instances 500 --json)
part=$($bin eval --model "$tmp/part/p-jl-1s.safetensors" --instances 500 --json)
echo "uninterrupted: $full"
echo "resumed:       $part"
test "$full" = "$part"
$bin report --task p-jl-1s --instances 200 --ours-dir "$tmp/full" --paper-recipe-dir "$tmp/part" >/dev/null

# A real kill: SIGKILL a 1000-iteration run (~6 s) once 50 iterations are logged, wherever it
# is (mid-step, mid-checkpoint write), then resume; nothing may be lost or differ.
long=("${tiny[@]}" --iterations 1000)
$bin train "${long[@]}" --out "$tmp/full1k" --checkpoint-dir "$tmp/full1k-ck"
$bin train "${long[@]}" --out "$tmp/kill" --checkpoint-dir "$tmp/kill-ck" &
pid=$!
logged() { if [ -f "$tmp/kill/p-jl-1s.metrics.jsonl" ]; then wc -l < "$tmp/kill/p-jl-1s.metrics.jsonl"; else echo 0; fi; }
for _ in $(seq 1 1200); do [ "$(logged)" -ge 50 ] && break; sleep 0.01; done
kill -KILL "$pid"
wait "$pid" 2>/dev/null && { echo "the run finished before it was killed" >&2; exit 1; }
echo "killed (SIGKILL) after $(logged) logged iterations"
test ! -e "$tmp/kill/p-jl-1s.safetensors"
$bin train "${long[@]}" --out "$tmp/kill" --checkpoint-dir "$tmp/kill-ck" --resume
test "$(logged)" -eq 1000
cmp <(no_time "$tmp/full1k/p-jl-1s.metrics.jsonl") <(no_time "$tmp/kill/p-jl-1s.metrics.jsonl")
full=$($bin eval --model "$tmp/full1k/p-jl-1s.safetensors" --instances 500 --json)
killed=$($bin eval --model "$tmp/kill/p-jl-1s.safetensors" --instances 500 --json)
echo "uninterrupted: $full"
echo "killed, resumed: $killed"
test "$full" = "$killed"
echo "tiny train, stop/kill, resume and eval: ok"
