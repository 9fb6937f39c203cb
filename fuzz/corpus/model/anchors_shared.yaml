name: quarter-car
description: >
  Two-mass quarter car: body on a suspension spring and damper,
  wheel on a tyre spring (and optional damper). Representative passenger-car
  values.
parameters:
  ms: 250        # kg, sprung (body) mass
  mu: 35         # kg, unsprung (wheel) mass
  ks: 16000      # N/m, suspension stiffness
  cs: 1000       # N·s/m, suspension damping
  kt: 160000     # N/m, tyre stiffness
  ct: 0          # N·s/m, tyre damping
bodies:
  body:  &b {mass: ms, position: [0, 0, 0.6], dofs: [z]}
  wheel: {mass: mu, position: [0, 0, 0.3], dofs: [z]}
points:
  body_mount:   {body: body, position: [0, 0, 0.6]}
  wheel_centre: {body: wheel, position: [0, 0, 0.3]}
  copy: *b
elements:
  susp: {type: spring_damper, from: body_mount, to: wheel_centre, axis: z, stiffness: ks, damping: cs}
tires:
  tire: {point: wheel_centre, stiffness: kt, damping: ct}
channels:
  body.az:         {quantity: acceleration, point: body_mount, axis: z}
  wheel.az:        {quantity: acceleration, point: wheel_centre, axis: z}
  susp.travel:     {quantity: deflection, element: susp}
  susp.velocity:   {quantity: deflection_rate, element: susp}
  tire.deflection: {quantity: deflection, tire: tire}
  tire.force:      {quantity: dynamic_force, tire: tire}
