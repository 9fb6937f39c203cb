// The parsed form of a model file: every expression evaluated, every name
// still a name. compile_model() turns it into the immutable Model the solvers
// use. Each item remembers where it came from (file, line, field) so compile
// errors can point at the mistake.
#pragma once

#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "roughride/tire/tire.hpp"

namespace roughride {

struct SourceRef {
  std::string file;   // path, or "builtin:NAME"
  int line = 0;       // 1-based; 0 unknown
  std::string field;  // dotted path, e.g. "elements.susp1.to"
};

// Rigid-body degrees of freedom. Rotations are small angles about the body's
// centre of gravity: roll about +x (right side down positive), pitch nose-up
// positive (a point d ahead of the CG rises by d·pitch), yaw about +z.
enum class Dof { x = 0, y = 1, z = 2, roll = 3, pitch = 4, yaw = 5 };
const char* dof_name(Dof dof);

struct BodyDesc {
  std::string name;
  double mass = 0;                            // kg
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  // kg·m², about the CG: Ixx (roll), Iyy (pitch), Izz (yaw)
  Eigen::Vector3d position = Eigen::Vector3d::Zero(); // m, CG in the vehicle frame
  std::vector<Dof> dofs;                      // active DOFs, in file order
  SourceRef where;
};

struct PointDesc {
  std::string name;
  std::string body;  // body name, or "ground"
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, vehicle frame
  SourceRef where;
};

enum class ElementType {
  spring,                // F = preload + k·d
  damper,                // F = c·v
  spring_damper,         // F = preload + k·d + c·v
  series_spring_damper,  // spring k in series with damper c (internal massless state)
  curve,                 // F = preload + f(d) + g(v), piecewise-linear tables
  bump_stop,             // F = k·(|d| - gap) + c·v beyond the gap, on one side; it never pulls
  friction,              // dry friction f opposing the deformation rate (the Tatra 815 study), see FrictionLaw
  rotational,            // torsional spring/damper between two bodies' rotations about an axis
};
const char* element_type_name(ElementType type);

// Laws of a friction element (docs/model-files.md, docs/engine.md).
enum class FrictionLaw {
  coulomb,     // F = f·tanh(v / v_c): regularised Coulomb, memoryless; creeps at |v| ≤ v_c under loads below f
  stick_slip,  // Dahl bristle model with presliding stiffness σ0: F = σ0·z, z' = v − σ0·|v|·z / f (internal state z)
};

// A force element. Deflection d = axis·(u_from − u_to) (extension positive),
// measured from the design position in the file; F > 0 is tension (pulls the
// two points together). Rotational elements use the rotation vectors of the
// two bodies instead of point displacements (moment > 0 resists).
struct ElementDesc {
  std::string name;
  ElementType type = ElementType::spring;
  std::string from, to;  // points ("ground" allowed for `to`); bodies for rotational
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit vector (rotational: rotation axis)
  double stiffness = 0;   // N/m (N·m/rad)
  double damping = 0;     // N·s/m (N·m·s/rad)
  double preload = 0;     // N, force at d = 0
  double gap = 0;         // m, bump stop clearance
  int side = -1;          // bump stop: -1 engages in compression (d < -gap), +1 in extension
  double friction_force = 0;  // N, Coulomb level f
  FrictionLaw friction_law = FrictionLaw::coulomb;
  double velocity_band = 0;         // m/s, coulomb: regularisation velocity v_c
  double presliding_stiffness = 0;  // N/m, stick_slip: bristle stiffness σ0
  std::vector<std::pair<double, double>> force_deflection;  // (m, N), increasing d
  std::vector<std::pair<double, double>> force_velocity;    // (m/s, N), increasing v
  bool tire_part = false;  // written by a tyre template (the rigid ring's sidewalls): its heat is the tyre's
  SourceRef where;
};

// A joint constrains the relative motion of two bodies at a point: equal
// displacement along the listed components (x, y, z translations; roll,
// pitch, yaw rotations). pin = translations + roll + yaw (hinge about y, in
// the pitch plane), spherical = translations, rigid = all six.
struct JointDesc {
  std::string name;
  std::string body1, body2;  // body2 may be "ground"
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  std::array<bool, 6> constrained{};                   // indexed by Dof
  SourceRef where;
};



// Resistances to the vehicle's forward motion (model file `road_load`), SI:
// used by the forward-motion modes of a simulation (solve/forward.hpp), where
// the speed is a state. At constant speed they are not used.
struct RoadLoad {
  double drag_area = 0;                 // CdA, m²
  double air_density = 1.2;             // ρ, kg/m³
  double rolling_resistance = 0;        // c_rr: rolling-resistance force per newton of tyre load (a tyre may set its own)
  double rolling_resistance_speed = 0;  // s/m: c_rr(v) = c_rr·(1 + k·v)
  double driveline_drag = 0;            // N at the wheels while moving (bearings, gearbox in neutral)
  double driveline_viscous = 0;         // N·s/m: the part of the rotating parts' losses that grows with speed
  double rotating_mass = 0;             // kg, Σ J/r² of the wheels and driveline turning with the road speed
  double drive_radius = 0;              // m, the driven tyres' effective rolling radius: a drive torque
                                        // history's force is torque / drive_radius (0: not given)
};

struct TireDesc {
  std::string name;
  TireKind kind = TireKind::point;
  std::string point;  // the wheel point (on the wheel/axle body): the wheel centre when radius > 0
  TireTrack track = TireTrack::only;
  double stiffness = 0;  // point/enveloping: N/m, radial; footprint: K, N/m per radian of arc
  double damping = 0;    // N·s/m
  double radius = 0;     // m, undeformed; horizontal forces act at the contact point `radius` below the wheel point
  SlipForceDesc lateral, longitudinal;
  CamDesc cams;
  FootprintContact contact = FootprintContact::radial_springs;
  double rolling_resistance = -1;  // c_rr of this tyre; −1: the model's road_load value
  SourceRef where;
};

enum class ChannelQuantity {
  displacement,      // point or body DOF, relative to static equilibrium (m or rad)
  velocity,          // m/s or rad/s
  acceleration,      // m/s² or rad/s²
  deflection,        // element or tyre, dynamic (relative to static)
  deflection_rate,   // element, m/s
  force,             // element: total force (tension +); tyre: total contact force (≥ 0)
  dynamic_force,     // element: force minus static; tyre: k·h + c·h' (= static − contact force)
  total_tire_force,  // sum of all tyres' contact forces
};
const char* channel_quantity_name(ChannelQuantity q);

struct ChannelDesc {
  std::string name;
  ChannelQuantity quantity = ChannelQuantity::acceleration;
  std::string point, body, element, tire;  // exactly one target (none for total_tire_force)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // point channels
  Dof dof = Dof::z;                                 // body channels
  SourceRef where;
};

struct ModelDescription {
  std::string name;
  std::string description;
  std::string file;  // where it was read from
  double gravity = 9.81;  // m/s²
  std::vector<std::pair<std::string, double>> parameters;  // resolved values, file order
  std::vector<BodyDesc> bodies;
  std::vector<PointDesc> points;
  std::vector<ElementDesc> elements;
  std::vector<JointDesc> joints;
  std::vector<TireDesc> tires;
  std::vector<ChannelDesc> channels;
  RoadLoad road_load;
  std::string resolved_yaml;  // the file with parameters resolved (for `model show --json`)
  std::string source_text;    // the file's own text, --set values written over the parameters' (`model show`)
};

// Parameter overrides from --set, applied before expressions are evaluated.
using ParameterOverrides = std::vector<std::pair<std::string, double>>;

// Parses YAML text. `file` is used in messages. Throws InputError.
ModelDescription parse_model(const std::string& yaml_text, const std::string& file,
                             const ParameterOverrides& overrides = {});
// The same content as JSON (mappings → objects, numbers → numbers), for
// `model show --json`.
nlohmann::json yaml_to_json(const std::string& yaml_text);

// MODEL as the CLI takes it: a built-in name or a path to a file.
ModelDescription load_model_description(const std::string& model, const ParameterOverrides& overrides = {});

}  // namespace roughride
