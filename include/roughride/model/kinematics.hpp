// Suspension kinematics of a compiled model: what a linkage of
// bodies and joints (arms, uprights, pins) gives at each wheel, from its
// geometry, about the design position (small displacements, as the engine).
//
// Each tyre's wheel is moved up by a unit of travel with the sprung body
// held and every other tyre's wheel held (a corner on a kinematics rig):
// the model's coordinates then follow the motion of least elastic energy in
// the elements (unique for a corner of one degree of freedom). From it:
//   motion ratio  MR_e = |∂d_e/∂w|, each element's deflection per unit of
//                 wheel travel (the spring's or damper's travel ratio);
//   wheel rate    k_w = Σ_e k_e·MR_e² in general form 2·E(w = 1): the
//                 vertical stiffness at the wheel (N/m), from the elements'
//                 tangent stiffness at static equilibrium (a series
//                 damper's spring and friction carry no static load);
//   camber gain   the wheel's camber per unit travel (deg/m; camber
//                 positive with the wheel's top outward);
//   track change  the ground contact point's lateral motion per unit
//                 travel, outward positive (m/m);
//   roll centre   the front-view construction of an independent suspension:
//                 the line from the contact point to the wheel's instant
//                 centre meets the vehicle's centreline at height
//                 h = |y_P|·(track change) (m above the ground).
// Camber, track change and the roll centre need a wheel body that carries
// one tyre (an independent suspension); a beam axle's wheels report none.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "roughride/model/model.hpp"

namespace roughride {

struct CornerKinematics {
  std::string tire;
  bool moves = false;          // the wheel can be moved with the sprung body and the other wheels held
  double wheel_rate = 0;       // N/m
  bool independent = false;    // the wheel's body carries only this tyre: the figures below apply
  double camber_gain = 0;      // deg/m of wheel travel
  double track_change = 0;     // m/m, outward positive
  double roll_centre_height = 0;  // m above the ground
  std::vector<std::pair<std::string, double>> motion_ratios;  // elements that move (|MR| > 1e-9), in model order
};

struct SuspensionKinematics {
  std::string sprung_body;  // the body held: the given one, else the heaviest
  std::vector<CornerKinematics> corners;  // one per tyre, in model order
};

// The body a suspension's travel is measured against: `name`, or the
// heaviest body for an empty name; −1 for "ground" (nothing held). Throws
// InputError naming --sprung for an unknown body.
int sprung_body_index(const Model& model, const std::string& name);

// `sprung_body`: a body name, or empty for the heaviest body. Throws
// InputError naming --sprung for an unknown body.
SuspensionKinematics suspension_kinematics(const Model& model, const std::string& sprung_body = "");

}  // namespace roughride
