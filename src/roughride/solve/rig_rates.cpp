#include "roughride/solve/rig_rates.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "roughride/error.hpp"
#include "roughride/model/kinematics.hpp"
#include "roughride/solve/forces.hpp"

namespace roughride {

RigRates rig_rates(const Model& model, const RigEquilibrium& before, const RigEquilibrium& after,
                   const std::string& sprung_body) {
  const Eigen::Index n = model.dof(), nt = Eigen::Index(model.tires.size());
  for (const RigEquilibrium* e : {&before, &after})
    if (e->z.size() != n || e->tire_load.size() != nt || e->pad.size() != nt)
      throw InputError(model.source, 0, "rig_rates",
                       fmt::format("an equilibrium needs {} coordinates, {} tyre loads and {} pad displacements",
                                   n, nt, nt));
  RigRates out;
  const int sprung = sprung_body_index(model, sprung_body);
  out.sprung_body = sprung >= 0 ? model.body_names[std::size_t(sprung)] : "ground";
  const Eigen::VectorXd dz = after.z - before.z;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index t = 0; t < nt; ++t) {
    RigCornerRates c;
    c.tire = model.tire_names[std::size_t(t)];
    c.pad_travel = after.pad[t] - before.pad[t];
    c.load_change = after.tire_load[t] - before.tire_load[t];
    c.wheel_travel = model.tire_rows.row(t).dot(dz);
    double body = 0;
    if (sprung >= 0) {
      // The sprung body's point above the wheel point: u_z = u_cg,z + θx·r_y − θy·r_x.
      const Eigen::Vector3d cg = model.sketch_points[std::size_t(sprung)].position;  // "<body>.cg" come first
      const Eigen::Vector3d r = model.tires[std::size_t(t)].position - cg;
      const Eigen::MatrixXd rot = model.body_rotation_rows.middleRows(Eigen::Index(3 * sprung), 3);
      const Eigen::RowVectorXd up = model.sketch_rows.row(Eigen::Index(3 * sprung + 2)) * model.coordinate_map +
                                    r.y() * rot.row(0) - r.x() * rot.row(1);
      body = up.dot(dz);
    }
    c.suspension_travel = c.wheel_travel - body;
    c.ride_rate = std::abs(c.pad_travel) > 1e-9 ? c.load_change / c.pad_travel : nan;
    c.wheel_rate = std::abs(c.suspension_travel) > 1e-9 ? c.load_change / c.suspension_travel : nan;
    out.corners.push_back(c);
  }
  return out;
}

DetailedSampleSink record_rig_ends(const Model& model, RigEnds& ends, SampleSink next) {
  return [&model, &ends, next = std::move(next)](double t, double x, std::span<const double> v, const Workspace& ws) {
    if (next) next(t, x, v);
    RigEquilibrium& e = ends.first ? ends.last : ends.first.emplace();
    e.z = ws.state.head(model.dof());
    e.tire_load = ws.tire_load;
    e.pad = ws.road_elevation;
  };
}

}  // namespace roughride
