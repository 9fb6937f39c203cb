// The delimited-text reader's parts (CSV and plain-text profiles), shared
// by the whole-file reader (formats.cpp) and the streaming IRI
// (iri_file.cpp): one set of rules for what a line, a number and a regular
// grid are. Private to src/roughride/road/.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/io/tokenizer.hpp"
#include "roughride/road/formats.hpp"
#include "roughride/road/profile.hpp"

namespace roughride::detail {

using text::parse_double;
using text::split_fields;

inline std::string_view trim(std::string_view s) { return text::trim_view(s); }

// Read buffer: 1 MB, or less for a smaller file (a short file needs no
// megabyte to be allocated and cleared).
inline std::size_t buffer_size(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  return ec ? std::size_t(1 << 20) : std::clamp<std::size_t>(std::size_t(size) + 1, 4096, 1 << 20);
}

// Buffered line reader over a FILE*: hands out string_views into its buffer
// (valid until the next call), so parsing allocates nothing per line.
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw InputError(path, 0, "", "cannot open file");
    buf_.resize(buffer_size(path));
  }
  ~LineReader() {
    if (file_) std::fclose(file_);
  }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  bool next(std::string_view& line) {
    for (;;) {
      const char* start = buf_.data() + pos_;
      const void* nl = std::memchr(start, '\n', end_ - pos_);
      if (nl) {
        const std::size_t len = std::size_t(static_cast<const char*>(nl) - start);
        line = std::string_view(start, len);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        pos_ += len + 1;
        ++line_;
        return true;
      }
      if (eof_) {
        if (pos_ == end_) return false;
        line = std::string_view(start, end_ - pos_);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        pos_ = end_;
        ++line_;
        return true;
      }
      // Move the partial line to the front and refill (grow for huge lines).
      const std::size_t rest = end_ - pos_;
      std::memmove(buf_.data(), start, rest);
      pos_ = 0;
      end_ = rest;
      if (end_ == buf_.size()) buf_.resize(buf_.size() * 2);
      const std::size_t got = std::fread(buf_.data() + end_, 1, buf_.size() - end_, file_);
      end_ += got;
      if (got == 0) eof_ = true;
    }
  }
  int line_number() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buf_;
  std::size_t pos_ = 0, end_ = 0;
  bool eof_ = false;
  int line_ = 0;
};

// Upper bound of the number of data rows: lines in the file. A fast first
// pass so the track vectors can be reserved exactly once (growth by doubling
// would transiently hold up to three times the samples).
inline std::size_t count_lines(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, 0, "", "cannot open file");
  std::vector<char> buf(buffer_size(path));
  std::size_t lines = 0, got = 0;
  char last = '\n';
  while ((got = std::fread(buf.data(), 1, buf.size(), f)) > 0) {
    lines += std::size_t(std::count(buf.data(), buf.data() + got, '\n'));
    last = buf[got - 1];
  }
  std::fclose(f);
  return lines + (last != '\n' ? 1 : 0);
}

// Why `field` is not a value (nullptr: it is one, in v).
inline const char* number_problem(std::string_view field, double& v) {
  if (trim(field).empty()) return "empty value";
  if (!parse_double(field, v)) return "is not a number";
  if (!std::isfinite(v)) return "is not a finite number (NaN/inf are not allowed)";
  return nullptr;
}

inline std::string number_message(std::string_view field, const char* problem) {
  if (std::string_view(problem) == "empty value") return problem;
  return fmt::format("{} {}", excerpt(trim(field)), problem);
}

inline double number_or_throw(std::string_view field, const LineReader& in, const std::string& name) {
  double v = 0;
  if (const char* problem = number_problem(field, v))
    throw InputError(in.path(), in.line_number(), name, number_message(field, problem));
  return v;
}

inline std::string implausible_message(double v, double bound, const char* what) {
  return fmt::format("{} {:g} m is implausible (|{}| must not exceed {:g} m; see docs/robustness.md)", what, v, what,
                     bound);
}

// Refuses values beyond the plausibility bounds of limits.hpp (an elevation
// after unit conversion, or a distance): a damaged file or a wrong unit.
inline double plausible_or_throw(double v, double bound, const LineReader& in, const std::string& name,
                                 const char* what) {
  if (!(std::abs(v) <= bound)) throw InputError(in.path(), in.line_number(), name, implausible_message(v, bound, what));
  return v;
}

inline bool is_comment_or_blank(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

// "z_mm", "z [mm]", "z (mm)", "z mm" -> ("z", "mm"); unit empty when none.
inline std::pair<std::string, std::string> split_unit(std::string name) {
  name = std::string(trim(name));
  for (const char* open : {"[", "("}) {
    const auto p = name.find(open);
    if (p != std::string::npos) {
      const auto close = name.find_first_of("])", p);
      const std::string unit = name.substr(p + 1, close == std::string::npos ? std::string::npos : close - p - 1);
      return {std::string(trim(name.substr(0, p))), std::string(trim(unit))};
    }
  }
  const auto us = name.find_last_of("_ ");
  if (us != std::string::npos && length_unit_scale(name.substr(us + 1)) > 0)
    return {name.substr(0, us), name.substr(us + 1)};
  return {name, ""};
}

// Feasible-interval test for a uniform grid: x_i lies within tol of
// x0 + i·d for some d iff the intersection of the intervals
// [(x_i − x0 − tol)/i, (x_i − x0 + tol)/i] is non-empty. O(1) memory, so
// regular files are checked without keeping their x column.
struct GridCheck {
  double x0 = 0, d_lo = -std::numeric_limits<double>::infinity(), d_hi = std::numeric_limits<double>::infinity();
  double tol = 0, last = 0, min_inc = std::numeric_limits<double>::infinity(), max_inc = 0;
  std::size_t n = 0;
  bool regular = true;
  void add(double x) {
    if (n == 0) {
      x0 = last = x;
    } else {
      const double inc = x - last;
      min_inc = std::min(min_inc, inc);
      max_inc = std::max(max_inc, inc);
      // Tolerance: 2 % of the first interval, enough for values printed with
      // few decimals, far below anything that would move the IRI.
      if (n == 1) tol = 0.02 * inc;
      const double i = double(n);
      d_lo = std::max(d_lo, (x - x0 - tol) / i);
      d_hi = std::min(d_hi, (x - x0 + tol) / i);
      if (d_lo > d_hi) regular = false;
      last = x;
    }
    ++n;
  }
  double interval() const {
    const double mean = (last - x0) / double(n - 1);
    return (mean >= d_lo && mean <= d_hi) ? mean : 0.5 * (d_lo + d_hi);
  }
};


// The layout of a delimited profile, from its first data or header line:
// the delimiter, the columns' names, the tracks and the elevation scale.
struct DelimitedLayout {
  char delimiter = 0;
  std::size_t columns = 0;
  std::vector<std::string> names;        // per column (x first)
  std::vector<std::string> track_names;  // "z", or "left", "right"
  double scale = 1;                      // elevation unit to m
  int swap_left_right = 0;               // 1: the file's columns are right, left
  bool header = false;                   // the line was a header, not data
};

DelimitedLayout delimited_layout(std::string_view line, const std::string& path, int line_number,
                                 const ProfileReadOptions& options);

}  // namespace roughride::detail
