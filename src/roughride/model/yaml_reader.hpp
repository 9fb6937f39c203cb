// The reading machinery shared by the model-file parsers (parse.cpp,
// parse_tire.cpp): the tree's checks before anything reads it (plain keys,
// no duplicates, UTF-8), the parameters and their expressions (muparser) with
// the --set overrides, and the field readers (numbers, text, vectors, axes,
// DOFs, tables) whose every message names the file, line and field; the
// templates and their instances, expanded before the sections are read
// (templates.cpp). Private to the library: not under include/.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/model/description.hpp"

namespace roughride::detail {

// About a hundred times the parameters of the largest built-in model.
constexpr std::size_t kMaxModelParameters = 10'000;

class YamlReader {
 public:
  YamlReader(std::string file, const ParameterOverrides& overrides) : file_(std::move(file)), overrides_(overrides) {}

 protected:
  // The whole tree and the parameters (yaml_reader.cpp).
  void check_tree(const YAML::Node& n, const std::string& path);
  void resolve_parameters(YAML::Node params, ModelDescription& m);
  void check_overrides_used(const std::string& model);
  std::string apply_overrides_to_text(std::string text) const;
  // The instances' entries merged into root's sections, `templates` and
  // `instances` removed (templates.cpp). text_size: the file's length.
  void expand_templates(YAML::Node root, std::size_t text_size);

  // Where a node stands, and the errors that name it. A node expanded from
  // a template stands on its template's line, and its field is prefixed
  // with the instance ("instances.a2 → bodies.a2.mass"; templates.cpp).
  int line(const YAML::Node& n) const { return line_of(n.Mark()); }
  int line_of(const YAML::Mark& mark) const;
  std::string field_of(const YAML::Node& n, const std::string& field) const;
  SourceRef ref(const YAML::Node& n, const std::string& field) const { return {file_, line(n), field_of(n, field)}; }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& field, const std::string& msg) const {
    throw InputError(file_, line(n), field_of(n, field), msg);
  }

  // The field readers (yaml_reader.cpp).
  void check_keys(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> allowed);
  YAML::Node required_map(const YAML::Node& parent, const char* key, const std::string& path);
  std::string name_at(const YAML::Node& n, const std::string& field);
  std::string text_field(const YAML::Node& parent, const char* key, const std::string& path, bool required);
  double evaluate(const std::string& expr, std::set<std::string>* used = nullptr) const;
  double number(YAML::Node n, const std::string& field);
  double optional_number(const YAML::Node& parent, const char* key, const std::string& path, double fallback);
  double required_number(const YAML::Node& parent, const char* key, const std::string& path);
  Eigen::Vector3d vector3(const YAML::Node& n, const std::string& field);
  Eigen::Vector3d axis(const YAML::Node& n, const std::string& field);
  Dof dof(const YAML::Node& n, const std::string& field);
  std::vector<std::pair<double, double>> table(const YAML::Node& n, const std::string& field);

  std::string file_;
  const ParameterOverrides& overrides_;
  std::map<std::string, double> params_;
  // Expressions are replaced by their values only when the tree is emitted:
  // assigning to a yaml-cpp node drops its source position, and later
  // messages about the same field must still name the line.
  std::vector<std::pair<YAML::Node, double>> resolved_;
  // Parameters named by the fields' expressions, and by each parameter's own
  // expression: a --set that reaches no field is refused.
  std::set<std::string> field_uses_;
  std::map<std::string, std::set<std::string>> parameter_uses_;
  // The parameters' value nodes that --set replaces, with the new values.
  std::vector<std::pair<YAML::Node, double>> overridden_nodes_;
  // The expanded entries (templates.cpp): they are read from a text of their
  // own whose positions start at expanded_from_, past the file's; each
  // position maps to the line of the template node it copies and the index
  // of its instance in instance_names_.
  struct Expanded {
    int line = 0;
    std::size_t instance = 0;
  };
  int expanded_from_ = -1;
  std::unordered_map<int, Expanded> expanded_;
  std::vector<std::string> instance_names_;
  friend class TemplateExpansion;
};

// The model-file parser: the entry point and the section parsers
// (parse.cpp), the tyres and the rigid-ring template (parse_tire.cpp), all
// reading through the YamlReader.
class Parser : public YamlReader {
 public:
  using YamlReader::YamlReader;

  ModelDescription parse(const std::string& text);

 private:
  ModelDescription parse_text(const std::string& text);
  BodyDesc parse_body(const YAML::Node& key, const YAML::Node& n);
  PointDesc parse_point(const YAML::Node& key, const YAML::Node& n, const ModelDescription& m);
  ElementDesc parse_element(const YAML::Node& key, const YAML::Node& n);
  JointDesc parse_joint(const YAML::Node& key, const YAML::Node& n, const ModelDescription& m);
  void expand_rigid_ring(const YAML::Node& n, const std::string& path, TireDesc& t, ModelDescription& m);
  TireDesc parse_tire(const YAML::Node& key, const YAML::Node& n, ModelDescription& m);
  ChannelDesc parse_channel(const YAML::Node& key, const YAML::Node& n);
  RoadLoad parse_road_load(const YAML::Node& n);
};

}  // namespace roughride::detail
