// A model shared by the tests of a rig's body posts (solve/rig.hpp).
#pragma once

namespace roughride::test {

// The quarter car (models.md §1) with an actuator from the ground point
// `post` (0.8 m up) to the body: stiffness kp, damping cp.
inline constexpr const char* kQuarterCarWithPost = R"(
name: quarter-car-post
parameters: {ms: 250, mu: 35, ks: 16000, cs: 1000, kt: 160000, kp: 200000, cp: 3000}
bodies:
  body:  {mass: ms, position: [0, 0, 0.6], dofs: [z]}
  wheel: {mass: mu, position: [0, 0, 0.3], dofs: [z]}
points:
  body_mount:   {body: body, position: [0, 0, 0.6]}
  wheel_centre: {body: wheel, position: [0, 0, 0.3]}
  post:         {body: ground, position: [0, 0, 0.8]}
elements:
  susp:     {type: spring_damper, from: body_mount, to: wheel_centre, axis: z, stiffness: ks, damping: cs}
  actuator: {type: spring_damper, from: post, to: body_mount, axis: z, stiffness: kp, damping: cp}
tires:
  tire: {point: wheel_centre, stiffness: kt}
channels:
  body.az:        {quantity: acceleration, point: body_mount, axis: z}
  actuator.force: {quantity: dynamic_force, element: actuator}
)";

}  // namespace roughride::test
