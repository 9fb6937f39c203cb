// Shared by the rig tests (solve/rig.hpp): a model with a body post, and
// what a rig run's InputError says.
#pragma once

#include <string>

#include "roughride/error.hpp"
#include "roughride/solve/rig.hpp"
#include "roughride/solve/simulate.hpp"

namespace roughride::test {

// The message of the InputError that loading `spec` as rig inputs and
// running `model` on them throws, or "no error".
inline std::string rig_run_error(const Model& model, const std::string& spec,
                                 SolverKind solver = SolverKind::automatic) {
  try {
    SimulationOptions o;
    o.rig = true;
    o.solver = solver;
    const RoadProfile inputs = load_rig_inputs(spec, model);
    simulate(model, &inputs, o);
  } catch (const InputError& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

// The quarter car (quarter-car) with an actuator from the ground point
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
