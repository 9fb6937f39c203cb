#!/usr/bin/env bash
# make bench: the Google Benchmark suite, then the comparisons with scipy.
set -euo pipefail
build=${1:-build}
# Debian's python3 (with python3-numpy/scipy), not a python that may come first on PATH.
py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$build/roughride_bench" --benchmark_counters_tabular=true
for script in bench/compare_*.py; do
  [ -e "$script" ] || continue
  echo "== $script"
  "$py" "$script" "$build/roughride"
done
for script in bench/*.sh; do
  case "$script" in bench/run.sh) continue ;; esac
  echo "== $script"
  bash "$script" "$build"
done
echo "== bench/bench_network.py"; "$py" bench/bench_network.py --build "$build"
