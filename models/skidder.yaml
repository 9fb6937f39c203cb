name: skidder
description: >
  Articulated forestry skidder without suspension, 5 DOF (the published
  forestry-skidder study):
  chassis, cab, axles and equipment as one rigid body m_s (x, y, z, roll,
  pitch) on four adaptive-footprint radial-spring tyres (kind footprint)
  with lateral force relaxation, driven straight at constant speed over
  two-track forestry terrain (2.5 m track). Published: m_s, the geometry
  (WB1, WB2, T, H, seat position), tyre radius, static deflection, tyre
  damping, cornering stiffness and relaxation length. The tyres' radial
  stiffness K follows from each tyre's static load at the design mass m_tyre
  (the lever rule over WB1/WB2) and the published 0.20 m static deflection,
  so --set m_s=... changes the load, not the tyres. REPRESENTATIVE (not
  published): the roll and pitch inertias (the suspended model's; the
  paper states none), and a longitudinal slip force (slip stiffness c_slip,
  relaxation length sigma_x) that holds the wheels to the travel speed: the
  paper drives at constant speed but does not say what holds the fore-aft
  motion; without it the chassis would roll freely down every slope.
  Geometry: x forward, y left, z up; the ground under the tyres at z = 0,
  the CG at H above it (the height of the horizontal tyre forces below the
  CG), wheel centres R_w above the ground in the unloaded design position.
  Seat channels: seat.ax, seat.ay, seat.az (m/s², at the operator seat h'
  above and l_x behind the CG) and seat.aroll, seat.apitch (rad/s², the
  body's angular accelerations).
parameters:
  m_s: 9662              # kg, rigid vehicle mass (published)
  m_tyre: 9662           # kg, the mass the tyres' stiffness is set for (published static state)
  I_roll: 10495          # kg·m² (representative: the suspended model's)
  I_pitch: 16353         # kg·m² (representative: the suspended model's)
  WB1: 1.23              # m, front axle ahead of the CG
  WB2: 1.90              # m, rear axle behind the CG
  T: 1.25                # m, half track
  H: 0.60                # m, height of the horizontal tyre forces below the CG
  h_seat: 0.43           # m, seat above the CG
  l_seat: 0.29           # m, seat behind the CG
  R_w: 0.80              # m, undeformed tyre radius
  delta_st: 0.20         # m, static tyre deflection
  C_tyre: 2000           # N·s/m, tyre damping
  C_alpha: 102000        # N/rad, cornering stiffness
  sigma: 0.40            # m, lateral relaxation length
  c_slip: 102000         # N per unit slip, longitudinal (representative: as C_alpha)
  sigma_x: 0.40          # m (representative)
  g: 9.81
  # Static loads per tyre by the lever rule, and K from W = 2·K·R·(sin α − α·cos α).
  alpha_st: acos((R_w - delta_st) / R_w)
  W_front: m_tyre * g * WB2 / (WB1 + WB2) / 2
  W_rear: m_tyre * g * WB1 / (WB1 + WB2) / 2
  K_front: W_front / (2 * R_w * (sin(alpha_st) - alpha_st * cos(alpha_st)))
  K_rear: W_rear / (2 * R_w * (sin(alpha_st) - alpha_st * cos(alpha_st)))
bodies:
  chassis:
    mass: m_s
    inertia: {roll: I_roll, pitch: I_pitch}
    position: [0, 0, H]
    dofs: [x, y, z, roll, pitch]
points:
  cg:       {body: chassis, position: [0, 0, H]}
  seat:     {body: chassis, position: [-l_seat, 0, H + h_seat]}
  wheel_fl: {body: chassis, position: [WB1, T, R_w]}
  wheel_fr: {body: chassis, position: [WB1, -T, R_w]}
  wheel_rl: {body: chassis, position: [-WB2, T, R_w]}
  wheel_rr: {body: chassis, position: [-WB2, -T, R_w]}
tires:
  tire_fl: {kind: footprint, point: wheel_fl, track: left, radius: R_w, stiffness: K_front, damping: C_tyre,
            lateral: {stiffness: C_alpha, relaxation_length: sigma},
            longitudinal: {stiffness: c_slip, relaxation_length: sigma_x}}
  tire_fr: {kind: footprint, point: wheel_fr, track: right, radius: R_w, stiffness: K_front, damping: C_tyre,
            lateral: {stiffness: C_alpha, relaxation_length: sigma},
            longitudinal: {stiffness: c_slip, relaxation_length: sigma_x}}
  tire_rl: {kind: footprint, point: wheel_rl, track: left, radius: R_w, stiffness: K_rear, damping: C_tyre,
            lateral: {stiffness: C_alpha, relaxation_length: sigma},
            longitudinal: {stiffness: c_slip, relaxation_length: sigma_x}}
  tire_rr: {kind: footprint, point: wheel_rr, track: right, radius: R_w, stiffness: K_rear, damping: C_tyre,
            lateral: {stiffness: C_alpha, relaxation_length: sigma},
            longitudinal: {stiffness: c_slip, relaxation_length: sigma_x}}
channels:
  seat.ax:     {quantity: acceleration, point: seat, axis: x}
  seat.ay:     {quantity: acceleration, point: seat, axis: y}
  seat.az:     {quantity: acceleration, point: seat, axis: z}
  seat.aroll:  {quantity: acceleration, body: chassis, dof: roll}
  seat.apitch: {quantity: acceleration, body: chassis, dof: pitch}
  cg.az:       {quantity: acceleration, point: cg, axis: z}
  tire_fl.force: {quantity: force, tire: tire_fl}
  tire_rl.force: {quantity: force, tire: tire_rl}
