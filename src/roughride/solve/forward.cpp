#include "forward.hpp"

#include <fmt/format.h>

#include <cmath>

#include "roughride/error.hpp"

namespace roughride::detail {

ForwardMotion::ForwardMotion(const Model& model, const RoadContact& contact, double wind, double initial_speed,
                             Cruise cruise)
    : model_(model), contact_(contact), wind_(wind), initial_speed_(initial_speed), cruise_(cruise),
      speed_index_(model.state_size()) {
  // Mass carried fore-aft by each independent coordinate: Nᵀ·M_full·e_x,
  // e_x the full coordinates that are x translations.
  Eigen::VectorXd ex = Eigen::VectorXd::Zero(model.full_inertia.size());
  for (Eigen::Index i = 0; i < ex.size(); ++i) {
    const std::string& name = model.full_dof_names[std::size_t(i)];
    if (name.size() > 2 && name.compare(name.size() - 2, 2, ".x") == 0) ex[i] = model.full_inertia[i];
  }
  coupling_ = model.coordinate_map.transpose() * ex;
  coupling_acc_ = model.mass_inverse * coupling_;
  effective_mass_ = model.total_mass + model.road_load.rotating_mass;
  schur_ = effective_mass_ - coupling_.dot(coupling_acc_);
  if (!(schur_ >= 0.5 * effective_mass_)) {
    std::string bodies;
    for (Eigen::Index i = 0; i < ex.size(); ++i)
      if (ex[i] > 0.1 * model.total_mass) bodies += (bodies.empty() ? "" : ", ") + model.full_dof_names[std::size_t(i)];
    throw InputError(model.source, 0, "--longitudinal",
                     fmt::format("model '{}': its fore-aft DOFs ({}) carry most of its mass, so its forward motion "
                                 "is already in them; a run whose speed is a state needs the bodies to move with the "
                                 "vehicle fore-aft (remove their x DOFs)",
                                 model.name, bodies.empty() ? "several bodies" : bodies));
  }
}

double ForwardMotion::aero_force(double v) const {
  const double air = v + wind_;
  return 0.5 * model_.road_load.air_density * model_.road_load.drag_area * air * std::abs(air);
}

double ForwardMotion::rolling_force(double v, const Eigen::VectorXd& tire_loads) const {
  if (!(v > 0)) return 0.0;
  double f = 0;
  for (std::size_t i = 0; i < model_.tires.size(); ++i) f += model_.tires[i].rolling_resistance * tire_loads[Eigen::Index(i)];
  return f * (1 + model_.road_load.rolling_resistance_speed * v);
}

double ForwardMotion::driveline_force(double v) const {
  if (!(v > 0)) return 0.0;
  return model_.road_load.driveline_drag + model_.road_load.driveline_viscous * v;
}

double ForwardMotion::drive_force(const double* y) const {
  if (!cruise_.active) return 0.0;
  return cruise_.kp * (cruise_.set_speed - speed(y)) + cruise_.ki * y[integral_index()];
}

double ForwardMotion::balanced_integral(const Eigen::VectorXd& static_loads) const {
  if (!cruise_.active || !(cruise_.ki > 0)) return 0.0;
  const double v = cruise_.set_speed;
  return (aero_force(v) + rolling_force(v, static_loads) + driveline_force(v)) / cruise_.ki;
}

double ForwardMotion::road_force(const Workspace& ws) const {
  double f = 0;
  for (std::size_t i = 0; i < model_.tires.size(); ++i) {
    const Eigen::Index k = Eigen::Index(i);
    // A point tyre's normal on the sloped road (its horizontal part is not in
    // tire_longitudinal_force: at constant speed the drive takes it up).
    if (model_.tires[i].kind == TireKind::point) f -= ws.tire_load[k] * ws.road_slope[k];
    // The contact law's own horizontal force (footprint, enveloping: the
    // tilted normal). Not the slip force: its law takes the slip velocity
    // as the contact point's relative to the moving frame (the wheel's spin
    // includes the rolling v/r), so the forward motion is no part of its
    // work, which its series spring and damper account for; with it here
    // the run gained ∫F_slip·v, a fluctuation that left the rigid-ring
    // tractor-semitrailer's account ±0.03 % open within a run.
    if (model_.tires_horizontal && ws.tire_load[k] > 0)
      f += ws.tire_longitudinal_force[k] - ws.tire_longitudinal_state[k];
  }
  return f;
}

double ForwardMotion::enveloping_power(const Workspace& ws) const {
  double p = 0;
  for (std::size_t i = 0; i < model_.tires.size(); ++i) {
    if (model_.tires[i].kind != TireKind::enveloping) continue;
    const Eigen::Index k = Eigen::Index(i);
    const double n = ws.tire_load[k];
    if (!(n > 0)) continue;
    const double u = model_.tires_horizontal ? ws.tire_longitudinal_velocity[k] : 0.0;
    p += n * (ws.contact_slope[k] * (ws.speed + u) - ws.road_slope[k] * ws.speed);
  }
  return p;
}

void ForwardMotion::derivative(const double* y, Workspace& ws, double* dydt) const {
  const int n = model_.dof();
  const double v = speed(y);
  compute_derivative(model_, contact_, v, y, ws, dydt);
  // ws.acceleration = M⁻¹·F; with the forward motion: the Schur step.
  const double f_aero = aero_force(v), f_rolling = rolling_force(v, ws.tire_load), f_driveline = driveline_force(v);
  const double f_drive = drive_force(y);
  const double f_ext = road_force(ws) - f_aero - f_rolling - f_driveline + f_drive;
  const double vdot = (f_ext - coupling_acc_.dot(ws.generalized_force)) / schur_;  // m_xᵀ·M⁻¹·F
  ws.acceleration.noalias() -= coupling_acc_ * vdot;
  ws.forward_acceleration = vdot;
  std::copy(ws.acceleration.data(), ws.acceleration.data() + n, dydt + n);
  dydt[speed_index_] = vdot;
  const DissipationSplit heat = dissipated_power_split(model_, ws);
  const double speed = std::max(v, 0.0);
  dydt[work_index(aero)] = f_aero * speed;
  dydt[work_index(rolling)] = f_rolling * speed;
  dydt[work_index(driveline)] = f_driveline * speed;
  dydt[work_index(dampers)] = heat.dampers;
  dydt[work_index(friction)] = heat.friction;
  dydt[work_index(tires)] = heat.tires;
  dydt[work_index(drive)] = f_drive * speed;
  dydt[work_index(enveloping)] = enveloping_power(ws);
  ws.drive_power = f_drive * speed;
  if (cruise_.active) dydt[integral_index()] = cruise_.set_speed - v;
}

double ForwardMotion::vibration_kinetic_energy(const double* y) const {
  const int n = model_.dof();
  Eigen::Map<const Eigen::VectorXd> zd(y + n, n);
  return speed(y) * coupling_.dot(zd) + 0.5 * zd.dot(model_.mass * zd);
}

}  // namespace roughride::detail
