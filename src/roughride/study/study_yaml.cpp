#include "study_yaml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace roughride::detail {

StudyYamlReader::StudyYamlReader(std::string file) : file_(std::move(file)) {
  const std::filesystem::path p(file_);
  dir_ = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
}

YAML::Node StudyYamlReader::load(const std::string& text) const {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file_, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
  }
}

std::string StudyYamlReader::where(const YAML::Node& n) const {
  return fmt::format("{}:{}", file_, int(n.Mark().line) + 1);
}

std::string StudyYamlReader::resolve(const std::string& path) const {
  std::error_code ec;
  const std::filesystem::path p = dir_ / path;
  return std::filesystem::path(path).is_relative() && std::filesystem::is_regular_file(p, ec) ? p.string() : path;
}

void StudyYamlReader::check_keys(const YAML::Node& map, const std::string& field,
                             std::initializer_list<const char*> allowed) const {
  if (!map.IsMap()) fail(map, field, "expected a mapping");
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(kv.first, field.empty() ? key : field + "." + key, fmt::format("unknown key '{}' (expected: {})", key, list));
    }
  }
}

double StudyYamlReader::number(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) fail(n, field, "expected a number");
  const std::string& s = n.Scalar();
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(v)) fail(n, field, fmt::format("'{}' is not a finite number", s));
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
