// The one tokenizer of roughride's line-oriented text readers: CSV and plain
// text profiles, ERD data lines and time-series CSV (road/formats.cpp,
// signal/timeseries.cpp). Fields are views into the line: no allocation per
// line.
#pragma once

#include <charconv>
#include <string_view>
#include <system_error>
#include <vector>

namespace roughride::text {

// Strips spaces, tabs and carriage returns at both ends.
inline std::string_view trim_view(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// The first of `candidates` that occurs in `line`, or 0 (fields separated by
// runs of blanks).
inline char detect_delimiter(std::string_view line, std::string_view candidates) {
  for (char c : candidates)
    if (line.find(c) != std::string_view::npos) return c;
  return 0;
}

// Splits `line` on `delim` (every occurrence separates, so empty fields are
// kept), or on runs of blanks and tabs when delim is 0 or ' ' (no empty
// fields). Fields are not trimmed.
inline void split_fields(std::string_view line, char delim, std::vector<std::string_view>& out) {
  out.clear();
  if (delim && delim != ' ') {
    std::size_t pos = 0;
    for (;;) {
      const std::size_t d = line.find(delim, pos);
      out.push_back(line.substr(pos, d == std::string_view::npos ? std::string_view::npos : d - pos));
      if (d == std::string_view::npos) break;
      pos = d + 1;
    }
    return;
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    out.push_back(line.substr(i, j - i));
    i = j;
  }
}

// A decimal number filling the whole (trimmed) field, optionally signed with
// '+'. "nan" and "inf" parse (callers refuse them with a better message);
// out-of-range values (1e400) do not.
inline bool parse_double(std::string_view field, double& v) {
  field = trim_view(field);
  const char* b = field.data();
  const char* e = b + field.size();
  if (b != e && *b == '+') ++b;
  if (b == e) return false;
  const auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e;
}

}  // namespace roughride::text
