#include "roughride/io/text.hpp"
#include "roughride/road/load.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/road/formats.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/io/spec.hpp"

namespace roughride {
namespace {


// Whether `path` names a regular file. Never throws: a --road string of 300
// characters (a long spec, ENAMETOOLONG) is simply not a file.
bool is_file(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

std::string extension(const std::string& path) {
  return to_lower(std::filesystem::path(path).extension().string());
}

ProfileReadOptions read_options(const RoadLoadOptions& o) {
  ProfileReadOptions r;
  r.units = o.units;
  r.strict = o.strict;
  r.resample_dx = o.resample_dx;
  r.lateral_offsets = o.lateral_offsets;
  r.tracks = o.tracks;
  r.track_width = o.track_width;
  return r;
}

std::pair<double, double> parse_band(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw InputError("", 0, "band", fmt::format("'{}' is not NMIN:NMAX", text));
  const double a = parse_number(text.substr(0, colon), "band");
  const double b = parse_number(text.substr(colon + 1), "band");
  if (!(a >= 0 && b > a)) throw InputError("", 0, "band", fmt::format("band '{}' needs 0 <= NMIN < NMAX", text));
  return {a, b};
}

void apply_features(RoadProfile& road, const std::vector<RoadFeature>& features) {
  // Lead-in/out last, so feature positions refer to the road's own distances.
  for (const auto& f : features)
    if (f.kind != "leadin" && f.kind != "leadout") apply_feature(road, f);
  for (const auto& f : features)
    if (f.kind == "leadin" || f.kind == "leadout") apply_feature(road, f);
}

// A generator with absurd parameters (G0=1e300) or a feature (ramp grade
// 1e308) must not hand inf or 1e300 m to the IRI: the same bound as the
// readers' (limits.hpp).
void check_plausible(const RoadProfile& road, const std::string& spec) {
  for (std::size_t t = 0; t < road.tracks.size(); ++t)
    for (std::size_t i = 0; i < road.tracks[t].size(); ++i) {
      const double z = road.tracks[t][i];
      if (!(std::abs(z) <= kMaxElevation))
        throw InputError("", 0, "road",
                         fmt::format("'{}' gives an elevation of {:g} m at x = {:g} m (track {}); |z| must not "
                                     "exceed {:g} m",
                                     spec, z, road.x0 + double(i) * road.dx,
                                     t < road.track_names.size() ? road.track_names[t] : std::to_string(t),
                                     kMaxElevation));
    }
}

}  // namespace

RoadProfile read_profile_file(const std::string& path, const RoadLoadOptions& options) {
  if (const std::string why = not_a_regular_file(path); !why.empty()) throw InputError(path, 0, "", why);
  const std::string ext = extension(path);
  const ProfileReadOptions ro = read_options(options);
  if (ext == ".erd") return read_erd_profile(path, ro);
  if (ext == ".crg") return read_crg_profile(path, ro);
  return read_csv_profile(path, ro);
}

std::string generator_spec(const std::string& psd) {
  const std::string spec = psd.empty() ? "flat" : psd;
  if (is_psd_spec(spec) || to_lower(spec) == "flat") return spec;
  if (is_file(spec)) return "table:" + spec;  // a CSV file of n, Gd
  (void)parse_psd_spec(spec);                 // throws the informative message
  return spec;
}

RoadProfile load_road(const std::string& spec, const RoadLoadOptions& options) {
  // 0 takes the default; anything else must be a length (a negative or NaN
  // length silently taking the default would hide a typing error).
  if (options.length != 0 && !(options.length > 0 && std::isfinite(options.length)))
    throw InputError("", 0, "--length",
                     fmt::format("{:g} is not a length: a positive number of metres (0 or none takes the default)",
                                 options.length));
  if (!(options.dx > 0 && options.dx <= kMaxSampleInterval))
    throw InputError("", 0, "--dx",
                     fmt::format("{:g} is not a sample interval: more than 0 and at most {:g} m", options.dx,
                                 kMaxSampleInterval));
  std::vector<RoadFeature> features;
  for (const auto& f : options.add_features) features.push_back(parse_feature(f));

  RoadProfile road;
  if (is_file(spec)) {
    road = read_profile_file(spec, options);
  } else if (to_lower(spec) == "flat") {
    double length = options.length;
    if (!(length > 0)) {
      // A feature-only road needs no 1000 m: cover the features and 20 m more.
      double end = 0;
      for (const auto& f : features) end = std::max(end, feature_end(f));
      length = std::max(100.0, end + 20.0);
    }
    road = flat_profile(length, options.dx, options.tracks);
  } else if (is_psd_spec(spec)) {
    const RoadPsd psd = parse_psd_spec(spec);
    GenerateOptions g;
    g.length = options.length > 0 ? options.length : 1000.0;
    g.dx = options.dx;
    g.tracks = options.tracks;
    g.seed = options.seed;
    g.method = options.method.empty() ? "fft" : options.method;
    if (options.tracks == 2) g.coherence = parse_coherence(options.coherence, options.track_width);
    if (!options.band.empty()) std::tie(g.n_min, g.n_max) = parse_band(options.band);
    road = generate_profile(psd, g);
    road.source = spec;
  } else {
    const bool looks_like_file = spec.find('.') != std::string::npos || spec.find('/') != std::string::npos;
    if (const std::string why = not_a_regular_file(spec); why != "no such file" || looks_like_file)
      throw InputError(spec, 0, "", why.empty() ? "no such file" : why);
    throw InputError("", 0, "road",
                     fmt::format("'{}' is neither a profile file nor a generator spec (iso8608:C, iso8608:Gd=…, "
                                 "powerlaw:G0=…, hac:…, flat)",
                                 spec));
  }
  if (!is_file(spec) && road.tracks.size() == 2)  // generated: the tracks lie where they were made for
    road.track_offsets = {0.5 * options.track_width, -0.5 * options.track_width};
  apply_features(road, features);
  check_plausible(road, spec);
  return road;
}

}  // namespace roughride
