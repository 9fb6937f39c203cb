// Model files: the tyres, and the rigid-ring template that expands into a
// ring body, its sidewall springs and a contact under it.
#include <fmt/format.h>

#include <cmath>
#include <string>
#include <utility>

#include "roughride/tire/kinds.hpp"
#include "yaml_reader.hpp"

namespace roughride::detail {

// The rigid-ring tyre as model data (docs/model-files.md "rigid_ring"): a
// ring body `<tyre>.ring` (x, z and its rotation, pitch) at the wheel
// point, held to the wheel's body by sidewall springs and dampers
// (vertical, longitudinal, and rotational about the axle), and the contact
// itself — the residual stiffness `stiffness`, the slip force, the cams —
// moved onto the ring, its contact point `radius` (default the effective
// rolling radius) below the ring's centre. So the ring's x velocity plus
// r_e times its spin is the contact's slip velocity.
void Parser::expand_rigid_ring(const YAML::Node& n, const std::string& path, TireDesc& t, ModelDescription& m) {
  if (!n["ring"]) fail(n, path + ".ring", "a rigid_ring tyre needs its ring (mass, inertia, sidewall stiffness)");
  const YAML::Node r = n["ring"];
  const std::string rp = path + ".ring";
  if (!r.IsMap()) fail(r, rp, "must be a mapping");
  check_keys(r, rp, {"mass", "inertia", "sidewall_vertical", "sidewall_longitudinal", "sidewall_rotational",
                     "damping_ratio", "effective_radius"});
  const double mass = required_number(r, "mass", rp), inertia = required_number(r, "inertia", rp);
  const double kz = required_number(r, "sidewall_vertical", rp), kx = required_number(r, "sidewall_longitudinal", rp);
  const double kr = required_number(r, "sidewall_rotational", rp), zeta = optional_number(r, "damping_ratio", rp, 0.06);
  const double re = required_number(r, "effective_radius", rp);
  for (auto [v, key] : {std::pair{mass, "mass"}, std::pair{inertia, "inertia"}, std::pair{kz, "sidewall_vertical"},
                        std::pair{kx, "sidewall_longitudinal"}, std::pair{kr, "sidewall_rotational"},
                        std::pair{re, "effective_radius"}})
    if (!(v > 0)) fail(r[key], rp + "." + key, "must be positive");
  if (zeta < 0) fail(r["damping_ratio"], rp + ".damping_ratio", "must not be negative");
  const PointDesc* wheel = nullptr;
  for (const PointDesc& p : m.points)
    if (p.name == t.point) wheel = &p;
  if (!wheel) fail(n["point"], path + ".point", fmt::format("undefined point '{}'", t.point));
  if (wheel->body == "ground") fail(n["point"], path + ".point", "a tyre's point must be on a body");
  const std::string wheel_body = wheel->body;
  const Eigen::Vector3d centre = wheel->position;
  BodyDesc body;
  body.name = t.name + ".ring";
  body.mass = mass;
  body.inertia = {0.0, inertia, 0.0};
  body.position = centre;
  body.dofs = {Dof::x, Dof::z, Dof::pitch};
  body.where = t.where;
  m.bodies.push_back(body);
  PointDesc ring_centre;
  ring_centre.name = t.name + ".ring_centre";
  ring_centre.body = body.name;
  ring_centre.position = centre;
  ring_centre.where = t.where;
  m.points.push_back(ring_centre);
  auto sidewall = [&](const char* what, ElementType type, const std::string& from, const std::string& to,
                      const Eigen::Vector3d& axis, double k, double inertia_or_mass) {
    ElementDesc e;
    e.name = t.name + ".sidewall_" + what;
    e.type = type;
    e.from = from;
    e.to = to;
    e.axis = axis;
    e.stiffness = k;
    e.damping = 2 * zeta * std::sqrt(k * inertia_or_mass);  // ζ of the ring on this spring alone
    e.tire_part = true;
    e.where = t.where;
    m.elements.push_back(e);
  };
  sidewall("vertical", ElementType::spring_damper, ring_centre.name, t.point, Eigen::Vector3d::UnitZ(), kz, mass);
  sidewall("longitudinal", ElementType::spring_damper, ring_centre.name, t.point, Eigen::Vector3d::UnitX(), kx, mass);
  // Pitch is a rotation about −y (nose-up positive): the ring's spin against the rim's.
  sidewall("rotational", ElementType::rotational, body.name, wheel_body, -Eigen::Vector3d::UnitY(), kr, inertia);
  t.point = ring_centre.name;
  if (!n["radius"]) t.radius = re;
}

TireDesc Parser::parse_tire(const YAML::Node& key, const YAML::Node& n, ModelDescription& m) {
  TireDesc t;
  t.name = key.as<std::string>();
  const std::string path = "tires." + t.name;
  t.where = ref(key, path);
  if (!n.IsMap()) fail(n, path, "must be a mapping");
  check_keys(n, path, {"kind", "model", "point", "track", "stiffness", "damping", "radius", "lateral", "longitudinal",
                       "cams", "contact", "ring", "rolling_resistance"});
  if (n["kind"] && n["model"]) fail(n["model"], path + ".model", "give the tyre kind once (kind:)");
  // `model:` is the key's old name, kept working.
  const char* kind_key = n["model"] ? "model" : "kind";
  const std::string kind = n[kind_key] ? text_field(n, kind_key, path, false) : "point";
  bool known = false;
  for (const TireKindTraits& k : kTireKinds)
    if (kind == k.name) t.kind = k.kind, known = true;
  const bool ring = kind == "rigid_ring";
  // A rigid ring is a template: a ring body on sidewall springs, with a
  // point (or, given cams, enveloping) contact under it (expand_rigid_ring).
  if (ring) t.kind = n["cams"] ? TireKind::enveloping : TireKind::point, known = true;
  if (!known)
    fail(n[kind_key], path + "." + kind_key,
         fmt::format("unknown tyre kind '{}' (point, footprint, enveloping, rigid_ring)", kind));
  if (n["ring"] && !ring) fail(n["ring"], path + ".ring", "ring applies to kind rigid_ring only");
  t.point = text_field(n, "point", path, true);
  const std::string track = text_field(n, "track", path, false);
  bool track_known = track.empty();
  for (TireTrack k : {TireTrack::left, TireTrack::right, TireTrack::surface})
    if (track == tire_track_name(k)) t.track = k, track_known = true;
  if (!track_known)
    fail(n["track"], path + ".track",
         "must be left, right or surface (the road at the tyre's own lateral position; omit it for the only "
         "track)");
  t.stiffness = required_number(n, "stiffness", path);
  t.damping = optional_number(n, "damping", path, 0);
  t.radius = optional_number(n, "radius", path, 0);
  if (!(t.stiffness > 0)) fail(n["stiffness"], path + ".stiffness", "tyre stiffness must be positive");
  if (t.damping < 0) fail(n["damping"], path + ".damping", "tyre damping must not be negative");
  if (t.radius < 0) fail(n["radius"], path + ".radius", "tyre radius must not be negative");
  if (t.kind == TireKind::footprint && !(t.radius > 0))
    fail(n, path + ".radius", "a footprint tyre needs its undeformed radius (radius: m)");
  if (n["contact"]) {
    if (t.kind != TireKind::footprint) fail(n["contact"], path + ".contact", "contact applies to kind footprint only");
    const std::string c = text_field(n, "contact", path, false);
    if (c == "radial_springs") t.contact = FootprintContact::radial_springs;
    else if (c == "chord") t.contact = FootprintContact::chord;
    else fail(n["contact"], path + ".contact", fmt::format("unknown footprint contact '{}' (radial_springs, chord)", c));
  }
  for (const char* side : {"lateral", "longitudinal"}) {
    if (!n[side]) continue;
    const std::string sp = path + "." + side;
    const YAML::Node s = n[side];
    if (!s.IsMap()) fail(s, sp, "must be a mapping (stiffness, relaxation_length)");
    check_keys(s, sp, {"stiffness", "relaxation_length"});
    SlipForceDesc& f = std::string(side) == "lateral" ? t.lateral : t.longitudinal;
    f.stiffness = required_number(s, "stiffness", sp);
    f.relaxation_length = required_number(s, "relaxation_length", sp);
    if (f.stiffness < 0) fail(s["stiffness"], sp + ".stiffness", "slip stiffness must not be negative");
    if (!(f.relaxation_length > 0))
      fail(s["relaxation_length"], sp + ".relaxation_length", "relaxation length must be positive (m)");
  }
  if (n["rolling_resistance"]) {
    t.rolling_resistance = number(n["rolling_resistance"], path + ".rolling_resistance");
    if (t.rolling_resistance < 0) fail(n["rolling_resistance"], path + ".rolling_resistance", "must not be negative");
  }
  if (ring) expand_rigid_ring(n, path, t, m);
  if (n["cams"] && t.kind != TireKind::enveloping)
    fail(n["cams"], path + ".cams", "cams apply to kind enveloping only");
  if (t.kind == TireKind::enveloping) {
    if (!n["cams"]) fail(n, path + ".cams", "an enveloping tyre needs its cams (half_length, height, exponent, spacing)");
    const YAML::Node c = n["cams"];
    const std::string cp = path + ".cams";
    if (!c.IsMap()) fail(c, cp, "must be a mapping (half_length, height, exponent, spacing)");
    check_keys(c, cp, {"half_length", "height", "exponent", "spacing"});
    t.cams.half_length = required_number(c, "half_length", cp);
    t.cams.height = required_number(c, "height", cp);
    t.cams.exponent = optional_number(c, "exponent", cp, 2.0);
    t.cams.spacing = required_number(c, "spacing", cp);
    if (!(t.cams.half_length > 0)) fail(c["half_length"], cp + ".half_length", "must be positive (m)");
    if (!(t.cams.height > 0)) fail(c["height"], cp + ".height", "must be positive (m)");
    if (!(t.cams.exponent > 1)) fail(c["exponent"], cp + ".exponent", "must be above 1 (2: an ellipse)");
    if (!(t.cams.spacing >= 0)) fail(c["spacing"], cp + ".spacing", "must not be negative (m)");
  }
  return t;
}

}  // namespace roughride::detail
