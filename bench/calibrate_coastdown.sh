#!/usr/bin/env bash
# The tractor-semitrailer's road load fitted to the four published coastdowns
# (docs/studies/tractor-coastdown.yaml: BOBYQA over CdA and c_rr, four 91-DOF
# coastdowns an evaluation, on every core) to convergence. Reports the wall
# time, the evaluations and the fit (target: <= 3 min on 2 cores).
# Usage: bench/calibrate_coastdown.sh BUILD_DIR
set -euo pipefail
build=${1:-build}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
/usr/bin/time -f "calibration to convergence: %e s wall, %U s CPU, peak RSS %M kB" "$build/roughride" calibrate \
  docs/studies/tractor-coastdown.yaml -o "$dir/fitted.yaml" 2> "$dir/log" > "$dir/out" || { cat "$dir/log"; exit 1; }
grep -E "^calibration of|^objective|^CdA|^crr" "$dir/out"
grep "calibration to convergence" "$dir/log"
