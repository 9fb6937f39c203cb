name: quarter-car-stiff-mount
description: >
  The quarter car (quarter-car) with its damper attached to the body through
  a stiff rubber top mount: a 1 kg strut top on a mount of 1e8 N/m, a
  1.6 kHz mode far above the ride modes. A stiff system: an explicit solver
  must resolve the mount's mode (steps of a few tenths of a millisecond) while
  the implicit solver (--solver implicit) steps at the pace of the road; it is
  the built-in case for comparing them. The mount values are REPRESENTATIVE,
  not measured; the rest is the quarter car's representative set.
parameters:
  ms: 250          # kg, sprung (body) mass
  mu: 35           # kg, unsprung (wheel) mass
  m_top: 1         # kg, strut top (damper upper end)
  ks: 16000        # N/m, suspension spring (body to wheel)
  cs: 1000         # N·s/m, damper (strut top to wheel)
  k_mount: 1.0e8   # N/m, top-mount rubber
  c_mount: 300     # N·s/m, top-mount rubber damping
  kt: 160000       # N/m, tyre stiffness
  ct: 0            # N·s/m, tyre damping
bodies:
  body:  {mass: ms, position: [0, 0, 0.6], dofs: [z]}
  top:   {mass: m_top, position: [0, 0, 0.55], dofs: [z]}
  wheel: {mass: mu, position: [0, 0, 0.3], dofs: [z]}
points:
  body_mount:   {body: body, position: [0, 0, 0.6]}
  strut_top:    {body: top, position: [0, 0, 0.55]}
  wheel_centre: {body: wheel, position: [0, 0, 0.3]}
elements:
  spring: {type: spring, from: body_mount, to: wheel_centre, axis: z, stiffness: ks}
  damper: {type: damper, from: strut_top, to: wheel_centre, axis: z, damping: cs}
  mount:  {type: spring_damper, from: body_mount, to: strut_top, axis: z, stiffness: k_mount, damping: c_mount}
tires:
  tire: {point: wheel_centre, stiffness: kt, damping: ct}
channels:
  body.az:         {quantity: acceleration, point: body_mount, axis: z}
  wheel.az:        {quantity: acceleration, point: wheel_centre, axis: z}
  susp.travel:     {quantity: deflection, element: spring}
  mount.force:     {quantity: dynamic_force, element: mount}
  tire.deflection: {quantity: deflection, tire: tire}
  tire.force:      {quantity: dynamic_force, tire: tire}
