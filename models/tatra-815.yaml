name: tatra-815
description: >
  Tatra 815 three-axle (6x6) heavy truck, spatial, "15 DOF" (the published
  Tatra 815 study):
  a sprung mass (vertical, pitch, roll) on a front axle split into two
  independent halves (vertical each) and a rear tandem of two bogies, right
  and left (vertical and pitch each, a front and a rear wheel on each). That
  is 9 mass DOFs; the paper's 6 massless contact coordinates are the road
  inputs under the six wheels, which here are the point contacts of the six
  tyres on their track (left/right, 2 m apart), so they are prescribed inputs,
  not states. Each front half and each bogie hangs on a spring, a damper and
  a dry-friction element: Coulomb friction f opposing the deflection rate,
  with stick-slip (a Dahl bristle law with presliding stiffness k_presliding,
  so a stuck suspension is stiff and a sliding one dissipates f per unit of
  travel). Tyres are springs with dampers; the published simulation
  neglected tyre damping (--set c_tire=0 to reproduce it: the bogies' pitch
  mode is then undamped and their tyres leave the road on rough roads).
  Total mass 21 500 kg (published); all other values, the tyre damping and
  the presliding stiffness included, are REPRESENTATIVE engineering
  estimates, not measured data (no published parameter set is available).
  Channel tire_*.force is the total (static + dynamic) contact force.
parameters:
  # Masses and inertias (representative, except that they sum to the
  # published 21 500 kg: 17 000 + 2·600 + 2·1650).
  m_sprung: 17000        # kg
  I_sprung_pitch: 90000  # kg·m²
  I_sprung_roll: 14500   # kg·m²
  m_half_axle: 600       # kg, each front half-axle
  m_bogie: 1650          # kg, each rear bogie
  I_bogie_pitch: 900     # kg·m², each bogie about its centre
  # Geometry (m). Origin below the sprung CG; x forward, y left, z up.
  a_front: 2.9           # sprung CG to front axle
  b_bogie: 1.5           # sprung CG to bogie centre (behind)
  bogie_spacing: 1.45    # between the two wheels of a bogie
  track: 2.0             # between the left and right wheel tracks (published)
  h_sprung: 1.3          # sprung CG height; heights do not enter the vertical dynamics
  h_axle: 0.55           # wheel centre height
  # Suspension per side (representative).
  k_front: 300000        # N/m, front half-axle spring
  c_front: 15000         # N·s/m
  k_bogie: 1000000       # N/m, bogie spring (at the bogie centre)
  c_bogie: 20000         # N·s/m
  f_friction: 2000       # N, dry friction force f of each suspension (Coulomb level)
  k_presliding: 4000000  # N/m, stiffness of a stuck suspension's friction (presliding 0.5 mm at f)
  k_tire: 900000         # N/m, each tyre
  # Tyre damping: representative. The published run used 0,
  # which leaves the bogies' pitch mode (the suspension acts at the bogie
  # centre) damped only by tyre lift-off.
  c_tire: 2000           # N·s/m, each tyre
  # Derived positions.
  x_front: a_front
  x_bogie: -b_bogie
  x_bogie_front: x_bogie + bogie_spacing / 2
  x_bogie_rear: x_bogie - bogie_spacing / 2
  y_left: track / 2
  y_right: -track / 2
bodies:
  sprung:
    mass: m_sprung
    inertia: {roll: I_sprung_roll, pitch: I_sprung_pitch}
    position: [0, 0, h_sprung]
    dofs: [z, pitch, roll]
  fa_right: {mass: m_half_axle, position: [x_front, y_right, h_axle], dofs: [z]}
  fa_left:  {mass: m_half_axle, position: [x_front, y_left, h_axle], dofs: [z]}
  bogie_right:
    mass: m_bogie
    inertia: {pitch: I_bogie_pitch}
    position: [x_bogie, y_right, h_axle]
    dofs: [z, pitch]
  bogie_left:
    mass: m_bogie
    inertia: {pitch: I_bogie_pitch}
    position: [x_bogie, y_left, h_axle]
    dofs: [z, pitch]
points:
  cg:              {body: sprung, offset: [0, 0, 0]}
  # Suspension mounts on the frame, above each front half and bogie centre.
  mount_fr:        {body: sprung, position: [x_front, y_right, h_sprung]}
  mount_fl:        {body: sprung, position: [x_front, y_left, h_sprung]}
  mount_rr:        {body: sprung, position: [x_bogie, y_right, h_sprung]}
  mount_rl:        {body: sprung, position: [x_bogie, y_left, h_sprung]}
  # Unsprung side: front wheel centres, bogie centres and bogie wheels.
  wheel_fr:        {body: fa_right, offset: [0, 0, 0]}
  wheel_fl:        {body: fa_left, offset: [0, 0, 0]}
  bogie_right_ctr: {body: bogie_right, offset: [0, 0, 0]}
  bogie_left_ctr:  {body: bogie_left, offset: [0, 0, 0]}
  wheel_rfr:       {body: bogie_right, position: [x_bogie_front, y_right, h_axle]}
  wheel_rrr:       {body: bogie_right, position: [x_bogie_rear, y_right, h_axle]}
  wheel_rfl:       {body: bogie_left, position: [x_bogie_front, y_left, h_axle]}
  wheel_rrl:       {body: bogie_left, position: [x_bogie_rear, y_left, h_axle]}
elements:
  # The four joining elements of the suspension, each spring + damper +
  # dry friction (the friction carries no static load).
  susp_fr:     {type: spring_damper, from: mount_fr, to: wheel_fr, axis: z, stiffness: k_front, damping: c_front}
  friction_fr: {type: friction, from: mount_fr, to: wheel_fr, axis: z, force: f_friction, law: stick_slip, presliding_stiffness: k_presliding}
  susp_fl:     {type: spring_damper, from: mount_fl, to: wheel_fl, axis: z, stiffness: k_front, damping: c_front}
  friction_fl: {type: friction, from: mount_fl, to: wheel_fl, axis: z, force: f_friction, law: stick_slip, presliding_stiffness: k_presliding}
  susp_rr:     {type: spring_damper, from: mount_rr, to: bogie_right_ctr, axis: z, stiffness: k_bogie, damping: c_bogie}
  friction_rr: {type: friction, from: mount_rr, to: bogie_right_ctr, axis: z, force: f_friction, law: stick_slip, presliding_stiffness: k_presliding}
  susp_rl:     {type: spring_damper, from: mount_rl, to: bogie_left_ctr, axis: z, stiffness: k_bogie, damping: c_bogie}
  friction_rl: {type: friction, from: mount_rl, to: bogie_left_ctr, axis: z, force: f_friction, law: stick_slip, presliding_stiffness: k_presliding}
tires:
  # Point contacts: the road elevation under each is the paper's massless
  # contact coordinate of that wheel.
  tire_fr:  {point: wheel_fr, track: right, stiffness: k_tire, damping: c_tire}
  tire_fl:  {point: wheel_fl, track: left, stiffness: k_tire, damping: c_tire}
  tire_rfr: {point: wheel_rfr, track: right, stiffness: k_tire, damping: c_tire}
  tire_rrr: {point: wheel_rrr, track: right, stiffness: k_tire, damping: c_tire}
  tire_rfl: {point: wheel_rfl, track: left, stiffness: k_tire, damping: c_tire}
  tire_rrl: {point: wheel_rrl, track: left, stiffness: k_tire, damping: c_tire}
channels:
  cg.az:          {quantity: acceleration, point: cg, axis: z}
  fa_right.az:    {quantity: acceleration, point: wheel_fr, axis: z}
  ra_right.az:    {quantity: acceleration, point: bogie_right_ctr, axis: z}
  tire_fr.force:  {quantity: force, tire: tire_fr}
  tire_fl.force:  {quantity: force, tire: tire_fl}
  tire_rfr.force: {quantity: force, tire: tire_rfr}
  tire_rrr.force: {quantity: force, tire: tire_rrr}
  tire_rfl.force: {quantity: force, tire: tire_rfl}
  tire_rrl.force: {quantity: force, tire: tire_rrl}
