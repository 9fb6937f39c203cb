#include "roughride/model/builtin.hpp"

namespace roughride {
const BuiltinModelFile* find_builtin_model(const std::string& name) {
  for (const auto& f : builtin_model_files())
    if (f.name == name) return &f;
  return nullptr;
}
}  // namespace roughride
