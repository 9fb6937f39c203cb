#!/usr/bin/env bash
# The main job at scale: `impact` of the 9-DOF truck over 100 km
# of generated class C road at 80 km/h, 1 kHz output, 1 km segments.
# Reports wall time, the simulated-to-wall ratio and the peak memory.
# Usage: bench/impact_100km.sh BUILD_DIR [LENGTH_M]
set -euo pipefail
build=${1:-build}
length=${2:-100000}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
/usr/bin/time -f "impact ${length} m: %e s wall, peak RSS %M kB" "$build/roughride" impact truck-trailer-9dof \
  --road iso8608:C --length "$length" --dx 0.05 --seed 1 --speed 80 --segment 1000 --quiet --json > "$dir/impact.json"
awk -v l="$length" 'BEGIN { printf "simulated time: %.0f s\n", l / (80 / 3.6) }'
# The same run uncut (one simulation, the accumulations on a second thread):
# what the parallel pieces (--piece, docs/impacts.md) gain.
/usr/bin/time -f "impact ${length} m uncut (--piece 0): %e s wall, peak RSS %M kB" "$build/roughride" impact \
  truck-trailer-9dof --road iso8608:C --length "$length" --dx 0.05 --seed 1 --speed 80 --segment 1000 --piece 0 \
  --quiet --json > "$dir/impact_uncut.json"
