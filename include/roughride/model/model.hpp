// The compiled model: immutable data that every solver reads.
//
// Coordinates. The full coordinates q are the active DOFs of all bodies,
// small displacements from the design position written in the model file.
// Joints are linear constraints G·q = 0, eliminated once here: q = N·z, where
// z are the independent coordinates (a subset of q chosen so that joints
// remove translations of later bodies first). All matrices below are in z.
//
// Kinematics are linear (small displacements about the design position): a
// point's displacement, an element's deflection and a tyre's vertical
// displacement are each a row vector times z, stored contiguously.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "roughride/model/description.hpp"

namespace roughride {

struct ForceKernel;  // model/force_kernel.hpp

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The laws of include/roughride/model/element_law.hpp.
enum class ForceLaw : std::uint8_t {
  linear,               // preload + k·d + c·v (springs, dampers, rotational elements)
  series,               // k in series with c: F = k·(d − s), s' = F / c
  curve,                // preload + f(d) + g(v), piecewise linear, linear extrapolation
  bump_stop,            // k·(d ∓ gap) + c·v beyond the gap on its side, 0 inside; only pushes
  coulomb_friction,     // f·tanh(v / v_c)
  stick_slip_friction,  // Dahl: F = σ0·s, s' = v − σ0·|v|·s / f
};

struct ForceElement {
  ForceLaw law = ForceLaw::linear;
  double stiffness = 0, damping = 0, preload = 0;  // N/m, N·s/m, N (rotational: N·m/rad, N·m·s/rad, N·m)
  double gap = 0;                                  // m
  int side = -1;                                   // bump stop side
  double friction_force = 0;                       // N, Coulomb level f
  double velocity_band = 0;                        // m/s, coulomb_friction: v_c
  double presliding_stiffness = 0;                 // N/m, stick_slip_friction: σ0
  int curve_d_begin = 0, curve_d_count = 0;        // into Model::curve_x / curve_f
  int curve_v_begin = 0, curve_v_count = 0;
  int internal_state = -1;                         // laws with memory: index into the internal states
  bool tire_part = false;                          // a rigid ring's sidewall: its heat counts as the tyre's
};

enum class ChannelSource : std::uint8_t { kinematic, element, tire, total_tire };

struct Channel {
  std::string name;
  ChannelQuantity quantity = ChannelQuantity::acceleration;
  ChannelSource source = ChannelSource::kinematic;
  int index = -1;  // kinematic: row of Model::kinematic_rows; element/tire: its index
  std::string unit;
  // Kinematic channels: the measured direction in the vehicle frame, a unit
  // vector (a point's axis, a body translation's axis, or a rotation's axis
  // with `rotational`); zero for element and tyre channels. What the ISO
  // 2631-1 weighting of an acceleration channel is chosen from.
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  bool rotational = false;
};

// Static equilibrium under gravity on a road of given elevation under each tyre.
struct StaticState {
  Eigen::VectorXd z;                   // independent coordinates
  Eigen::VectorXd internal;            // element internal states (series dampers, friction bristles)
  Eigen::VectorXd element_deflection;  // m (rad)
  Eigen::VectorXd element_force;       // N (N·m)
  Eigen::VectorXd tire_deflection;     // m: wheel minus road (negative = compressed)
  Eigen::VectorXd tire_load;           // N, contact force (≥ 0)
  Eigen::VectorXd road_elevation;      // m, under each tyre
};

struct Model {
  std::string name;
  std::string description;
  std::string source;  // file it came from
  double gravity = 9.81;
  std::vector<std::pair<std::string, double>> parameters;

  // Bodies and full coordinates.
  std::vector<std::string> body_names;
  std::vector<double> body_mass;                // kg
  std::vector<std::string> full_dof_names;      // "body.dof"
  Eigen::VectorXd full_inertia;                 // kg or kg·m² per full coordinate (the diagonal mass matrix)
  Eigen::MatrixXd coordinate_map;               // N: q = N·z (full × independent)
  std::vector<std::string> dof_names;           // names of the independent coordinates
  double total_mass = 0;                        // kg

  // Dynamics in independent coordinates.
  Eigen::MatrixXd mass;          // Nᵀ·M·N, kg
  Eigen::MatrixXd mass_inverse;  // its inverse (dense: models are small)
  Eigen::VectorXd gravity_force; // Nᵀ·Q_gravity, N

  // Force elements (structure of arrays: one row per element).
  std::vector<std::string> element_names;
  std::vector<ElementType> element_types;
  std::vector<ForceElement> elements;
  RowMatrix element_rows;  // deflection d = row·z
  // Element ends on a point of `ground` (not `ground` itself): a rig may
  // drive such a point vertically (a seven-post rig's body posts, solve/rig.hpp),
  // and the element's deflection then gains coefficient·u, u the point's
  // vertical displacement (m): d = axis·(u_from − u_to), so coefficient is
  // +axis_z for a `from` end and −axis_z for a `to` end.
  struct GroundEnd {
    int element = -1;
    std::string point;
    double coefficient = 0;
  };
  std::vector<GroundEnd> ground_ends;  // in element order; ends with axis_z = 0 left out
  std::vector<std::string> ground_points;  // every point on `ground`, in file order
  std::vector<double> curve_x, curve_f;
  int internal_states = 0;  // elements' and tyres' internal states (each names its own index)

  // Tyres.
  std::vector<std::string> tire_names;
  std::vector<Tire> tires;
  // Contact kinematics, 3 rows per tyre: the wheel point's vertical
  // displacement (the contact point's is the same: it lies straight below)
  // and the contact point's longitudinal and lateral displacement.
  RowMatrix tire_rows;               // vertical = row·z
  RowMatrix tire_longitudinal_rows;  // x of the contact point = row·z
  RowMatrix tire_lateral_rows;       // y of the contact point = row·z
  bool tires_horizontal = false;     // some tyre has a horizontal force (footprint, enveloping, slip)

  // The force kernel's stacked forms (model/force_kernel.hpp), derived
  // from the rows above once at compile time; immutable, so copies of a
  // model share them.
  std::shared_ptr<const ForceKernel> force_kernel;

  // Forward motion (used when the speed is a state).
  RoadLoad road_load;

  // Output channels.
  std::vector<Channel> channels;
  RowMatrix kinematic_rows;  // for kinematic channels: value = row·(z − z_static) (or its derivatives)

  // Equilibrium on a flat road at zero elevation.
  StaticState static_state;

  // Geometry for drawing (side views of mode shapes): each body's CG
  // ("<body>.cg"), every point on a body, and each tyre's wheel point
  // ("tire:<name>", in tyre order), with the point's displacement as rows over
  // the full coordinates, the space of a Mode's shape: 3 rows per point
  // (x, y, z), displacement = row · q (small motions).
  struct SketchPoint {
    std::string name;
    int body = -1;  // index into body_names
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, vehicle frame
  };
  std::vector<SketchPoint> sketch_points;
  RowMatrix sketch_rows;  // (3·points) × full coordinates
  // Per body (body_names order), 3 rows: its small rotation vector (rad,
  // about x, y, z of the vehicle frame) = rows · z, independent coordinates.
  RowMatrix body_rotation_rows;

  int dof() const { return int(mass.rows()); }
  int state_size() const { return 2 * dof() + internal_states + 1; }  // z, z', internal, travelled distance
  int find_channel(const std::string& name) const;
  int find_tire(const std::string& name) const;
  int find_element(const std::string& name) const;
};

// Compiles a description. Throws InputError (with file, line, field) for
// undefined names, singular mass matrices and unsupported bodies.
Model compile_model(const ModelDescription& description);
// MODEL as the CLI takes it (built-in name or file), parsed and compiled.
Model load_model(const std::string& model, const ParameterOverrides& overrides = {});

}  // namespace roughride
