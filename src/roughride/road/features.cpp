// Deterministic road features (road synthesis) and the simulation lead-in/out.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/io/spec.hpp"

namespace roughride {
namespace {

// Elevation (m) of a single bump of the given shape at u m from its start.
double bump_shape(const RoadFeature& f, double u) {
  const double len = f.length, h = f.height;
  if (u < 0 || u > len) return 0.0;
  if (f.shape == "cosine") return 0.5 * h * (1.0 - std::cos(2.0 * M_PI * u / len));
  if (f.shape == "trapezoid") {
    const double r = f.ramp >= 0 ? f.ramp : 0.25 * len;
    if (r <= 0) return h;
    if (u < r) return h * u / r;
    if (u > len - r) return h * (len - u) / r;
    return h;
  }
  // Circular segment of chord len and height |h|.
  const double ah = std::abs(h);
  if (ah == 0) return 0.0;
  const double radius = (0.25 * len * len + ah * ah) / (2.0 * ah);
  const double d = u - 0.5 * len;
  const double z = std::sqrt(std::max(0.0, radius * radius - d * d)) - (radius - ah);
  return std::copysign(std::max(0.0, z), h);
}

std::vector<std::size_t> selected_tracks(const RoadProfile& road, const RoadFeature& f) {
  std::vector<std::size_t> out;
  if (f.track == "both" || f.track == "all") {
    for (std::size_t i = 0; i < road.tracks.size(); ++i) out.push_back(i);
    return out;
  }
  const int i = road.track_index(f.track);
  if (i < 0) throw InputError("", 0, "track", fmt::format("feature '{}': the profile has no track '{}'", f.spec, f.track));
  out.push_back(std::size_t(i));
  return out;
}

template <class Fn>
void add_over(RoadProfile& road, const RoadFeature& f, double from, double to, Fn fn) {
  const std::size_t n = road.samples();
  if (n == 0) return;
  const double first = std::max(0.0, std::ceil((from - road.x0) / road.dx - 1e-9));
  const double last = std::min(double(n - 1), std::floor((to - road.x0) / road.dx + 1e-9));
  if (last < first) return;
  for (std::size_t t : selected_tracks(road, f))
    for (std::size_t i = std::size_t(first); i <= std::size_t(last); ++i)
      road.tracks[t][i] += fn(road.x0 + double(i) * road.dx);
}

}  // namespace

RoadFeature parse_feature(const std::string& spec) {
  const KeyValueSpec kv = parse_key_values(spec);
  RoadFeature f;
  f.kind = kv.kind;
  f.spec = spec;
  f.shape = kv.text("shape", "cosine");
  f.track = kv.text("track", "both");
  if (f.shape != "cosine" && f.shape != "trapezoid" && f.shape != "circular")
    throw InputError("", 0, "shape", fmt::format("unknown shape '{}' in '{}' (cosine, trapezoid, circular)", f.shape, spec));
  auto need = [&](const std::string& key) {
    if (!kv.has(key)) throw InputError("", 0, key, fmt::format("feature '{}' needs {}=…", spec, key));
    return kv.number(key, 0);
  };
  auto positive = [&](double v, const std::string& key) {
    if (!(v > 0)) throw InputError("", 0, key, fmt::format("must be positive in '{}'", spec));
  };
  if (f.kind == "bump" || f.kind == "pothole") {
    kv.allow_only({"at", "height", "depth", "length", "shape", "ramp", "track"});
    f.at = need("at");
    f.length = need("length");
    positive(f.length, "length");
    if (f.kind == "bump")
      f.height = need("height");
    else
      f.height = -std::abs(kv.has("depth") ? need("depth") : need("height"));
    f.ramp = kv.number("ramp", -1);
    if (f.shape == "trapezoid" && f.ramp > 0.5 * f.length)
      throw InputError("", 0, "ramp", fmt::format("ramp longer than half the bump in '{}'", spec));
  } else if (f.kind == "step") {
    kv.allow_only({"at", "height", "track"});
    f.at = need("at");
    f.height = need("height");
  } else if (f.kind == "ramp") {
    kv.allow_only({"at", "grade", "length", "track"});
    f.at = need("at");
    f.grade = need("grade");
    f.length = kv.number("length", -1);
    if (kv.has("length")) positive(f.length, "length");
  } else if (f.kind == "markers") {
    kv.allow_only({"from", "every", "height", "length", "count", "to", "shape", "ramp", "track"});
    f.at = need("from");
    f.every = need("every");
    f.height = need("height");
    f.length = need("length");
    positive(f.every, "every");
    positive(f.length, "length");
    if (f.length > f.every) throw InputError("", 0, "length", fmt::format("markers overlap in '{}'", spec));
    f.ramp = kv.number("ramp", -1);
    if (kv.has("count")) {
      const double c = need("count");
      if (!(c >= 1) || c != std::floor(c)) throw InputError("", 0, "count", "count must be a positive integer");
      check_sample_count(c, "markers", "", 0, "count");  // before the conversion: 1e30 is no long
      f.count = long(c);
    }
    f.to = kv.number("to", -1);
  } else if (f.kind == "leadin" || f.kind == "leadout") {
    kv.allow_only({"length", "ramp"});
    f.length = kv.number("length", 20.0);
    f.ramp = kv.number("ramp", 10.0);
    if (f.length < 0 || f.ramp < 0) throw InputError("", 0, "length", "lead-in lengths must not be negative");
  } else {
    throw InputError("", 0, "add",
                     fmt::format("unknown feature '{}' (bump, pothole, step, ramp, markers, leadin, leadout)", spec));
  }
  return f;
}

double feature_end(const RoadFeature& f) {
  if (f.kind == "bump" || f.kind == "pothole") return f.at + f.length;
  if (f.kind == "step") return f.at;
  if (f.kind == "ramp") return f.at + std::max(0.0, f.length);
  if (f.kind == "markers") {
    if (f.count > 0) return f.at + double(f.count - 1) * f.every + f.length;
    if (f.to >= 0) return f.to;
    return f.at + f.length;
  }
  return 0.0;
}

void apply_feature(RoadProfile& road, const RoadFeature& f) {
  const double inf = std::numeric_limits<double>::infinity();
  if (f.kind == "bump" || f.kind == "pothole") {
    add_over(road, f, f.at, f.at + f.length, [&](double x) { return bump_shape(f, x - f.at); });
  } else if (f.kind == "step") {
    add_over(road, f, f.at, inf, [&](double) { return f.height; });
  } else if (f.kind == "ramp") {
    const double end = f.length > 0 ? f.at + f.length : inf;
    add_over(road, f, f.at, inf, [&](double x) { return f.grade * (std::min(x, end) - f.at); });
  } else if (f.kind == "markers") {
    const double profile_end = road.x0 + road.length();
    const double stop = f.count > 0 ? f.at + double(f.count - 1) * f.every + 0.5 * f.every
                                    : (f.to >= 0 ? f.to : profile_end);
    // Bounded work: no more markers than the road has samples (a marker
    // spacing far below the sample interval cannot be represented anyway).
    const double markers = std::floor((std::min(stop, profile_end) - f.at) / f.every) + 1;
    if (markers > double(road.samples()) + 1)
      throw InputError("", 0, "every",
                       fmt::format("'{}' places {:.4g} markers on a road of {} samples (dx = {:g} m): make 'every' "
                                   "at least the sample interval",
                                   f.spec, markers, road.samples(), road.dx));
    for (long j = 0;; ++j) {
      const double start = f.at + double(j) * f.every;
      if (start > stop || start > profile_end) break;
      if (f.count > 0 && j >= f.count) break;
      add_over(road, f, start, start + f.length, [&](double x) { return bump_shape(f, x - start); });
    }
  } else if (f.kind == "leadin") {
    add_lead_in(road, f.length, f.ramp);
  } else if (f.kind == "leadout") {
    add_lead_out(road, f.length, f.ramp);
  } else {
    throw InputError("", 0, "add", fmt::format("unknown feature '{}'", f.spec));
  }
}

void add_lead_in(RoadProfile& road, double flat, double ramp) {
  const std::size_t n = road.samples();
  if (n == 0 || !(road.dx > 0)) return;
  check_sample_count(double(n) + (flat + ramp) / road.dx, fmt::format("a lead-in of {:g} m", flat + ramp), "", 0,
                     "length");
  const std::size_t extra = std::size_t(std::llround((flat + ramp) / road.dx));
  if (extra == 0) return;
  for (auto& z : road.tracks) {
    std::vector<double> out(n + extra);
    const double z0 = z.front();
    for (std::size_t j = 0; j < extra; ++j) {
      const double d = double(extra - j) * road.dx;  // distance before the first sample
      out[j] = d >= ramp ? 0.0 : z0 * (1.0 - d / ramp);
    }
    std::copy(z.begin(), z.end(), out.begin() + std::ptrdiff_t(extra));
    z.swap(out);
  }
  road.x0 -= double(extra) * road.dx;
}

void add_lead_out(RoadProfile& road, double flat, double ramp) {
  const std::size_t n = road.samples();
  if (n == 0 || !(road.dx > 0)) return;
  check_sample_count(double(n) + (flat + ramp) / road.dx, fmt::format("a lead-out of {:g} m", flat + ramp), "", 0,
                     "length");
  const std::size_t extra = std::size_t(std::llround((flat + ramp) / road.dx));
  if (extra == 0) return;
  for (auto& z : road.tracks) {
    const double zl = z.back();
    z.reserve(n + extra);
    for (std::size_t j = 1; j <= extra; ++j) {
      const double d = double(j) * road.dx;  // distance after the last sample
      z.push_back(d >= ramp ? 0.0 : zl * (1.0 - d / ramp));
    }
  }
}

}  // namespace roughride
