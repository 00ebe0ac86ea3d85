#!/usr/bin/env bash
# The test command: sets up a fresh machine, then runs every check CI runs, in CI's order.
set -euo pipefail
cd "$(dirname "$0")/.."
export RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-1}

# Each step says how long the one before it took (wall clock, seconds), and the last the total.
previous="" started=$SECONDS since=$SECONDS
step() {
  [ -z "$previous" ] || printf '== took %4d s: %s\n' $((SECONDS - since)) "$previous"
  previous="$*" since=$SECONDS
  printf '\n== check: %s\n' "$*"
}

step "setup"
bash scripts/setup.sh

step "format"
cargo fmt --all --check

step "clippy (native, wasm32)"
cargo clippy --workspace --all-targets --release -- -D warnings
cargo clippy --lib --tests --release --target wasm32-unknown-unknown -- -D warnings

step "native tests (release)"
cargo test --workspace --release
if [ ! -d ../shared/reference/paper-checkpoints ]; then
  # tests/model_file.rs: its tests of the paper's checkpoints returned early (LDL_IK_REFERENCE
  # unset; .ci/run sets it to required, which makes the missing folder a failure).
  echo "note: SKIPPED the tests of the paper's checkpoints: ../shared/reference/paper-checkpoints is absent"
fi

step "benches compile"
cargo check --benches --release

for extra in scripts/check.d/*.sh; do
  [ -e "$extra" ] || continue
  step "$(basename "$extra" .sh)"
  bash "$extra"
done
step "all checks passed"
printf '== total %d s\n' $((SECONDS - started))
