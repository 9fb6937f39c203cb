#!/usr/bin/env bash
# make run: the main job on the bundled default — the road-impact report of
# the built-in 9-DOF truck on a generated ISO 8608 class C road.
set -euo pipefail
exe=${1:-build/roughride}
exec "$exe" impact truck-trailer-9dof --road iso8608:C --length 2000 --dx 0.05 --seed 1 --speed 80 --segment 250 --exposure 8h
