#include "study_yaml.hpp"

#include "../io/yaml_load.hpp"
#include "roughride/io/option_values.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace roughride::detail {

StudyYamlReader::StudyYamlReader(std::string file, bool allow_outside)
    : file_(std::move(file)), allow_outside_(allow_outside) {
  const std::filesystem::path p(file_);
  dir_ = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
}

YAML::Node StudyYamlReader::load(const std::string& text) const { return load_yaml(text, file_, "study"); }

std::string StudyYamlReader::where(const YAML::Node& n) const {
  return fmt::format("{}:{}", file_, int(n.Mark().line) + 1);
}

std::filesystem::path StudyYamlReader::inside(const std::string& path, const YAML::Node& node,
                                              const std::string& field) const {
  namespace fs = std::filesystem;
  const fs::path given(path);
  const fs::path candidate = given.is_relative() ? dir_ / given : given;
  if (allow_outside_) return candidate;
  const auto refuse = [&](const std::string& why) {
    fail(node, field,
         fmt::format("{} {}: a study names only files in its own folder ({}), since it may come from someone else; "
                     "pass --allow-outside-paths to allow it", excerpt(path), why, dir_.string()));
  };
  if (given.is_absolute()) refuse("is an absolute path");
  const fs::path relative = given.lexically_normal();
  if (!relative.empty() && *relative.begin() == "..") refuse("leads out of the study's folder");
  // A link inside the folder may still lead out of it.
  std::error_code ec;
  const fs::path real_dir = fs::weakly_canonical(fs::absolute(dir_, ec), ec);
  const fs::path real = fs::weakly_canonical(fs::absolute(candidate, ec), ec);
  if (!ec) {
    const fs::path rel = real.lexically_relative(real_dir);
    if (rel.empty() || *rel.begin() == "..") refuse("leads out of the study's folder through a link");
  }
  return candidate;
}

std::string StudyYamlReader::resolve(const std::string& path, const YAML::Node& node, const std::string& field) const {
  std::error_code ec;
  const std::filesystem::path given(path);
  // A built-in model or a generator spec: no folder part, and no such file here.
  if (given.is_relative() && !given.has_parent_path() && !std::filesystem::exists(dir_ / given, ec)) return path;
  return inside(path, node, field).string();
}

std::string StudyYamlReader::resolve_output(const std::string& path, const YAML::Node& node,
                                            const std::string& field) const {
  return inside(path, node, field).string();
}

void StudyYamlReader::check_keys(const YAML::Node& map, const std::string& field,
                             std::initializer_list<const char*> allowed) const {
  if (!map.IsMap()) fail(map, field, "expected a mapping");
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(kv.first, field.empty() ? key : field + "." + key, fmt::format("unknown key {} (expected: {})", excerpt(key), list));
    }
  }
}

double StudyYamlReader::number(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) fail(n, field, "expected a number");
  const std::string& s = n.Scalar();
  double v = 0;
  if (!parse_number(s, v)) fail(n, field, fmt::format("'{}' is not a finite decimal number", s));
  return v;
}

double StudyYamlReader::number_or(const YAML::Node& map, const char* key, const std::string& field,
                              double fallback) const {
  const YAML::Node n = map[key];
  return n.IsDefined() && !n.IsNull() ? number(n, field + "." + key) : fallback;
}

std::string StudyYamlReader::text(const YAML::Node& n, const std::string& field) const {
  if (!n.IsDefined() || n.IsNull()) fail(n, field, "missing");
  if (!n.IsScalar() || n.Scalar().empty()) fail(n, field, "expected a text value");
  return n.Scalar();
}

std::vector<std::string> StudyYamlReader::texts(const YAML::Node& n, const std::string& field) const {
  if (n.IsSequence()) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(text(n[i], fmt::format("{}[{}]", field, i)));
    if (out.empty()) fail(n, field, "empty list");
    return out;
  }
  return {text(n, field)};
}

}  // namespace roughride::detail
