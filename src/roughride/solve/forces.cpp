#include "roughride/solve/forces.hpp"

#include "roughride/model/element_law.hpp"
#include "roughride/tire/point.hpp"

namespace roughride {

Workspace::Workspace(const Model& model) {
  const Eigen::Index ne = Eigen::Index(model.elements.size());
  const Eigen::Index nt = Eigen::Index(model.tires.size());
  const Eigen::Index n = model.dof();
  element_deflection.setZero(ne);
  element_rate.setZero(ne);
  element_force.setZero(ne);
  element_state.setZero(ne);
  tire_deflection.setZero(nt);
  tire_rate.setZero(nt);
  tire_load.setZero(nt);
  road_elevation.setZero(nt);
  road_rate.setZero(nt);
  road_slope.setZero(nt);
  state.setZero(model.state_size());
  generalized_force.setZero(n);
  acceleration.setZero(n);
  element_stiffness.setZero(ne);
  element_damping.setZero(ne);
  tire_stiffness.setZero(nt);
  tire_damping.setZero(nt);
  stiffness.setZero(n, n);
  damping.setZero(n, n);
}

RoadContact make_road_contact(const Model& model, const RoadProfile* road) {
  RoadContact c;
  c.road = road;
  c.tire_track.assign(model.tires.size(), 0);
  if (!road) return c;
  if (!road->tracks.empty() && !road->tracks[0].empty()) c.reference_elevation = road->tracks[0][0];
  if (road->tracks.size() < 2) return c;
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const int idx = model.tires[i].track.empty() ? 0 : road->track_index(model.tires[i].track);
    c.tire_track[i] = idx < 0 ? 0 : idx;
  }
  return c;
}

void sample_road(const Model& model, const RoadContact& contact, double speed, double distance, Workspace& ws) {
  if (!contact.road) return;  // flat: the workspace's zeros
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const Eigen::Index k = Eigen::Index(i);
    const RoadPoint p =
        sample_track(*contact.road, contact.tire_track[i], distance - model.tires[i].offset, ws.knot_side);
    ws.road_elevation[k] = p.elevation - contact.reference_elevation;
    ws.road_slope[k] = p.slope;
    ws.road_rate[k] = p.slope * speed;
  }
}

namespace {

// Deflections, rates and forces of every element and tyre at y; with Tangent
// also the laws' partial derivatives. Returns nothing: all goes to `ws`, and
// internal-state rates to dydt (when not null).
template <bool Tangent>
void evaluate_forces(const Model& model, const RoadContact& contact, double speed, const double* y, Workspace& ws,
                     double* state_rates) {
  const int n = model.dof();
  const int ni = model.internal_states;
  Eigen::Map<const Eigen::VectorXd> z(y, n), zd(y + n, n), s(y + 2 * n, ni);
  const double distance = y[2 * n + ni];

  ws.element_deflection.noalias() = model.element_rows * z;
  ws.element_rate.noalias() = model.element_rows * zd;
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const ForceElement& e = model.elements[i];
    const Eigen::Index k = Eigen::Index(i);
    const double si = e.internal_state >= 0 ? s[e.internal_state] : 0.0;
    ws.element_state[k] = si;
    const ElementResponse r = element_response<Tangent>(model, e, ws.element_deflection[k], ws.element_rate[k], si);
    ws.element_force[k] = r.force;
    if (e.internal_state >= 0 && state_rates) state_rates[e.internal_state] = r.state_rate;
    if constexpr (Tangent) ws.element_stiffness[k] = r.dforce_dd, ws.element_damping[k] = r.dforce_dv;
  }

  sample_road(model, contact, speed, distance, ws);
  ws.tire_deflection.noalias() = model.tire_rows * z;
  ws.tire_rate.noalias() = model.tire_rows * zd;
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const Eigen::Index k = Eigen::Index(i);
    ws.tire_deflection[k] -= ws.road_elevation[k];
    ws.tire_rate[k] -= ws.road_rate[k];
    const TireResponse r = point_tire_response(model.tires[i], ws.tire_deflection[k], ws.tire_rate[k]);
    ws.tire_load[k] = r.load;
    if constexpr (Tangent) ws.tire_stiffness[k] = r.dload_dh, ws.tire_damping[k] = r.dload_dhdot;
  }
}

}  // namespace

void compute_derivative(const Model& model, const RoadContact& contact, double speed, const double* y,
                        Workspace& ws, double* dydt) {
  const int n = model.dof();
  const int ni = model.internal_states;
  evaluate_forces<false>(model, contact, speed, y, ws, dydt + 2 * n);

  ws.generalized_force = model.gravity_force;
  ws.generalized_force.noalias() -= model.element_rows.transpose() * ws.element_force;
  ws.generalized_force.noalias() += model.tire_rows.transpose() * ws.tire_load;
  ws.acceleration.noalias() = model.mass_inverse * ws.generalized_force;

  std::copy(y + n, y + 2 * n, dydt);
  std::copy(ws.acceleration.data(), ws.acceleration.data() + n, dydt + n);
  dydt[2 * n + ni] = speed;
}

double dissipated_power(const Model& model, const Workspace& ws) {
  double p = 0;
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const Eigen::Index k = Eigen::Index(i);
    p += element_dissipation(model, model.elements[i], ws.element_deflection[k], ws.element_rate[k], ws.element_state[k]);
  }
  for (std::size_t i = 0; i < model.tires.size(); ++i)
    p += point_tire_dissipation(model.tires[i], ws.tire_deflection[Eigen::Index(i)], ws.tire_rate[Eigen::Index(i)]);
  return p;
}

double stored_energy(const Model& model, const Workspace& ws) {
  double energy = 0;
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const Eigen::Index k = Eigen::Index(i);
    energy += element_stored_energy(model, model.elements[i], ws.element_deflection[k], ws.element_state[k]);
  }
  for (std::size_t i = 0; i < model.tires.size(); ++i)
    energy += point_tire_stored_energy(model.tires[i], ws.tire_deflection[Eigen::Index(i)]);
  return energy;
}

double mechanical_energy(const Model& model, const Workspace& ws, const double* y) {
  const int n = model.dof();
  Eigen::Map<const Eigen::VectorXd> z(y, n), zd(y + n, n);
  return 0.5 * zd.dot(model.mass * zd) + stored_energy(model, ws) - model.gravity_force.dot(z);
}

void compute_jacobian(const Model& model, const RoadContact& contact, double speed, const double* y, Workspace& ws,
                      double* jacobian) {
  const int n = model.dof();
  const int ni = model.internal_states;
  const int ns = model.state_size();
  evaluate_forces<true>(model, contact, speed, y, ws, nullptr);
  Eigen::Map<Eigen::MatrixXd> jac(jacobian, ns, ns);
  jac.setZero();
  const auto& E = model.element_rows;
  const auto& T = model.tire_rows;

  // ∂Q/∂z and ∂Q/∂z' with Q = gravity − Eᵀ·F + Tᵀ·N (tyre loads N fall as the wheel rises).
  ws.stiffness.noalias() = E.transpose() * ws.element_stiffness.asDiagonal() * E;
  ws.stiffness.noalias() -= T.transpose() * ws.tire_stiffness.asDiagonal() * T;
  ws.damping.noalias() = E.transpose() * ws.element_damping.asDiagonal() * E;
  ws.damping.noalias() -= T.transpose() * ws.tire_damping.asDiagonal() * T;
  jac.block(0, n, n, n).setIdentity();
  jac.block(n, 0, n, n).noalias() = -model.mass_inverse * ws.stiffness;
  jac.block(n, n, n, n).noalias() = -model.mass_inverse * ws.damping;

  // Internal states: their force on the bodies and their own rates.
  Eigen::Map<const Eigen::VectorXd> s(y + 2 * n, ni);
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const ForceElement& e = model.elements[i];
    if (e.internal_state < 0) continue;
    const Eigen::Index k = Eigen::Index(i);
    const ElementResponse r =
        element_response<true>(model, e, ws.element_deflection[k], ws.element_rate[k], s[e.internal_state]);
    const int col = 2 * n + e.internal_state;
    jac.block(n, col, n, 1).noalias() = -r.dforce_ds * (model.mass_inverse * E.row(k).transpose());
    jac.block(col, 0, 1, n) = r.drate_dd * E.row(k);
    jac.block(col, n, 1, n) = r.drate_dv * E.row(k);
    jac(col, col) = r.drate_ds;
  }

  // The travelled distance moves every tyre along its road: ∂h/∂x = −slope.
  if (contact.road && !model.tires.empty()) {
    ws.generalized_force.noalias() = T.transpose() * (ws.tire_stiffness.cwiseProduct(-ws.road_slope));
    jac.block(n, ns - 1, n, 1).noalias() = model.mass_inverse * ws.generalized_force;
  }
}

}  // namespace roughride
