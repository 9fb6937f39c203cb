#!/usr/bin/env bash
# The five published workflows from command to finished figures (docs/workflows.md):
# every figure under docs/figures/workflows/ is made by the commands below, with
# fixed seeds, and nothing else. Run from the repository root after `make`:
#
#   bash docs/figures/workflows.sh [WORKFLOW ...]   # coastdown mini-baja truck skidder tatra (default: all)
#
# R names the CLI (default build/roughride); the HTML pages the workflows also write
# go to a scratch folder (WORK, default a temporary one), the PNG figures to OUT.
set -euo pipefail
R=${R:-build/roughride}
OUT=${OUT:-docs/figures/workflows}
WORK=${WORK:-$(mktemp -d)}
DPI=${DPI:-80}
mkdir -p "$OUT"
plot() { "$R" plot "$@" --dpi "$DPI" 2>/dev/null; }
run() { echo "+ roughride ${*}" >&2; "$R" "$@"; }

coastdown() {
  # The tractor-semitrailer: a coastdown's speed, seat and front tyre over 300 m of class B, and the fuel the
  # roughness costs on ISO 8608 classes A to D at 80 km/h (cruise).
  run simulate tractor-semitrailer --road iso8608:B --length 300 --seed 2 --speed 80 --longitudinal coastdown \
    --channels seat.az,a1l.force -o "$WORK/coastdown.csv" >/dev/null
  plot "$WORK/coastdown.csv" --kind time --channels v,seat.az,a1l.force --road iso8608:B --seed 2 --length 300 \
    --title "tractor-semitrailer coasting down from 80 km/h on class B" -o "$OUT/coastdown-time.png"
  run sweep tractor-semitrailer --road iso8608:B --road-classes A,C,D --length 300 --speed 80 \
    --longitudinal cruise --quiet --json --html "$WORK/fuel-sweep.html" >"$WORK/fuel.json"
  plot "$WORK/fuel.json" --kind sweep --by road \
    --figures fuel_l_per_100km,fuel_roughness_l_per_100km,fuel_roughness_share,aw_z,dlc \
    --title "tractor-semitrailer at 80 km/h: fuel and ride against road roughness" -o "$OUT/fuel-vs-iri.png"
}

mini_baja() {
  # The Mini Baja over a 10 cm bump at 20 km/h (the page animates it), its modes in three
  # views, and its rig: a sine sweep under the front left wheel and the transmissibility.
  run simulate mini-baja --road flat --length 40 --speed 20 --add bump:at=10,height=0.1,length=1 \
    --channels cg.az,front_wheel.az --html "$WORK/mini-baja-bump.html" -o "$WORK/bump.csv" >/dev/null
  plot "$WORK/bump.csv" --kind time --channels cg.az,front_wheel.az --xlim 1:4 \
    --title "mini-baja over a 10 cm bump at 20 km/h" -o "$OUT/mini-baja-bump.png"
  run modes mini-baja --html "$WORK/mini-baja-modes.html" >/dev/null
  plot mini-baja --kind modes --count 4 -o "$OUT/mini-baja-modes.png"
  run simulate mini-baja --rig sweep:f0=0.5,f1=25,amplitude=0.002,duration=40 --channels cg.az \
    -o "$WORK/rig.csv" >/dev/null
  run signal "$WORK/rig.csv" frf --input input.tire_fl --column cg.az --segment 8s -o "$WORK/rig-frf.csv" >/dev/null
  plot "$WORK/rig-frf.csv" --kind frf --model mini-baja --channels cg.az --xlim 0.5:25 --labels "H1 estimate" \
    --title "mini-baja on the rig: body acceleration over the front-left actuator" -o "$OUT/mini-baja-rig-frf.png"
}

truck() {
  # The 9-DOF truck with trailer: seat PSDs at three speeds on the two-slope class B road,
  # its one-third octaves at 70 km/h against ISO 2631 (1978), and the impact report of 2 km
  # of class C at 80 km/h (seat, tyre loads, the worst segment, the road).
  run spectral truck-trailer-9dof --road-psd powerlaw:class=B --speed 40,70,100 --band 0.3:40 --points 1000 \
    -o "$WORK/spec.csv" >/dev/null
  plot "$WORK/spec.csv" --kind psd --channels seat.az --model truck-trailer-9dof -o "$OUT/truck-seat-psd.png"
  run spectral truck-trailer-9dof --road-psd powerlaw:class=B --speed 70 -o "$WORK/spec70.csv" >/dev/null
  plot "$WORK/spec70.csv" --kind third-octave --channels seat.az --exposure 8 -o "$OUT/truck-third-octave.png"
  run impact truck-trailer-9dof --road iso8608:C --length 2000 --speed 80 --quiet --json --distributions \
    --html "$WORK/truck-impact.html" >"$WORK/impact.json"
  plot "$WORK/impact.json" --kind segments -o "$OUT/truck-segments.png"
  plot "$WORK/impact.json" --kind tire-loads -o "$OUT/truck-tire-loads.png"
  plot "$WORK/impact.json" --kind worst-segment -o "$OUT/truck-worst-segment.png"
  plot "$WORK/impact.json" --kind road-psd -o "$OUT/truck-road-psd.png"
}

skidder() {
  # The forestry skidder on the published terrain at 5 km/h: the seat's one-third octaves
  # on all three axes against ISO 2631 (1978) for a 4 h day, and the suspended skidder's
  # a_w against its vertical suspension stiffness.
  run road generate --psd hac:mu1=0.19,mu2=2.00,mu3=0.76,mu4=0.2,mu5=0.003 --length 120 --dx 0.05 --tracks 2 \
    --track-width 2.5 --method filter --coherence paper-fit --seed 1 -o "$WORK/forest.csv" >/dev/null
  run impact skidder --road "$WORK/forest.csv" --speed 5 --segment 40 --exposure 4h --solver implicit --quiet \
    --json --distributions >"$WORK/skidder.json"
  plot "$WORK/skidder.json" --kind seat-octaves -o "$OUT/skidder-seat-octaves.png"
  run sweep skidder-torsio --road "$WORK/forest.csv" --length 100 --speed 5 --vary k_z=-50%,+50% \
    --exposure 4h --quiet --json >"$WORK/skidder-sweep.json"
  plot "$WORK/skidder-sweep.json" --kind sweep --by k_z --figures aw_x,aw_y,aw_z,av_health \
    -o "$OUT/skidder-kz.png"
}

tatra() {
  # The Tatra 815 on class B at 15 to 53 km/h against measured runs. The repository holds no
  # measurement of the truck, so a stand-in is made here: the same truck with 30 % softer
  # front dampers, which a user replaces with the measured CSV (t, x and the channels).
  for v in 30 53; do
    run simulate tatra-815 --road iso8608:B --length 300 --seed 3 --speed $v --set c_front=10500 \
      --channels cg.az,fa_right.az -o "$WORK/measured-$v.csv" >/dev/null
  done
  run simulate tatra-815 --road iso8608:B --length 300 --seed 3 --speed 15,30,53 --channels cg.az,fa_right.az \
    --measured "30:$WORK/measured-30.csv" --measured "53:$WORK/measured-53.csv" --json >"$WORK/tatra-speeds.json"
  plot "$WORK/tatra-speeds.json" --kind rms-speed --channels cg.az,fa_right.az -o "$OUT/tatra-rms-speed.png"
  run simulate tatra-815 --road iso8608:B --length 300 --seed 3 --speed 53 --channels cg.az,fa_right.az \
    -o "$WORK/simulated-53.csv" >/dev/null
  run compare "$WORK/measured-53.csv" "$WORK/simulated-53.csv" -c cg.az,fa_right.az --band 0.5:20 \
    --html "$WORK/tatra-compare.html" >/dev/null
  plot "$WORK/measured-53.csv" "$WORK/simulated-53.csv" --kind psd --channels cg.az,fa_right.az \
    --labels measured,simulated --band 0.5:20 -o "$OUT/tatra-psd.png"
}

all=(coastdown mini_baja truck skidder tatra)
chosen=("${@:-${all[@]}}")
for w in "${chosen[@]}"; do
  w=${w//-/_}
  "$w"
done
echo "figures in $OUT; pages in $WORK" >&2
