// Model files: YAML -> ModelDescription.
//
// Every numeric field is either a number or an arithmetic expression of the
// parameters (muparser). Parameters may refer to one another in any order;
// --set overrides replace a parameter's value before anything that depends on
// it is evaluated. Unknown keys are errors (a typo must not silently become a
// default), and every message names the file, line and field.
//
// This file: the entry points and the section parsers (bodies, points,
// elements, joints, channels). The reading machinery they share is
// yaml_reader.hpp/.cpp; the tyres and the rigid-ring template, parse_tire.cpp;
// the templates and instances, expanded into the sections first, templates.cpp.
#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <array>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "roughride/error.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/tire/kinds.hpp"
#include "roughride/model/builtin.hpp"
#include "roughride/model/description.hpp"
#include "../io/yaml_load.hpp"
#include "yaml_reader.hpp"

namespace roughride {

const char* dof_name(Dof dof) {
  static const char* names[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  return names[int(dof)];
}

const char* element_type_name(ElementType type) {
  switch (type) {
    case ElementType::spring: return "spring";
    case ElementType::damper: return "damper";
    case ElementType::spring_damper: return "spring_damper";
    case ElementType::series_spring_damper: return "series_spring_damper";
    case ElementType::curve: return "curve";
    case ElementType::bump_stop: return "bump_stop";
    case ElementType::friction: return "friction";
    case ElementType::rotational: return "rotational";
  }
  return "?";
}

const char* tire_kind_name(TireKind kind) { return tire_kind_traits(kind).name; }

const char* channel_quantity_name(ChannelQuantity q) {
  switch (q) {
    case ChannelQuantity::displacement: return "displacement";
    case ChannelQuantity::velocity: return "velocity";
    case ChannelQuantity::acceleration: return "acceleration";
    case ChannelQuantity::deflection: return "deflection";
    case ChannelQuantity::deflection_rate: return "deflection_rate";
    case ChannelQuantity::force: return "force";
    case ChannelQuantity::dynamic_force: return "dynamic_force";
    case ChannelQuantity::total_tire_force: return "total_tire_force";
  }
  return "?";
}

}  // namespace roughride

namespace roughride::detail {

ModelDescription Parser::parse(const std::string& text) {
  // Anything yaml-cpp throws beyond the syntax errors (a bad conversion, an
  // invalid node) is still the file's fault: name the file and the line.
  try {
    return parse_text(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file_, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(file_, line_of(e.mark), "", "unreadable YAML: " + e.msg);
  }
}

// `road_load`: the resistances to forward motion (description.hpp RoadLoad).
RoadLoad Parser::parse_road_load(const YAML::Node& n) {
  const std::string path = "road_load";
  if (!n.IsMap()) fail(n, path, "must be a mapping");
  check_keys(n, path,
             {"CdA", "rho_air", "crr", "crr_speed", "driveline_drag", "driveline_viscous", "rotating_mass", "drive_radius"});
  auto read = [&](const char* key, double fallback) {
    const double v = optional_number(n, key, path, fallback);
    if (v < 0) fail(n[key], path + "." + key, "must not be negative");
    return v;
  };
  RoadLoad r;
  r.drag_area = read("CdA", 0.0);
  r.air_density = read("rho_air", 1.2);
  r.rolling_resistance = read("crr", 0.0);
  r.rolling_resistance_speed = read("crr_speed", 0.0);
  r.driveline_drag = read("driveline_drag", 0.0);
  r.driveline_viscous = read("driveline_viscous", 0.0);
  r.rotating_mass = read("rotating_mass", 0.0);
  r.drive_radius = read("drive_radius", 0.0);
  if (n["drive_radius"] && !(r.drive_radius > 0))
    fail(n["drive_radius"], path + ".drive_radius", "must be positive (the driven tyres' rolling radius, m)");
  return r;
}

ModelDescription Parser::parse_text(const std::string& text) {
  const YAML::Node root = load_yaml(text, file_, "model file");
  check_tree(root, "");
  if (!root.IsMap()) throw InputError(file_, 1, "", "a model file must be a YAML mapping");
  check_keys(root, "", {"name", "description", "gravity", "parameters", "bodies", "points", "elements",
                        "joints", "tires", "channels", "road_load", "templates", "instances"});
  expand_templates(root, text.size());
  ModelDescription m;
  m.file = file_;
  m.name = text_field(root, "name", "", true);
  m.description = text_field(root, "description", "", false);
  resolve_parameters(root["parameters"], m);
  if (root["gravity"]) m.gravity = number(root["gravity"], "gravity");

  for (const char* section : {"points", "elements", "joints", "tires", "channels"})
    if (root[section] && !root[section].IsMap())
      throw InputError(file_, line(root[section]), section, "must be a mapping of names to entries");
  const YAML::Node bodies = required_map(root, "bodies", "");
  for (auto it = bodies.begin(); it != bodies.end(); ++it) m.bodies.push_back(parse_body(it->first, it->second));
  if (m.bodies.empty()) throw InputError(file_, line(bodies), "bodies", "a model needs at least one body");
  if (root["points"])
    for (auto it = root["points"].begin(); it != root["points"].end(); ++it)
      m.points.push_back(parse_point(it->first, it->second, m));
  if (root["elements"])
    for (auto it = root["elements"].begin(); it != root["elements"].end(); ++it)
      m.elements.push_back(parse_element(it->first, it->second));
  if (root["joints"])
    for (auto it = root["joints"].begin(); it != root["joints"].end(); ++it)
      m.joints.push_back(parse_joint(it->first, it->second, m));
  if (root["tires"])
    for (auto it = root["tires"].begin(); it != root["tires"].end(); ++it)
      m.tires.push_back(parse_tire(it->first, it->second, m));
  if (root["channels"])
    for (auto it = root["channels"].begin(); it != root["channels"].end(); ++it)
      m.channels.push_back(parse_channel(it->first, it->second));
  if (root["road_load"]) m.road_load = parse_road_load(root["road_load"]);
  check_overrides_used(m.name);
  m.source_text = apply_overrides_to_text(text);
  for (auto& [node, value] : resolved_) node = fmt::format("{:.12g}", value);
  YAML::Emitter out;
  out << root;
  m.resolved_yaml = std::string(out.c_str()) + "\n";
  return m;
}

BodyDesc Parser::parse_body(const YAML::Node& key, const YAML::Node& n) {
  BodyDesc b;
  b.name = key.as<std::string>();
  const std::string path = "bodies." + b.name;
  b.where = ref(key, path);
  if (!n.IsMap()) fail(n, path, "must be a mapping");
  check_keys(n, path, {"mass", "inertia", "position", "dofs"});
  b.mass = required_number(n, "mass", path);
  if (!(b.mass > 0)) fail(n["mass"], path + ".mass", fmt::format("mass must be positive (got {})", b.mass));
  if (n["position"]) b.position = vector3(n["position"], path + ".position");
  if (n["inertia"]) {
    const YAML::Node in = n["inertia"];
    if (in.IsMap()) {
      check_keys(in, path + ".inertia", {"roll", "pitch", "yaw"});
      b.inertia = {optional_number(in, "roll", path + ".inertia", 0), optional_number(in, "pitch", path + ".inertia", 0),
                   optional_number(in, "yaw", path + ".inertia", 0)};
    } else {
      b.inertia = vector3(in, path + ".inertia");
    }
    for (int i = 0; i < 3; ++i)
      if (b.inertia[i] < 0) fail(in, path + ".inertia", "inertia must not be negative");
  }
  if (!n["dofs"]) fail(n, path + ".dofs", "missing required field (the active DOFs, e.g. [z, pitch])");
  const YAML::Node d = n["dofs"];
  if (!d.IsSequence() || d.size() == 0) fail(d, path + ".dofs", "must be a non-empty list of x, y, z, roll, pitch, yaw");
  for (std::size_t i = 0; i < d.size(); ++i) {
    const Dof dd = dof(d[i], fmt::format("{}.dofs[{}]", path, i));
    for (Dof prev : b.dofs)
      if (prev == dd) fail(d[i], path + ".dofs", fmt::format("DOF '{}' listed twice", dof_name(dd)));
    if (int(dd) >= 3 && b.inertia[int(dd) - 3] <= 0)
      fail(d[i], path + ".inertia",
           fmt::format("body '{}' has the rotational DOF '{}' but no positive inertia about it (singular mass matrix)",
                       b.name, dof_name(dd)));
    b.dofs.push_back(dd);
  }
  return b;
}

PointDesc Parser::parse_point(const YAML::Node& key, const YAML::Node& n, const ModelDescription& m) {
  PointDesc p;
  p.name = key.as<std::string>();
  const std::string path = "points." + p.name;
  p.where = ref(key, path);
  if (!n.IsMap()) fail(n, path, "must be a mapping");
  check_keys(n, path, {"body", "position", "offset"});
  p.body = text_field(n, "body", path, true);
  if (n["position"] && n["offset"]) fail(n, path, "give either position or offset, not both");
  if (n["position"]) {
    p.position = vector3(n["position"], path + ".position");
  } else if (n["offset"]) {
    const BodyDesc* body = nullptr;
    for (const auto& b : m.bodies)
      if (b.name == p.body) body = &b;
    if (!body)
      fail(n["body"], path + ".body",
           p.body == "ground" ? std::string("a ground point needs a position, not an offset")
                              : fmt::format("undefined body '{}'", p.body));
    p.position = body->position + vector3(n["offset"], path + ".offset");
  } else {
    fail(n, path + ".position", "missing required field (position, or offset from the body's CG)");
  }
  return p;
}

ElementDesc Parser::parse_element(const YAML::Node& key, const YAML::Node& n) {
  ElementDesc e;
  e.name = key.as<std::string>();
  const std::string path = "elements." + e.name;
  e.where = ref(key, path);
  if (!n.IsMap()) fail(n, path, "must be a mapping");
  check_keys(n, path, {"type", "from", "to", "axis", "stiffness", "damping", "preload", "gap", "side", "force",
                       "band", "law", "velocity_band", "presliding_stiffness", "force_deflection",
                       "force_velocity"});
  const std::string type = text_field(n, "type", path, true);
  static const std::map<std::string, ElementType> types = {
      {"spring", ElementType::spring},
      {"damper", ElementType::damper},
      {"spring_damper", ElementType::spring_damper},
      {"series_spring_damper", ElementType::series_spring_damper},
      {"curve", ElementType::curve},
      {"bump_stop", ElementType::bump_stop},
      {"friction", ElementType::friction},
      {"rotational", ElementType::rotational}};
  const auto t = types.find(type);
  if (t == types.end())
    fail(n["type"], path + ".type",
         fmt::format("unknown element type '{}' (spring, damper, spring_damper, series_spring_damper, curve, "
                     "bump_stop, friction, rotational)", type));
  e.type = t->second;
  {
    static const std::map<ElementType, std::vector<std::string>> used = {
        {ElementType::spring, {"stiffness", "preload"}},
        {ElementType::damper, {"damping"}},
        {ElementType::spring_damper, {"stiffness", "damping", "preload"}},
        {ElementType::rotational, {"stiffness", "damping", "preload"}},
        {ElementType::series_spring_damper, {"stiffness", "damping"}},
        {ElementType::curve, {"force_deflection", "force_velocity", "preload"}},
        {ElementType::bump_stop, {"stiffness", "gap", "damping", "side"}},
        {ElementType::friction, {"force", "band", "law", "velocity_band", "presliding_stiffness"}}};
    const auto& ok = used.at(e.type);
    for (const char* k : {"stiffness", "damping", "preload", "gap", "side", "force", "band", "law", "velocity_band",
                          "presliding_stiffness", "force_deflection", "force_velocity"})
      if (n[k] && std::find(ok.begin(), ok.end(), k) == ok.end())
        fail(n[k], path + "." + k, fmt::format("'{}' does not apply to a {} element", k, type));
  }
  e.from = text_field(n, "from", path, true);
  e.to = text_field(n, "to", path, true);
  if (n["axis"]) e.axis = axis(n["axis"], path + ".axis");
  const auto need = [&](const char* k) { return required_number(n, k, path); };
  const auto opt = [&](const char* k, double d) { return optional_number(n, k, path, d); };
  switch (e.type) {
    case ElementType::spring: e.stiffness = need("stiffness"); e.preload = opt("preload", 0); break;
    case ElementType::damper: e.damping = need("damping"); break;
    case ElementType::spring_damper:
    case ElementType::rotational:
      e.stiffness = opt("stiffness", 0);
      e.damping = opt("damping", 0);
      e.preload = opt("preload", 0);
      if (!n["stiffness"] && !n["damping"]) fail(n, path + ".stiffness", "missing required field (stiffness and/or damping)");
      break;
    case ElementType::series_spring_damper:
      e.stiffness = need("stiffness");
      e.damping = need("damping");
      if (!(e.stiffness > 0 && e.damping > 0))
        fail(n, path + ".damping", "a series spring-damper needs positive stiffness and damping");
      break;
    case ElementType::curve:
      if (n["force_deflection"]) e.force_deflection = table(n["force_deflection"], path + ".force_deflection");
      if (n["force_velocity"]) e.force_velocity = table(n["force_velocity"], path + ".force_velocity");
      if (e.force_deflection.empty() && e.force_velocity.empty())
        fail(n, path + ".force_deflection", "a curve element needs force_deflection and/or force_velocity");
      e.preload = opt("preload", 0);
      break;
    case ElementType::bump_stop: {
      e.stiffness = need("stiffness");
      e.gap = need("gap");
      e.damping = opt("damping", 0);
      if (e.gap < 0) fail(n["gap"], path + ".gap", "gap must not be negative");
      const std::string side = n["side"] ? text_field(n, "side", path, false) : "compression";
      if (side == "compression") e.side = -1;
      else if (side == "extension") e.side = +1;
      else fail(n["side"], path + ".side", "must be compression or extension");
      break;
    }
    case ElementType::friction: {
      // Dry friction opposes the deformation rate (the Tatra 815 study). The old
      // deflection band made a conservative saturating spring: refuse it
      // with the way forward rather than reading it as something else.
      if (n["band"])
        fail(n["band"], path + ".band",
             "'band' (a deflection band) no longer applies: dry friction opposes the deformation rate; give "
             "velocity_band (m/s, law coulomb) or law: stick_slip with presliding_stiffness (N/m)");
      e.friction_force = need("force");
      if (!(e.friction_force >= 0)) fail(n["force"], path + ".force", "friction force must not be negative");
      const std::string law = n["law"] ? text_field(n, "law", path, false) : "coulomb";
      if (law == "coulomb") {
        e.friction_law = FrictionLaw::coulomb;
        if (n["presliding_stiffness"])
          fail(n["presliding_stiffness"], path + ".presliding_stiffness",
               "presliding_stiffness applies to law stick_slip only");
        e.velocity_band = opt("velocity_band", 1e-3);
        if (!(e.velocity_band > 0)) fail(n["velocity_band"], path + ".velocity_band", "velocity_band must be positive");
      } else if (law == "stick_slip") {
        e.friction_law = FrictionLaw::stick_slip;
        if (n["velocity_band"])
          fail(n["velocity_band"], path + ".velocity_band", "velocity_band applies to law coulomb only");
        e.presliding_stiffness = need("presliding_stiffness");
        if (!(e.presliding_stiffness > 0))
          fail(n["presliding_stiffness"], path + ".presliding_stiffness", "presliding_stiffness must be positive");
      } else {
        fail(n["law"], path + ".law", fmt::format("unknown friction law '{}' (coulomb, stick_slip)", law));
      }
      break;
    }
  }
  if (e.stiffness < 0) fail(n["stiffness"], path + ".stiffness", "stiffness must not be negative");
  if (e.damping < 0) fail(n["damping"], path + ".damping", "damping must not be negative");
  return e;
}

JointDesc Parser::parse_joint(const YAML::Node& key, const YAML::Node& n, const ModelDescription& m) {
  JointDesc j;
  j.name = key.as<std::string>();
  const std::string path = "joints." + j.name;
  j.where = ref(key, path);
  if (!n.IsMap()) fail(n, path, "must be a mapping");
  check_keys(n, path, {"type", "bodies", "at", "position", "constrain"});
  const std::string type = text_field(n, "type", path, true);
  std::array<bool, 6> c{};
  if (type == "pin") c = {true, true, true, true, false, true};
  else if (type == "spherical") c = {true, true, true, false, false, false};
  else if (type == "rigid") c = {true, true, true, true, true, true};
  else if (type == "custom") c = {};
  else fail(n["type"], path + ".type", fmt::format("unknown joint type '{}' (pin, spherical, rigid, custom)", type));
  if (n["constrain"]) {
    c = {};
    const YAML::Node l = n["constrain"];
    if (!l.IsSequence()) fail(l, path + ".constrain", "must be a list of x, y, z, roll, pitch, yaw");
    for (std::size_t i = 0; i < l.size(); ++i) c[int(dof(l[i], fmt::format("{}.constrain[{}]", path, i)))] = true;
  } else if (type == "custom") {
    fail(n, path + ".constrain", "a custom joint needs the list of constrained components");
  }
  j.constrained = c;
  if (!n["bodies"] || !n["bodies"].IsSequence() || n["bodies"].size() != 2)
    fail(n["bodies"] ? n["bodies"] : n, path + ".bodies", "must be a list of two bodies [a, b] (b may be ground)");
  j.body1 = name_at(n["bodies"][0], path + ".bodies[0]");
  j.body2 = name_at(n["bodies"][1], path + ".bodies[1]");
  if (n["at"] && n["position"]) fail(n, path, "give either at (a point) or position, not both");
  if (n["position"]) {
    j.position = vector3(n["position"], path + ".position");
  } else if (n["at"]) {
    const std::string pname = name_at(n["at"], path + ".at");
    const PointDesc* p = nullptr;
    for (const auto& pt : m.points)
      if (pt.name == pname) p = &pt;
    if (!p) fail(n["at"], path + ".at", fmt::format("undefined point '{}'", pname));
    j.position = p->position;
  } else {
    fail(n, path + ".at", "missing required field (at: a point, or position: [x, y, z])");
  }
  return j;
}

ChannelDesc Parser::parse_channel(const YAML::Node& key, const YAML::Node& n) {
  ChannelDesc c;
  c.name = key.as<std::string>();
  const std::string path = "channels." + c.name;
  c.where = ref(key, path);
  if (!n.IsMap()) fail(n, path, "must be a mapping");
  check_keys(n, path, {"quantity", "point", "body", "element", "tire", "axis", "dof"});
  const std::string q = text_field(n, "quantity", path, true);
  bool found = false;
  for (int i = 0; i <= int(ChannelQuantity::total_tire_force); ++i)
    if (q == channel_quantity_name(ChannelQuantity(i))) {
      c.quantity = ChannelQuantity(i);
      found = true;
    }
  if (!found)
    fail(n["quantity"], path + ".quantity",
         fmt::format("unknown quantity '{}' (displacement, velocity, acceleration, deflection, deflection_rate, "
                     "force, dynamic_force, total_tire_force)", q));
  int targets = 0;
  for (const char* k : {"point", "body", "element", "tire"}) targets += n[k] ? 1 : 0;
  if (c.quantity == ChannelQuantity::total_tire_force) {
    if (targets != 0) fail(n, path, "total_tire_force takes no point, body, element or tire");
    return c;
  }
  if (targets != 1) fail(n, path, "needs exactly one of point, body, element, tire");
  c.point = text_field(n, "point", path, false);
  c.body = text_field(n, "body", path, false);
  c.element = text_field(n, "element", path, false);
  c.tire = text_field(n, "tire", path, false);
  if (n["axis"]) c.axis = axis(n["axis"], path + ".axis");
  if (n["dof"]) c.dof = dof(n["dof"], path + ".dof");
  const bool kinematic = c.quantity == ChannelQuantity::displacement || c.quantity == ChannelQuantity::velocity ||
                         c.quantity == ChannelQuantity::acceleration;
  if (kinematic && c.point.empty() && c.body.empty())
    fail(n, path + ".quantity", fmt::format("'{}' applies to a point or a body", q));
  if (!kinematic && (!c.point.empty() || !c.body.empty()))
    fail(n, path + ".quantity", fmt::format("'{}' applies to an element or a tire", q));
  if (c.quantity == ChannelQuantity::deflection_rate && c.element.empty())
    fail(n, path + ".quantity", "deflection_rate applies to an element");
  if (!c.body.empty() && !n["dof"]) fail(n, path + ".dof", "missing required field for a body channel");
  return c;
}

}  // namespace roughride::detail

namespace roughride {

namespace {
nlohmann::json node_to_json(const YAML::Node& n) {
  if (n.IsMap()) {
    nlohmann::json o = nlohmann::json::object();
    for (auto it = n.begin(); it != n.end(); ++it) o[it->first.as<std::string>()] = node_to_json(it->second);
    return o;
  }
  if (n.IsSequence()) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : n) a.push_back(node_to_json(e));
    return a;
  }
  if (!n.IsScalar()) return nullptr;
  const std::string& s = n.Scalar();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (!s.empty() && end && *end == '\0' && s.find_first_of("xX") == std::string::npos) return v;
  return s;
}
}  // namespace

nlohmann::json yaml_to_json(const std::string& yaml_text) { return node_to_json(YAML::Load(yaml_text)); }

ModelDescription parse_model(const std::string& yaml_text, const std::string& file, const ParameterOverrides& overrides) {
  return detail::Parser(file, overrides).parse(yaml_text);
}

ModelDescription load_model_description(const std::string& model, const ParameterOverrides& overrides) {
  if (const BuiltinModelFile* builtin = find_builtin_model(model))
    return parse_model(builtin->text, "builtin:" + builtin->name, overrides);
  std::error_code ec;
  if (!std::filesystem::exists(model, ec)) {
    std::string names;
    for (const auto& f : builtin_model_files()) names += (names.empty() ? "" : ", ") + f.name;
    throw InputError(model, 0, "", fmt::format("no such model file, and no built-in model of that name (built-in: {})", names));
  }
  TextFileRule rule;
  rule.max_bytes = kMaxYamlFileBytes;
  rule.text_only = true;
  rule.what = "model file";
  return parse_model(read_text_file(model, rule), model, overrides);
}

}  // namespace roughride
