#!/usr/bin/env bash
# The speed benchmark, one command: the forward pass (candle reference and the packed kernel)
# natively and in wasm (release, simd128) in Node, Chromium, Firefox and WebKit, at batch
# 1, 8, 64 and 512, printed as a markdown table beside the paper's Table 2 with the ratio and
# the fraction of the machine's measured multiply-add peak.
#
#   scripts/bench.sh            # full run (~3 minutes after the builds)
#   scripts/bench.sh --quick    # every path briefly; the numbers are not meant to be read
#
# One thread throughout (RAYON_NUM_THREADS=1). The machine may be shared: the table gives
# medians with the 25th–75th percentile spread, and compares runs made in this one command.
set -euo pipefail
cd "$(dirname "$0")/.."
export RAYON_NUM_THREADS=1

quick=0
[ "${1:-}" = "--quick" ] && quick=1
target=${CARGO_TARGET_DIR:-target}
out=$target/bench
mkdir -p "$out"

need() { command -v "$1" >/dev/null || { echo "bench.sh: $1 not found ($2)" >&2; exit 1; }; }
need node "Node.js runs the wasm bench and prints the table"
need wasm-bindgen-test-runner "cargo install wasm-bindgen-cli --version 0.2.130 (scripts/setup.sh)"
source scripts/engines.sh
[ -x "${CHROMEDRIVER_BIN:-/usr/bin/chromedriver}" ] || { echo "bench.sh: chromedriver missing (scripts/setup.sh installs it)" >&2; exit 1; }

test=bench_forward_full
[ $quick = 1 ] && test=bench_forward_quick
echo "== native" >&2
cargo test --release --test forward_bench -- --include-ignored --nocapture --exact "$test" \
  >"$out/native.log" 2>&1 || { cat "$out/native.log" >&2; echo "bench.sh: native bench failed" >&2; exit 1; }
grep -E "^(SIMD|MACS|BENCH|PEAK)" "$out/native.log" >&2 || true

# The wasm bench in every engine of scripts/engines.sh: Node, then Chromium, Firefox ESR and
# WebKitGTK through their WebDriver servers.
export WASM_BINDGEN_TEST_TIMEOUT=600
for engine in "${ENGINES[@]}"; do
  echo "== wasm ($engine)" >&2
  run_wasm_tests "$engine" "$out" --test forward_bench -- --include-ignored --nocapture --exact "$test" \
    >"$out/$engine.log" 2>&1 || {
    cat "$out/$engine.log" >&2; echo "bench.sh: wasm bench in $engine failed" >&2; exit 1; }
  grep -E "^(SIMD|MACS|BENCH|PEAK)" "$out/$engine.log" >&2 || true
done

node - "$out" <<'EOF'
// Reads the BENCH / PEAK / SIMD / MACS lines of every target's log; prints the markdown table.
const fs = require("fs"), path = require("path");
const [out] = process.argv.slice(2);
const batches = [1, 8, 64, 512];
// The paper's Table 2 (GTX 1050M GPU), ms per example -> µs per example.
const paper = { 1: 329, 8: 38.7, 64: 4.78, 512: 0.595 };
const targets = { native: { 1: 5, 512: 1.2 }, chromium: { 1: 12, 512: 4 } };

// Multiply-adds per example of the 8 × 100 and the compact network, from Architecture
// (every log prints them: `MACS paper compact`).
let MACS = 0, COMPACT_MACS = 0;
const results = {}; // env -> impl -> batch -> {median, lo, hi} (µs per call)
const peaks = {}; // env -> {median, lo, hi} (G multiply-adds/s)
const simd = {};
// Every target ran tests/forward_bench.rs, so every log has the same lines.
const envs = ["native", "node", "chromium", "firefox", "webkit"];
for (const env of envs) {
  results[env] = { candle: {}, kernel: {}, kernel2: {}, compact: {} };
  for (const line of fs.readFileSync(path.join(out, `${env}.log`), "utf8").split("\n")) {
    // Natively the test runner may print "test … ... " before the first line on the same line.
    const m = line.match(/\b(BENCH|PEAK|SIMD|MACS) .*/);
    if (!m) continue;
    const f = m[0].trim().split(/\s+/);
    if (f[0] === "BENCH") results[env][f[1]][+f[2]] = { median: +f[3], lo: +f[4], hi: +f[5] };
    if (f[0] === "PEAK") peaks[env] = { median: +f[1], lo: +f[2], hi: +f[3] };
    if (f[0] === "SIMD") simd[env] = f[1];
    if (f[0] === "MACS") [MACS, COMPACT_MACS] = [+f[1], +f[2]];
  }
}
if (!MACS || !COMPACT_MACS) throw new Error("bench logs: no MACS line (multiply-adds from Architecture)");

const fmt = (x) => (x >= 100 ? x.toFixed(0) : x >= 10 ? x.toFixed(1) : x >= 1 ? x.toFixed(2) : x.toFixed(3));
const label = { native: "native", node: "wasm Node", chromium: "wasm Chromium", firefox: "wasm Firefox", webkit: "wasm WebKit" };
const rows = [];
rows.push("| batch | paper GPU µs/ex | where | forward | µs/call median (p25–p75) | µs/ex | paper ÷ ours | % of peak |");
rows.push("|---:|---:|---|---|---:|---:|---:|---:|");
for (const b of batches)
  for (const env of envs)
    for (const impl of ["candle", "kernel"]) {
      const r = results[env][impl][b];
      if (!r) throw new Error(`missing result: ${env} ${impl} batch ${b}`);
      const perEx = r.median / b;
      const gmacs = (MACS * b) / r.median / 1e3;
      rows.push(`| ${b} | ${paper[b]} | ${label[env]} | ${impl} | ${fmt(r.median)} (${fmt(r.lo)}–${fmt(r.hi)}) | ` +
        `${fmt(perEx)} | ${fmt(paper[b] / perEx)}× | ${(100 * gmacs / peaks[env].median).toFixed(1)}% |`);
    }
console.log(rows.join("\n"));
console.log("\n| where | SIMD | measured peak, G multiply-adds/s median (p25–p75) |");
console.log("|---|---|---:|");
for (const env of envs)
  console.log(`| ${label[env]} | ${simd[env]} | ${fmt(peaks[env].median)} (${fmt(peaks[env].lo)}–${fmt(peaks[env].hi)}) |`);
console.log("\n| compact network (3 × 16), batch 1, kernel | µs/call median (p25–p75) | % of peak |");
console.log("|---|---:|---:|");
for (const env of envs) {
  const r = results[env].compact[1];
  if (!r) throw new Error(`missing result: ${env} compact batch 1`);
  console.log(`| ${label[env]} | ${fmt(r.median)} (${fmt(r.lo)}–${fmt(r.hi)}) | ` +
    `${(100 * COMPACT_MACS / r.median / 1e3 / peaks[env].median).toFixed(1)}% |`);
}
console.log("\n| target (one thread, kernel) | measured | met |");
console.log("|---|---:|---|");
for (const env of ["native", "chromium"]) {
  const k = results[env].kernel;
  const b1 = k[1].median, b512 = k[512].median / 512;
  console.log(`| ${label[env]} batch 1 ≤ ${targets[env][1]} µs/call | ${fmt(b1)} µs | ${b1 <= targets[env][1] ? "yes" : "no"} |`);
  console.log(`| ${label[env]} batch 512 ≤ ${targets[env][512]} µs/ex | ${fmt(b512)} µs | ${b512 <= targets[env][512] ? "yes" : "no"} |`);
}
// Natively, two threads against one in this run (issue 41: at batch 512 ≥ 1.7× and ≤ 0.5 µs/ex).
{
  const one = results.native.kernel, two = results.native.kernel2;
  if (!two[512]) throw new Error("missing result: native kernel2 batch 512");
  console.log("\n| native kernel, two threads | µs/call median (p25–p75) | µs/ex | × one thread | target |");
  console.log("|---|---:|---:|---:|---|");
  for (const b of [64, 512]) {
    const speedup = one[b].median / two[b].median, perEx = two[b].median / b;
    const target = b === 512 ? `≥ 1.7× and ≤ 0.5 µs/ex: ${speedup >= 1.7 && perEx <= 0.5 ? "met" : "not met"}` : "–";
    console.log(`| batch ${b} | ${fmt(two[b].median)} (${fmt(two[b].lo)}–${fmt(two[b].hi)}) | ${fmt(perEx)} | ${speedup.toFixed(2)}× | ${target} |`);
  }
}
console.log(`\nMultiply-adds per example: ${MACS} (8 × 100 network, one head). % of peak = achieved ` +
  "multiply-adds/s ÷ the measured single-thread peak of a tight loop of independent vector " +
  "multiply-adds in the same SIMD (FMA natively; simd128 has no FMA, so a multiply plus an add).");
EOF
