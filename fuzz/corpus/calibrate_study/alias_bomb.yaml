a0: &a0 [1,1,1,1,1,1,1,1,1,1]
a1: &a1 [*a0,*a0,*a0,*a0,*a0,*a0,*a0,*a0,*a0,*a0]
a2: &a2 [*a1,*a1,*a1,*a1,*a1,*a1,*a1,*a1,*a1,*a1]
a3: &a3 [*a2,*a2,*a2,*a2,*a2,*a2,*a2,*a2,*a2,*a2]
a4: &a4 [*a3,*a3,*a3,*a3,*a3,*a3,*a3,*a3,*a3,*a3]
a5: &a5 [*a4,*a4,*a4,*a4,*a4,*a4,*a4,*a4,*a4,*a4]
a6: &a6 [*a5,*a5,*a5,*a5,*a5,*a5,*a5,*a5,*a5,*a5]
a7: &a7 [*a6,*a6,*a6,*a6,*a6,*a6,*a6,*a6,*a6,*a6]
a8: &a8 [*a7,*a7,*a7,*a7,*a7,*a7,*a7,*a7,*a7,*a7]
model: quarter-car
parameters:
  ks: {min: 8000, max: 40000}
  cs: {min: 300, max: 4000}
runs:
  rough: {road: road.csv, speed_kmh: 50, rate: 200}
terms:
  - {kind: acceleration_r2, run: rough, channel: body.az, measured: measured.csv, skip: 1}
  - {kind: natural_frequency, run: rough, channel: body.az, measured: measured.csv, band: [0.5, 4], weight: 0.2}
