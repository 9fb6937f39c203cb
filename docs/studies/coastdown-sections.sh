#!/usr/bin/env bash
# The published coastdowns of the tractor-semitrailer (a published multibody study) simulated:
# the two sections (East 714 m, West 518 m between the cone pairs; 724 m and
# 528 m between the pairs' midpoints, where v_i and v_f are measured), each
# way, from the published mean initial speeds, on generated two-track
# profiles (the measured ones are not published) with the left track 5 cm
# higher, and the grade the published going/returning difference gives
# (`roughride coastdown`: East −0.192 %, West +0.045 % along going).
# Prints one line per run: class, section, direction, v_i, v_f, E_kg and its
# split by cause (J/kg). Usage: docs/studies/coastdown-sections.sh [ROUGHRIDE]
set -euo pipefail
R=${1:-build/roughride}
run() {  # class seed section distance grade v_i direction
  "$R" simulate tractor-semitrailer --road "iso8608:$1" --seed "$2" --length $(($4 + 40)) --distance "$4" \
    --speed "$6" --longitudinal coastdown --rate 50 --channels seat.az \
    --add "ramp:at=0,grade=$5" --add "step:at=0,height=0.05,track=left" --json |
    python3 -c "
import json, sys
l = json.load(sys.stdin)['longitudinal']
c = l['energy_j_per_kg']
print('$1 $3 $7', f\"{l['v_initial_kmh']:.1f} {l['v_final_kmh']:.1f} {l['e_kg']:.2f}\",
      ' '.join(f'{k}={v:.2f}' for k, v in c.items()))"
}
for class in A B; do
  run $class 7 East 724 -0.0019169 75.5 going
  run $class 7 East 724 0.0019169 77.7 returning
  run $class 8 West 528 0.00044798 77.6 going
  run $class 8 West 528 -0.00044798 77.2 returning
done
