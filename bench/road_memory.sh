#!/usr/bin/env bash
# Peak memory of loading and analysing a 1000 km two-track profile at 5 cm
# (2 × 20 M samples = 320 MB of doubles).
# Usage: bench/road_memory.sh BUILD_DIR [LENGTH_M]
set -euo pipefail
build=${1:-build}
length=${2:-1000000}
bin="$build/roughride"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
file="$dir/road.csv"
samples=$(awk -v l="$length" 'BEGIN { printf "%d", l / 0.05 + 1 }')
echo "generating $length m two-track profile ($samples samples per track) ..."
/usr/bin/time -f "generate: %e s, peak RSS %M kB" "$bin" road generate --psd iso8608:C --length "$length" --dx 0.05 \
  --tracks 2 --coherence piecewise:n1=0.1 --seed 1 -o "$file"
ls -l "$file" | awk '{ printf "file: %.0f MB\n", $5 / 1e6 }'
/usr/bin/time -f "analyze: %e s, peak RSS %M kB" "$bin" road analyze "$file" --segment 1000 --json > "$dir/out.json"
awk -v n="$samples" 'BEGIN { printf "samples held: 2 x %d doubles = %.0f MB\n", n, 2 * n * 8 / 1e6 }'
