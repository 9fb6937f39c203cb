#include "roughride/solve/rig.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <filesystem>
#include <functional>
#include <map>

#include "roughride/error.hpp"
#include "roughride/io/spec.hpp"
#include "roughride/io/tokenizer.hpp"
#include "roughride/limits.hpp"

namespace roughride {

RoadProfile rig_histories(const CsvTable& table) {
  const std::string time = time_column_name(table);
  if (time.empty())
    throw InputError(table.source, 0, "t", "a rig file needs a time column 't' (s), then one column per tyre (m)");
  const Sampling sampling = table_sampling(table, std::nullopt);
  RoadProfile p;
  p.source = table.source;
  p.x0 = sampling.t0;
  p.dx = 1.0 / sampling.fs;
  for (std::size_t c = 0; c < table.names.size(); ++c) {
    if (table.names[c] == time) continue;
    for (std::size_t r = 0; r < table.rows(); ++r)
      if (!(std::abs(table.columns[c][r]) <= kMaxElevation))
        throw InputError(table.source, table.lines[r], table.names[c],
                         fmt::format("displacement {:.6g} m is not plausible", table.columns[c][r]));
    p.track_names.push_back(table.names[c]);
    p.tracks.push_back(table.columns[c]);
  }
  if (p.tracks.empty()) throw InputError(table.source, 0, "", "no tyre or post columns besides the time");
  if (p.samples() < 2) throw InputError(table.source, 0, time, "a rig history needs at least two samples");
  return p;
}

namespace {

// The names of a `tyres=` or `posts=` list, separated by ';'.
std::vector<std::string> names_in(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ';');)
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

RoadProfile load_rig_inputs(const std::string& spec, const Model& model, double rate) {
  const auto colon = spec.find(':');
  const std::string kind = colon == std::string::npos ? "" : spec.substr(0, colon);
  if (kind != "sine" && kind != "sweep" && kind != "step" && kind != "ramp") {
    std::error_code ec;
    if (colon != std::string::npos && !std::filesystem::exists(spec, ec))
      throw InputError("", 0, "--rig",
                       fmt::format("'{}': unknown rig input (sine:, sweep:, step:, ramp: or a CSV file)", spec));
    return rig_histories(read_csv_table(spec));
  }
  const KeyValueSpec kv = parse_key_values(spec);
  static const std::map<std::string, std::vector<std::string>> known = {
      {"sine", {"f", "amplitude", "duration", "phase", "tyres", "posts"}},
      {"sweep", {"f0", "f1", "amplitude", "duration", "tyres", "posts"}},
      {"step", {"height", "at", "duration", "tyres", "posts"}},
      {"ramp", {"height", "time", "duration", "tyres", "posts"}}};
  try {
    kv.allow_only(known.at(kind));
  } catch (const InputError& e) {
    throw InputError("", 0, "--rig", e.detail());
  }
  if (!(rate > 0)) throw InputError("", 0, "--rate", "the rig's sampling rate must be positive");
  std::vector<bool> driven(model.tires.size(), !kv.has("tyres"));
  if (kv.has("tyres"))
    for (const std::string& name : names_in(kv.text("tyres"))) {
      const auto it = std::find(model.tire_names.begin(), model.tire_names.end(), name);
      if (it == model.tire_names.end())
        throw InputError("", 0, "--rig", fmt::format("'{}': no tyre '{}' (tyres: {})", spec, name,
                                                     fmt::join(model.tire_names, ", ")));
      driven[std::size_t(it - model.tire_names.begin())] = true;
    }
  std::vector<std::string> posts;
  if (kv.has("posts"))
    for (const std::string& name : names_in(kv.text("posts"))) {
      if (std::find(model.ground_points.begin(), model.ground_points.end(), name) == model.ground_points.end())
        throw InputError("", 0, "--rig", fmt::format("'{}': no ground point '{}' (ground points: {})", spec, name,
                                                     model.ground_points.empty()
                                                         ? std::string("none")
                                                         : fmt::format("{}", fmt::join(model.ground_points, ", "))));
      if (std::find(posts.begin(), posts.end(), name) == posts.end()) posts.push_back(name);
    }
  const auto number = [&](const char* key, std::optional<double> fallback = std::nullopt) {
    return fallback ? kv.number(key, *fallback) : kv.required(key, "--rig");
  };
  const double duration = number("duration", kind == "sine" ? 10.0 : kind == "step" ? 5.0 : std::optional<double>{});
  if (!(duration > 0)) throw InputError("", 0, "--rig", fmt::format("'{}': duration must be positive", spec));
  check_sample_count(duration * rate + 1, fmt::format("rig input of {:g} s at {:g} Hz", duration, rate));
  const std::size_t count = std::size_t(std::floor(duration * rate + 1e-9)) + 1;
  // Each input's parameters, read once.
  std::function<double(double)> input;  // m at t (s)
  if (kind == "sine") {
    const double amplitude = number("amplitude"), f = number("f"), phase = number("phase", 0.0) * M_PI / 180;
    input = [=](double t) { return amplitude * std::sin(2 * M_PI * f * t + phase); };
  } else if (kind == "sweep") {
    // Linear chirp: instantaneous frequency f0 + (f1 − f0)·t/T.
    const double f0 = number("f0"), f1 = number("f1"), amplitude = number("amplitude");
    input = [=](double t) { return amplitude * std::sin(2 * M_PI * (f0 * t + 0.5 * (f1 - f0) * t * t / duration)); };
  } else if (kind == "step") {
    const double at = number("at", 1.0), height = number("height");
    input = [=](double t) { return t >= at ? height : 0.0; };
  } else {
    const double rise = number("time");
    if (!(rise > 0)) throw InputError("", 0, "--rig", fmt::format("'{}': time must be positive", spec));
    const double height = number("height");
    input = [=](double t) { return height * std::min(1.0, t / rise); };
  }
  std::vector<double> z(count);
  for (std::size_t k = 0; k < count; ++k) z[k] = input(double(k) / rate);
  RoadProfile p;
  p.source = spec;
  p.dx = 1.0 / rate;
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    p.track_names.push_back(model.tire_names[i]);
    p.tracks.push_back(driven[i] ? z : std::vector<double>(count, 0.0));
  }
  for (const std::string& post : posts) {
    p.track_names.push_back(post);
    p.tracks.push_back(z);
  }
  return p;
}

bool rig_drives_ground_points(const Model& model, const RoadProfile& histories) {
  for (const std::string& column : histories.track_names)
    if (std::find(model.ground_points.begin(), model.ground_points.end(), column) != model.ground_points.end())
      return true;
  return false;
}

}  // namespace roughride
