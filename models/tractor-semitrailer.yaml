name: tractor-semitrailer
description: >
  Class 8 tractor-semitrailer, 43 t, 22 wheels (the published
  tractor-semitrailer study): steer axle,
  tandem drive axles and a tri-axle box semitrailer, each axle a body in
  bounce and roll on its suspension; the tractor frame (bounce, roll,
  pitch) carrying the cab on four mounts, the engine on its mounts, the
  driver seat (the measured 5 716.7 N/m, 78 % of the 79 kg driver on the
  cushion) and the passenger seat; the semitrailer (bounce, roll, pitch)
  on the fifth wheel, a joint without stiffness, and its axles. Every tyre
  is a rigid ring (the study's representative truck set: belt
  45 kg, sidewalls 5.7 MN/m vertical, 0.93 MN/m longitudinal,
  2.4e5 N·m/rad, 6 % damping, residual 1.0 MN/m, slip stiffness 190 kN,
  r_e 0.49 m) on the tandem-cam effective road (cams 0.51 m, order 1.8,
  spacing 0.286 m), and reads the road surface at its own lateral position
  (track: surface; duals 0.34 m apart). Published: the axle-group loads
  (steer 5 250, drive 15 720, trailer 22 080 kg), the 32 mm lateral CG offset
  to the right, the tractor wheelbase 5.33 m, the seat stiffness and the
  occupants. The axles are templates (an axle with single tyres, one with
  duals) placed by instances, so each is written once. REPRESENTATIVE (not published): the road load (CdA 6.5 m²,
  ρ 1.2 kg/m³, rolling resistance 0.0078/0.0082/0.0072 steer/drive/trailer,
  300 N driveline drag in neutral, 2 000 kg of rotating parts: typical
  values for such a truck), every other mass, inertia,
  position, suspension and mount value; the kingpin load (11 500 kg) that
  splits the trailer between the fifth wheel and its axles. The frame's and
  the trailer's masses and CG positions are derived in the parameters so
  that the static loads are the published ones. No fore-aft DOFs: the fifth
  wheel ties the bounce at the coupling (type custom, z), which is what a
  spherical joint does in a model without fore-aft and lateral DOFs.
  Axis: x forward from the steer axle, y left, z up from the ground.
parameters:
  # Published axle-group loads (kg, scale at the start of the day).
  W_steer: 5250
  W_drive: 15720
  W_trailer: 22080
  # Geometry (m): steer axle at x = 0; the tractor wheelbase 5.33 m to the
  # tandem's centre (published); tandem and tri-axle spacing, fifth wheel and
  # trailer axles representative (a 16 m box).
  wheelbase: 5.33
  tandem_spacing: 1.32
  x1: 0
  x2: -wheelbase + tandem_spacing / 2
  x3: -wheelbase - tandem_spacing / 2
  x_fifth_wheel: -wheelbase + 0.30
  x_trailer_group: x_fifth_wheel - 12.2
  x4: x_trailer_group + 1.31
  x5: x_trailer_group
  x6: x_trailer_group - 1.31
  y_steer: 1.025          # m, steer tyres' half track
  y_dual: 0.925           # m, a dual set's centre
  dual_spacing: 0.34      # m, between the tyres of a dual
  y_spring: 0.50          # m, suspension springs' half spacing
  y_cg: -0.032            # m, the published lateral CG offset of the whole vehicle (right)
  # Unsprung masses (kg, axle, brakes, rims and tyres' belts; representative).
  m_u_steer: 700
  m_u_drive: 1100
  m_u_trailer: 800
  m_belt: 45              # kg, a tyre's belt (ring), the study's truck set
  I_belt: 10.8            # kg·m², thin ring at 0.49 m
  # Cab, engine, occupants (published occupants; the rest representative).
  m_cab_structure: 1000
  m_driver: 79
  m_passenger: 85
  m_passenger2: 70        # in the sleeper, carried by the cab
  cushion_share: 0.78     # of an occupant's mass on the seat cushion (published for the driver)
  m_seat_top: 10          # kg, the suspended seat top (representative)
  m_engine: 1300
  x_cab: -1.2
  x_seat: -1.3
  x_engine: -0.3
  # Kingpin load (kg, representative): how much of the trailer the fifth wheel carries.
  m_kingpin: 11500
  # Derived: sprung loads on each group, the trailer's and the frame's mass and CG.
  S_steer: W_steer - m_u_steer
  S_drive: W_drive - 2 * m_u_drive
  S_trailer: W_trailer - 3 * m_u_trailer
  m_trailer: S_trailer + m_kingpin
  x_trailer: (S_trailer * x_trailer_group + m_kingpin * x_fifth_wheel) / m_trailer
  m_cab: m_cab_structure + (1 - cushion_share) * (m_driver + m_passenger) + m_passenger2
  m_seat_driver: m_seat_top + cushion_share * m_driver
  m_seat_passenger: m_seat_top + cushion_share * m_passenger
  m_tractor_sprung: S_steer + S_drive - m_kingpin
  x_tractor_sprung: (S_drive * (x2 + x3) / 2 + S_steer * x1 - m_kingpin * x_fifth_wheel) / m_tractor_sprung
  m_frame: m_tractor_sprung - m_cab - m_engine - m_seat_driver - m_seat_passenger
  # the sprung bodies' lateral offset that puts the whole vehicle's CG at y_cg
  y_sprung: y_cg * (W_steer + W_drive + W_trailer) / (m_frame + m_trailer + m_cab + m_engine)
  x_frame: (m_tractor_sprung * x_tractor_sprung - m_cab * x_cab - m_engine * x_engine - (m_seat_driver + m_seat_passenger) * x_seat) / m_frame
  # Suspensions (per spring, representative): the same static deflection on
  # the tractor's axles keeps the frame level, so the tandem shares equally.
  g: 9.81
  delta_susp: 0.09
  k_steer: S_steer * g / 2 / delta_susp
  k_drive: S_drive * g / 4 / delta_susp
  k_trailer: S_trailer * g / 6 / delta_susp
  zeta_susp: 0.25
  c_steer: 2 * zeta_susp * sqrt(k_steer * S_steer / 2)
  c_drive: 2 * zeta_susp * sqrt(k_drive * S_drive / 4)
  c_trailer: 2 * zeta_susp * sqrt(k_trailer * S_trailer / 6)
  # Seats: the measured driver-seat stiffness, damping representative.
  k_seat: 5716.7
  c_seat: 2 * 0.3 * sqrt(k_seat * m_seat_driver)
  # Cab and engine mounts (per mount, representative).
  k_cab_front: 400000
  c_cab_front: 4000
  k_cab_rear: 60000
  c_cab_rear: 5000
  k_engine: 1500000
  c_engine: 3000
  # Road load (representative): drag, rolling resistance per
  # tyre kind, driveline drag in neutral, rotating parts (rims, hubs, drums,
  # the belts' spin, the driveline turning in neutral) as an equivalent mass.
  CdA: 6.5                # m²
  rho_air: 1.2            # kg/m³
  crr: 0.0077             # the fleet's mean; per axle group below, in proportion to it
  crr_steer: crr * 0.0078 / 0.0077   # 0.0078 (so that fitting crr scales every group)
  crr_drive: crr * 0.0082 / 0.0077   # 0.0082
  crr_trailer: crr * 0.0072 / 0.0077 # 0.0072
  driveline_drag: 300     # N
  rotating_mass: 2000     # kg, Σ J/r²
  # Tyres: the study's rigid-ring truck set (representative).
  k_residual: 1.0e6       # N/m, residual (contact) stiffness
  c_residual: 500         # N·s/m
  k_sidewall_z: 5.7e6     # N/m
  k_sidewall_x: 0.93e6    # N/m
  k_sidewall_rot: 2.4e5   # N·m/rad
  zeta_sidewall: 0.06
  r_effective: 0.49       # m
  c_slip: 190000          # N per unit slip
  sigma_x: 0.5            # m, longitudinal relaxation length (representative)
  cam_size: 0.51          # m, a_e = b_e: the unloaded tyre
  cam_order: 1.8
  cam_spacing: 0.286      # m, 1.1 × the 0.26 m contact length
bodies:
  frame:
    mass: m_frame
    inertia: {roll: 1200, pitch: 0.8 * m_frame * 2.0^2}
    position: [x_frame, y_sprung, 1.0]
    dofs: [z, roll, pitch]
  cab:
    mass: m_cab
    inertia: {roll: 900, pitch: 1300}
    position: [x_cab, y_sprung, 2.2]
    dofs: [z, roll, pitch]
  seat_driver: {mass: m_seat_driver, position: [x_seat, 0.55, 1.9], dofs: [z]}
  seat_passenger: {mass: m_seat_passenger, position: [x_seat, -0.55, 1.9], dofs: [z]}
  engine:
    mass: m_engine
    inertia: {roll: 150, pitch: 450}
    position: [x_engine, y_sprung, 1.0]
    dofs: [z, roll, pitch]
  trailer:
    mass: m_trailer
    inertia: {roll: m_trailer * 1.0^2, pitch: m_trailer * 4.5^2}
    position: [x_trailer, y_sprung, 2.0]
    dofs: [z, roll, pitch]
points:
  seat:          {body: seat_driver, position: [x_seat, 0.55, 1.9]}
  floor:         {body: cab, position: [x_seat, 0.55, 1.4]}
  seat_mount:    {body: cab, position: [x_seat, 0.55, 1.4]}
  pseat:         {body: seat_passenger, position: [x_seat, -0.55, 1.9]}
  pseat_mount:   {body: cab, position: [x_seat, -0.55, 1.4]}
  cab_fl:        {body: cab, position: [-0.3, 0.5, 1.3]}
  frame_cab_fl:  {body: frame, position: [-0.3, 0.5, 1.3]}
  cab_fr:        {body: cab, position: [-0.3, -0.5, 1.3]}
  frame_cab_fr:  {body: frame, position: [-0.3, -0.5, 1.3]}
  cab_rl:        {body: cab, position: [-2.2, 0.5, 1.3]}
  frame_cab_rl:  {body: frame, position: [-2.2, 0.5, 1.3]}
  cab_rr:        {body: cab, position: [-2.2, -0.5, 1.3]}
  frame_cab_rr:  {body: frame, position: [-2.2, -0.5, 1.3]}
  eng_f:         {body: engine, position: [0.3, 0, 0.9]}
  frame_eng_f:   {body: frame, position: [0.3, 0, 0.9]}
  eng_rl:        {body: engine, position: [-0.8, 0.4, 0.9]}
  frame_eng_rl:  {body: frame, position: [-0.8, 0.4, 0.9]}
  eng_rr:        {body: engine, position: [-0.8, -0.4, 0.9]}
  frame_eng_rr:  {body: frame, position: [-0.8, -0.4, 0.9]}
  fifth_wheel:   {body: frame, position: [x_fifth_wheel, 0, 1.2]}
  frame_front:   {body: frame, position: [x1, 0, 1.0]}
  frame_rear:    {body: frame, position: [x3, 0, 1.0]}
  frame_front_sensor: {body: frame, position: [x1, 0, 1.1]}
  frame_rear_sensor:  {body: frame, position: [x3, 0, 1.1]}
  steer_axle_sensor:  {body: a1, position: [x1, 0, 0.6]}
joints:
  # The fifth wheel: the trailer's kingpin follows the frame's point in z
  # (pitch and roll free; no stiffness).
  fifth_wheel: {type: custom, constrain: [z], bodies: [trailer, frame], at: fifth_wheel}
elements:
  seat_driver:    {type: spring_damper, from: seat, to: seat_mount, axis: z, stiffness: k_seat, damping: c_seat}
  seat_passenger: {type: spring_damper, from: pseat, to: pseat_mount, axis: z, stiffness: k_seat, damping: c_seat}
  mount_cab_fl: {type: spring_damper, from: cab_fl, to: frame_cab_fl, axis: z, stiffness: k_cab_front, damping: c_cab_front}
  mount_cab_fr: {type: spring_damper, from: cab_fr, to: frame_cab_fr, axis: z, stiffness: k_cab_front, damping: c_cab_front}
  mount_cab_rl: {type: spring_damper, from: cab_rl, to: frame_cab_rl, axis: z, stiffness: k_cab_rear, damping: c_cab_rear}
  mount_cab_rr: {type: spring_damper, from: cab_rr, to: frame_cab_rr, axis: z, stiffness: k_cab_rear, damping: c_cab_rear}
  mount_eng_f: {type: spring_damper, from: eng_f, to: frame_eng_f, axis: z, stiffness: k_engine, damping: c_engine}
  mount_eng_rl: {type: spring_damper, from: eng_rl, to: frame_eng_rl, axis: z, stiffness: k_engine, damping: c_engine}
  mount_eng_rr: {type: spring_damper, from: eng_rr, to: frame_eng_rr, axis: z, stiffness: k_engine, damping: c_engine}
templates:
  # An axle (bounce, roll) on two suspension springs to its carrier, with a
  # rigid-ring tyre each side (names a<n>l, a<n>r).
  single_axle:
    arguments: {x: null, carrier: null, mass: null, half_track: null, k: null, c: null, crr: null, z_carrier: 1.0}
    bodies:
      $name: {mass: $mass - 2 * m_belt, inertia: {roll: 0.5 * ($mass - 2 * m_belt)}, position: [$x, 0, 0.5], dofs: [z, roll]}
    points:
      ${name}_centre: {body: $name, position: [$x, 0, 0.5]}
      ${name}_top_l: {body: $carrier, position: [$x, y_spring, $z_carrier]}
      ${name}_seat_l: {body: $name, position: [$x, y_spring, 0.5]}
      ${name}_top_r: {body: $carrier, position: [$x, -y_spring, $z_carrier]}
      ${name}_seat_r: {body: $name, position: [$x, -y_spring, 0.5]}
      ${name}_wheel_l: {body: $name, position: [$x, $half_track, 0.5]}
      ${name}_wheel_r: {body: $name, position: [$x, -$half_track, 0.5]}
    elements:
      ${name}_spring_l: {type: spring_damper, from: "${name}_top_l", to: "${name}_seat_l", axis: z, stiffness: $k, damping: $c}
      ${name}_spring_r: {type: spring_damper, from: "${name}_top_r", to: "${name}_seat_r", axis: z, stiffness: $k, damping: $c}
    tires:
      ${name}l:
        {kind: rigid_ring, point: "${name}_wheel_l", track: surface, stiffness: k_residual, damping: c_residual, rolling_resistance: $crr,
         cams: {half_length: cam_size, height: cam_size, exponent: cam_order, spacing: cam_spacing},
         ring: {mass: m_belt, inertia: I_belt, sidewall_vertical: k_sidewall_z, sidewall_longitudinal: k_sidewall_x, sidewall_rotational: k_sidewall_rot, damping_ratio: zeta_sidewall, effective_radius: r_effective},
         longitudinal: {stiffness: c_slip, relaxation_length: sigma_x}}
      ${name}r:
        {kind: rigid_ring, point: "${name}_wheel_r", track: surface, stiffness: k_residual, damping: c_residual, rolling_resistance: $crr,
         cams: {half_length: cam_size, height: cam_size, exponent: cam_order, spacing: cam_spacing},
         ring: {mass: m_belt, inertia: I_belt, sidewall_vertical: k_sidewall_z, sidewall_longitudinal: k_sidewall_x, sidewall_rotational: k_sidewall_rot, damping_ratio: zeta_sidewall, effective_radius: r_effective},
         longitudinal: {stiffness: c_slip, relaxation_length: sigma_x}}
  # The same with dual tyres each side, 0.34 m apart about ±half_track
  # (names a<n>lo, a<n>li, a<n>ri, a<n>ro).
  dual_axle:
    arguments: {x: null, carrier: null, mass: null, half_track: null, k: null, c: null, crr: null, z_carrier: 1.0}
    bodies:
      $name: {mass: $mass - 4 * m_belt, inertia: {roll: 0.5 * ($mass - 4 * m_belt)}, position: [$x, 0, 0.5], dofs: [z, roll]}
    points:
      ${name}_centre: {body: $name, position: [$x, 0, 0.5]}
      ${name}_top_l: {body: $carrier, position: [$x, y_spring, $z_carrier]}
      ${name}_seat_l: {body: $name, position: [$x, y_spring, 0.5]}
      ${name}_top_r: {body: $carrier, position: [$x, -y_spring, $z_carrier]}
      ${name}_seat_r: {body: $name, position: [$x, -y_spring, 0.5]}
      ${name}_wheel_lo: {body: $name, position: [$x, $half_track + dual_spacing / 2, 0.5]}
      ${name}_wheel_li: {body: $name, position: [$x, $half_track - dual_spacing / 2, 0.5]}
      ${name}_wheel_ri: {body: $name, position: [$x, -($half_track - dual_spacing / 2), 0.5]}
      ${name}_wheel_ro: {body: $name, position: [$x, -($half_track + dual_spacing / 2), 0.5]}
    elements:
      ${name}_spring_l: {type: spring_damper, from: "${name}_top_l", to: "${name}_seat_l", axis: z, stiffness: $k, damping: $c}
      ${name}_spring_r: {type: spring_damper, from: "${name}_top_r", to: "${name}_seat_r", axis: z, stiffness: $k, damping: $c}
    tires:
      ${name}lo:
        {kind: rigid_ring, point: "${name}_wheel_lo", track: surface, stiffness: k_residual, damping: c_residual, rolling_resistance: $crr,
         cams: {half_length: cam_size, height: cam_size, exponent: cam_order, spacing: cam_spacing},
         ring: {mass: m_belt, inertia: I_belt, sidewall_vertical: k_sidewall_z, sidewall_longitudinal: k_sidewall_x, sidewall_rotational: k_sidewall_rot, damping_ratio: zeta_sidewall, effective_radius: r_effective},
         longitudinal: {stiffness: c_slip, relaxation_length: sigma_x}}
      ${name}li:
        {kind: rigid_ring, point: "${name}_wheel_li", track: surface, stiffness: k_residual, damping: c_residual, rolling_resistance: $crr,
         cams: {half_length: cam_size, height: cam_size, exponent: cam_order, spacing: cam_spacing},
         ring: {mass: m_belt, inertia: I_belt, sidewall_vertical: k_sidewall_z, sidewall_longitudinal: k_sidewall_x, sidewall_rotational: k_sidewall_rot, damping_ratio: zeta_sidewall, effective_radius: r_effective},
         longitudinal: {stiffness: c_slip, relaxation_length: sigma_x}}
      ${name}ri:
        {kind: rigid_ring, point: "${name}_wheel_ri", track: surface, stiffness: k_residual, damping: c_residual, rolling_resistance: $crr,
         cams: {half_length: cam_size, height: cam_size, exponent: cam_order, spacing: cam_spacing},
         ring: {mass: m_belt, inertia: I_belt, sidewall_vertical: k_sidewall_z, sidewall_longitudinal: k_sidewall_x, sidewall_rotational: k_sidewall_rot, damping_ratio: zeta_sidewall, effective_radius: r_effective},
         longitudinal: {stiffness: c_slip, relaxation_length: sigma_x}}
      ${name}ro:
        {kind: rigid_ring, point: "${name}_wheel_ro", track: surface, stiffness: k_residual, damping: c_residual, rolling_resistance: $crr,
         cams: {half_length: cam_size, height: cam_size, exponent: cam_order, spacing: cam_spacing},
         ring: {mass: m_belt, inertia: I_belt, sidewall_vertical: k_sidewall_z, sidewall_longitudinal: k_sidewall_x, sidewall_rotational: k_sidewall_rot, damping_ratio: zeta_sidewall, effective_radius: r_effective},
         longitudinal: {stiffness: c_slip, relaxation_length: sigma_x}}
instances:
  a1: {template: single_axle, x: x1, carrier: frame, mass: m_u_steer, half_track: y_steer, k: k_steer, c: c_steer, crr: crr_steer}
  a2: {template: dual_axle, x: x2, carrier: frame, mass: m_u_drive, half_track: y_dual, k: k_drive, c: c_drive, crr: crr_drive}
  a3: {template: dual_axle, x: x3, carrier: frame, mass: m_u_drive, half_track: y_dual, k: k_drive, c: c_drive, crr: crr_drive}
  a4: {template: dual_axle, x: x4, carrier: trailer, mass: m_u_trailer, half_track: y_dual, k: k_trailer, c: c_trailer, crr: crr_trailer}
  a5: {template: dual_axle, x: x5, carrier: trailer, mass: m_u_trailer, half_track: y_dual, k: k_trailer, c: c_trailer, crr: crr_trailer}
  a6: {template: dual_axle, x: x6, carrier: trailer, mass: m_u_trailer, half_track: y_dual, k: k_trailer, c: c_trailer, crr: crr_trailer}
road_load: {CdA: CdA, rho_air: rho_air, crr: crr, driveline_drag: driveline_drag, rotating_mass: rotating_mass}
channels:
  seat.az:        {quantity: acceleration, point: seat, axis: z}
  floor.az:       {quantity: acceleration, point: floor, axis: z}
  front_axle.az:  {quantity: acceleration, point: a1_centre, axis: z}
  rear_axle.az:   {quantity: acceleration, point: a3_centre, axis: z}
  frame_front.az: {quantity: acceleration, point: frame_front, axis: z}
  frame_rear.az:  {quantity: acceleration, point: frame_rear, axis: z}
  # The study's triaxial accelerometers (front and rear of the frame, the
  # steer axle), on the rails' top flange and the axle's spring seat, 0.1 m
  # above the bodies' reference height (REPRESENTATIVE positions): x and y
  # are what the bodies' pitch and roll give there (the frame and axles
  # have no fore-aft or lateral DOF), without the forward motion's own
  # deceleration.
  frame_front.ax: {quantity: acceleration, point: frame_front_sensor, axis: x}
  frame_front.ay: {quantity: acceleration, point: frame_front_sensor, axis: y}
  frame_rear.ax:  {quantity: acceleration, point: frame_rear_sensor, axis: x}
  frame_rear.ay:  {quantity: acceleration, point: frame_rear_sensor, axis: y}
  front_axle.ay:  {quantity: acceleration, point: steer_axle_sensor, axis: y}
  cab.aroll:      {quantity: acceleration, body: cab, dof: roll}
  cab.apitch:     {quantity: acceleration, body: cab, dof: pitch}
  trailer.az:     {quantity: acceleration, body: trailer, dof: z}
  seat.travel:    {quantity: deflection, element: seat_driver}
  a1l.force: {quantity: force, tire: a1l}
  a1r.force: {quantity: force, tire: a1r}
  a2lo.force: {quantity: force, tire: a2lo}
  a2li.force: {quantity: force, tire: a2li}
  a2ri.force: {quantity: force, tire: a2ri}
  a2ro.force: {quantity: force, tire: a2ro}
  a3lo.force: {quantity: force, tire: a3lo}
  a3li.force: {quantity: force, tire: a3li}
  a3ri.force: {quantity: force, tire: a3ri}
  a3ro.force: {quantity: force, tire: a3ro}
  a4lo.force: {quantity: force, tire: a4lo}
  a4li.force: {quantity: force, tire: a4li}
  a4ri.force: {quantity: force, tire: a4ri}
  a4ro.force: {quantity: force, tire: a4ro}
  a5lo.force: {quantity: force, tire: a5lo}
  a5li.force: {quantity: force, tire: a5li}
  a5ri.force: {quantity: force, tire: a5ri}
  a5ro.force: {quantity: force, tire: a5ro}
  a6lo.force: {quantity: force, tire: a6lo}
  a6li.force: {quantity: force, tire: a6li}
  a6ri.force: {quantity: force, tire: a6ri}
  a6ro.force: {quantity: force, tire: a6ro}
