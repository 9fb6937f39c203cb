// One entry point for every kind of ROAD the CLI and the simulator accept:
// a profile file or a generator spec.
// Implementation: src/roughride/road/load.cpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "roughride/road/profile.hpp"

namespace roughride {

struct RoadLoadOptions {
  double length = 0;      // m, for generator specs (0 = a default of 1000 m)
  double dx = 0.05;       // m, generator sample interval
  std::uint64_t seed = 1; // generator seed
  int tracks = 1;         // generator track count (1 or 2); CRG: profiles sampled
  std::string coherence = "none"; double track_width = kDefaultTrackWidth;  // for two-track generation (m)
  std::string units;      // "" (auto/default m), "m", "mm" for CSV/plain text (elevations only)
  bool strict = false;    // refuse irregular spacing instead of resampling with a warning
  std::vector<std::string> add_features;  // e.g. "bump:at=50,height=0.08,length=3.7"
  // Additions:
  double resample_dx = 0;               // m, interval for irregular files (0 = mean spacing)
  std::vector<double> lateral_offsets;  // m, v of the profiles taken from a .crg (positive
                                        // left); empty: 0 for one track, ±track_width/2 for two
  std::string band;                     // "NMIN:NMAX" cycles/m for generators ("" = default)
  std::string method = "fft";           // generator method: fft | filter (hac)
};

// ROAD spec: a file (.csv, .erd, .crg, .txt/.dat plain text) or a generator spec such as
// "iso8608:C", "iso8608:Gd=2.56e-4", "powerlaw:G0=..,n0=..,w1=..[,w2=..]", "hac:mu1=..,..." or a feature-only
// road like "flat" + add_features. Throws InputError naming file, line, field on bad input.
// Warnings (e.g. resampling) go to std::cerr prefixed "roughride: warning: ".
RoadProfile load_road(const std::string& spec, const RoadLoadOptions& options);

// What `road generate --psd` (and Python's generate) takes, as load_road's
// spec: "" is "flat", a CSV table of (n, Gd) becomes "table:FILE", a
// generator spec is checked (InputError with its reason); a name that is
// neither is refused without asking the file system for more than whether
// it is a regular file (a 300-character spec is not a file name error).
std::string generator_spec(const std::string& psd);

// Reads a profile file, choosing the reader by extension (.erd, .crg, else
// CSV/plain text by content). Same options as load_road (files only).
RoadProfile read_profile_file(const std::string& path, const RoadLoadOptions& options);

}  // namespace roughride
