// A run's inputs as every front end gives them: the road (a file or a
// generator spec, made or read for the model's tracks) and a report's
// forward motion. The command line's flags and the Python package's
// keywords fill these; the library checks them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/road/load.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/solve/spectral.hpp"
#include "roughride/study/impact.hpp"

namespace roughride {

// What a run's road is: a profile file or a generator spec and the options
// that make or read it (every front end that takes a ROAD: simulate,
// impact, sweep, calibrate, road infer). Lengths in m.
struct RoadRequest {
  std::string road;
  double length = 0, dx = 0.05;
  double track_width = 0;  // m; 0: kDefaultTrackWidth (1.8 m), or for a model of `surface` tyres its own track width
  std::uint64_t seed = 1;
  int tracks = 0;         // 0: as many as the model's tyres use (1 or 2)
  std::string coherence;  // "": none for --tracks 2, parametric:class=C when chosen for the model
  std::string units;
  bool strict = false, same_track = false;
  std::vector<std::string> add;
  // Whether errors name command-line options (--road, --same-track) or
  // keyword arguments (road, same_track).
  bool command_line = true;
  RoadLoadOptions load_options() const;
  // m: the track width the model's `surface` tyres find the tracks at
  // (track_width, else the model's own, else kDefaultTrackWidth).
  double surface_track_width(const Model& model) const;
};

// Loads the ROAD for a run of `model`. A model whose tyres use the left and
// right tracks gets a two-track road: generators make two correlated tracks
// (unless --tracks 1), a one-track profile file is refused unless
// --same-track lets both sides read it. What a user should be told (tyres
// without a track on a two-track road read the left one; both sides on one
// track) goes to `warnings`, when given.
RoadProfile load_road_for(const Model& model, const RoadRequest& options,
                          std::vector<std::string>* warnings = nullptr);
// The same for a profile already in memory (the Python package's arrays
// and Roads): place_road_for lays the tracks at the model's track width
// where its tyres read the surface (model_has_surface_tyres); check_road_for
// refuses a one-track road under a two-track model (unless tracks = 1 or
// same_track) and puts what a user should be told in `warnings`.
void place_road_for(const Model& model, const RoadRequest& options, RoadProfile& road);
void check_road_for(const Model& model, const RoadRequest& options, const RoadProfile& road,
                    std::vector<std::string>* warnings = nullptr);

// The forward motion of a report (impact, sweep): constant speed or
// cruise, and the cruise's BSFC; checked and applied to a run's options (a
// coastdown is refused: a report runs at a held speed). Errors name
// --longitudinal and --bsfc.
struct ReportLongitudinalOptions {
  std::string longitudinal = "constant";
  double bsfc = 200;  // g/kWh
};
void apply_report_longitudinal_options(const ReportLongitudinalOptions& o, SimulationOptions& sim);

// The road of a frequency-domain analysis of `model`: the PSD spec, and for
// a model whose tyres read two tracks their coherence (spec as --coherence
// takes it) at the track width: `track_width` (m) when given, else the
// model's own, else kDefaultTrackWidth. A coherence given to a one-track
// model is ignored, and `warnings` (when given) says so.
RoadInput spectral_road_for(const Model& model, const std::string& psd, const std::string& coherence,
                            double track_width, std::vector<std::string>* warnings = nullptr);

// What a front end asks of a road-impact report, with the defaults both
// front ends show: the report's own options (segments, exponents, seat
// channels, pieces, jobs, ISO 2631-5 and its working life; their defaults
// are ImpactOptions'), the daily exposure as written, and the run's rate,
// solver and forward motion.
struct ImpactRequest {
  ImpactOptions report;
  std::string exposure = "8h";  // daily exposure (8h, 4.5h, 90min, 3600s): report.exposure_s
  double rate = 1000;           // Hz, the run's output rate (ISO 2631 weighting needs ≥ 250)
  std::string solver = "auto";
  ReportLongitudinalOptions forward;
  // Whether errors name command-line options (--segment) or keyword
  // arguments (segment).
  bool command_line = true;
  std::string field(const std::string& name) const;
};

// The run's rate, solver and forward motion and the report's options for
// `request`, every value checked (a sweep, whose cases set the speed and
// the road).
void report_run_options(const ImpactRequest& request, SimulationOptions& sim, ImpactOptions& report);
// report_run_options at `speed` (m/s) over `length` m of `road` (0: the
// whole profile), the segment length checked against it.
void impact_run_options(const ImpactRequest& request, double speed, double length, const RoadProfile& road,
                        SimulationOptions& sim, ImpactOptions& report);

}  // namespace roughride
