# The tractor-semitrailer's road load fitted to the published coastdowns
# (a published multibody study): CdA and the rolling-resistance coefficient (every axle
# group in proportion) from the mean E_kg of the two sections in both
# directions. The measured profiles are not published: generated two-track
# class-A roads stand in, with the left track 5 cm higher and the grade that
# the going/returning difference gives (`roughride coastdown`). Each
# evaluation runs four coastdowns of the 91-DOF model (about 1.6 s on two
# cores; the fit converges in 22 evaluations, 34 s).
#   roughride calibrate docs/studies/tractor-coastdown.yaml -o tractor-road-load.yaml
model: tractor-semitrailer
algorithm: bobyqa
max_evaluations: 40
x_tolerance: 1e-3
parameters:
  CdA: {min: 3, max: 10}
  crr: {min: 0.004, max: 0.012}
runs:
  east_going:     {road: "iso8608:A", seed: 7, length: 764, distance: 724, speed_kmh: 75.5, longitudinal: coastdown, rate: 20,
                   add: ["ramp:at=0,grade=-0.0019169", "step:at=0,height=0.05,track=left"]}
  east_returning: {road: "iso8608:A", seed: 7, length: 764, distance: 724, speed_kmh: 77.7, longitudinal: coastdown, rate: 20,
                   add: ["ramp:at=0,grade=0.0019169", "step:at=0,height=0.05,track=left"]}
  west_going:     {road: "iso8608:A", seed: 8, length: 568, distance: 528, speed_kmh: 77.6, longitudinal: coastdown, rate: 20,
                   add: ["ramp:at=0,grade=0.00044798", "step:at=0,height=0.05,track=left"]}
  west_returning: {road: "iso8608:A", seed: 8, length: 568, distance: 528, speed_kmh: 77.2, longitudinal: coastdown, rate: 20,
                   add: ["ramp:at=0,grade=-0.00044798", "step:at=0,height=0.05,track=left"]}
terms:
  - {kind: e_kg, run: east_going, timing: ../../tests/data/coastdown/published_means.csv, section: East, direction: going}
  - {kind: e_kg, run: east_returning, timing: ../../tests/data/coastdown/published_means.csv, section: East, direction: returning}
  - {kind: e_kg, run: west_going, timing: ../../tests/data/coastdown/published_means.csv, section: West, direction: going}
  - {kind: e_kg, run: west_returning, timing: ../../tests/data/coastdown/published_means.csv, section: West, direction: returning}
