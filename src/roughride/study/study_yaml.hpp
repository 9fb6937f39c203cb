// The reading machinery of study files (calibrate's STUDY.yaml, and later
// studies): YAML loaded with its errors located, and field readers whose
// every message names the file, the node's line and its dotted field.
// Private to the library: not under include/.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include "roughride/error.hpp"

namespace roughride::detail {

class StudyYamlReader {
 public:
  // allow_outside: whether the study may name files outside its folder
  // (absolute paths, "../", links leading out).
  explicit StudyYamlReader(std::string file, bool allow_outside = false);

 protected:
  // The document; InputError (file, line) when it is not YAML.
  YAML::Node load(const std::string& text) const;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& field, const std::string& msg) const {
    throw InputError(file_, n.IsDefined() ? int(n.Mark().line) + 1 : 0, field, msg);
  }
  std::string where(const YAML::Node& n) const;  // "file:line"
  // Refuses keys outside `allowed` (and a node that is not a mapping).
  void check_keys(const YAML::Node& map, const std::string& field, std::initializer_list<const char*> allowed) const;
  double number(const YAML::Node& n, const std::string& field) const;  // a finite number
  double number_or(const YAML::Node& map, const char* key, const std::string& field, double fallback) const;
  std::string text(const YAML::Node& n, const std::string& field) const;  // a non-empty scalar
  std::vector<std::string> texts(const YAML::Node& n, const std::string& field) const;  // one, or a list
  // A path in the study, taken inside the study's folder: a study is often
  // received from someone else and run elsewhere, so a name that is
  // absolute or leads out of the folder ("../", a link) is refused (field,
  // node) unless allow_outside. A name that is no file there and has no
  // folder part (a built-in model, a generator spec) is returned as it is.
  std::string resolve(const std::string& path, const YAML::Node& node, const std::string& field) const;
  // The same for a file the study writes: always inside the folder.
  std::string resolve_output(const std::string& path, const YAML::Node& node, const std::string& field) const;

  std::string file_;
  std::filesystem::path dir_;
  bool allow_outside_ = false;

 private:
  std::filesystem::path inside(const std::string& path, const YAML::Node& node, const std::string& field) const;
};

}  // namespace roughride::detail
