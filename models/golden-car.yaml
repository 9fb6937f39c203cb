name: golden-car
description: >
  The Golden Car, the reference quarter car of the International Roughness
  Index (ASTM E1926), defined per unit sprung mass and made
  physical with a 250 kg sprung mass. Drive it at 80 km/h; the average of
  |susp.velocity| over the travelled distance is the IRI.
parameters:
  ms: 250            # kg, sprung mass (the IRI definition is per unit ms)
  k1: 653            # 1/s², kt/ms
  k2: 63.3           # 1/s², ks/ms
  c: 6.0             # 1/s, cs/ms
  u: 0.15            # mu/ms
  kt: k1 * ms        # N/m (163 250)
  ks: k2 * ms        # N/m (15 825)
  cs: c * ms         # N·s/m (1 500)
  mu: u * ms         # kg (37.5)
bodies:
  body:  {mass: ms, position: [0, 0, 0.6], dofs: [z]}
  wheel: {mass: mu, position: [0, 0, 0.3], dofs: [z]}
points:
  body_mount:   {body: body, position: [0, 0, 0.6]}
  wheel_centre: {body: wheel, position: [0, 0, 0.3]}
elements:
  susp: {type: spring_damper, from: body_mount, to: wheel_centre, axis: z, stiffness: ks, damping: cs}
tires:
  tire: {point: wheel_centre, stiffness: kt}
channels:
  body.az:         {quantity: acceleration, point: body_mount, axis: z}
  wheel.az:        {quantity: acceleration, point: wheel_centre, axis: z}
  susp.travel:     {quantity: deflection, element: susp}
  susp.velocity:   {quantity: deflection_rate, element: susp}
  tire.deflection: {quantity: deflection, tire: tire}
  tire.force:      {quantity: dynamic_force, tire: tire}
