// ModelDescription -> Model: coordinates, joint elimination, mass matrix,
// element/tyre/channel tables, static equilibrium.
#include <Eigen/Dense>
#include <fmt/format.h>
#include <tuple>

#include "roughride/model/slip_springs.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <map>

#include "roughride/error.hpp"
#include "roughride/model/force_kernel.hpp"
#include "roughride/model/element_law.hpp"
#include "roughride/model/model.hpp"
#include "roughride/tire/kinds.hpp"
#include "roughride/model/statics.hpp"

namespace roughride {

int Model::find_channel(const std::string& n) const {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i].name == n) return int(i);
  return -1;
}
int Model::find_tire(const std::string& n) const {
  for (std::size_t i = 0; i < tire_names.size(); ++i)
    if (tire_names[i] == n) return int(i);
  return -1;
}
int Model::find_element(const std::string& n) const {
  for (std::size_t i = 0; i < element_names.size(); ++i)
    if (element_names[i] == n) return int(i);
  return -1;
}

namespace {

// Unit axis of each rotational DOF as a rotation vector: pitch is nose-up,
// which is a right-hand rotation about −y.
Eigen::Vector3d rotation_axis(Dof d) {
  switch (d) {
    case Dof::roll: return Eigen::Vector3d::UnitX();
    case Dof::pitch: return -Eigen::Vector3d::UnitY();
    case Dof::yaw: return Eigen::Vector3d::UnitZ();
    default: return Eigen::Vector3d::Zero();
  }
}

int matrix_rank(const Eigen::MatrixXd& a) {
  if (a.size() == 0) return 0;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(1e-10);
  return int(qr.rank());
}

class Compiler {
 public:
  explicit Compiler(const ModelDescription& d) : d_(d) {}

  Model compile() {
    m_.name = d_.name;
    m_.description = d_.description;
    m_.source = d_.file;
    m_.gravity = d_.gravity;
    m_.parameters = d_.parameters;
    m_.road_load = d_.road_load;
    build_coordinates();
    build_points();
    eliminate_joints();
    build_mass();
    build_elements();
    build_tires();
    build_channels();
    build_sketch();
    build_force_kernel();
    check_support();
    try {
      m_.static_state = solve_static(m_);
    } catch (const NumericalError& e) {
      throw InputError(d_.file, 0, "", std::string("no static equilibrium: ") + e.what());
    }
    return m_;
  }

 private:
  const ModelDescription& d_;
  Model m_;
  std::map<std::string, int> body_index_;
  std::vector<std::vector<int>> body_dof_column_;  // [body][Dof] -> full column or -1
  std::map<std::string, int> point_index_;
  std::vector<int> point_body_;                    // -1 = ground
  std::vector<Eigen::Vector3d> point_position_;
  int nf_ = 0;

  [[noreturn]] void fail(const SourceRef& r, const std::string& field, const std::string& msg) const {
    throw InputError(r.file, r.line, field.empty() ? r.field : field, msg);
  }

  void build_coordinates() {
    for (const BodyDesc& b : d_.bodies) {
      if (body_index_.count(b.name) || b.name == "ground")
        fail(b.where, "", fmt::format("body name '{}' is used twice or reserved", b.name));
      body_index_[b.name] = int(m_.body_names.size());
      m_.body_names.push_back(b.name);
      m_.body_mass.push_back(b.mass);
      m_.total_mass += b.mass;
      std::vector<int> cols(6, -1);
      for (Dof dof : b.dofs) {
        cols[int(dof)] = nf_++;
        m_.full_dof_names.push_back(b.name + "." + dof_name(dof));
      }
      body_dof_column_.push_back(cols);
    }
    m_.full_inertia.resize(nf_);
    for (std::size_t bi = 0; bi < d_.bodies.size(); ++bi)
      for (int k = 0; k < 6; ++k)
        if (body_dof_column_[bi][k] >= 0)
          m_.full_inertia[body_dof_column_[bi][k]] = k < 3 ? d_.bodies[bi].mass : d_.bodies[bi].inertia[k - 3];
  }

  int body_of(const std::string& name, const SourceRef& where, const std::string& field, bool allow_ground) const {
    if (allow_ground && name == "ground") return -1;
    const auto it = body_index_.find(name);
    if (it == body_index_.end()) fail(where, field, fmt::format("undefined body '{}'", name));
    return it->second;
  }

  void build_points() {
    for (const PointDesc& p : d_.points) {
      if (point_index_.count(p.name) || p.name == "ground")
        fail(p.where, "", fmt::format("point name '{}' is used twice or reserved", p.name));
      point_index_[p.name] = int(point_body_.size());
      point_body_.push_back(body_of(p.body, p.where, p.where.field + ".body", true));
      point_position_.push_back(p.position);
      if (point_body_.back() < 0) m_.ground_points.push_back(p.name);
    }
  }

  int point_of(const std::string& name, const SourceRef& where, const std::string& field, bool allow_ground) const {
    if (allow_ground && name == "ground") return -1;
    const auto it = point_index_.find(name);
    if (it == point_index_.end()) fail(where, field, fmt::format("undefined point '{}'", name));
    return it->second;
  }

  // Displacement of a material point of `body` at `position` in full coordinates (3 × nf).
  Eigen::MatrixXd point_jacobian(int body, const Eigen::Vector3d& position) const {
    Eigen::MatrixXd t = Eigen::MatrixXd::Zero(3, nf_);
    if (body < 0) return t;
    const Eigen::Vector3d r = position - d_.bodies[std::size_t(body)].position;
    for (int k = 0; k < 6; ++k) {
      const int col = body_dof_column_[std::size_t(body)][std::size_t(k)];
      if (col < 0) continue;
      if (k < 3) t(k, col) = 1.0;
      else t.col(col) = rotation_axis(Dof(k)).cross(r);
    }
    return t;
  }

  // Rotation vector of a body in full coordinates (3 × nf).
  Eigen::MatrixXd rotation_jacobian(int body) const {
    Eigen::MatrixXd t = Eigen::MatrixXd::Zero(3, nf_);
    if (body < 0) return t;
    for (int k = 3; k < 6; ++k) {
      const int col = body_dof_column_[std::size_t(body)][std::size_t(k)];
      if (col >= 0) t.col(col) = rotation_axis(Dof(k));
    }
    return t;
  }

  Eigen::MatrixXd point_jacobian(int point) const {
    return point < 0 ? Eigen::MatrixXd::Zero(3, nf_) : point_jacobian(point_body_[std::size_t(point)], point_position_[std::size_t(point)]);
  }

  void eliminate_joints() {
    std::vector<Eigen::RowVectorXd> rows;
    for (const JointDesc& j : d_.joints) {
      const int b1 = body_of(j.body1, j.where, j.where.field + ".bodies", false);
      const int b2 = body_of(j.body2, j.where, j.where.field + ".bodies", true);
      if (b1 == b2) fail(j.where, j.where.field + ".bodies", "a joint needs two different bodies");
      const Eigen::MatrixXd dt = point_jacobian(b1, j.position) - point_jacobian(b2, j.position);
      const Eigen::MatrixXd dr = rotation_jacobian(b1) - rotation_jacobian(b2);
      for (int k = 0; k < 6; ++k) {
        if (!j.constrained[std::size_t(k)]) continue;
        Eigen::RowVectorXd row = k < 3 ? Eigen::RowVectorXd(dt.row(k)) : Eigen::RowVectorXd(dr.row(k - 3));
        if (row.norm() > 1e-12) rows.push_back(row);
      }
    }
    Eigen::MatrixXd g(Eigen::Index(rows.size()), nf_);
    for (std::size_t i = 0; i < rows.size(); ++i) g.row(Eigen::Index(i)) = rows[i];
    const int rank = matrix_rank(g);

    // Choose the dependent coordinates: translations of later bodies first,
    // then rotations, so the independent set reads like the textbook models.
    std::vector<int> order;
    for (int pass = 0; pass < 2; ++pass)
      for (int b = int(d_.bodies.size()) - 1; b >= 0; --b)
        for (int k = pass == 0 ? 0 : 3; k < (pass == 0 ? 3 : 6); ++k)
          if (body_dof_column_[std::size_t(b)][std::size_t(k)] >= 0) order.push_back(body_dof_column_[std::size_t(b)][std::size_t(k)]);
    std::vector<int> dependent;
    for (int col : order) {
      if (int(dependent.size()) == rank) break;
      std::vector<int> trial = dependent;
      trial.push_back(col);
      Eigen::MatrixXd sub(g.rows(), Eigen::Index(trial.size()));
      for (std::size_t i = 0; i < trial.size(); ++i) sub.col(Eigen::Index(i)) = g.col(trial[i]);
      if (matrix_rank(sub) == int(trial.size())) dependent = trial;
    }
    std::vector<int> independent;
    for (int c = 0; c < nf_; ++c)
      if (std::find(dependent.begin(), dependent.end(), c) == dependent.end()) independent.push_back(c);
    const int n = int(independent.size());
    if (n == 0) throw InputError(d_.file, 0, "joints", "the joints leave no degree of freedom");

    Eigen::MatrixXd gd(g.rows(), Eigen::Index(dependent.size())), gi(g.rows(), n);
    for (std::size_t i = 0; i < dependent.size(); ++i) gd.col(Eigen::Index(i)) = g.col(dependent[i]);
    for (int i = 0; i < n; ++i) gi.col(i) = g.col(independent[std::size_t(i)]);
    Eigen::MatrixXd coupling = Eigen::MatrixXd::Zero(Eigen::Index(dependent.size()), n);
    if (!dependent.empty()) coupling = -gd.colPivHouseholderQr().solve(gi);

    m_.coordinate_map = Eigen::MatrixXd::Zero(nf_, n);
    for (int i = 0; i < n; ++i) {
      m_.coordinate_map(independent[std::size_t(i)], i) = 1.0;
      m_.dof_names.push_back(m_.full_dof_names[std::size_t(independent[std::size_t(i)])]);
    }
    for (std::size_t i = 0; i < dependent.size(); ++i) m_.coordinate_map.row(dependent[i]) = coupling.row(Eigen::Index(i));
    if (g.rows() > 0 && (g * m_.coordinate_map).norm() > 1e-8 * (1.0 + g.norm()))
      throw InputError(d_.file, 0, "joints", "the joint constraints could not be eliminated consistently");
  }

  void build_mass() {
    const Eigen::MatrixXd& nmap = m_.coordinate_map;
    m_.mass = nmap.transpose() * m_.full_inertia.asDiagonal() * nmap;
    Eigen::VectorXd qg = Eigen::VectorXd::Zero(nf_);
    for (std::size_t b = 0; b < d_.bodies.size(); ++b)
      if (body_dof_column_[b][int(Dof::z)] >= 0) qg[body_dof_column_[b][int(Dof::z)]] = -d_.bodies[b].mass * d_.gravity;
    m_.gravity_force = nmap.transpose() * qg;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m_.mass);
    const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
    if (eig.eigenvalues().minCoeff() <= 1e-12 * largest) {
      Eigen::Index k;
      eig.eigenvalues().minCoeff(&k);
      const std::string dof = dominant_full_dof(nmap * eig.eigenvectors().col(k));
      const BodyDesc& body = d_.bodies[std::size_t(body_index_.at(dof.substr(0, dof.rfind('.'))))];
      throw InputError(body.where.file, body.where.line, body.where.field,
                       fmt::format("the mass matrix is singular after the joints are eliminated (no inertia along "
                                   "coordinate '{}')", dof));
    }
    m_.mass_inverse = m_.mass.inverse();
  }

  // A stiffness-like scale (N/m) of an element that carries no static load,
  // so its rows count as support in check_support.
  static double element_scale(const ForceElement& e) {
    return std::max({e.stiffness, e.damping, e.presliding_stiffness, e.friction_force, 1.0});
  }

  std::string dominant_full_dof(const Eigen::VectorXd& q) const {
    Eigen::Index k;
    q.cwiseAbs().maxCoeff(&k);
    return m_.full_dof_names[std::size_t(k)];
  }

  void build_elements() {
    const Eigen::Index ne = Eigen::Index(d_.elements.size());
    m_.element_rows.resize(ne, m_.dof());
    std::map<std::string, int> seen;
    for (Eigen::Index i = 0; i < ne; ++i) {
      const ElementDesc& e = d_.elements[std::size_t(i)];
      if (seen.count(e.name)) fail(e.where, "", fmt::format("element name '{}' is used twice", e.name));
      seen[e.name] = int(i);
      Eigen::RowVectorXd row;
      if (e.type == ElementType::rotational) {
        const int b1 = body_of(e.from, e.where, e.where.field + ".from", false);
        const int b2 = body_of(e.to, e.where, e.where.field + ".to", true);
        row = e.axis.transpose() * (rotation_jacobian(b1) - rotation_jacobian(b2));
      } else {
        const int p1 = point_of(e.from, e.where, e.where.field + ".from", false);
        const int p2 = point_of(e.to, e.where, e.where.field + ".to", true);
        row = e.axis.transpose() * (point_jacobian(p1) - point_jacobian(p2));
        // Ends on a ground point: what a rig driving that point adds.
        for (auto [p, sign] : {std::pair{p1, 1.0}, std::pair{p2, -1.0}})
          if (p >= 0 && point_body_[std::size_t(p)] < 0 && std::abs(e.axis.z()) > 1e-12)
            m_.ground_ends.push_back({int(i), d_.points[std::size_t(p)].name, sign * e.axis.z()});
      }
      if (row.norm() < 1e-12)
        fail(e.where, "", fmt::format("element '{}' cannot deflect: its axis is not along any active DOF of its bodies", e.name));
      m_.element_rows.row(i) = row * m_.coordinate_map;
      ForceElement fe;
      fe.tire_part = e.tire_part;
      fe.stiffness = e.stiffness;
      fe.damping = e.damping;
      fe.preload = e.preload;
      fe.gap = e.gap;
      fe.side = e.side;
      fe.friction_force = e.friction_force;
      fe.velocity_band = e.velocity_band;
      fe.presliding_stiffness = e.presliding_stiffness;
      switch (e.type) {
        case ElementType::spring:
        case ElementType::damper:
        case ElementType::spring_damper:
        case ElementType::rotational: fe.law = ForceLaw::linear; break;
        case ElementType::series_spring_damper:
          fe.law = ForceLaw::series;
          break;
        case ElementType::curve:
          fe.law = ForceLaw::curve;
          fe.curve_d_begin = int(m_.curve_x.size());
          fe.curve_d_count = int(e.force_deflection.size());
          for (auto [x, f] : e.force_deflection) m_.curve_x.push_back(x), m_.curve_f.push_back(f);
          fe.curve_v_begin = int(m_.curve_x.size());
          fe.curve_v_count = int(e.force_velocity.size());
          for (auto [x, f] : e.force_velocity) m_.curve_x.push_back(x), m_.curve_f.push_back(f);
          break;
        case ElementType::bump_stop: fe.law = ForceLaw::bump_stop; break;
        case ElementType::friction:
          // f = 0 (e.g. --set f_friction=0) is no friction: the memoryless law gives F ≡ 0.
          fe.law = e.friction_law == FrictionLaw::stick_slip && e.friction_force > 0 ? ForceLaw::stick_slip_friction
                                                                                       : ForceLaw::coulomb_friction;
          if (fe.velocity_band <= 0) fe.velocity_band = 1e-3;
          break;
      }
      if (law_has_state(fe.law)) fe.internal_state = m_.internal_states++;
      m_.elements.push_back(fe);
      m_.element_names.push_back(e.name);
      m_.element_types.push_back(e.type);
    }
  }

  void build_sketch() {
    std::vector<Model::SketchPoint> pts;
    for (std::size_t b = 0; b < d_.bodies.size(); ++b) pts.push_back({d_.bodies[b].name + ".cg", int(b), d_.bodies[b].position});
    for (std::size_t p = 0; p < d_.points.size(); ++p)
      if (point_body_[p] >= 0) pts.push_back({d_.points[p].name, point_body_[p], point_position_[p]});
    for (const TireDesc& t : d_.tires) {
      const int p = point_index_.at(t.point);
      pts.push_back({"tire:" + t.name, point_body_[std::size_t(p)], point_position_[std::size_t(p)]});
    }
    m_.sketch_rows.resize(Eigen::Index(3 * pts.size()), nf_);
    for (std::size_t i = 0; i < pts.size(); ++i)
      m_.sketch_rows.middleRows(Eigen::Index(3 * i), 3) = point_jacobian(pts[i].body, pts[i].position);
    m_.sketch_points = std::move(pts);
    // Each body's rotation vector over the independent coordinates: what a
    // moment applied to the body works through (solve/excitation.hpp).
    m_.body_rotation_rows.resize(Eigen::Index(3 * d_.bodies.size()), m_.dof());
    for (std::size_t b = 0; b < d_.bodies.size(); ++b)
      m_.body_rotation_rows.middleRows(Eigen::Index(3 * b), 3) = rotation_jacobian(int(b)) * m_.coordinate_map;
  }

  void build_tires() {
    const Eigen::Index nt = Eigen::Index(d_.tires.size());
    m_.tire_rows.resize(nt, m_.dof());
    m_.tire_longitudinal_rows.resize(nt, m_.dof());
    m_.tire_lateral_rows.resize(nt, m_.dof());
    std::vector<double> xs;
    for (Eigen::Index i = 0; i < nt; ++i) {
      const TireDesc& t = d_.tires[std::size_t(i)];
      if (m_.find_tire(t.name) >= 0) fail(t.where, "", fmt::format("tire name '{}' is used twice", t.name));
      const int p = point_of(t.point, t.where, t.where.field + ".point", false);
      const int body = point_body_[std::size_t(p)];
      if (body < 0) fail(t.where, t.where.field + ".point", "a tyre's point must be on a body");
      const Eigen::RowVectorXd row = Eigen::RowVector3d::UnitZ() * point_jacobian(p);
      if (row.norm() < 1e-12)
        fail(t.where, t.where.field + ".point", fmt::format("the tyre's point '{}' cannot move vertically", t.point));
      m_.tire_rows.row(i) = row * m_.coordinate_map;
      // Horizontal forces act at the contact point, `radius` straight below
      // the wheel point (on the same body): a wheel's longitudinal and
      // lateral forces pitch and roll its body about their lever arm.
      const Eigen::Vector3d contact = point_position_[std::size_t(p)] - t.radius * Eigen::Vector3d::UnitZ();
      const Eigen::MatrixXd jc = point_jacobian(body, contact) * m_.coordinate_map;
      m_.tire_longitudinal_rows.row(i) = jc.row(0);
      m_.tire_lateral_rows.row(i) = jc.row(1);
      Tire tire;
      tire.kind = t.kind;
      tire.stiffness = t.stiffness;
      tire.damping = t.damping;
      tire.radius = t.radius;
      tire.track = t.track;
      tire.rolling_resistance = t.rolling_resistance >= 0 ? t.rolling_resistance : d_.road_load.rolling_resistance;
      tire.position = point_position_[std::size_t(p)];
      tire.cams = t.cams;
      tire.contact = t.contact;
      // A slip force with zero stiffness (e.g. --set C=0) is no force: no state.
      for (auto [desc, slip, row_c] : {std::tuple{&t.lateral, &tire.lateral, jc.row(1)},
                                       std::tuple{&t.longitudinal, &tire.longitudinal, jc.row(0)}}) {
        if (!(desc->stiffness > 0)) continue;
        if (row_c.norm() < 1e-12)
          fail(t.where, t.where.field + (slip == &tire.lateral ? ".lateral" : ".longitudinal"),
               fmt::format("the contact point of tyre '{}' cannot move in this direction (no DOF of its body does)",
                           t.name));
        slip->stiffness = desc->stiffness;
        slip->relaxation_length = desc->relaxation_length;
        slip->internal_state = m_.internal_states++;
      }
      if (tire_kind_traits(t.kind).horizontal_contact || tire.lateral.active() || tire.longitudinal.active()) m_.tires_horizontal = true;
      m_.tires.push_back(tire);
      m_.tire_names.push_back(t.name);
      xs.push_back(point_position_[std::size_t(p)].x());
    }
    if (!xs.empty()) {
      const double front = *std::max_element(xs.begin(), xs.end());
      for (std::size_t i = 0; i < xs.size(); ++i) m_.tires[i].offset = front - xs[i];
    }
  }

  void build_channels() {
    std::vector<Eigen::RowVectorXd> rows;
    for (const ChannelDesc& c : d_.channels) {
      if (m_.find_channel(c.name) >= 0) fail(c.where, "", fmt::format("channel name '{}' is used twice", c.name));
      Channel ch;
      ch.name = c.name;
      ch.quantity = c.quantity;
      const bool rotation = !c.body.empty() && int(c.dof) >= 3;
      switch (c.quantity) {
        case ChannelQuantity::displacement: ch.unit = rotation ? "rad" : "m"; break;
        case ChannelQuantity::velocity: ch.unit = rotation ? "rad/s" : "m/s"; break;
        case ChannelQuantity::acceleration: ch.unit = rotation ? "rad/s^2" : "m/s^2"; break;
        case ChannelQuantity::deflection: ch.unit = "m"; break;
        case ChannelQuantity::deflection_rate: ch.unit = "m/s"; break;
        default: ch.unit = "N"; break;
      }
      if (c.quantity == ChannelQuantity::total_tire_force) {
        ch.source = ChannelSource::total_tire;
      } else if (!c.point.empty()) {
        const int p = point_of(c.point, c.where, c.where.field + ".point", false);
        ch.source = ChannelSource::kinematic;
        ch.index = int(rows.size());
        ch.axis = c.axis.normalized();
        rows.push_back(c.axis.transpose() * point_jacobian(p) * m_.coordinate_map);
      } else if (!c.body.empty()) {
        const int b = body_of(c.body, c.where, c.where.field + ".body", false);
        const int col = body_dof_column_[std::size_t(b)][std::size_t(int(c.dof))];
        if (col < 0)
          fail(c.where, c.where.field + ".dof", fmt::format("body '{}' has no active DOF '{}'", c.body, dof_name(c.dof)));
        Eigen::RowVectorXd unit = Eigen::RowVectorXd::Zero(nf_);
        unit[col] = 1.0;
        ch.rotational = rotation;
        ch.axis = rotation ? rotation_axis(c.dof) : Eigen::Vector3d::Unit(int(c.dof));
        ch.source = ChannelSource::kinematic;
        ch.index = int(rows.size());
        rows.push_back(unit * m_.coordinate_map);
      } else if (!c.element.empty()) {
        ch.source = ChannelSource::element;
        ch.index = m_.find_element(c.element);
        if (ch.index < 0) fail(c.where, c.where.field + ".element", fmt::format("undefined element '{}'", c.element));
        if (m_.element_types[std::size_t(ch.index)] == ElementType::rotational && ch.unit == "N") ch.unit = "N*m";
        if (m_.element_types[std::size_t(ch.index)] == ElementType::rotational && ch.unit == "m") ch.unit = "rad";
        if (m_.element_types[std::size_t(ch.index)] == ElementType::rotational && ch.unit == "m/s") ch.unit = "rad/s";
      } else {
        ch.source = ChannelSource::tire;
        ch.index = m_.find_tire(c.tire);
        if (ch.index < 0) fail(c.where, c.where.field + ".tire", fmt::format("undefined tire '{}'", c.tire));
      }
      m_.channels.push_back(ch);
    }
    m_.kinematic_rows.resize(Eigen::Index(rows.size()), m_.dof());
    for (std::size_t i = 0; i < rows.size(); ++i) m_.kinematic_rows.row(Eigen::Index(i)) = rows[i];
  }

  // A coordinate that nothing resists, neither at rest nor in motion (no
  // element or tyre deflects along it), is a rigid-body mode: report the body
  // instead of failing in Newton. A direction resisted only by elements that
  // carry no static load (a series spring–damper, as the lateral force of a
  // relaxation tyre; dampers; friction) is accepted: where no static load
  // acts along it the static solver keeps the design position, and where one
  // does it says so.
  void build_force_kernel() {
    const Eigen::Index n = m_.dof(), ne = m_.element_rows.rows(), nt = m_.tire_rows.rows();
    auto kernel = std::make_shared<ForceKernel>();
    const Eigen::Index rows = ne + (m_.tires_horizontal ? 3 : 1) * nt;
    RowMatrix motion(rows, n);
    if (m_.tires_horizontal)
      motion << m_.element_rows, m_.tire_rows, m_.tire_longitudinal_rows, m_.tire_lateral_rows;
    else
      motion << m_.element_rows, m_.tire_rows;
    Eigen::MatrixXd to_force = motion.transpose();
    to_force.leftCols(ne) *= -1.0;  // an element's force pushes its ends apart: −Eᵀ·F
    // Exact zeros only are left out (sparseView's reference 0): the products
    // are the dense ones' terms, summed in another order.
    kernel->motion_rows = motion.sparseView();
    kernel->force_rows = to_force.sparseView();
    kernel->mass_inverse = m_.mass_inverse.sparseView();
    kernel->motion_rows.makeCompressed();
    kernel->force_rows.makeCompressed();
    kernel->mass_inverse.makeCompressed();
    m_.force_kernel = std::move(kernel);
  }

  void check_support() {
    Eigen::MatrixXd k = tangent_stiffness(m_, Eigen::VectorXd::Zero(m_.dof()));
    for (std::size_t i = 0; i < m_.elements.size(); ++i)
      if (!law_carries_static_load(m_.elements[i].law))
        k += m_.element_rows.row(Eigen::Index(i)).transpose() * m_.element_rows.row(Eigen::Index(i)) *
             element_scale(m_.elements[i]);
    add_slip_springs(m_, k);  // slip forces are series spring–dampers too: motion, not a static load
    // Mass-normalised so the threshold does not depend on units of rotation.
    const Eigen::MatrixXd l = m_.mass.llt().matrixL();
    const Eigen::MatrixXd linv = l.inverse();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(linv * k * linv.transpose());
    const double largest = std::max(eig.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
    for (Eigen::Index i = 0; i < eig.eigenvalues().size(); ++i) {
      if (eig.eigenvalues()[i] > 1e-10 * largest) continue;
      const Eigen::VectorXd z = linv.transpose() * eig.eigenvectors().col(i);
      const std::string dof = dominant_full_dof(m_.coordinate_map * z);
      const std::string body = dof.substr(0, dof.rfind('.'));
      const SourceRef& where = d_.bodies[std::size_t(body_index_.at(body))].where;
      if (eig.eigenvalues()[i] < -1e-10 * largest)
        fail(where, "", fmt::format("body '{}' is unstable along '{}': the stiffness there is negative (a "
                                    "force–deflection curve falling at the static deflection, or a negative "
                                    "stiffness), so a displacement grows instead of being pushed back",
                                    body, dof.substr(dof.rfind('.') + 1)));
      // A stiffness many orders above the rest (ks = 1e308) hides every
      // other one in rounding: say that, not "no support".
      double stiffest = 0, softest = std::numeric_limits<double>::infinity();
      std::string stiffest_name;
      for (std::size_t j = 0; j < m_.elements.size(); ++j) {
        const double kj = m_.elements[j].stiffness;
        if (kj > stiffest) stiffest = kj, stiffest_name = "element '" + m_.element_names[j] + "'";
        if (kj > 0) softest = std::min(softest, kj);
      }
      for (std::size_t j = 0; j < m_.tires.size(); ++j) {
        const double kj = m_.tires[j].stiffness;
        if (kj > stiffest) stiffest = kj, stiffest_name = "tyre '" + m_.tire_names[j] + "'";
        if (kj > 0) softest = std::min(softest, kj);
      }
      if (stiffest > 1e10 * softest)
        fail(where, "", fmt::format("the stiffnesses span more than ten orders of magnitude ({} has {:g}, the softest "
                                    "{:g}): in double precision the motion of body '{}' along '{}' cannot be told "
                                    "from an unsupported one; is {:g} a typing error?",
                                    stiffest_name, stiffest, softest, body, dof.substr(dof.rfind('.') + 1), stiffest));
      fail(where, "", fmt::format("body '{}' has no support along '{}' (a rigid-body mode: no spring, tyre or joint "
                                  "resists this motion)", body, dof.substr(dof.rfind('.') + 1)));
    }
  }
};

}  // namespace

Model compile_model(const ModelDescription& description) { return Compiler(description).compile(); }

Model load_model(const std::string& model, const ParameterOverrides& overrides) {
  return compile_model(load_model_description(model, overrides));
}

}  // namespace roughride
