// Static equilibrium: the deflections under gravity, found by Newton's method
// on the element and tyre force laws (dampers, series elements and friction
// carry no static load). It lives in the model room: the equilibrium is the
// compiled model's reference state (compile_model stores it), built from the
// same laws as everything else; simulations re-solve it on the road under
// the tyres at t = 0.
#pragma once

#include <Eigen/Core>

#include "roughride/model/model.hpp"

namespace roughride {

// road_elevation: m under each tyre (size = tyre count; empty = all zero).
// element_base: m added to each element's deflection by a rig's driven
// ground points (size = element count; empty = all zero).
// Throws NumericalError when no equilibrium exists (e.g. a rigid-body mode).
StaticState solve_static(const Model& model, const Eigen::VectorXd& road_elevation = {},
                         const Eigen::VectorXd& element_base = {});

// Tangent stiffness at z (N/m) of the elements (friction excluded) and of
// every tyre as if in contact. Newton with it converges to the same root when
// a tyre is off the ground (the residual is exact), and a wheel that starts
// above a dip in the road does not make the first iteration singular.
// `road`: the elevation under each tyre (m); empty = zero.
// `element_base`: as solve_static's.
Eigen::MatrixXd tangent_stiffness(const Model& model, const Eigen::VectorXd& z, const Eigen::VectorXd& road = {},
                                  const Eigen::VectorXd& element_base = {});

}  // namespace roughride
