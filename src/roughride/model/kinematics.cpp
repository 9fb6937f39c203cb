#include "roughride/model/kinematics.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "roughride/error.hpp"
#include "roughride/model/element_law.hpp"

namespace roughride {

namespace {

// The elements' quasi-static tangent stiffness at the static state (N/m):
// springs, curves and engaged stops; a series element's damper creeps and
// friction slides, so neither carries a slow wheel travel.
Eigen::VectorXd quasi_static_stiffness(const Model& model) {
  Eigen::VectorXd k = Eigen::VectorXd::Zero(Eigen::Index(model.elements.size()));
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const ForceElement& e = model.elements[i];
    if (e.law == ForceLaw::series || e.law == ForceLaw::coulomb_friction || e.law == ForceLaw::stick_slip_friction)
      continue;
    const double d = model.static_state.element_deflection[Eigen::Index(i)];
    k[Eigen::Index(i)] = element_response<true>(model, e, d, 0.0, 0.0).dforce_dd;
  }
  return k;
}

// Rows over the independent coordinates of a body's CG translation (3).
Eigen::MatrixXd cg_rows(const Model& model, int body) {
  return model.sketch_rows.middleRows(Eigen::Index(3 * body), 3) * model.coordinate_map;
}

}  // namespace

int sprung_body_index(const Model& model, const std::string& name) {
  if (name == "ground") return -1;
  int sprung = -1;
  if (!name.empty()) {
    for (std::size_t b = 0; b < model.body_names.size(); ++b)
      if (model.body_names[b] == name) sprung = int(b);
    if (sprung < 0)
      throw InputError(model.source, 0, "--sprung", fmt::format("model '{}' has no body '{}' (or give ground)", model.name, name));
    return sprung;
  }
  for (std::size_t b = 0; b < model.body_names.size(); ++b)
    if (sprung < 0 || model.body_mass[b] > model.body_mass[std::size_t(sprung)]) sprung = int(b);
  return sprung;
}

SuspensionKinematics suspension_kinematics(const Model& model, const std::string& sprung_body) {
  SuspensionKinematics out;
  const Eigen::Index n = model.dof(), nt = Eigen::Index(model.tires.size());
  // The body held: named, or the heaviest; "ground" holds none.
  const int sprung = sprung_body_index(model, sprung_body);
  out.sprung_body = sprung >= 0 ? model.body_names[std::size_t(sprung)] : "ground";

  const Eigen::VectorXd k = quasi_static_stiffness(model);
  const Eigen::MatrixXd stiffness = model.element_rows.transpose() * k.asDiagonal() * model.element_rows;
  // Constraints: the sprung body's six motions, every wheel's travel.
  const Eigen::Index held = sprung >= 0 ? 6 : 0;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(held + nt, n);
  if (sprung >= 0) {
    c.topRows(3) = cg_rows(model, sprung);
    c.middleRows(3, 3) = model.body_rotation_rows.middleRows(Eigen::Index(3 * sprung), 3);
  }
  c.bottomRows(nt) = model.tire_rows;
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(c);
  // The motions the constraints leave free (the corner's mechanism beyond
  // the one travel, if any): the null space of c.
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(c);
  const Eigen::MatrixXd free = lu.kernel();
  const bool has_free = lu.rank() < n;

  // Bodies carrying more than one tyre: a beam axle.
  std::vector<int> tyres_on_body(model.body_names.size(), 0);
  std::vector<int> tire_point(model.tires.size(), -1);
  for (std::size_t p = 0; p < model.sketch_points.size(); ++p)
    if (model.sketch_points[p].name.rfind("tire:", 0) == 0) {
      const int t = model.find_tire(model.sketch_points[p].name.substr(5));
      if (t >= 0) tire_point[std::size_t(t)] = int(p), ++tyres_on_body[std::size_t(model.sketch_points[p].body)];
    }

  for (Eigen::Index t = 0; t < nt; ++t) {
    CornerKinematics corner;
    corner.tire = model.tire_names[std::size_t(t)];
    Eigen::VectorXd b = Eigen::VectorXd::Zero(held + nt);
    b[held + t] = 1.0;
    Eigen::VectorXd z = cod.solve(b);
    corner.moves = (c * z - b).norm() < 1e-9;
    if (!corner.moves) {
      out.corners.push_back(std::move(corner));
      continue;
    }
    // The least-energy motion: z + F·y with Fᵀ·K·(z + F·y) = 0.
    if (has_free && free.cols() > 0) {
      const Eigen::MatrixXd kff = free.transpose() * stiffness * free;
      const Eigen::VectorXd y = kff.completeOrthogonalDecomposition().solve(-(free.transpose() * stiffness * z));
      z += free * y;
    }
    corner.wheel_rate = z.dot(stiffness * z);
    const Eigen::VectorXd d = model.element_rows * z;
    for (Eigen::Index e = 0; e < d.size(); ++e)
      if (std::abs(d[e]) > 1e-9) corner.motion_ratios.emplace_back(model.element_names[std::size_t(e)], std::abs(d[e]));
    const int p = tire_point[std::size_t(t)];
    if (p >= 0 && tyres_on_body[std::size_t(model.sketch_points[std::size_t(p)].body)] == 1) {
      corner.independent = true;
      const int body = model.sketch_points[std::size_t(p)].body;
      const Eigen::Vector3d wheel = model.sketch_points[std::size_t(p)].position;
      const Eigen::Vector3d cg = model.sketch_points[std::size_t(body)].position;  // "<body>.cg" come first
      const Eigen::MatrixXd rot = model.body_rotation_rows.middleRows(Eigen::Index(3 * body), 3);
      // The contact point on the ground below the wheel point: its lateral
      // motion u_y = u_cg,y + θ_z·r_x − θ_x·r_z, r = P − cg.
      const Eigen::Vector3d r = Eigen::Vector3d(wheel.x(), wheel.y(), 0.0) - cg;
      const Eigen::RowVectorXd lateral = cg_rows(model, body).row(1) + r.x() * rot.row(2) - r.z() * rot.row(0);
      const double side = wheel.y() >= 0 ? 1.0 : -1.0;  // outward: +y on the left
      corner.track_change = side * lateral.dot(z);
      // Rotation about +x tips the wheel's top towards −y: inward on the
      // left (negative camber), outward on the right.
      corner.camber_gain = -side * rot.row(0).dot(z) * 180.0 / std::numbers::pi;
      corner.roll_centre_height = std::abs(wheel.y()) * corner.track_change;
      // Rounding's residue of an exact zero (a vertical slider): written as 0.
      for (double* v : {&corner.track_change, &corner.camber_gain, &corner.roll_centre_height})
        if (std::abs(*v) < 1e-12) *v = 0.0;
    }
    out.corners.push_back(std::move(corner));
  }
  return out;
}

}  // namespace roughride
