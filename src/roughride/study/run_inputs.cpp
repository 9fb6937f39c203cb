#include "roughride/study/run_inputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "roughride/assess/shocks.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/io/option_values.hpp"
#include "roughride/io/text.hpp"
#include "roughride/road/two_track.hpp"
#include "roughride/solve/spectral.hpp"

namespace roughride {

RoadLoadOptions RoadRequest::load_options() const {
  RoadLoadOptions o;
  o.length = length;
  o.dx = dx;
  o.seed = seed;
  o.tracks = tracks > 0 ? tracks : 1;
  o.coherence = coherence.empty() ? "none" : coherence;
  o.track_width = track_width > 0 ? track_width : kDefaultTrackWidth;
  o.units = units;
  o.strict = strict;
  o.add_features = add;
  return o;
}

RoadProfile load_road_for(const Model& model, const RoadRequest& options, std::vector<std::string>* warnings) {
  const bool named = model_names_tracks(model);
  RoadLoadOptions lo = options.load_options();
  if (options.tracks == 0 && named) {
    lo.tracks = 2;
    if (options.coherence.empty()) lo.coherence = "parametric:class=C";
  }
  // Tyres that read the surface at their own lateral position: the road is
  // made for (or, from a file, placed under) the model's own track width,
  // and an OpenCRG grid is sampled at every tyre's position.
  const bool surface = model_has_surface_tyres(model);
  if (surface) lo.track_width = options.surface_track_width(model);
  if (surface && lo.lateral_offsets.empty() && options.road.size() > 4 &&
      to_lower(options.road.substr(options.road.size() - 4)) == ".crg") {
    for (const Tire& t : model.tires)
      if (std::none_of(lo.lateral_offsets.begin(), lo.lateral_offsets.end(),
                       [&](double v) { return std::abs(v - t.position.y()) < 1e-3; }))
        lo.lateral_offsets.push_back(t.position.y());
  }
  RoadProfile road = load_road(options.road, lo);
  if (surface) assume_track_offsets(road, lo.track_width);
  check_road_for(model, options, road, warnings);
  return road;
}

double RoadRequest::surface_track_width(const Model& model) const {
  if (track_width > 0) return track_width;
  return model_track_width(model) > 0 ? model_track_width(model) : kDefaultTrackWidth;
}

void place_road_for(const Model& model, const RoadRequest& options, RoadProfile& road) {
  if (model_has_surface_tyres(model)) assume_track_offsets(road, options.surface_track_width(model));
}

void check_road_for(const Model& model, const RoadRequest& options, const RoadProfile& road,
                    std::vector<std::string>* warnings) {
  const auto warn = [&](std::string text) {
    if (warnings) warnings->push_back(std::move(text));
  };
  bool named = false, unnamed = false;
  for (const auto& t : model.tires) (t.track == TireTrack::only ? unnamed : named) = true;
  if (road.track_names.size() >= 2 && unnamed)
    warn("the model's tyres name no track; on this two-track road they read the '" + road.track_names.front() +
         "' track");
  if (road.track_names.size() == 1 && named) {
    if (options.tracks == 1 || options.same_track)
      warn("one-track road: the left and right tyres all read the same profile");
    else if (options.command_line)
      throw InputError(options.road, 0, "--road",
                       fmt::format("model '{}' runs on a left and a right track but this road has one; give a "
                                   "two-track profile (CSV columns left,right, or a .crg), or --same-track to let "
                                   "both sides read this profile",
                                   model.name));
    else
      throw InputError(road.source, 0, "road",
                       fmt::format("model '{}' runs on a left and a right track but this road has one; give a "
                                   "two-track road (a 2-row array, a Road of tracks left, right), or same_track=True "
                                   "to let both sides read it",
                                   model.name));
  }
}

void apply_report_longitudinal_options(const ReportLongitudinalOptions& o, SimulationOptions& sim) {
  sim.longitudinal = parse_longitudinal(o.longitudinal);
  if (sim.longitudinal == LongitudinalMode::coastdown)
    throw InputError("", 0, "--longitudinal", "a report runs at constant speed or cruising (use simulate for a coastdown)");
  if (!(o.bsfc > 0) || !std::isfinite(o.bsfc)) throw InputError("", 0, "--bsfc", "must be a positive number of g/kWh");
  sim.bsfc = o.bsfc;
}

RoadInput spectral_road_for(const Model& model, const std::string& psd, const std::string& coherence,
                            double track_width, std::vector<std::string>* warnings) {
  RoadInput road;
  road.psd = parse_psd_spec(psd);
  double width = track_width;
  if (!(width > 0)) width = model_track_width(model);
  if (!(width > 0)) width = kDefaultTrackWidth;
  road.coherence = parse_coherence(coherence, width);
  road.track_width = width;
  if (!model_reads_two_tracks(model) && coherence != "none" && warnings)
    warnings->push_back(fmt::format("model '{}' has one road track; the coherence is ignored", model.name));
  return road;
}

std::string ImpactRequest::field(const std::string& name) const {
  if (!command_line) return name;
  std::string option = "--" + name;
  std::replace(option.begin(), option.end(), '_', '-');
  return option;
}

void report_run_options(const ImpactRequest& request, SimulationOptions& sim, ImpactOptions& report) {
  sim.rate = request.rate;
  sim.solver = parse_solver(request.solver);
  apply_report_longitudinal_options(request.forward, sim);
  check_weighting_rate(request.rate, request.field("rate"));
  report = request.report;
  report.exposure_s = parse_duration(request.exposure, request.field("exposure"));
  if (report.jobs < 0)
    throw InputError("", 0, request.field("jobs"), "the number of jobs must be at least 1 (0: all hardware threads)");
  if (!(report.piece_length >= 0) || !std::isfinite(report.piece_length))
    throw InputError("", 0, request.field("piece"), "the piece length must be >= 0 m");
  report.shock_life.daily_exposure_s = report.exposure_s;
  if (report.shocks) validate_shock_exposure(report.shock_life);
}

void impact_run_options(const ImpactRequest& request, double speed, double length, const RoadProfile& road,
                        SimulationOptions& sim, ImpactOptions& report) {
  report_run_options(request, sim, report);
  sim.speed = speed;
  sim.distance = length;  // 0: the whole profile
  const double segment = report.segment_length;
  if (!(segment >= 0)) throw InputError("", 0, request.field("segment"), "segment length must not be negative");
  if (segment > 0) check_count((length > 0 ? length : road.length()) / segment, request.field("segment"), "segments");
}

}  // namespace roughride
