#include "roughride/solve/forces.hpp"

namespace roughride {

Workspace::Workspace(const Model& model) {
  const Eigen::Index ne = Eigen::Index(model.elements.size());
  const Eigen::Index nt = Eigen::Index(model.tires.size());
  element_deflection.setZero(ne);
  element_rate.setZero(ne);
  element_force.setZero(ne);
  tire_deflection.setZero(nt);
  tire_rate.setZero(nt);
  tire_load.setZero(nt);
  road_elevation.setZero(nt);
  road_rate.setZero(nt);
  generalized_force.setZero(model.dof());
  acceleration.setZero(model.dof());
}

RoadContact make_road_contact(const Model& model, const RoadProfile* road) {
  RoadContact c;
  c.road = road;
  c.tire_track.assign(model.tires.size(), 0);
  if (!road || road->tracks.size() < 2) return c;
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const int idx = model.tires[i].track.empty() ? 0 : road->track_index(model.tires[i].track);
    c.tire_track[i] = idx < 0 ? 0 : idx;
  }
  return c;
}

void compute_derivative(const Model& model, const RoadContact& contact, double speed, const double* y,
                        Workspace& ws, double* dydt) {
  const int n = model.dof();
  const int ni = model.internal_states;
  Eigen::Map<const Eigen::VectorXd> z(y, n), zd(y + n, n), s(y + 2 * n, ni);
  const double distance = y[2 * n + ni];

  ws.element_deflection.noalias() = model.element_rows * z;
  ws.element_rate.noalias() = model.element_rows * zd;
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const ForceElement& e = model.elements[i];
    double s_rate = 0;
    const double si = e.internal_state >= 0 ? s[e.internal_state] : 0.0;
    ws.element_force[Eigen::Index(i)] =
        element_force(model, e, ws.element_deflection[Eigen::Index(i)], ws.element_rate[Eigen::Index(i)], si, &s_rate);
    if (e.internal_state >= 0) dydt[2 * n + e.internal_state] = s_rate;
  }

  // Tyres: point contact, a spring and damper that can only push (lift-off).
  ws.tire_deflection.noalias() = model.tire_rows * z;
  ws.tire_rate.noalias() = model.tire_rows * zd;
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const Tire& t = model.tires[i];
    const Eigen::Index k = Eigen::Index(i);
    if (contact.road) {
      const RoadPoint p = sample_track(*contact.road, contact.tire_track[i], distance - t.offset);
      ws.road_elevation[k] = p.elevation;
      ws.road_rate[k] = p.slope * speed;
    }
    ws.tire_deflection[k] -= ws.road_elevation[k];
    ws.tire_rate[k] -= ws.road_rate[k];
    ws.tire_load[k] = std::max(0.0, -(t.stiffness * ws.tire_deflection[k] + t.damping * ws.tire_rate[k]));
  }

  ws.generalized_force = model.gravity_force;
  ws.generalized_force.noalias() -= model.element_rows.transpose() * ws.element_force;
  ws.generalized_force.noalias() += model.tire_rows.transpose() * ws.tire_load;
  ws.acceleration.noalias() = model.mass_inverse * ws.generalized_force;

  std::copy(y + n, y + 2 * n, dydt);
  std::copy(ws.acceleration.data(), ws.acceleration.data() + n, dydt + n);
  dydt[2 * n + ni] = speed;
}

}  // namespace roughride
