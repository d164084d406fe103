#!/usr/bin/env bash
# Fuzz the URDF, BVH and CSV readers for a bounded time per target, and print the executions
# reached (docs/reliability.md records the figures of a run).
#
#   scripts/fuzz.sh [SECONDS]        default 60 s per target and engine
#
# Two engines, each run on the three readers:
#
# 1. libFuzzer through cargo-fuzz (coverage-guided), when `cargo fuzz` is installed
#    (`cargo install cargo-fuzz`): the targets in fuzz/ (urdf, bvh, csv). On the stable toolchain
#    they build with `--sanitizer none`, which needs no nightly: libFuzzer's coverage guidance
#    works; only the sanitizers are off (safe Rust needs none to find a panic). Seed corpora are
#    the test data files (URDF, BVH), hostile files written here (deep nesting, huge numbers:
#    issue 12) and a few CSV files; fuzz/dict/{urdf,bvh}.dict are the targets' dictionaries. A
#    crash stops that target and leaves the input in fuzz/artifacts/TARGET/ (reproduce:
#    cargo fuzz run --sanitizer none TARGET fuzz/artifacts/TARGET/crash-...).
# 2. The proptest-based fuzz tests, always: crates/kinetik-urdf/tests/fuzz.rs,
#    crates/kinetik-bvh/tests/fuzz.rs and crates/kinetik-cli/tests/fuzz_csv.rs, run in batches
#    under `timeout` until the time is up (a batch cut off by the timeout is not counted), each
#    batch with fresh random seeds. fuzz_csv (and the other files of docs/reliability.md) read
#    PROPTEST_CASES, which sets the batch size (default here: 200 for fuzz_csv, whose every case
#    spawns the binary); the URDF and BVH tests fix 256 cases per property in their config, so
#    their batches are 256 cases per property.
#
# Environment: PROPTEST_CASES (fuzz_csv batch size), FUZZ_ENGINES ("libfuzzer proptest" by
# default), CARGO_TARGET_DIR / CARGO_BUILD_JOBS as for any cargo run. Exit status 1 if any target
# found a failure.
set -uo pipefail
cd "$(dirname "$0")/.."
SECS=${1:-60}
ENGINES=${FUZZ_ENGINES:-libfuzzer proptest}
status=0

# ---- engine 1: libFuzzer ---------------------------------------------------------------------

seed_corpus() {
  mkdir -p fuzz/corpus/urdf fuzz/corpus/bvh fuzz/corpus/csv
  cp crates/kinetik-urdf/tests/data/*.urdf fuzz/corpus/urdf/ 2>/dev/null || true
  cp crates/kinetik-bvh/tests/data/*.bvh fuzz/corpus/bvh/ 2>/dev/null || true
  # Hostile seeds (issue 12): nesting far beyond the caps (URDF 64 elements, BVH 256 joints),
  # lengths at and beyond LENGTH_LIMIT (1e100), huge axes and angles, a huge frame count. They
  # are larger than libFuzzer's default -max_len (4096), which then grows to fit them.
  local deep_x="" close_x="" k
  for ((k = 0; k < 3000; k++)); do deep_x+="<x>"; close_x+="</x>"; done
  printf '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="fixed"><parent link="a"/><child link="b"/>%s%s</joint></robot>\n' \
    "$deep_x" "$close_x" > fuzz/corpus/urdf/hostile-deep.urdf
  printf '%s\n' '<robot name="r"><link name="a"/><link name="b"/><link name="c"/>' \
    '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="1e100 -1e100 1e308" rpy="1e300 -1e308 1.7976931348623157e308"/><axis xyz="0 1e200 1e200"/><limit lower="-1e308" upper="1e308" effort="1" velocity="1"/></joint>' \
    '<joint name="p" type="prismatic"><parent link="b"/><child link="c"/><axis xyz="1e-300 0 0"/><limit lower="-1e101" upper="1e100" effort="1" velocity="1"/><mimic joint="j" multiplier="1e308" offset="-1e100"/></joint>' \
    '</robot>' > fuzz/corpus/urdf/hostile-numbers.urdf
  {
    printf 'HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n'
    for ((k = 1; k < 300; k++)); do printf 'JOINT J%d { OFFSET 0 1e100 0 CHANNELS 1 Zrotation\n' "$k"; done
    for ((k = 0; k < 300; k++)); do printf '}\n'; done
    printf 'MOTION\nFrames: 999999999999\nFrame Time: 0.01\n1e308 -1e100 1e101 1e308 -1e308 1.7976931348623157e308\n'
  } > fuzz/corpus/bvh/hostile.bvh
  printf 'q0,q1,q2,q3,q4,q5,q6\n0,0,0,-1,0,1,0\n0.1,0.2,0.3,-1.5,0,1.2,0.4\n' > fuzz/corpus/csv/configs.csv
  printf 'x,y,z,qw,qx,qy,qz\n0.3,0,0.5,0,1,0,0\n0.3,0.1,0.5,0,1,0,0\n' > fuzz/corpus/csv/targets.csv
  printf 'hand.x,hand.y,hand.z,hand.qw,hand.qx,hand.qy,hand.qz\r\n1,2,3,1,0,0,0\r\n' > fuzz/corpus/csv/prefixed.csv
  printf 'q0,q1\n"1",2\n,\n' > fuzz/corpus/csv/quoted.csv
  printf 'x,y,z,qw,qx,qy,qz\n1.3e154,0,-1e308,1e160,0,0,0\n1e100,1e-320,0,0,1e300,1e300,0\n' > fuzz/corpus/csv/huge.csv
}

libfuzzer() {
  if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "libfuzzer: cargo-fuzz is not installed (cargo install cargo-fuzz); skipped"
    return
  fi
  seed_corpus
  mkdir -p fuzz/target # the run logs
  (cd fuzz && cargo fuzz build --sanitizer none) || { echo "libfuzzer: build failed"; status=1; return; }
  for t in urdf bvh csv; do
    local log="fuzz/target/$t.log"
    local dict=()
    [ -f "fuzz/dict/$t.dict" ] && dict=("-dict=dict/$t.dict")
    (cd fuzz && timeout $((SECS + 120)) cargo fuzz run --sanitizer none "$t" -- \
      -max_total_time="$SECS" -print_final_stats=1 -rss_limit_mb=2048 "${dict[@]}") >"$log" 2>&1
    local rc=$?
    local execs
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    local cov
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
    if [ "$rc" -eq 0 ]; then
      echo "libfuzzer $t: ${execs:-?} executions in ${SECS} s, ${cov:-cov ?}, corpus $(ls fuzz/corpus/$t | wc -l) files, no crash"
    else
      echo "libfuzzer $t: FAILED (exit $rc) after ${execs:-?} executions; see $log and fuzz/artifacts/$t/"
      grep -m3 -E 'panicked|ERROR|SUMMARY' "$log"
      status=1
    fi
  done
  rm -f "${TMPDIR:-/tmp}"/kinetik-fuzz-csv-*.csv # the csv target's input file
}

# ---- engine 2: proptest batches ----------------------------------------------------------------

# The test binary of package $1, test target $2 (built first).
test_binary() {
  cargo test -p "$1" --test "$2" --no-run --message-format=json 2>/dev/null |
    grep '"profile":{[^}]*"test":true' | grep "\"name\":\"$2\"" |
    grep -o '"executable":"[^"]*"' | sed 's/"executable":"//; s/"$//' | tail -1
}

# batches NAME CASES_PER_PROPERTY PROPERTIES SEED_VAR BINARY [ARGS...]
batches() {
  local name=$1 per=$2 props=$3 seedvar=$4
  shift 4
  local start end n=0 rc
  start=$(date +%s)
  end=$((start + SECS))
  while [ "$(date +%s)" -lt "$end" ]; do
    local left=$((end - $(date +%s)))
    [ "$left" -gt 0 ] || break
    env "$seedvar=$((RANDOM * 32768 + RANDOM + n))" timeout "$left" "$@" >"/tmp/kinetik-fuzz-$name.log" 2>&1
    rc=$?
    if [ "$rc" -eq 124 ]; then break; fi
    if [ "$rc" -ne 0 ]; then
      echo "proptest $name: FAILED in batch $((n + 1)); see /tmp/kinetik-fuzz-$name.log"
      grep -m5 -E 'minimal failing input|panicked|Test failed' "/tmp/kinetik-fuzz-$name.log"
      status=1
      return
    fi
    n=$((n + 1))
  done
  echo "proptest $name: $n batches x $per cases x $props properties = $((n * per * props)) executions in $(($(date +%s) - start)) s, no failure"
}

proptest_engine() {
  local urdf bvh csv
  urdf=$(test_binary kinetik-urdf fuzz)
  bvh=$(test_binary kinetik-bvh fuzz)
  csv=$(test_binary kinetik-cli fuzz_csv)
  local csv_batch=${PROPTEST_CASES:-200}
  # PROPTEST_RNG_SEED is unset, so every batch draws a fresh random seed; the variable passed as
  # the "seed" is only for fuzz_csv's own generator (KINETIK_FUZZ_SEED).
  batches urdf 256 5 KINETIK_UNUSED_SEED "$urdf" --test-threads 2
  batches bvh 256 6 KINETIK_UNUSED_SEED "$bvh" --test-threads 2
  batches csv "$csv_batch" 1 KINETIK_FUZZ_SEED env PROPTEST_CASES="$csv_batch" "$csv"
}

for e in $ENGINES; do
  case $e in
    libfuzzer) libfuzzer ;;
    proptest) proptest_engine ;;
    *) echo "unknown engine $e" >&2; exit 2 ;;
  esac
done
exit $status
