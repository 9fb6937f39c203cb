// Many vehicles, one road: the estimates `road infer` makes of the same
// road from different records (vehicles, days, speeds) put on one distance
// axis and combined, each point weighted by its estimate's variance.
//
// Alignment: by position (the records' own x, a GPS-referenced frame), or
// by correlation (each estimate shifted onto the first by the lag that
// maximises the normalised correlation of their profiles; signal/align.hpp
// record_lag). The combination is the inverse-variance weighted mean,
//   z = Σ z_i/σ_i² / Σ 1/σ_i²,   σ = (Σ 1/σ_i²)^(−1/2),
// which treats the vehicles' errors as independent: true of their sensors'
// noise and of the prior's draws, not of a model error they share.
// Units: m.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "roughride/road/iri.hpp"
#include "roughride/signal/timeseries.hpp"
#include "roughride/study/road_inference.hpp"

namespace roughride {

// One estimate of a road: `road infer -o`'s CSV (x, then per track its
// elevation and `<track>_sd`), on a uniform grid.
struct RoadEstimate {
  std::string source;
  double x0 = 0, dx = 0;                     // m
  std::vector<std::string> tracks;           // "z", or "left", "right"
  std::vector<std::vector<double>> z, sd;    // per track, per sample, m
  std::size_t samples() const { return z.empty() ? 0 : z.front().size(); }
};

// Throws InputError naming the file, line and column for an x that is not
// uniform and increasing, a track without its `_sd` column, or a σ that is
// not positive.
RoadEstimate road_estimate_from_table(const CsvTable& table);
RoadEstimate read_road_estimate(const std::string& path);
RoadEstimate road_estimate_of(const RoadInferenceResult& result);
// The CSV road infer writes; `note` is its first line's comment.
void write_road_estimate_csv(const RoadEstimate& estimate, const std::string& note, const std::string& path);

enum class MergeAlignment { position, correlation };
// "position" | "correlation"; InputError naming `option` otherwise.
MergeAlignment parse_merge_alignment(const std::string& text, const std::string& option = "--align");

struct RoadMergeOptions {
  MergeAlignment align = MergeAlignment::position;
  double max_shift = 50;   // m: correlation, the largest shift searched
  double segment = 100;    // m: IRI segments (0: the whole road only)
};

struct RoadMergeTrack {
  std::string name;
  double iri = 0;                          // m/km, of the merged profile
  std::vector<IriSegment> segments;        // of the merged profile
  // Per input, per segment: its own estimate's IRI where it covers the
  // segment whole (NaN elsewhere).
  std::vector<std::vector<double>> inputs;
  double spread = 0;                       // largest |input − merged| / merged over covered segments
  double mean_spread = 0;                  // its mean
};

struct RoadMergeResult {
  RoadEstimate merged;
  std::vector<std::string> sources;
  std::vector<double> shifts;              // m added to each input's x (0 for the first)
  std::vector<double> correlations;        // correlation: at the chosen shift (1 for the first)
  std::vector<RoadMergeTrack> tracks;
  std::vector<std::string> warnings;
};

// Throws InputError for estimates of different tracks or grids that do
// not overlap, or that leave a gap in the merged road.
RoadMergeResult merge_road_estimates(const std::vector<RoadEstimate>& estimates, const RoadMergeOptions& options);
nlohmann::json road_merge_json(const RoadMergeResult& result);

}  // namespace roughride
