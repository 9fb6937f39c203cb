// The road from the ride: a vehicle's measured response, its model and its
// speed in; the road under each track, its IRI with an interval and how well
// the model explains the record out. The estimator is
// solve/road_estimator.hpp; this is the orchestration around it: the record
// checked and put on a distance grid, the sensors' noise and the prior's
// level taken from the record where not given, the IRI of the posterior
// draws, the fit. Method and limits: docs/inverse.md.
//
// Units: SI inside (m, s, m/s, the channels' units); the record's
// accelerations may be in g (input_units), converted by g0 = 9.80665 m/s².
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/signal/timeseries.hpp"

namespace roughride {

// A record in time: one row per sample.
struct DriveRecord {
  std::string source;                         // file name, for messages
  std::vector<double> t;                      // s, strictly increasing
  std::vector<int> lines;                     // 1-based file line of each row (0: not from a file)
  std::vector<std::string> channel_names;     // the model's channel names
  std::vector<std::vector<double>> channels;  // per channel, per row, SI units
  std::vector<double> scale;                  // per channel: what took the record's unit to SI (g₀ for g, else 1)
  std::vector<double> position;               // m along the road at each row (strictly increasing)
  std::vector<double> speed;                  // m/s at each row (> 0)
  std::vector<std::string> notes;             // what was read and what was not (handed on as warnings)
};

struct DriveRecordOptions {
  std::vector<std::string> channels;   // columns to take, named as the model's channels
  std::optional<double> speed;         // m/s, constant: when the record has neither `x` nor `v`
  bool input_g = false;                // acceleration columns in g
  // Rows whose time step exceeds this multiple of the median step are a gap
  // (a lost stretch of record): refused, since the road under it is unknown.
  double gap_factor = 2.0;
};

// From a CSV table with `t` (s), the channels, and optionally `x` (m) or
// `v` (m/s). Throws InputError naming the file, line and column for a
// missing column, time that does not increase, a gap, a speed ≤ 0 or a
// position that does not advance. `model` picks the acceleration channels
// that input_g converts.
DriveRecord drive_record_from_table(const CsvTable& table, const Model& model, const DriveRecordOptions& options);
DriveRecord read_drive_record(const std::string& path, const Model& model, const DriveRecordOptions& options);

// The record read a block of rows at a time, for records longer than one
// should hold: the same checks, rows and numbers as read_drive_record,
// whatever the block size. (The gap rule's step is the median of the
// record's first 4 096 steps, in both.)
class DriveRecordReader {
 public:
  DriveRecordReader(const std::string& path, const Model& model, const DriveRecordOptions& options);
  ~DriveRecordReader();
  // The next rows, about max_rows of them (a row whose speed comes from
  // `x` waits for the next one), into `block` (replaced); false once the
  // file is done and no row is left.
  bool next(DriveRecord& block, std::size_t max_rows);

 private:
  DriveRecordOptions options_;
  struct State;
  std::unique_ptr<State> state_;
};
// The same from columns already in memory (a record handed over as arrays):
// `names[i]` names `columns[i]` as a CSV header would. Columns of unequal
// length and values that are not finite are refused naming the column, as
// the CSV reader refuses such a file; the rest is drive_record_from_table's.
DriveRecord drive_record_from_columns(const std::string& source, std::vector<std::string> names,
                                      std::vector<std::vector<double>> columns, const Model& model,
                                      const DriveRecordOptions& options);

struct RoadInferenceOptions {
  // Per channel, the sensor's noise σ in the record's unit (g for an
  // acceleration recorded in g); a channel not named is estimated from the
  // record's spectrum (and said so).
  std::vector<std::pair<std::string, double>> noise;
  std::string prior;            // PSD spec "iso8608:C" / "iso8608:Gd=…" (w = 2); empty: from the record's level
  double segment = 100.0;       // m, IRI segments (0: whole track only)
  double dx = 0;                // m, the estimate's grid; 0: near the distance per record sample at the median
                                // speed, a whole fraction of the axles' distances where one is within ±15 %
  double highpass = 91.0;       // m, the reported profile's high-pass cut-off wavelength (0: none)
  double lag = 0;               // m of road behind the rearmost tyre the smoother keeps; 0: from the vehicle
  int draws = 64;               // posterior draws for the IRI intervals
  std::uint64_t seed = 1;
  double bias_drift = 0.002;    // a sensor bias's random walk, in units of its noise σ per √s
  double track_width = 0;       // m, surface tyres (0: the model's)
  bool series = false;          // keep the fit's series for a report (RoadInferenceResult::series)
};

struct IriInterval {
  double start_m = 0, end_m = 0;  // m
  double iri = 0;                 // m/km: the posterior mean of the IRI
  double lo = 0, hi = 0;          // m/km: the 95 % interval (mean ± 1.96 σ of the draws)
  double of_profile = 0;          // m/km: the IRI of the estimated (smoothed) profile itself
};

struct ChannelFit {
  std::string name;
  double r2 = 0;                   // record against the model re-simulated on the estimated road
  double whiteness = 0;            // max |autocorrelation| of the normalised innovations, lags 1–10
  double innovation_variance = 0;  // mean normalised innovation²: 1 when model and noise fit
  double noise_sd = 0;             // channel unit: the sensor's (given, or estimated from the record)
  // Channel unit: what the filter counted as noise, the sensor's and the
  // model's own error together (maximum likelihood; ≥ noise_sd when given).
  double effective_noise_sd = 0;
  bool noise_estimated = false;
};

// The fit as signals, for a report (with RoadInferenceOptions::series).
struct RoadInferenceSeries {
  std::vector<double> t;                                    // s: 30 s of the record past the start's transient
  std::vector<std::vector<double>> measured, resimulated;   // per channel on t, channel unit
  std::vector<double> psd_f;                                // Hz
  std::vector<std::vector<double>> psd_measured, psd_resimulated;  // per channel, unit²/Hz
};

struct RoadInferenceResult {
  std::string model;
  double speed = 0;        // m/s, median
  double length = 0;       // m
  double lag = 0;          // m
  double prior_gd = 0;     // m³
  bool prior_estimated = false;
  double prior_sd_log = 0; // the estimated level's standard error, of ln Gd (0: given; +∞: not determined)
  double prior_gd_spectral = 0;  // m³, the level fitted to the record's spectrum (the likelihood's start)
  RoadProfile profile;     // the estimate, high-passed at `highpass` (x0: the record's start)
  double highpass = 0;     // m
  std::vector<std::vector<double>> sd;  // per track: 1 σ per sample, m
  std::vector<IriInterval> iri;                   // per track, the whole record
  std::vector<std::vector<IriInterval>> segments; // per track
  std::optional<IriInterval> mri;                 // two tracks
  std::vector<ChannelFit> fit;
  std::vector<std::string> warnings;
  int draws = 0;
  RoadInferenceSeries series;  // empty unless asked for
};

RoadInferenceResult infer_road(const Model& model, const DriveRecord& record, const RoadInferenceOptions& options);
// The same from a record file read `block_rows` rows at a time (the record
// is never held whole; the result, the estimated profile, is): the same
// result as read_drive_record then infer_road, for any block size. The
// choices (grid, level, noise, bias, lag) come from the record's first
// 5 km in both.
RoadInferenceResult infer_road_file(const Model& model, const std::string& path, const DriveRecordOptions& record,
                                    const RoadInferenceOptions& options, std::size_t block_rows = 65536);

// The result as JSON: model, speed_kmh, length_m, tracks (iri, iri_lo,
// iri_hi, segments), mri, fit, and the choices made; with a reference road
// (in the record's position frame) its IRI beside the estimate's as
// `iri_true`, per segment it covers whole and for a track it covers whole.
nlohmann::json road_inference_json(const RoadInferenceResult& result, const RoadProfile* truth = nullptr);
// The JSON with the series a report draws (`series`: the profile and its σ
// decimated to at most max_points, the truth where `truth` is given, and
// its IRI per segment beside the estimate's as `iri_true`; the channels'
// window and PSDs) and the channels' units from the model.
nlohmann::json road_inference_report_json(const RoadInferenceResult& result, const Model& model,
                                          const RoadProfile* truth = nullptr, std::size_t max_points = 5000);
// The profile as CSV: x, then per track its elevation and `<track>_sd`, m.
void write_road_inference_csv(const RoadInferenceResult& result, const std::string& path);

}  // namespace roughride
