// A rigid body (bounce z, roll, pitch) on four damped point tyres at
// (±a, ±T) on the left and right tracks, with the forestry skidder's seat
// channel names: seat.ax/ay/az at a point h above the CG,
// seat.aroll/apitch the body's angular accelerations. The CG sits in the
// middle of the tyres, so bounce, roll and pitch decouple (the closed form
// of tests/study/test_impact_seat_axes.cpp); parameters m, Ir, Ip, k, c,
// a, T, h.
#pragma once

namespace roughride::test {

inline constexpr const char* kRigidBodyOnFourTyres = R"(
name: rigid-4-tyres
parameters:
  m: 2000
  Ir: 800
  Ip: 3000
  k: 100000
  c: 3000
  a: 1.0
  T: 0.8
  h: 0.5
bodies:
  body: {mass: m, inertia: {roll: Ir, pitch: Ip}, position: [0, 0, 1], dofs: [z, roll, pitch]}
points:
  seat: {body: body, position: [0, 0, 1 + h]}
  fl: {body: body, position: [a, T, 0.5]}
  fr: {body: body, position: [a, -T, 0.5]}
  rl: {body: body, position: [-a, T, 0.5]}
  rr: {body: body, position: [-a, -T, 0.5]}
tires:
  tire_fl: {point: fl, track: left, stiffness: k, damping: c}
  tire_fr: {point: fr, track: right, stiffness: k, damping: c}
  tire_rl: {point: rl, track: left, stiffness: k, damping: c}
  tire_rr: {point: rr, track: right, stiffness: k, damping: c}
channels:
  seat.az:     {quantity: acceleration, point: seat, axis: z}
  seat.ax:     {quantity: acceleration, point: seat, axis: x}
  seat.ay:     {quantity: acceleration, point: seat, axis: y}
  seat.aroll:  {quantity: acceleration, body: body, dof: roll}
  seat.apitch: {quantity: acceleration, body: body, dof: pitch}
)";

}  // namespace roughride::test
