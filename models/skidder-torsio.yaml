name: skidder-torsio
description: >
  Articulated forestry skidder with a torsio-elastic rear suspension, 14 DOF
  (the published forestry-skidder study): a sprung mass m_sprung (chassis,
  cab, front axle and equipment: x, y, z, roll, pitch) on two front adaptive-footprint tyres; a
  rear axle m_ur (y, z, roll, and x and pitch tied to the chassis by a joint
  at its centre) on two rear footprint tyres; and two torsio-elastic
  suspension units, each a link of mass m_link (y, z, roll) whose rubber
  pivot on the chassis gives the published vertical and lateral stiffness
  k_z, k_y and damping c_z, c_y, and whose torsion about the vehicle's x
  axis gives k_t, c_t; the rear axle hangs at the end of each link's arm,
  L0 further out. All tyres have the published lateral force relaxation.
  Published: the masses and inertias of the sprung mass, rear axle and
  links, L0, h_l, the suspension stiffness and damping, the geometry and the
  tyre data of the skidder model. REPRESENTATIVE (not published): L1 (the
  links' lateral offset, 0.5 m; the paper does not state it), the links' roll
  inertia, the rear axle's pitch inertia, the bushing (k_end, c_end) between
  each arm's end and the axle (the paper's 14 DOF keep the links' motion
  independent of the axle's), and the longitudinal slip force holding the
  wheels to the travel speed (as in `skidder`). The topology of the links is
  our reading of the paper's description. The tyres' radial stiffness
  follows from their static loads at the design masses (m_sprung_tyre and
  the axle and links) with the 0.20 m static deflection, so --set
  m_sprung=... (the loaded case) changes the load, not the tyres.
parameters:
  m_sprung: 8616         # kg (published)
  m_sprung_tyre: 8616    # kg, the sprung mass the tyres' stiffness is set for
  I_roll: 10495          # kg·m² (published)
  I_pitch: 16353         # kg·m² (published)
  m_ur: 1500             # kg, rear axle (published)
  I_ur_roll: 3500        # kg·m² (published)
  I_ur_pitch: 300        # kg·m² (representative; the axle pitches with the chassis)
  m_link: 42.6           # kg, each suspension link (published)
  I_link: 1.0            # kg·m², each link about x (representative)
  L0: 0.16               # m, link (arm) length (published)
  L1: 0.5                # m, lateral offset of each link's pivot (representative)
  h_l: 0.21              # m, links above the rear axle centre (published)
  k_z: 185000            # N/m, per unit (published)
  k_y: 185000            # N/m
  k_t: 125000            # N·m/rad
  c_z: 4000              # N·s/m
  c_y: 4000              # N·s/m
  c_t: 3500              # N·m·s/rad
  k_end: 2000000         # N/m, arm end to axle, vertical and lateral (representative)
  c_end: 2000            # N·s/m (representative)
  WB1: 1.23              # m
  WB2: 1.90              # m
  T: 1.25                # m, half track
  H: 0.60                # m, height of the horizontal tyre forces below the CG
  h_seat: 0.43           # m
  l_seat: 0.29           # m
  R_w: 0.80              # m
  delta_st: 0.20         # m
  C_tyre: 2000           # N·s/m
  C_alpha: 102000        # N/rad
  sigma: 0.40            # m
  c_slip: 102000         # N per unit slip (representative)
  sigma_x: 0.40          # m (representative)
  g: 9.81
  alpha_st: acos((R_w - delta_st) / R_w)
  footprint_arm: 2 * R_w * (sin(alpha_st) - alpha_st * cos(alpha_st))   # m: W = K · this at δ_st
  W_front: m_sprung_tyre * g * WB2 / (WB1 + WB2) / 2
  W_rear: (m_sprung_tyre * g * WB1 / (WB1 + WB2) + (m_ur + 2 * m_link) * g) / 2
  K_front: W_front / footprint_arm
  K_rear: W_rear / footprint_arm
  z_link: R_w + h_l
  y_end: L1 + L0
bodies:
  sprung:
    mass: m_sprung
    inertia: {roll: I_roll, pitch: I_pitch}
    position: [0, 0, H]
    dofs: [x, y, z, roll, pitch]
  rear_axle:
    mass: m_ur
    inertia: {roll: I_ur_roll, pitch: I_ur_pitch}
    position: [-WB2, 0, R_w]
    dofs: [x, y, z, roll, pitch]
  link_l:
    mass: m_link
    inertia: {roll: I_link}
    position: [-WB2, L1, z_link]
    dofs: [y, z, roll]
  link_r:
    mass: m_link
    inertia: {roll: I_link}
    position: [-WB2, -L1, z_link]
    dofs: [y, z, roll]
points:
  cg:          {body: sprung, position: [0, 0, H]}
  seat:        {body: sprung, position: [-l_seat, 0, H + h_seat]}
  wheel_fl:    {body: sprung, position: [WB1, T, R_w]}
  wheel_fr:    {body: sprung, position: [WB1, -T, R_w]}
  wheel_rl:    {body: rear_axle, position: [-WB2, T, R_w]}
  wheel_rr:    {body: rear_axle, position: [-WB2, -T, R_w]}
  pivot_l:     {body: sprung, position: [-WB2, L1, z_link]}
  pivot_r:     {body: sprung, position: [-WB2, -L1, z_link]}
  link_l_pivot: {body: link_l, position: [-WB2, L1, z_link]}
  link_r_pivot: {body: link_r, position: [-WB2, -L1, z_link]}
  link_l_end:  {body: link_l, position: [-WB2, y_end, z_link]}
  link_r_end:  {body: link_r, position: [-WB2, -y_end, z_link]}
  axle_l_end:  {body: rear_axle, position: [-WB2, y_end, z_link]}
  axle_r_end:  {body: rear_axle, position: [-WB2, -y_end, z_link]}
joints:
  # The axle's fore-aft motion and pitch follow the chassis (trailing links
  # not modelled): its tyres' longitudinal forces reach the chassis.
  axle_guide: {type: custom, constrain: [x, pitch], bodies: [rear_axle, sprung], position: [-WB2, 0, R_w]}
elements:
  unit_l_z:   {type: spring_damper, from: pivot_l, to: link_l_pivot, axis: z, stiffness: k_z, damping: c_z}
  unit_l_y:   {type: spring_damper, from: pivot_l, to: link_l_pivot, axis: y, stiffness: k_y, damping: c_y}
  unit_l_t:   {type: rotational, from: sprung, to: link_l, axis: x, stiffness: k_t, damping: c_t}
  unit_r_z:   {type: spring_damper, from: pivot_r, to: link_r_pivot, axis: z, stiffness: k_z, damping: c_z}
  unit_r_y:   {type: spring_damper, from: pivot_r, to: link_r_pivot, axis: y, stiffness: k_y, damping: c_y}
  unit_r_t:   {type: rotational, from: sprung, to: link_r, axis: x, stiffness: k_t, damping: c_t}
  end_l_z:    {type: spring_damper, from: link_l_end, to: axle_l_end, axis: z, stiffness: k_end, damping: c_end}
  end_l_y:    {type: spring_damper, from: link_l_end, to: axle_l_end, axis: y, stiffness: k_end, damping: c_end}
  end_r_z:    {type: spring_damper, from: link_r_end, to: axle_r_end, axis: z, stiffness: k_end, damping: c_end}
  end_r_y:    {type: spring_damper, from: link_r_end, to: axle_r_end, axis: y, stiffness: k_end, damping: c_end}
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
  seat.aroll:  {quantity: acceleration, body: sprung, dof: roll}
  seat.apitch: {quantity: acceleration, body: sprung, dof: pitch}
  cg.az:       {quantity: acceleration, point: cg, axis: z}
  rear_axle.az: {quantity: acceleration, body: rear_axle, dof: z}
  unit_l.deflection: {quantity: deflection, element: unit_l_z}
  tire_fl.force: {quantity: force, tire: tire_fl}
  tire_rl.force: {quantity: force, tire: tire_rl}
