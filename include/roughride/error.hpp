// Error types shared by every part of roughride.
//
// InputError: the user's input is wrong (model file, profile, option). The
// CLI maps it to exit status 2. It carries the file, line and field so the
// message points at the mistake.
// NumericalError: the input parsed but the numbers cannot be trusted (singular
// mass matrix, rigid-body mode, diverging integration, NaN). Exit status 1
// unless the cause is the input, in which case it is an InputError.
#pragma once

#include <stdexcept>
#include <string>

namespace roughride {

class InputError : public std::runtime_error {
 public:
  // line: 1-based; 0 when unknown. field: dotted path such as
  // "elements.susp1.stiffness"; empty when not applicable.
  InputError(std::string file, int line, std::string field, const std::string& message);
  explicit InputError(const std::string& message) : InputError("", 0, "", message) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  // The message without the location prefix.
  const std::string& detail() const { return detail_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string detail_;
};

class NumericalError : public std::runtime_error {
 public:
  explicit NumericalError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace roughride
