name: mini-baja-linkage
description: >
  The Mini Baja (mini-baja) with its corners built as linkages of bodies
  and joints: short-long double wishbones in front
  (lower and upper arm pinned to the frame, an upright on their ball joints,
  a coil-over on the lower arm) and trailing arms at the rear (an arm pinned
  to the frame ahead of the wheel, a coil-over on the arm). The measured
  values are mini-baja's (masses, wheelbase and CG, tyres); the geometry is
  REPRESENTATIVE, chosen so each corner's wheel rate equals mini-baja's (the
  coils are the wheel rates over the square of the geometry's motion ratio),
  with 18.5 kg of unsprung parts per corner as there. `model check` reports
  each wheel's rate, motion ratio, camber gain and roll centre from the
  geometry (small displacements about the design position). Point tyres and
  no lateral dynamics: camber and the roll centre do not enter the ride.
parameters:
  m_sprung: 180          # kg, with driver (measured)
  m_wheel: 18.5          # kg, unsprung per corner (representative), split over the linkage
  m_total: m_sprung + 4 * m_wheel
  I_pitch: 60            # kg·m², sprung (representative)
  I_roll: 25             # kg·m²
  a: 0.872               # m, front axle to CG
  b: 0.653               # m, CG to rear axle
  wheelbase: a + b
  front_share: b / wheelbase
  h_cg: 0.518            # m, whole-vehicle CG height (measured)
  track: 1.3             # m (representative)
  r_wheel: 0.29          # m, wheel centre height
  x_front: a
  x_rear: -b
  y_wheel: track / 2
  x_sprung: -2 * m_wheel * (x_front + x_rear) / m_sprung
  h_sprung: (m_total * h_cg - 4 * m_wheel * r_wheel) / m_sprung
  kt_front: 69000        # N/m (measured)
  kt_rear: 117000        # N/m (measured)
  # Wheel rates and dampers at the wheel: mini-baja's ride targets.
  f_front: 2.0           # Hz
  f_rear: 2.3            # Hz
  zeta: 0.3
  m_corner_front: (front_share * m_total - 2 * m_wheel) / 2
  m_corner_rear: ((1 - front_share) * m_total - 2 * m_wheel) / 2
  kr_front: m_corner_front * (2 * _pi * f_front)^2
  kr_rear: m_corner_rear * (2 * _pi * f_rear)^2
  ks_front: kr_front * kt_front / (kt_front - kr_front)   # N/m, wheel rate
  ks_rear: kr_rear * kt_rear / (kt_rear - kr_rear)
  cs_front: 2 * zeta * sqrt(ks_front * m_corner_front)    # N·s/m, at the wheel
  cs_rear: 2 * zeta * sqrt(ks_rear * m_corner_rear)
  # Front double wishbone, front view of the left corner (y outward from the
  # centreline, z up; the right corner mirrors it). The arms' lines meet at
  # the instant centre (y_ic, z_ic), inboard; the upright turns about it.
  yl_in: 0.15            # m, lower arm's inner pivot
  zl_in: 0.18
  yl_out: 0.58           # m, lower ball joint
  zl_out: 0.15
  yu_in: 0.22            # m, upper arm's inner pivot
  zu_in: 0.40
  yu_out: 0.56           # m, upper ball joint
  zu_out: 0.43
  coil_at: 0.75          # the coil's seat on the lower arm, as a share of the arm from its inner pivot
  coil_length: 0.35      # m, seat to top mount (vertical)
  sl: (zl_out - zl_in) / (yl_out - yl_in)
  su: (zu_out - zu_in) / (yu_out - yu_in)
  y_ic: (zu_in - zl_in + sl * yl_in - su * yu_in) / (sl - su)
  z_ic: zl_in + sl * (y_ic - yl_in)
  # The coil's travel per unit of wheel travel (see tests/model/test_suspension_kinematics.cpp).
  mr_front: coil_at * (yl_out - y_ic) / (y_wheel - y_ic)
  k_coil_front: ks_front / mr_front^2
  c_coil_front: cs_front / mr_front^2
  # Rear trailing arm, side view: pivot arm_length ahead of the wheel centre,
  # at its height; the coil seat coil_share of the way from pivot to wheel.
  arm_length: 0.45       # m
  coil_share: 0.8
  k_coil_rear: ks_rear / coil_share^2
  c_coil_rear: cs_rear / coil_share^2
bodies:
  body:
    mass: m_sprung
    inertia: {roll: I_roll, pitch: I_pitch}
    position: [x_sprung, 0, h_sprung]
    dofs: [z, pitch, roll]
points:
  cg: {body: body, position: [0, 0, h_cg]}
  engine: {body: body, position: [x_rear + 0.3, 0, 0.45]}   # as mini-baja's
templates:
  # A double wishbone at x on side s (+1 left, −1 right): names ${name}_*.
  double_wishbone:
    arguments: {x: null, s: null}
    bodies:
      ${name}_lower: {mass: 2.5, inertia: {roll: 0.04}, position: [$x, $s * (yl_in + yl_out) / 2, (zl_in + zl_out) / 2], dofs: [y, z, roll]}
      ${name}_upper: {mass: 1.5, inertia: {roll: 0.02}, position: [$x, $s * (yu_in + yu_out) / 2, (zu_in + zu_out) / 2], dofs: [y, z, roll]}
      ${name}_upright: {mass: m_wheel - 4, inertia: {roll: 0.4}, position: [$x, $s * y_wheel, r_wheel], dofs: [y, z, roll]}
    points:
      ${name}_lower_in: {body: "${name}_lower", position: [$x, $s * yl_in, zl_in]}
      ${name}_lower_out: {body: "${name}_lower", position: [$x, $s * yl_out, zl_out]}
      ${name}_upper_in: {body: "${name}_upper", position: [$x, $s * yu_in, zu_in]}
      ${name}_upper_out: {body: "${name}_upper", position: [$x, $s * yu_out, zu_out]}
      ${name}_seat: {body: "${name}_lower", position: [$x, $s * (yl_in + coil_at * (yl_out - yl_in)), zl_in + coil_at * (zl_out - zl_in)]}
      ${name}_top: {body: body, position: [$x, $s * (yl_in + coil_at * (yl_out - yl_in)), zl_in + coil_at * (zl_out - zl_in) + coil_length]}
      ${name}_hub: {body: "${name}_upright", position: [$x, $s * y_wheel, r_wheel]}
    joints:
      ${name}_lower_pivot: {type: custom, constrain: [y, z], bodies: ["${name}_lower", body], at: "${name}_lower_in"}
      ${name}_upper_pivot: {type: custom, constrain: [y, z], bodies: ["${name}_upper", body], at: "${name}_upper_in"}
      ${name}_lower_ball: {type: custom, constrain: [y, z], bodies: ["${name}_lower", "${name}_upright"], at: "${name}_lower_out"}
      ${name}_upper_ball: {type: custom, constrain: [y, z], bodies: ["${name}_upper", "${name}_upright"], at: "${name}_upper_out"}
    elements:
      ${name}_coil: {type: spring_damper, from: "${name}_top", to: "${name}_seat", axis: z, stiffness: k_coil_front, damping: c_coil_front}
  # A trailing arm carrying the wheel at x: names ${name}_*.
  trailing_arm:
    arguments: {x: null, y: null}
    bodies:
      ${name}_arm: {mass: m_wheel, inertia: {pitch: 0.3}, position: [$x, $y, r_wheel], dofs: [z, pitch]}
    points:
      ${name}_pivot: {body: "${name}_arm", position: [$x + arm_length, $y, r_wheel]}
      ${name}_seat: {body: "${name}_arm", position: [$x + arm_length * (1 - coil_share), $y, r_wheel]}
      ${name}_top: {body: body, position: [$x + arm_length * (1 - coil_share), $y, h_sprung]}
      ${name}_hub: {body: "${name}_arm", position: [$x, $y, r_wheel]}
    joints:
      ${name}_hinge: {type: custom, constrain: [z], bodies: ["${name}_arm", body], at: "${name}_pivot"}
    elements:
      ${name}_coil: {type: spring_damper, from: "${name}_top", to: "${name}_seat", axis: z, stiffness: k_coil_rear, damping: c_coil_rear}
instances:
  fl: {template: double_wishbone, x: x_front, s: 1}
  fr: {template: double_wishbone, x: x_front, s: -1}
  rl: {template: trailing_arm, x: x_rear, y: y_wheel}
  rr: {template: trailing_arm, x: x_rear, y: -y_wheel}
tires:
  tire_fl: {point: fl_hub, track: left, stiffness: kt_front}
  tire_fr: {point: fr_hub, track: right, stiffness: kt_front}
  tire_rl: {point: rl_hub, track: left, stiffness: kt_rear}
  tire_rr: {point: rr_hub, track: right, stiffness: kt_rear}
channels:
  cg.az:          {quantity: acceleration, point: cg, axis: z}
  cg.ax:          {quantity: acceleration, point: cg, axis: x}
  front_wheel.az: {quantity: acceleration, point: fl_hub, axis: z}
  rear_wheel.az:  {quantity: acceleration, point: rl_hub, axis: z}
