// The force kernel's stacked forms, derived from a Model's rows once at
// compile time (model/compile.cpp) so that a derivative evaluation
// (solve/forces.cpp) is three sparse products. Whether the horizontal rows
// are there is the model's tires_horizontal.
//
// The rows are sparse: an element or a tyre touches the few coordinates of
// the bodies it joins, and M⁻¹ is block-diagonal but for the constraints
// (the tractor-semitrailer: 2.1 % of the motion rows, 2.1 % of the
// force rows and 1.3 % of M⁻¹ are nonzero). Kept apart from model.hpp so
// that only the two files that build and use them parse Eigen's sparse
// module.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace roughride {

struct ForceKernel {
  using Rows = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  // The deflection and rate of every element, then every tyre's wheel
  // (vertical), then, where some tyre has a horizontal force, every tyre's
  // contact point longitudinally and laterally: motion_rows·[z ż]
  // (m, m/s; rad, rad/s for rotational elements).
  Rows motion_rows;
  // The generalized force Q = gravity_force + force_rows·[F_elements;
  // N_tyres; Fx_tyres; Fy_tyres] (N or N·m): the columns are [−Eᵀ, Tᵀ, TXᵀ,
  // TYᵀ], the horizontal ones only where some tyre has a horizontal force.
  Rows force_rows;
  // M⁻¹ with its exact zeros left out: z̈ = mass_inverse·Q (m/s², rad/s²).
  // Two products (Q, then z̈) cost fewer terms than one with M⁻¹ folded into
  // the force rows (the tractor-semitrailer: 409 against 622).
  Rows mass_inverse;
};

}  // namespace roughride
