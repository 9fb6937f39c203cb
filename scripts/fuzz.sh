#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ with clang (ASan + UBSan) in
# build-fuzz/ and runs each for FUZZ_SECONDS (default 600) under nice -n 19,
# FUZZ_JOBS at a time (default 1). Seeds: fuzz/corpus/<name>, models/ and
# tests/data; the growing corpus stays in build-fuzz/corpus/<name>, findings
# in build-fuzz/artifacts/<name>/. FUZZ_KEEP_GOING=1 runs libFuzzer in fork
# mode and goes on after a finding (slow: each job reloads the corpus).
# See docs/robustness.md.
#   scripts/fuzz.sh [HARNESS...]     (default: every fuzz/fuzz_*.cpp)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${FUZZ_BUILD_DIR:-build-fuzz}
SECONDS_EACH=${FUZZ_SECONDS:-600}
JOBS=${FUZZ_JOBS:-1}
KEEP_GOING=${FUZZ_KEEP_GOING:-0}
# The exception types of the former known bugs (tests/fuzz_regressions) are
# swallowed only with FUZZ_KNOWN_BUGS=skip: both are fixed, so runs report them.
[ "${FUZZ_KNOWN_BUGS:-report}" = report ] || export ROUGHRIDE_FUZZ_SKIP_KNOWN=1
keep=()
[ "$KEEP_GOING" = 1 ] && keep=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
BUILD_JOBS=${BUILD_JOBS:-2}

bash scripts/install-deps.sh --fuzz
CC=clang CXX=clang++ cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROUGHRIDE_FUZZ=ON >/dev/null

if [ $# -gt 0 ]; then harnesses=("$@"); else
  harnesses=()
  for f in fuzz/fuzz_*.cpp; do harnesses+=("$(basename "$f" .cpp)"); done
fi
nice -n 19 cmake --build "$BUILD" -j "$BUILD_JOBS" --target "${harnesses[@]}"

seed() {  # seed directories of a harness
  case "$1" in
    fuzz_model) echo models fuzz/corpus/model ;;
    fuzz_calibrate_study) echo fuzz/corpus/calibrate_study ;;
    fuzz_profile_csv) echo fuzz/corpus/csv tests/data/profiles ;;
    fuzz_profile_erd) echo fuzz/corpus/erd ;;
    fuzz_profile_crg) echo fuzz/corpus/crg ;;
    fuzz_timeseries) echo fuzz/corpus/timeseries ;;
    fuzz_specs) echo fuzz/corpus/specs ;;
    fuzz_coastdown) echo fuzz/corpus/coastdown tests/data/coastdown ;;
    fuzz_drive) echo fuzz/corpus/drive ;;
    fuzz_road_record) echo fuzz/corpus/road_record ;;
  esac
}

# A timeout under CPU contention (the machine shared, nice -n 19) is not a
# finding unless it repeats alone: each timeout artifact of this run is run
# once more, not niced, with the same 10 s limit; one that finishes is moved
# to slow/ and reported as such, not counted.
recheck_timeouts() {
  local h=$1 art=$2 t
  for t in "$art"timeout-*; do
    [ -f "$t" ] || continue
    if timeout 60 "$BUILD/fuzz/$h" -timeout=10 -rss_limit_mb=2048 -runs=1 "$t" >/dev/null 2>&1; then
      mkdir -p "$art/slow"
      mv "$t" "$art/slow/"
      echo "$h: $(basename "$t") timed out only under load (finishes alone): kept in $art""slow/, not a finding"
    fi
  done
}

run_one() {
  local h=$1 corpus="$BUILD/corpus/$1" art="$BUILD/artifacts/$1/"
  mkdir -p "$corpus" "$art"
  local before
  before=$(find "$art" -maxdepth 1 -type f | wc -l)
  # shellcheck disable=SC2046
  nice -n 19 "$BUILD/fuzz/$h" "$corpus" $(seed "$h") -max_total_time="$SECONDS_EACH" \
    -rss_limit_mb=2048 -timeout=10 -max_len=65536 -artifact_prefix="$art" -print_final_stats=1 "${keep[@]}" \
    >"$BUILD/$h.log" 2>&1 || true
  recheck_timeouts "$h" "$art"
  local execs crashes
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$BUILD/$h.log" | grep -o '[0-9]*$' | tail -1)
  # Fork mode prints no final stats: the last "#N" status line counts.
  [ -z "$execs" ] && execs=$(grep -o '^#[0-9]*' "$BUILD/$h.log" | tail -1 | tr -d '#')
  crashes=$(( $(find "$art" -maxdepth 1 -type f | wc -l) - before ))
  [ "$crashes" -lt 0 ] && crashes=0
  echo "$h: ${execs:-?} executions, $crashes new finding(s) in $art"
  echo "$crashes" >"$BUILD/$h.findings"
}

running=0
for h in "${harnesses[@]}"; do
  run_one "$h" &
  running=$((running + 1))
  if [ "$running" -ge "$JOBS" ]; then wait -n || true; running=$((running - 1)); fi
done
wait
found=0
for h in "${harnesses[@]}"; do found=$((found + $(cat "$BUILD/$h.findings" 2>/dev/null || echo 0))); done
echo "fuzz: $found new finding(s) this run; reproduce one with $BUILD/fuzz/HARNESS FILE"
[ "$found" -eq 0 ]
