// The values options carry, as text: speeds, durations, ranges, lists,
// NAME=VALUE overrides, and the bound on how much work a count may ask
// for. One parser for every front end (the command line's flags, the
// Python package's keywords, study files); errors name the option.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace roughride {

// A decimal number at the start of `text` (strtod's syntax less
// hexadecimal, which model files refuse too: "0x10" is not 16), finite;
// `rest` is what follows, leading spaces dropped. False when there is none.
bool parse_number_prefix(const std::string& text, double& value, std::string& rest);
// The whole of `text` as a finite decimal number (no spaces, nothing after).
bool parse_number(const std::string& text, double& value);

// A Welch segment as "1024" (samples) or "4s" (seconds).
struct SegmentSpec {
  std::size_t samples = 0;
  double seconds = 0;
};
SegmentSpec parse_segment_spec(const std::string& text, const std::string& option = "--segment");
// The segment in samples at rate fs (Hz) for a record of n samples: empty
// text gives about 8 segments (≈ 15 averages with 50 % overlap), a power of
// two; at least 4 samples, at most n.
std::size_t segment_samples(const std::string& text, double fs, std::size_t n,
                            const std::string& option = "--segment");

// "90" (km/h), "90kmh", "25m/s" -> m/s, between 0.01 and 1000 km/h. Throws
// InputError naming `option`; a list ("15,30") is refused with a pointer to
// the verbs that take lists.
double parse_speed(const std::string& text, const std::string& option = "--speed");
// Comma-separated list of speeds, each as parse_speed.
std::vector<double> parse_speed_list(const std::string& text, const std::string& option = "--speed");
// "NAME=VALUE" strings -> (name, value). Throws InputError on a malformed one.
std::vector<std::pair<std::string, double>> parse_set_options(const std::vector<std::string>& sets);
// "A:B" -> (A, B) with A < B. Throws InputError naming `option`.
std::pair<double, double> parse_range(const std::string& text, const std::string& option);
// Splits "a,b,c" (empty parts dropped).
std::vector<std::string> split_list(const std::string& text, char sep = ',');
// Duration such as "8h", "30min", "90s", "3600" (seconds) -> s.
double parse_duration(const std::string& text, const std::string& option);

// The largest number of samples, bins, points or segments an option may ask
// for: refused before anything is allocated.
inline constexpr double kMaxCount = 1e7;
// Throws InputError naming `option` unless 0 < count <= kMaxCount (count is
// the number the option implies, e.g. length / segment).
void check_count(double count, const std::string& option, const std::string& what);

}  // namespace roughride
