// Small text helpers shared by the file readers and spec parsers.
#pragma once

#include <cctype>
#include <string>

namespace roughride {

inline std::string to_lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Strips spaces, tabs and carriage returns (files written on Windows) at both ends.
inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace roughride
