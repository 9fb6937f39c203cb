#include "roughride/solve/forces.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "roughride/error.hpp"
#include "roughride/parallel.hpp"
#include "roughride/model/element_law.hpp"
#include "roughride/model/force_kernel.hpp"
#include "roughride/road/two_track.hpp"
#include "roughride/tire/contact.hpp"
#include "roughride/tire/kinds.hpp"
#include "roughride/tire/response.hpp"
#include "roughride/tire/slip.hpp"

namespace roughride {

Workspace::Workspace(const Model& model) {
  const Eigen::Index ne = Eigen::Index(model.elements.size());
  const Eigen::Index nt = Eigen::Index(model.tires.size());
  const Eigen::Index n = model.dof();
  element_deflection.setZero(ne);
  element_rate.setZero(ne);
  element_force.setZero(ne);
  element_state.setZero(ne);
  element_base.setZero(ne);
  element_base_rate.setZero(ne);
  tire_deflection.setZero(nt);
  tire_rate.setZero(nt);
  tire_load.setZero(nt);
  tire_longitudinal_force.setZero(nt);
  tire_lateral_force.setZero(nt);
  tire_longitudinal_velocity.setZero(nt);
  tire_lateral_velocity.setZero(nt);
  tire_longitudinal_state.setZero(nt);
  tire_lateral_state.setZero(nt);
  tire_spring_force.setZero(nt);
  tire_energy.setZero(nt);
  tire_fx_stiffness.setZero(nt);
  tire_fx_damping.setZero(nt);
  tire_fz_distance.setZero(nt);
  tire_fx_distance.setZero(nt);
  road_elevation.setZero(nt);
  road_rate.setZero(nt);
  road_slope.setZero(nt);
  contact_slope.setZero(nt);
  state.setZero(model.state_size());
  generalized_force.setZero(n);
  external_force.setZero(n);
  const Eigen::Index stacked = model.force_kernel ? model.force_kernel->motion_rows.rows() : ne + nt;
  motion.setZero(stacked, 2);
  stacked_force.setZero(stacked);
  acceleration.setZero(n);
  element_stiffness.setZero(ne);
  element_damping.setZero(ne);
  tire_stiffness.setZero(nt);
  tire_damping.setZero(nt);
  stiffness.setZero(n, n);
  damping.setZero(n, n);
}

namespace {
// The flat road a footprint tyre reads when the run has none.
constexpr double kFlatSamples[2] = {0.0, 0.0};
}  // namespace

RoadContact make_road_contact(const Model& model, const RoadProfile* road) {
  RoadContact c;
  c.road = road;
  c.tire_line.assign(model.tires.size(), nullptr);
  c.tire_view.assign(model.tires.size(), TrackView{kFlatSamples, 2, 1.0, 0.0});
  c.tire_effective.assign(model.tires.size(), -1);
  if (!road) return c;
  if (!road->tracks.empty() && !road->tracks[0].empty()) c.reference_elevation = road->tracks[0][0];
  // Surface lines, one per distinct lateral position (to 1 mm).
  auto lines = std::make_shared<std::vector<std::vector<double>>>();
  std::vector<double> line_at;
  std::vector<int> tire_surface(model.tires.size(), -1);
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const Tire& t = model.tires[i];
    int idx = 0;
    if (road->tracks.size() >= 2 && t.track != TireTrack::only) idx = road->track_index(tire_track_name(t.track));
    if (idx >= 0) {
      c.tire_line[i] = &road->tracks[std::size_t(idx)];
      continue;
    }
    const double v = t.position.y();
    for (std::size_t k = 0; k < line_at.size(); ++k)
      if (std::abs(line_at[k] - v) < 1e-3) tire_surface[i] = int(k);
    if (tire_surface[i] < 0) {
      line_at.push_back(v);
      tire_surface[i] = int(line_at.size() - 1);
    }
  }
  // The lines, and below the effective roads, are passes over the whole
  // road, independent of each other: on all cores for a long road (each
  // writes its own slot, so the contact is the same for any thread count).
  const std::size_t workers =
      road->samples() * (line_at.size() + model.tires.size()) > 200000 ? detail::worker_count(64, 0) : 1;
  lines->resize(line_at.size());
  for (const auto& e : detail::parallel_for(line_at.size(), std::min(workers, line_at.size()),
                                            [&](std::size_t k) { (*lines)[k] = surface_line(*road, line_at[k]); }))
    if (e) std::rethrow_exception(e);
  c.surface_lines = lines;  // no reallocation from here on: the pointers stay valid
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    if (tire_surface[i] >= 0) c.tire_line[i] = &(*lines)[std::size_t(tire_surface[i])];
    const std::vector<double>& z = *c.tire_line[i];
    if (!z.empty()) c.tire_view[i] = TrackView{z.data(), z.size(), road->dx, c.reference_elevation};
  }
  std::vector<std::pair<std::size_t, std::size_t>> made;  // (tyre that makes it, index)
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const Tire& t = model.tires[i];
    if (!tire_kind_traits(t.kind).effective_road || c.tire_view[i].z == kFlatSamples) continue;
    for (auto [j, k] : made) {
      const Tire& u = model.tires[j];
      if (c.tire_line[j] == c.tire_line[i] && u.cams.half_length == t.cams.half_length &&
          u.cams.height == t.cams.height && u.cams.exponent == t.cams.exponent && u.cams.spacing == t.cams.spacing)
        c.tire_effective[i] = int(k);
    }
    if (c.tire_effective[i] >= 0) continue;
    c.tire_effective[i] = int(made.size());
    made.emplace_back(i, made.size());
  }
  c.effective_roads.resize(made.size());
  for (const auto& e : detail::parallel_for(made.size(), std::min(workers, std::max<std::size_t>(1, made.size())),
                                            [&](std::size_t k) {
                                              const Tire& t = model.tires[made[k].first];
                                              const TandemCamParameters cams{t.cams.half_length, t.cams.height,
                                                                             t.cams.exponent, t.cams.spacing};
                                              c.effective_roads[k] = tandem_cam_effective_road(c.tire_view[made[k].first], cams);
                                            }))
    if (e) std::rethrow_exception(e);
  return c;
}

RoadContact make_rig_contact(const Model& model, const RoadProfile& histories) {
  RoadContact c = make_road_contact(model, nullptr);
  c.road = &histories;
  c.rig = true;
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const std::string& name = model.tire_names[i];
    if (!tire_kind_traits(model.tires[i].kind).rig)
      throw InputError(histories.source, 0, name,
                       fmt::format("tyre '{}' is not a point tyre: a rig drives point tyres only (the plate under a "
                                   "footprint, enveloping or rigid-ring tyre is not modelled). Instead, drive the "
                                   "input as a road: a profile whose elevation is the actuator's history laid out "
                                   "at a constant speed (x = v·t; `simulate --road FILE --speed V`), which the tyre "
                                   "then envelops as on a real road; or give the model point tyres",
                                   name));
    const int k = histories.track_index(name);
    if (k < 0)
      throw InputError(histories.source, 0, name,
                       fmt::format("no column for tyre '{}' (the rig file needs one column per tyre, named after it: "
                                   "{})", name, fmt::join(model.tire_names, ", ")));
    c.tire_line[i] = &histories.tracks[std::size_t(k)];
  }
  for (std::size_t k = 0; k < histories.track_names.size(); ++k) {
    const std::string& column = histories.track_names[k];
    if (std::find(model.tire_names.begin(), model.tire_names.end(), column) != model.tire_names.end()) continue;
    // A body post: a point on the ground that the rig moves, and with it the
    // ends of the elements attached there (the actuator's own stiffness and
    // damping are those elements').
    if (std::find(model.ground_points.begin(), model.ground_points.end(), column) == model.ground_points.end())
      throw InputError(histories.source, 0, column,
                       fmt::format("column '{}' names no tyre and no ground point of model '{}' (tyres: {}; ground "
                                   "points: {})", column, model.name, fmt::join(model.tire_names, ", "),
                                   model.ground_points.empty() ? "none" : fmt::format("{}", fmt::join(model.ground_points, ", "))));
    const std::size_t before = c.element_bases.size();
    for (const Model::GroundEnd& end : model.ground_ends)
      if (end.point == column) c.element_bases.push_back({end.element, end.coefficient, &histories.tracks[k]});
    if (c.element_bases.size() == before)
      throw InputError(histories.source, 0, column,
                       fmt::format("ground point '{}' has no element with a vertical component attached: moving it "
                                   "would drive nothing", column));
  }
  c.reference_elevation = 0;  // actuator displacements are absolute about their rest position
  return c;
}

namespace {
// sample_series with its knot rule widened to next_road_knot's: a tyre
// within 1e-6 of an interval of a knot is on it (run.hpp), so that `side`
// picks the interval it reads there. A step whose end was predicted onto a
// knot (a run whose speed is a state lands a few 1e-9 of an interval off
// it) must not start the next step with the slope of the interval it has
// left; nor, at the profile's start, with the flat run-in's zero slope
// (sample_series gives 0 for s ≤ 0 whatever the side). Elevations are
// interpolated at s itself, on whichever interval is read.
RoadPoint sample_line(const std::vector<double>& z, double dx, double s, int side) {
  constexpr double tol = 1e-6;
  const std::size_t n = z.size();
  if (n == 0) return {0.0, 0.0};
  const double u = s / dx;
  if (n == 1 || u <= -tol || (u <= 0.0 && side < 0)) return {z.front(), 0.0};
  std::size_t i = u > 0 ? std::size_t(u) : 0;
  if (side > 0 && double(i + 1) - u < tol) ++i;
  if (side < 0 && i > 0 && u - double(i) < tol) --i;
  if (i >= n - 1) return {z.back(), 0.0};
  return {z[i] + (u - double(i)) * (z[i + 1] - z[i]), (z[i + 1] - z[i]) / dx};
}
}  // namespace

void sample_road(const Model& model, const RoadContact& contact, double speed, double distance, Workspace& ws) {
  if (!contact.road) return;  // flat: the workspace's zeros
  const double dx = contact.road->dx;
  for (const RoadContact::ElementBase& b : contact.element_bases) {
    ws.element_base[b.element] = 0, ws.element_base_rate[b.element] = 0;
  }
  for (const RoadContact::ElementBase& b : contact.element_bases) {
    // A driven ground point at the rig's clock (an element may have both ends on posts).
    const RoadPoint p = sample_line(*b.line, dx, distance, ws.knot_side);
    ws.element_base[b.element] += b.coefficient * p.elevation;
    ws.element_base_rate[b.element] += b.coefficient * p.slope;
  }
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const Eigen::Index k = Eigen::Index(i);
    const double s = distance - model.tires[i].offset;
    const int e = contact.tire_effective.empty() ? -1 : contact.tire_effective[i];
    if (e >= 0) {
      // Enveloping: the cams' effective height (already relative to the
      // reference) and the tangent of their plane's slope β.
      const EffectiveRoad& eff = contact.effective_roads[std::size_t(e)];  // eff.dx = dx
      const RoadPoint h = sample_line(eff.height, eff.dx, s, ws.knot_side);
      ws.road_elevation[k] = h.elevation;
      ws.road_slope[k] = h.slope;
      ws.road_rate[k] = h.slope * speed;
      ws.contact_slope[k] = std::tan(sample_line(eff.slope, eff.dx, s, ws.knot_side).elevation);
      continue;
    }
    if (contact.rig) {
      // The actuator's displacement at the run's clock: its slope is a rate.
      const RoadPoint p = sample_line(*contact.tire_line[i], dx, distance, ws.knot_side);
      ws.road_elevation[k] = p.elevation - contact.reference_elevation;
      ws.road_rate[k] = p.slope;
      continue;  // the plate is level: no slope
    }
    const RoadPoint p = sample_line(*contact.tire_line[i], dx, s, ws.knot_side);
    ws.road_elevation[k] = p.elevation - contact.reference_elevation;
    ws.road_slope[k] = p.slope;
    ws.road_rate[k] = p.slope * speed;
    ws.contact_slope[k] = p.slope;
  }
}

namespace {

// The kernel's products, written over Eigen's own compressed row storage
// (the matrices stay Eigen's, built and checked by it): rows·[z ż] in one
// pass over the rows, each stored index read once for both columns, where
// Eigen's sparse × dense product walks the rows once per column and goes
// through its iterators (the tractor-semitrailer's run: 25 % faster). Each
// row's sum runs in the order Eigen's product uses.
void motion_product(const ForceKernel::Rows& rows, const double* z, const double* zd,
                    Eigen::Matrix<double, Eigen::Dynamic, 2>& out) {
  const int* start = rows.outerIndexPtr();
  const int* column = rows.innerIndexPtr();
  const double* value = rows.valuePtr();
  double* displacement = out.col(0).data();
  double* rate = out.col(1).data();
  for (Eigen::Index r = 0; r < rows.outerSize(); ++r) {
    double d = 0, v = 0;
    for (int k = start[r]; k < start[r + 1]; ++k) {
      d += value[k] * z[column[k]];
      v += value[k] * zd[column[k]];
    }
    displacement[r] = d;
    rate[r] = v;
  }
}

// out = base + rows·x (base may be null: 0), the same loop for one column.
void sparse_product(const ForceKernel::Rows& rows, const double* x, const double* base, double* out) {
  const int* start = rows.outerIndexPtr();
  const int* column = rows.innerIndexPtr();
  const double* value = rows.valuePtr();
  for (Eigen::Index r = 0; r < rows.outerSize(); ++r) {
    double sum = 0;
    for (int k = start[r]; k < start[r + 1]; ++k) sum += value[k] * x[column[k]];
    out[r] = base ? base[r] + sum : sum;
  }
}

// Deflections, rates and forces of every element and tyre at y; with Tangent
// also the laws' partial derivatives. Returns nothing: all goes to `ws`, and
// internal-state rates to dydt (when not null).
template <bool Tangent>
void evaluate_forces(const Model& model, const RoadContact& contact, double speed, const double* y, Workspace& ws,
                     double* state_rates) {
  const int n = model.dof();
  const int ni = model.internal_states;
  Eigen::Map<const Eigen::VectorXd> s(y + 2 * n, ni);
  const double distance = y[2 * n + ni];

  const Eigen::Index ne = Eigen::Index(model.elements.size()), nt = Eigen::Index(model.tires.size());
  // Every element's and wheel's displacement and rate in one sparse product
  // (and the contact points' horizontal velocities where a tyre has a
  // horizontal force).
  const ForceKernel& kernel = *model.force_kernel;
  motion_product(kernel.motion_rows, y, y + n, ws.motion);
  sample_road(model, contact, speed, distance, ws);
  ws.element_deflection = ws.motion.col(0).head(ne);
  ws.element_rate = ws.motion.col(1).head(ne);
  if (!contact.element_bases.empty()) {
    ws.element_deflection += ws.element_base;
    ws.element_rate += ws.element_base_rate;
  }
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

  ws.speed = speed;
  // Vertical wheel displacement w and rate (tire_deflection/rate hold them
  // until each law turns them into its deflection).
  ws.tire_deflection = ws.motion.col(0).segment(ne, nt);
  ws.tire_rate = ws.motion.col(1).segment(ne, nt);
  if (model.tires_horizontal) {
    ws.tire_longitudinal_velocity = ws.motion.col(1).segment(ne + nt, nt);
    ws.tire_lateral_velocity = ws.motion.col(1).segment(ne + 2 * nt, nt);
  }
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const Tire& t = model.tires[i];
    const Eigen::Index k = Eigen::Index(i);
    const double w = ws.tire_deflection[k], w_rate = ws.tire_rate[k];
    TireRoadInput in;
    in.elevation = ws.road_elevation[k];
    in.rate = ws.road_rate[k];
    in.contact_slope = ws.contact_slope[k];
    in.road_slope = ws.road_slope[k];
    in.terrain = &contact.tire_view[i];
    in.distance = distance - t.offset;
    in.distance_step = contact.road ? contact.road->dx : 1.0;
    in.speed = speed;
    const TireContactResponse r = tire_response<Tangent>(t, w, w_rate, in);
    const ContactForce& c = r.contact;
    if constexpr (Tangent) {
      ws.tire_stiffness[k] = r.dfz_dw, ws.tire_damping[k] = r.dfz_dv;
      ws.tire_fx_stiffness[k] = r.dfx_dw, ws.tire_fx_damping[k] = r.dfx_dv;
      ws.tire_fz_distance[k] = r.dfz_ds, ws.tire_fx_distance[k] = r.dfx_ds;
    }
    ws.tire_deflection[k] = c.deflection;
    ws.tire_rate[k] = c.deflection_rate;
    ws.tire_load[k] = c.fz;
    ws.tire_spring_force[k] = c.spring;
    ws.tire_energy[k] = c.energy;
    if (!model.tires_horizontal) continue;
    // Slip forces: applied while in contact, their states' rates always.
    auto slip = [&](const SlipForce& f, double velocity, double& state_out) {
      if (!f.active()) return 0.0;
      const double force = s[f.internal_state];
      state_out = force;
      if (state_rates) state_rates[f.internal_state] = slip_force_rate(f, velocity, force, speed, c.in_contact);
      return slip_force_applied(force, c.in_contact);
    };
    const double fy = slip(t.lateral, ws.tire_lateral_velocity[k], ws.tire_lateral_state[k]);
    const double fx = c.fx + slip(t.longitudinal, ws.tire_longitudinal_velocity[k], ws.tire_longitudinal_state[k]);
    ws.tire_longitudinal_force[k] = fx;
    ws.tire_lateral_force[k] = fy;
  }
}

}  // namespace

void compute_derivative(const Model& model, const RoadContact& contact, double speed, const double* y,
                        Workspace& ws, double* dydt) {
  const int n = model.dof();
  const int ni = model.internal_states;
  evaluate_forces<false>(model, contact, speed, y, ws, dydt + 2 * n);

  const Eigen::Index ne = ws.element_force.size(), nt = ws.tire_load.size();
  ws.stacked_force.head(ne) = ws.element_force;
  ws.stacked_force.segment(ne, nt) = ws.tire_load;
  if (model.tires_horizontal) {
    ws.stacked_force.segment(ne + nt, nt) = ws.tire_longitudinal_force;
    ws.stacked_force.segment(ne + 2 * nt, nt) = ws.tire_lateral_force;
  }
  const ForceKernel& kernel = *model.force_kernel;
  sparse_product(kernel.force_rows, ws.stacked_force.data(), model.gravity_force.data(), ws.generalized_force.data());
  if (ws.external_active) ws.generalized_force += ws.external_force;
  sparse_product(kernel.mass_inverse, ws.generalized_force.data(), nullptr, ws.acceleration.data());

  std::copy(y + n, y + 2 * n, dydt);
  std::copy(ws.acceleration.data(), ws.acceleration.data() + n, dydt + n);
  dydt[2 * n + ni] = contact.rig ? 1.0 : speed;
}

DissipationSplit dissipated_power_split(const Model& model, const Workspace& ws) {
  DissipationSplit p;
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const Eigen::Index k = Eigen::Index(i);
    const ForceElement& e = model.elements[i];
    const double heat = element_dissipation(model, e, ws.element_deflection[k], ws.element_rate[k], ws.element_state[k]);
    const bool friction = e.law == ForceLaw::coulomb_friction || e.law == ForceLaw::stick_slip_friction;
    (e.tire_part ? p.tires : friction ? p.friction : p.dampers) += heat;
  }
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const Tire& t = model.tires[i];
    const Eigen::Index k = Eigen::Index(i);
    ContactForce c;
    c.deflection = ws.tire_deflection[k], c.deflection_rate = ws.tire_rate[k];
    c.fz = ws.tire_load[k], c.in_contact = c.fz > 0, c.spring = ws.tire_spring_force[k];
    // The footprint's normal force from f_z and the geometric part of f_x (slip force taken out).
    if (c.in_contact) c.fx = ws.tire_longitudinal_force[k] - ws.tire_longitudinal_state[k];
    p.tires += contact_dissipation(t, c);
    if (t.lateral.active()) p.tires += slip_dissipation(t.lateral, ws.tire_lateral_state[k], ws.speed);
    if (t.longitudinal.active()) p.tires += slip_dissipation(t.longitudinal, ws.tire_longitudinal_state[k], ws.speed);
  }
  return p;
}

double dissipated_power(const Model& model, const Workspace& ws) {
  const DissipationSplit p = dissipated_power_split(model, ws);
  return p.dampers + p.friction + p.tires;
}

double stored_energy(const Model& model, const Workspace& ws) {
  double energy = 0;
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const Eigen::Index k = Eigen::Index(i);
    energy += element_stored_energy(model, model.elements[i], ws.element_deflection[k], ws.element_state[k]);
  }
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const Tire& t = model.tires[i];
    const Eigen::Index k = Eigen::Index(i);
    energy += ws.tire_energy[k];
    if (t.lateral.active()) energy += slip_stored_energy(t.lateral, ws.tire_lateral_state[k]);
    if (t.longitudinal.active()) energy += slip_stored_energy(t.longitudinal, ws.tire_longitudinal_state[k]);
  }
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
  if (model.tires_horizontal) {
    const auto& TX = model.tire_longitudinal_rows;
    ws.stiffness.noalias() -= TX.transpose() * ws.tire_fx_stiffness.asDiagonal() * T;
    ws.damping.noalias() -= TX.transpose() * ws.tire_fx_damping.asDiagonal() * T;
  }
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
    // On a driven post the clock moves d too (its rate's jump at a knot is not in it).
    if (!contact.element_bases.empty()) jac(col, ns - 1) = r.drate_dd * ws.element_base_rate[k];
  }

  // Slip-force states: their force on the bodies while in contact, their rates.
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const Tire& t = model.tires[i];
    const Eigen::Index k = Eigen::Index(i);
    const bool in_contact = ws.tire_load[k] > 0;
    for (auto [f, rows] : {std::pair{&t.lateral, &model.tire_lateral_rows},
                           std::pair{&t.longitudinal, &model.tire_longitudinal_rows}}) {
      if (!f->active()) continue;
      const int col = 2 * n + f->internal_state;
      if (in_contact) {
        jac.block(n, col, n, 1).noalias() = model.mass_inverse * rows->row(k).transpose();
        jac.block(col, n, 1, n) = -slip_spring(*f) * rows->row(k);
      }
      jac(col, col) = -speed / f->relaxation_length;
    }
  }

  // The travelled distance moves every tyre along its road (and on a rig,
  // the clock moves the driven ground points: ∂d/∂s = base rate).
  if (contact.road && (!model.tires.empty() || !contact.element_bases.empty())) {
    ws.generalized_force.noalias() = T.transpose() * ws.tire_fz_distance;
    if (model.tires_horizontal)
      ws.generalized_force.noalias() += model.tire_longitudinal_rows.transpose() * ws.tire_fx_distance;
    if (!contact.element_bases.empty())
      ws.generalized_force.noalias() -= E.transpose() * ws.element_stiffness.cwiseProduct(ws.element_base_rate);
    jac.block(n, ns - 1, n, 1).noalias() = model.mass_inverse * ws.generalized_force;
  }
}

}  // namespace roughride
