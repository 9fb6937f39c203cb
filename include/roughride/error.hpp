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
#include <string_view>

namespace roughride {

// A piece of an input file for a message: between single quotes, control
// bytes and invalid UTF-8 written as \xNN, cut to `max_chars` characters
// with "…". A message quotes at most that much of a file that failed to
// parse (a file that is not the user's, /etc/shadow named as a table, must
// not be printed), and never raw bytes.
std::string excerpt(std::string_view text, std::size_t max_chars = 40);
// The same without the quotes and without the cut: every byte printable.
std::string printable(std::string_view text);

class InputError : public std::runtime_error {
 public:
  // line: 1-based; 0 when unknown. field: dotted path such as
  // "elements.susp1.stiffness"; empty when not applicable. The field is made
  // printable and cut to 64 characters (it may come from a file's header or
  // keys); the message is made printable (quote a file's text with excerpt()).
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
