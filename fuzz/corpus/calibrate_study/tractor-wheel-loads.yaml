# The weight-distribution fit of the tractor-semitrailer (a published multibody study): the
# axle-group loads and the lateral CG offset fitted to the published wheel
# loads (kg, left / right; duals summed: "a2l" is a2lo + a2li), minimising
# the sum of absolute wheel-load errors. Run:
#   roughride calibrate docs/studies/tractor-wheel-loads.yaml -o tractor-fitted.yaml
model: tractor-semitrailer
algorithm: neldermead
max_evaluations: 400
parameters:
  y_cg:      {min: -0.10, max: 0.10, initial: 0}
  W_steer:   {min: 4500,  max: 6000}
  W_drive:   {min: 14500, max: 17000}
  W_trailer: {min: 20500, max: 23500}
terms:
  - kind: wheel_loads
    unit: kg
    measured: {a1l: 2450, a1r: 2600, a2l: 3800, a2r: 4050, a3l: 3750, a3r: 4100,
               a4l: 3550, a4r: 3900, a5l: 3500, a5r: 3850, a6l: 3650, a6r: 3600}
