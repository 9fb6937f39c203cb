#include "roughride/solve/rig.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <filesystem>
#include <map>

#include "roughride/error.hpp"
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

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

double number(const std::map<std::string, std::string>& kv, const std::string& key, const std::string& spec,
              std::optional<double> fallback = std::nullopt) {
  const auto it = kv.find(key);
  if (it == kv.end()) {
    if (fallback) return *fallback;
    throw InputError("", 0, "--rig", fmt::format("'{}': {}= is required", spec, key));
  }
  double v = 0;
  if (!text::parse_double(it->second, v) || !std::isfinite(v))
    throw InputError("", 0, "--rig", fmt::format("'{}': {}={} is not a number", spec, key, it->second));
  return v;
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
  std::map<std::string, std::string> kv;
  for (const std::string& item : split(spec.substr(colon + 1), ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError("", 0, "--rig", fmt::format("'{}': '{}' is not KEY=VALUE", spec, item));
    kv[item.substr(0, eq)] = item.substr(eq + 1);
  }
  static const std::map<std::string, std::vector<std::string>> known = {
      {"sine", {"f", "amplitude", "duration", "phase", "tyres", "posts"}},
      {"sweep", {"f0", "f1", "amplitude", "duration", "tyres", "posts"}},
      {"step", {"height", "at", "duration", "tyres", "posts"}},
      {"ramp", {"height", "time", "duration", "tyres", "posts"}}};
  for (const auto& [key, value] : kv)
    if (std::find(known.at(kind).begin(), known.at(kind).end(), key) == known.at(kind).end())
      throw InputError("", 0, "--rig", fmt::format("'{}': unknown key '{}' for {} ({})", spec, key, kind,
                                                   fmt::join(known.at(kind), ", ")));
  if (!(rate > 0)) throw InputError("", 0, "--rate", "the rig's sampling rate must be positive");
  std::vector<bool> driven(model.tires.size(), !kv.count("tyres"));
  if (kv.count("tyres"))
    for (const std::string& name : split(kv.at("tyres"), ';')) {
      const auto it = std::find(model.tire_names.begin(), model.tire_names.end(), name);
      if (it == model.tire_names.end())
        throw InputError("", 0, "--rig", fmt::format("'{}': no tyre '{}' (tyres: {})", spec, name,
                                                     fmt::join(model.tire_names, ", ")));
      driven[std::size_t(it - model.tire_names.begin())] = true;
    }
  std::vector<std::string> posts;
  if (kv.count("posts"))
    for (const std::string& name : split(kv.at("posts"), ';')) {
      if (std::find(model.ground_points.begin(), model.ground_points.end(), name) == model.ground_points.end())
        throw InputError("", 0, "--rig", fmt::format("'{}': no ground point '{}' (ground points: {})", spec, name,
                                                     model.ground_points.empty()
                                                         ? std::string("none")
                                                         : fmt::format("{}", fmt::join(model.ground_points, ", "))));
      if (std::find(posts.begin(), posts.end(), name) == posts.end()) posts.push_back(name);
    }
  const double duration = number(kv, "duration", spec, kind == "sine" ? 10.0 : kind == "step" ? 5.0 : std::optional<double>{});
  if (!(duration > 0)) throw InputError("", 0, "--rig", fmt::format("'{}': duration must be positive", spec));
  check_sample_count(duration * rate + 1, fmt::format("rig input of {:g} s at {:g} Hz", duration, rate));
  const std::size_t count = std::size_t(std::floor(duration * rate + 1e-9)) + 1;
  std::vector<double> z(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double t = double(k) / rate;
    if (kind == "sine") {
      z[k] = number(kv, "amplitude", spec) * std::sin(2 * M_PI * number(kv, "f", spec) * t +
                                                     number(kv, "phase", spec, 0.0) * M_PI / 180);
    } else if (kind == "sweep") {
      // Linear chirp: instantaneous frequency f0 + (f1 − f0)·t/T.
      const double f0 = number(kv, "f0", spec), f1 = number(kv, "f1", spec);
      z[k] = number(kv, "amplitude", spec) * std::sin(2 * M_PI * (f0 * t + 0.5 * (f1 - f0) * t * t / duration));
    } else if (kind == "step") {
      z[k] = t >= number(kv, "at", spec, 1.0) ? number(kv, "height", spec) : 0.0;
    } else {
      const double rise = number(kv, "time", spec);
      if (!(rise > 0)) throw InputError("", 0, "--rig", fmt::format("'{}': time must be positive", spec));
      z[k] = number(kv, "height", spec) * std::min(1.0, t / rise);
    }
  }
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
