#include "forward.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "roughride/error.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/signal/timeseries.hpp"
#include "roughride/tire/kinds.hpp"

namespace roughride::detail {

ForwardMotion::ForwardMotion(const Model& model, const RoadContact& contact, double wind, double initial_speed,
                             Cruise cruise, Drive drive)
    : model_(model), contact_(contact), wind_(wind), initial_speed_(initial_speed), cruise_(cruise), drive_(drive),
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
  if (cruise_.active) return cruise_.kp * (cruise_.set_speed - speed(y)) + cruise_.ki * y[integral_index()];
  if (!drive_.history) return 0.0;
  const DriveHistory& h = *drive_.history;
  const double a = drive_by_time() ? y[clock_index()] : y[speed_index_ - 1];  // t, or the travelled distance
  // Linear between samples, held beyond the ends.
  const auto next = std::upper_bound(h.at.begin(), h.at.end(), a);
  double value;
  if (next == h.at.begin()) value = h.value.front();
  else if (next == h.at.end()) value = h.value.back();
  else {
    const std::size_t i = std::size_t(next - h.at.begin());
    const double w = (a - h.at[i - 1]) / (h.at[i] - h.at[i - 1]);
    value = h.value[i - 1] + w * (h.value[i] - h.value[i - 1]);
  }
  switch (h.quantity) {
    case DriveHistory::Quantity::force: return value;
    case DriveHistory::Quantity::torque: return value / drive_.radius;
    case DriveHistory::Quantity::power: return value / std::max(speed(y), drive_.stop_speed);
  }
  return 0.0;
}

double ForwardMotion::next_drive_sample(const double* y) const {
  if (!drive_.history) return std::numeric_limits<double>::infinity();
  const std::vector<double>& at = drive_.history->at;
  const double a = drive_by_time() ? y[clock_index()] : y[speed_index_ - 1];
  // Samples within 1e-9 (relative) count as reached, as road knots do.
  const auto next = std::upper_bound(at.begin(), at.end(), a + 1e-9 * std::max(1.0, std::abs(a)));
  return next == at.end() ? std::numeric_limits<double>::infinity() : *next - a;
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
    if (!tire_kind_traits(model_.tires[i].kind).horizontal_contact) f -= ws.tire_load[k] * ws.road_slope[k];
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
    if (!tire_kind_traits(model_.tires[i].kind).effective_road) continue;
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
  if (drive_.history) {
    dydt[clock_index()] = 1.0;
    dydt[traction_index()] = std::max(f_drive * speed, 0.0);
  }
}

double ForwardMotion::vibration_kinetic_energy(const double* y) const {
  const int n = model_.dof();
  Eigen::Map<const Eigen::VectorXd> zd(y + n, n);
  return speed(y) * coupling_.dot(zd) + 0.5 * zd.dot(model_.mass * zd);
}

}  // namespace roughride::detail

// The drive history of LongitudinalMode::drive (simulate.hpp DriveHistory).
namespace roughride {
namespace {
const char* abscissa_name(DriveHistory::Abscissa a) { return a == DriveHistory::Abscissa::time ? "t" : "x"; }

}  // namespace

const char* drive_quantity_name(DriveHistory::Quantity quantity) {
  switch (quantity) {
    case DriveHistory::Quantity::force: return "force";
    case DriveHistory::Quantity::torque: return "torque";
    case DriveHistory::Quantity::power: return "power";
  }
  return "force";
}

void validate_drive_history(const DriveHistory& d) {
  const std::string a = abscissa_name(d.abscissa), q = drive_quantity_name(d.quantity);
  if (d.at.empty()) throw InputError(d.source, 0, a, "a drive history needs at least one sample");
  if (d.value.size() != d.at.size())
    throw InputError(d.source, 0, q,
                     fmt::format("{} values for {} samples of {}: give one per sample", d.value.size(), d.at.size(), a));
  for (std::size_t i = 0; i < d.at.size(); ++i) {
    if (!std::isfinite(d.at[i])) throw InputError(d.source, 0, a, fmt::format("sample {} is not a finite number", i + 1));
    if (!std::isfinite(d.value[i])) throw InputError(d.source, 0, q, fmt::format("sample {} is not a finite number", i + 1));
    if (i > 0 && !(d.at[i] > d.at[i - 1]))
      throw InputError(d.source, 0, a,
                       fmt::format("sample {} ({:g}) does not follow sample {} ({:g}): {} must increase", i + 1, d.at[i],
                                   i, d.at[i - 1], a));
  }
}

DriveHistory parse_drive_history(const std::string& text, const std::string& source) {
  const CsvTable table = parse_csv_table(text, source);
  const int header = table.header_line;
  DriveHistory d;
  d.source = source;
  int abscissa = -1, quantity = -1;
  for (std::size_t i = 0; i < table.names.size(); ++i) {
    const std::string& name = table.names[i];
    if (name == "t" || name == "x") {
      if (abscissa >= 0)
        throw InputError(source, header, name, "a drive history has one abscissa: a column t (s) or x (m), not both");
      abscissa = int(i);
      d.abscissa = name == "t" ? DriveHistory::Abscissa::time : DriveHistory::Abscissa::distance;
    } else if (name == "force" || name == "torque" || name == "power") {
      if (quantity >= 0)
        throw InputError(source, header, name,
                         fmt::format("a drive history has one of force, torque and power (also '{}')",
                                     table.names[std::size_t(quantity)]));
      quantity = int(i);
      d.quantity = name == "force" ? DriveHistory::Quantity::force
                   : name == "torque" ? DriveHistory::Quantity::torque
                                      : DriveHistory::Quantity::power;
    } else {
      throw InputError(source, header, name,
                       fmt::format("unknown column '{}': a drive history has a column t (s) or x (m) and one of "
                                   "force (N), torque (N·m) or power (W)", name));
    }
  }
  if (abscissa < 0) throw InputError(source, header, "t", "a drive history needs a column t (s) or x (m)");
  if (quantity < 0)
    throw InputError(source, header, "force", "a drive history needs a column force (N), torque (N·m) or power (W)");
  if (table.rows() == 0) throw InputError(source, header, table.names[std::size_t(abscissa)], "no samples below the header");
  d.at = table.columns[std::size_t(abscissa)];
  d.value = table.columns[std::size_t(quantity)];
  const std::string& a = table.names[std::size_t(abscissa)];
  for (std::size_t r = 0; r < d.at.size(); ++r) {
    const int line = table.lines[r];
    if (!std::isfinite(d.at[r])) throw InputError(source, line, a, "not a finite number");
    if (!std::isfinite(d.value[r]))
      throw InputError(source, line, table.names[std::size_t(quantity)], "not a finite number");
    if (r > 0 && !(d.at[r] > d.at[r - 1]))
      throw InputError(source, line, a,
                       fmt::format("{:g} does not follow {:g} (line {}): {} must increase", d.at[r], d.at[r - 1],
                                   table.lines[r - 1], a));
  }
  return d;
}

DriveHistory read_drive_history(const std::string& path) {
  TextFileRule rule;
  rule.field = "--drive";
  rule.what = "drive history";
  return parse_drive_history(read_text_file(path, rule), path);
}

}  // namespace roughride
