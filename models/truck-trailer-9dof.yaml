name: truck-trailer-9dof
description: >
  Truck with full trailer, 9 DOF in the pitch plane (the published
  truck-with-full-trailer ride study): a
  two-axle tractor with a driver seat, a drawbar pinned to the tractor and a
  two-axle trailer pinned to the drawbar. Rigid bodies, linear suspensions,
  point-contact tyres, one road track. Cargo is a point mass at the CG of
  each unit (cargo_tractor, cargo_trailer: 0 empty .. 12400 kg full).
parameters:
  cargo_tractor: 6200    # kg, half-laden
  cargo_trailer: 6200    # kg, half-laden
  m_axle: 800            # kg, each axle
  m_tractor: 4000        # kg, tractor sprung mass without cargo
  I_tractor: 8500        # kg·m², tractor pitch inertia
  m_drawbar: 200         # kg
  I_drawbar: 45          # kg·m²
  m_trailer: 3600        # kg, trailer sprung mass without cargo
  I_trailer: 7500        # kg·m²
  m_seat: 100            # kg, driver + seat
  k_seat: 4000           # N/m
  c_seat: 250            # N·s/m
  k_susp: 80000          # N/m, each suspension
  c_susp: 30000          # N·s/m, each suspension
  k_tire: 800000         # N/m, each tyre
  c_tire: 2000           # N·s/m, each tyre
  # Geometry along x (m, forward positive), origin at the tractor CG.
  x_axle1: 1.6
  x_axle2: -1.4
  x_seat: 1.3
  x_hitch: -2.7
  drawbar_length: 1.65
  x_drawbar_cg: x_hitch - 0.85
  x_pin: x_hitch - drawbar_length
  x_trailer_cg: x_pin - 2.4
  x_axle3: x_trailer_cg + 1.7
  x_axle4: x_trailer_cg - 1.3
bodies:
  tractor: {mass: m_tractor + cargo_tractor, inertia: {pitch: I_tractor}, position: [0, 0, 1.2], dofs: [z, pitch]}
  seat:    {mass: m_seat, position: [x_seat, 0, 1.8], dofs: [z]}
  drawbar: {mass: m_drawbar, inertia: {pitch: I_drawbar}, position: [x_drawbar_cg, 0, 1.2], dofs: [z, pitch]}
  trailer: {mass: m_trailer + cargo_trailer, inertia: {pitch: I_trailer}, position: [x_trailer_cg, 0, 1.2], dofs: [z, pitch]}
  axle1:   {mass: m_axle, position: [x_axle1, 0, 0.5], dofs: [z]}
  axle2:   {mass: m_axle, position: [x_axle2, 0, 0.5], dofs: [z]}
  axle3:   {mass: m_axle, position: [x_axle3, 0, 0.5], dofs: [z]}
  axle4:   {mass: m_axle, position: [x_axle4, 0, 0.5], dofs: [z]}
points:
  seat_mount:    {body: tractor, position: [x_seat, 0, 1.2]}
  seat_cushion:  {body: seat, position: [x_seat, 0, 1.8]}
  body1:         {body: tractor, position: [x_axle1, 0, 1.2]}
  body2:         {body: tractor, position: [x_axle2, 0, 1.2]}
  body3:         {body: trailer, position: [x_axle3, 0, 1.2]}
  body4:         {body: trailer, position: [x_axle4, 0, 1.2]}
  wheel1:        {body: axle1, position: [x_axle1, 0, 0.5]}
  wheel2:        {body: axle2, position: [x_axle2, 0, 0.5]}
  wheel3:        {body: axle3, position: [x_axle3, 0, 0.5]}
  wheel4:        {body: axle4, position: [x_axle4, 0, 0.5]}
  hitch:         {body: tractor, position: [x_hitch, 0, 1.2]}
  drawbar_pin:   {body: drawbar, position: [x_pin, 0, 1.2]}
elements:
  seat:  {type: spring_damper, from: seat_cushion, to: seat_mount, axis: z, stiffness: k_seat, damping: c_seat}
  susp1: {type: spring_damper, from: body1, to: wheel1, axis: z, stiffness: k_susp, damping: c_susp}
  susp2: {type: spring_damper, from: body2, to: wheel2, axis: z, stiffness: k_susp, damping: c_susp}
  susp3: {type: spring_damper, from: body3, to: wheel3, axis: z, stiffness: k_susp, damping: c_susp}
  susp4: {type: spring_damper, from: body4, to: wheel4, axis: z, stiffness: k_susp, damping: c_susp}
joints:
  # Pins in the pitch plane. The model has no longitudinal DOFs, so only the
  # vertical displacements are tied (the trailer's vertical motion follows
  # from the two pins).
  hitch:      {type: custom, constrain: [z], bodies: [tractor, drawbar], at: hitch}
  trailer_pin: {type: custom, constrain: [z], bodies: [drawbar, trailer], at: drawbar_pin}
tires:
  tire1: {point: wheel1, stiffness: k_tire, damping: c_tire}
  tire2: {point: wheel2, stiffness: k_tire, damping: c_tire}
  tire3: {point: wheel3, stiffness: k_tire, damping: c_tire}
  tire4: {point: wheel4, stiffness: k_tire, damping: c_tire}
channels:
  seat.az:          {quantity: acceleration, point: seat_cushion, axis: z}
  susp1.travel:     {quantity: deflection, element: susp1}
  susp2.travel:     {quantity: deflection, element: susp2}
  susp3.travel:     {quantity: deflection, element: susp3}
  susp4.travel:     {quantity: deflection, element: susp4}
  tire1.deflection: {quantity: deflection, tire: tire1}
  tire2.deflection: {quantity: deflection, tire: tire2}
  tire3.deflection: {quantity: deflection, tire: tire3}
  tire4.deflection: {quantity: deflection, tire: tire4}
  tire1.force:      {quantity: dynamic_force, tire: tire1}
  tire2.force:      {quantity: dynamic_force, tire: tire2}
  tire3.force:      {quantity: dynamic_force, tire: tire3}
  tire4.force:      {quantity: dynamic_force, tire: tire4}
