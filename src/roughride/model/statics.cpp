#include "roughride/model/statics.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <cmath>

#include "roughride/error.hpp"
#include "roughride/model/element_law.hpp"
#include "roughride/tire/contact.hpp"

namespace roughride {
namespace {

// Static force and tangent of one element: the element's own law at rest.
// Laws that carry no static load (series dampers, friction) give zero.
double static_force(const Model& model, const ForceElement& e, double d, double* tangent) {
  *tangent = 0;
  if (!law_carries_static_load(e.law)) return 0.0;
  const ElementResponse r = element_response<true>(model, e, d, 0.0, 0.0);
  *tangent = r.dforce_dd;
  return r.force;
}

struct Residual {
  Eigen::VectorXd r;
  Eigen::VectorXd d, f, h, load;
};

Residual residual(const Model& model, const Eigen::VectorXd& z, const Eigen::VectorXd& road,
                  const Eigen::VectorXd& base) {
  Residual out;
  out.d = model.element_rows * z;
  if (base.size()) out.d += base;
  out.f.resize(out.d.size());
  for (Eigen::Index i = 0; i < out.d.size(); ++i) {
    double t;
    out.f[i] = static_force(model, model.elements[std::size_t(i)], out.d[i], &t);
  }
  out.h = model.tire_rows * z - road;
  out.load.resize(out.h.size());
  for (Eigen::Index i = 0; i < out.h.size(); ++i)
    out.load[i] = static_contact(model.tires[std::size_t(i)], out.h[i]).load;
  out.r = model.gravity_force - model.element_rows.transpose() * out.f + model.tire_rows.transpose() * out.load;
  return out;
}

// The minimum-norm solution of K·step = r. Directions that no element
// resists at rest (a body held sideways only by a series spring–damper, whose
// damper relaxes) leave K singular; where no load acts along them, any
// position along them is in equilibrium and the design position (no motion
// along them) is taken. `unbalanced` receives the part of r that K cannot
// balance (N).
Eigen::VectorXd newton_step(const Eigen::MatrixXd& k, const Eigen::VectorXd& r, double* unbalanced) {
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
  cod.setThreshold(1e-12);
  cod.compute(k);
  const Eigen::VectorXd step = cod.solve(r);
  if (unbalanced) *unbalanced = cod.rank() == k.rows() ? 0.0 : (k * step - r).norm();
  return step;
}

// Every tyre's vertical stiffness in contact (N/m) at deflection h, from its
// law's tangent; a tyre off the ground (or at h = 0) is taken at the tangent
// of a just-loaded tyre so Newton can bring it down to the road.
Eigen::VectorXd contact_stiffness(const Model& model, const Eigen::VectorXd& h) {
  Eigen::VectorXd kt(Eigen::Index(model.tires.size()));
  for (Eigen::Index i = 0; i < kt.size(); ++i) kt[i] = -contact_tangent(model.tires[std::size_t(i)], h[i]).tangent;
  return kt;
}

}  // namespace

Eigen::MatrixXd tangent_stiffness(const Model& model, const Eigen::VectorXd& z, const Eigen::VectorXd& road,
                                  const Eigen::VectorXd& element_base) {
  Eigen::VectorXd d = model.element_rows * z;
  if (element_base.size()) d += element_base;
  Eigen::VectorXd kd(d.size());
  for (Eigen::Index i = 0; i < d.size(); ++i) static_force(model, model.elements[std::size_t(i)], d[i], &kd[i]);
  Eigen::MatrixXd k = model.element_rows.transpose() * kd.asDiagonal() * model.element_rows;
  Eigen::VectorXd h = model.tire_rows * z;
  if (road.size()) h -= road;
  const Eigen::VectorXd kt = contact_stiffness(model, h);
  k += model.tire_rows.transpose() * kt.asDiagonal() * model.tire_rows;
  return k;
}

StaticState solve_static(const Model& model, const Eigen::VectorXd& road_elevation,
                         const Eigen::VectorXd& element_base) {
  if (element_base.size() && element_base.size() != Eigen::Index(model.elements.size()))
    throw NumericalError("solve_static: element_base needs one entry per element");
  const Eigen::VectorXd& base = element_base;
  const Eigen::VectorXd road =
      road_elevation.size() ? road_elevation : Eigen::VectorXd::Zero(Eigen::Index(model.tires.size()));
  // Start from the solution with every tyre touching and the elements at
  // their design-position tangents: exact for linear models, and it puts the
  // wheels on the road when the road starts below their unloaded position
  // (from z = 0 every tyre would be airborne and damped Newton would creep).
  Eigen::VectorXd z = Eigen::VectorXd::Zero(model.dof());
  {
    const Residual at_design = residual(model, z, road, base);
    const Eigen::VectorXd kt = contact_stiffness(model, Eigen::VectorXd::Zero(road.size()));
    // Residual with unclamped (linear) tyres: the contact force k·(road − wheel) at z = 0.
    const Eigen::VectorXd r_contact = at_design.r - model.tire_rows.transpose() * at_design.load +
                                      model.tire_rows.transpose() * kt.cwiseProduct(road);
    z = newton_step(tangent_stiffness(model, z, road, base), r_contact, nullptr);
  }
  Residual res = residual(model, z, road, base);
  const double scale = model.gravity_force.norm() + 1.0;
  bool converged = false;
  for (int iter = 0; iter < 100 && !converged; ++iter) {
    double unbalanced = 0;
    const Eigen::VectorXd step = newton_step(tangent_stiffness(model, z, road, base), res.r, &unbalanced);
    if (unbalanced > 1e-9 * scale)
      throw NumericalError(fmt::format(
          "no static equilibrium: {:.3g} N of load acts along a direction that no spring or tyre resists at rest "
          "(a body without support, all its tyres off the ground, or held only by dampers or friction)", unbalanced));
    // Damped Newton: halve the step until the residual falls (piecewise
    // force laws such as bump stops and tyre lift-off make plain Newton cycle).
    double alpha = 1.0;
    Residual trial = residual(model, z + step, road, base);
    for (int k2 = 0; k2 < 40 && trial.r.norm() > res.r.norm() && trial.r.norm() > 1e-12 * scale; ++k2) {
      alpha *= 0.5;
      trial = residual(model, z + alpha * step, road, base);
    }
    z += alpha * step;
    res = std::move(trial);
    converged = res.r.norm() <= 1e-10 * scale && alpha * step.norm() <= 1e-12 * (1.0 + z.norm());
    if (res.r.norm() <= 1e-13 * scale) converged = true;
  }
  if (!converged)
    throw NumericalError(fmt::format("Newton iteration for static equilibrium did not converge (residual {:.3g} N)", res.r.norm()));
  if (!z.allFinite()) throw NumericalError("static equilibrium is not finite");

  StaticState s;
  s.z = z;
  s.internal = Eigen::VectorXd::Zero(model.internal_states);
  for (std::size_t i = 0; i < model.elements.size(); ++i)
    if (model.elements[i].internal_state >= 0)
      s.internal[model.elements[i].internal_state] = static_internal_state(model.elements[i], res.d[Eigen::Index(i)]);
  s.element_deflection = res.d;
  s.element_force = res.f;
  s.tire_deflection = res.h;
  s.tire_load = res.load;
  s.road_elevation = road;
  return s;
}

}  // namespace roughride
