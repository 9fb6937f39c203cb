#include "roughride/io/option_values.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"

namespace roughride {
namespace {
constexpr double kMinSpeedKmh = 0.01, kMaxSpeedKmh = 1000;
double parse_speed_value(const std::string& text, const std::string& option);

}  // namespace

bool parse_number_prefix(const std::string& text, double& value, std::string& rest) {
  std::size_t i = 0;
  while (i < text.size() && (text[i] == ' ' || text[i] == '+' || text[i] == '-')) ++i;
  if (i + 1 < text.size() && text[i] == '0' && (text[i + 1] == 'x' || text[i + 1] == 'X')) return false;
  const char* begin = text.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(value)) return false;
  rest = std::string(end);
  while (!rest.empty() && rest.front() == ' ') rest.erase(rest.begin());
  return true;
}

bool parse_number(const std::string& text, double& value) {
  std::string rest;
  return !text.empty() && text.front() != ' ' && text.back() != ' ' && parse_number_prefix(text, value, rest) &&
         rest.empty();
}

SegmentSpec parse_segment_spec(const std::string& text, const std::string& option) {
  double v = 0;
  std::string unit;
  if (!parse_number_prefix(text, v, unit) || !(v > 0) || !(unit.empty() || unit == "s"))
    throw InputError("", 0, option, fmt::format("'{}' is not a segment length (samples, or seconds as 4s)", text));
  SegmentSpec s;
  if (unit == "s") {
    s.seconds = v;
  } else {
    check_sample_count(v, "a Welch segment", "", 0, option);
    s.samples = std::size_t(std::llround(v));
  }
  return s;
}

std::size_t segment_samples(const std::string& text, double fs, std::size_t n, const std::string& option) {
  if (text.empty()) {
    std::size_t seg = 16;
    while (seg * 2 <= n / 8) seg *= 2;
    return std::min(seg, n);
  }
  const SegmentSpec s = parse_segment_spec(text, option);
  std::size_t seg = s.samples;
  if (s.seconds > 0) {
    check_sample_count(s.seconds * fs, fmt::format("a Welch segment of {:g} s at {:g} Hz", s.seconds, fs), "", 0,
                       option);
    seg = std::size_t(std::llround(s.seconds * fs));
  }
  if (seg < 4) throw InputError("", 0, option, "segment must hold at least 4 samples");
  return std::min(seg, n);
}

double parse_speed(const std::string& text, const std::string& option) {
  if (text.find(',') != std::string::npos)
    throw InputError("", 0, option,
                     fmt::format("'{}' is a list; this verb takes one speed (lists belong to `spectral` and "
                                 "`simulate`)", text));
  return parse_speed_value(text, option);
}

namespace {
double parse_speed_value(const std::string& text, const std::string& option) {
  double v = 0;
  std::string unit;
  if (!parse_number_prefix(text, v, unit))
    throw InputError("", 0, option, fmt::format("'{}' is not a speed (use 90, 90kmh or 25m/s)", text));
  double ms;
  if (unit.empty() || unit == "kmh" || unit == "km/h" || unit == "kph")
    ms = v / 3.6;
  else if (unit == "m/s" || unit == "ms")
    ms = v;
  else
    throw InputError("", 0, option, fmt::format("unknown speed unit '{}' (use km/h or m/s)", unit));
  if (!(ms > 0)) throw InputError("", 0, option, "speed must be positive");
  if (!(ms * 3.6 >= kMinSpeedKmh && ms * 3.6 <= kMaxSpeedKmh))
    throw InputError("", 0, option,
                     fmt::format("speed '{}' is outside {:g} to {:g} km/h", text, kMinSpeedKmh, kMaxSpeedKmh));
  return ms;
}
}  // namespace

std::vector<double> parse_speed_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  for (const auto& part : split_list(text)) out.push_back(parse_speed_value(part, option));
  if (out.empty()) throw InputError("", 0, option, "no speed given");
  return out;
}

std::vector<std::pair<std::string, double>> parse_set_options(const std::vector<std::string>& sets) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    double value = 0;
    std::string rest;
    if (eq == std::string::npos || eq == 0 || !parse_number_prefix(s.substr(eq + 1), value, rest) ||
        !rest.empty())
      throw InputError("", 0, "--set", fmt::format("'{}' is not NAME=VALUE with a number", s));
    out.emplace_back(s.substr(0, eq), value);
  }
  return out;
}

std::pair<double, double> parse_range(const std::string& text, const std::string& option) {
  const auto colon = text.find(':');
  double a = 0, b = 0;
  std::string ra, rb;
  if (colon == std::string::npos || !parse_number_prefix(text.substr(0, colon), a, ra) ||
      !parse_number_prefix(text.substr(colon + 1), b, rb) || !ra.empty() || !rb.empty())
    throw InputError("", 0, option, fmt::format("'{}' is not a range MIN:MAX", text));
  if (!(a < b)) throw InputError("", 0, option, fmt::format("range '{}' must have MIN < MAX", text));
  return {a, b};
}

std::vector<std::string> split_list(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == sep) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

double parse_duration(const std::string& text, const std::string& option) {
  double v = 0;
  std::string unit;
  if (!parse_number_prefix(text, v, unit) || v < 0)
    throw InputError("", 0, option, fmt::format("'{}' is not a duration (use 8h, 30min or 90s)", text));
  if (unit.empty() || unit == "s") return v;
  if (unit == "min" || unit == "m") return v * 60.0;
  if (unit == "h") return v * 3600.0;
  throw InputError("", 0, option, fmt::format("unknown duration unit '{}' (use h, min or s)", unit));
}

void check_count(double count, const std::string& option, const std::string& what) {
  if (!(count > 0) || !(count <= kMaxCount))
    throw InputError("", 0, option,
                     fmt::format("{} {:.4g} {} (at most {:g})", count > kMaxCount ? "too many:" : "not a usable count:",
                                 count, what, kMaxCount));
}

}  // namespace roughride
