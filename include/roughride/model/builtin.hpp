// The built-in models: ordinary model files (models/*.yaml) embedded in the
// binary at build time by cmake/embed_models.cmake.
#pragma once

#include <string>
#include <vector>

namespace roughride {

struct BuiltinModelFile {
  std::string name;  // file name without .yaml, e.g. "quarter-car"
  std::string text;  // the YAML source
};

const std::vector<BuiltinModelFile>& builtin_model_files();
// nullptr when no built-in model has this name.
const BuiltinModelFile* find_builtin_model(const std::string& name);

}  // namespace roughride
