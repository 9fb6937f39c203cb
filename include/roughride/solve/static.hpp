// Static equilibrium: the deflections under gravity, found by Newton's method
// on the element and tyre force laws (dampers, series elements and friction
// carry no static load).
#pragma once

#include <Eigen/Core>

#include "roughride/model/model.hpp"

namespace roughride {

// road_elevation: m under each tyre (size = tyre count; empty = all zero).
// Throws NumericalError when no equilibrium exists (e.g. a rigid-body mode).
StaticState solve_static(const Model& model, const Eigen::VectorXd& road_elevation = {});

// Tangent stiffness at z (N/m) of elements and tyres in contact, friction
// excluded. Used by the static solver, the modal analysis and linearisation.
Eigen::MatrixXd tangent_stiffness(const Model& model, const Eigen::VectorXd& z, const Eigen::VectorXd& road_elevation);

}  // namespace roughride
