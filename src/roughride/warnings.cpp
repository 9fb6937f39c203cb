#include "roughride/warnings.hpp"

#include <iostream>
#include <utility>

namespace roughride {
namespace {
thread_local WarningCollector* current = nullptr;
}  // namespace

WarningCollector::WarningCollector() : outer_(current) { current = this; }

WarningCollector::~WarningCollector() { current = outer_; }

std::vector<std::string> WarningCollector::take() { return std::exchange(warnings_, {}); }

void warn(const std::string& text) {
  if (current) {
    current->warnings_.push_back(text);
    return;
  }
  std::cerr << "roughride: warning: " << text << "\n";
}

}  // namespace roughride
