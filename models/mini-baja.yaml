name: mini-baja
description: >
  Mini Baja off-road car, full vehicle, 7 DOF (the published Mini Baja
  study): a sprung mass
  (vertical, pitch, roll) on four independent corners (wheel vertical each),
  linear wheel-rate springs and dampers, point-contact tyres without damping
  on the left and right tracks. Measured: total mass 254 kg with driver,
  sprung 180 kg, 43 % of the weight on the front axle, wheelbase 1.525 m split
  0.872 m (front axle to CG) and 0.653 m (CG to rear axle), CG height 0.518 m,
  tyres 69 kN/m front and 117 kN/m rear. The published facts give the split
  the other way round (0.653 m behind the front axle), but then only 43 % of
  the weight could sit on the REAR axle; the split is taken as the one the
  43 % front share implies. The 0.872/0.653 split and the 0.518 m height locate the
  whole-vehicle CG; the sprung CG is placed so the whole vehicle balances
  there. REPRESENTATIVE (estimates, not data): track 1.3 m, unsprung 18.5 kg
  per corner, wheel centre height 0.29 m, springs for 2.0 Hz front and 2.3 Hz
  rear ride frequencies and dampers for a damping ratio of 0.3 (computed
  below from the corner loads), pitch inertia 60 kg·m², roll 25 kg·m².
  Channels at the whole-vehicle CG point and the left wheels; cg.ax is the
  fore-aft acceleration of that point from pitch alone (no longitudinal DOF,
  and no gravity-tilt term g·pitch that a body-fixed accelerometer would add).
parameters:
  # Masses.
  m_sprung: 180          # kg, with driver (measured)
  m_wheel: 18.5          # kg, unsprung per corner (representative)
  m_total: m_sprung + 4 * m_wheel   # kg, 254 (measured total)
  I_pitch: 60            # kg·m², sprung (representative)
  I_roll: 25             # kg·m², sprung (representative)
  # Geometry (m). Origin on the ground below the whole-vehicle CG.
  a: 0.872               # front axle to CG
  b: 0.653               # CG to rear axle
  wheelbase: a + b       # 1.525
  front_share: b / wheelbase        # static weight on the front axle, 0.428
  h_cg: 0.518            # whole-vehicle CG height (measured)
  track: 1.3             # representative
  r_wheel: 0.29          # wheel centre height (representative, 23-inch tyre)
  x_front: a
  x_rear: -b
  y_left: track / 2
  y_right: -track / 2
  # Sprung CG from the balance m_total·x_cg = m_sprung·x_s + Σ m_wheel·x_wheel
  # with x_cg = 0 and h_cg (the wheels sit on the axles, symmetric left/right).
  x_sprung: -2 * m_wheel * (x_front + x_rear) / m_sprung
  h_sprung: (m_total * h_cg - 4 * m_wheel * r_wheel) / m_sprung
  # Tyres (measured, no tyre damping).
  kt_front: 69000        # N/m
  kt_rear: 117000        # N/m
  # Ride targets (representative): per corner, the static sprung load m_c on
  # the suspension spring k_s in series with the tyre k_t has the ride rate
  # k_r = k_s·k_t/(k_s + k_t) and ride frequency f = sqrt(k_r/m_c)/(2π), so
  # k_r = m_c·(2π·f)² and k_s = k_r·k_t/(k_t − k_r). Damping ratio as
  # Gillespie defines it for the suspension: c = 2·ζ·sqrt(k_s·m_c).
  f_front: 2.0           # Hz
  f_rear: 2.3            # Hz
  zeta: 0.3
  m_corner_front: (front_share * m_total - 2 * m_wheel) / 2        # kg, sprung load per front corner
  m_corner_rear: ((1 - front_share) * m_total - 2 * m_wheel) / 2   # kg, per rear corner
  kr_front: m_corner_front * (2 * _pi * f_front)^2                 # N/m, ride rate
  kr_rear: m_corner_rear * (2 * _pi * f_rear)^2
  ks_front: kr_front * kt_front / (kt_front - kr_front)            # N/m, wheel rate
  ks_rear: kr_rear * kt_rear / (kt_rear - kr_rear)
  cs_front: 2 * zeta * sqrt(ks_front * m_corner_front)             # N·s/m
  cs_rear: 2 * zeta * sqrt(ks_rear * m_corner_rear)
bodies:
  body:
    mass: m_sprung
    inertia: {roll: I_roll, pitch: I_pitch}
    position: [x_sprung, 0, h_sprung]
    dofs: [z, pitch, roll]
  wheel_fl: {mass: m_wheel, position: [x_front, y_left, r_wheel], dofs: [z]}
  wheel_fr: {mass: m_wheel, position: [x_front, y_right, r_wheel], dofs: [z]}
  wheel_rl: {mass: m_wheel, position: [x_rear, y_left, r_wheel], dofs: [z]}
  wheel_rr: {mass: m_wheel, position: [x_rear, y_right, r_wheel], dofs: [z]}
points:
  cg:        {body: body, position: [0, 0, h_cg]}   # whole-vehicle CG, on the sprung body
  # The engine (a single cylinder, 3 600 rpm governed: a 60 Hz shake; apply
  # it with simulate --force engine:z=AMPLITUDE@60), ahead of the rear axle
  # behind the driver, on the sprung body (representative place).
  engine:    {body: body, position: [x_rear + 0.3, 0, 0.45]}
  mount_fl:  {body: body, position: [x_front, y_left, h_sprung]}
  mount_fr:  {body: body, position: [x_front, y_right, h_sprung]}
  mount_rl:  {body: body, position: [x_rear, y_left, h_sprung]}
  mount_rr:  {body: body, position: [x_rear, y_right, h_sprung]}
  hub_fl:    {body: wheel_fl, offset: [0, 0, 0]}
  hub_fr:    {body: wheel_fr, offset: [0, 0, 0]}
  hub_rl:    {body: wheel_rl, offset: [0, 0, 0]}
  hub_rr:    {body: wheel_rr, offset: [0, 0, 0]}
elements:
  susp_fl: {type: spring_damper, from: mount_fl, to: hub_fl, axis: z, stiffness: ks_front, damping: cs_front}
  susp_fr: {type: spring_damper, from: mount_fr, to: hub_fr, axis: z, stiffness: ks_front, damping: cs_front}
  susp_rl: {type: spring_damper, from: mount_rl, to: hub_rl, axis: z, stiffness: ks_rear, damping: cs_rear}
  susp_rr: {type: spring_damper, from: mount_rr, to: hub_rr, axis: z, stiffness: ks_rear, damping: cs_rear}
tires:
  tire_fl: {point: hub_fl, track: left, stiffness: kt_front}
  tire_fr: {point: hub_fr, track: right, stiffness: kt_front}
  tire_rl: {point: hub_rl, track: left, stiffness: kt_rear}
  tire_rr: {point: hub_rr, track: right, stiffness: kt_rear}
channels:
  cg.az:          {quantity: acceleration, point: cg, axis: z}
  cg.ax:          {quantity: acceleration, point: cg, axis: x}
  front_wheel.az: {quantity: acceleration, point: hub_fl, axis: z}
  rear_wheel.az:  {quantity: acceleration, point: hub_rl, axis: z}
