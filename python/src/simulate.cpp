// simulate and impact: `roughride simulate` and `roughride impact` with numpy
// arrays out. The time series are collected straight into std::vectors that
// the returned arrays then own (no copy); the JSON-shaped summaries are the
// CLI's --json objects.
#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "roughride/io/option_values.hpp"
#include "roughride/study/run_inputs.hpp"
#include "common.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/solve/rig.hpp"
#include "roughride/solve/rig_rates.hpp"
#include "roughride/solve/rig_rates_json.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/study/impact.hpp"
#include "roughride/study/impact_json.hpp"
#include "roughride/solve/simulate_json.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/motion.hpp"
#include "roughride/solve/motion_json.hpp"

#include <optional>

namespace roughride::python {

namespace {

struct SimArgs {
  double rate = 1000, rtol = 1e-3, atol = 1e-6, step = 0, duration = 0, distance = 0, wind_kmh = 0, bsfc = 200;
  std::string solver = "auto", longitudinal = "constant";
  bool rig = false;  // `road` holds actuator histories (SimulationOptions::rig)
  std::vector<std::string> forces;  // force inputs in the CLI's form (simulate --force)
  std::size_t motion_frames = 0;    // > 0: record the sketch's motion (SketchMotionRecorder) in that many frames at most
};

// One run: {"t", "x", "names", "units", "quantities", "values" (arrays), "summary"}.
// `ends`: when given, the run's first and last samples' equilibria go there
// too (a rig's quasi-static load case).
py::dict run_once(const Model& model, const RoadProfile& road, const SimArgs& a, const std::vector<int>& channels,
                  double speed, double road_length, RigEnds* ends = nullptr) {
  if (a.motion_frames == 1 || a.motion_frames > 100000)
    throw InputError("", 0, "motion_frames", "the frames of the motion must be 0 (none) or 2 to 100000");
  SimulationOptions opt;
  opt.solver = parse_solver(a.solver);
  opt.longitudinal = parse_longitudinal(a.longitudinal);
  opt.wind = a.wind_kmh / 3.6;
  if (!(a.bsfc > 0) || !std::isfinite(a.bsfc)) throw InputError("", 0, "bsfc", "must be a positive number of g/kWh");
  opt.bsfc = a.bsfc;
  opt.speed = speed;
  opt.rig = a.rig;
  opt.rate = a.rate;
  opt.rtol = a.rtol;
  opt.atol = a.atol;
  opt.step = a.step;
  opt.duration = a.duration;
  opt.distance = a.rig ? 0.0 : a.distance > 0 ? a.distance : road_length;
  opt.channels = channels;
  for (const std::string& spec : a.forces) opt.forces.push_back(parse_force_input(spec, "forces"));

  std::vector<int> ids = channels;
  if (ids.empty())
    for (std::size_t i = 0; i < model.channels.size(); ++i) ids.push_back(int(i));
  // Reserve what the run will write (the buffers then never move).
  std::size_t expected = 0;
  if (opt.rate > 0 && std::isfinite(opt.rate) && opt.rate < 1e7) {
    double seconds = opt.duration > 0 ? opt.duration
                     : a.rig      ? road.length()
                                  : (opt.distance > 0 ? opt.distance : road.length()) / std::max(speed, 1e-9);
    if (opt.longitudinal == LongitudinalMode::coastdown) seconds = 0;  // unknown: grow as needed
    if (seconds * opt.rate < 2e8) expected = std::size_t(seconds * opt.rate) + 2;
  }
  std::vector<double> t, x, speeds;
  std::vector<std::vector<double>> values(ids.size());
  // A run whose speed is a state (coastdown, cruise, drive) reports it as the channel v (m/s).
  const bool speed_channel = opt.longitudinal != LongitudinalMode::constant && !opt.rig;
  // A rig run reports each actuator's displacement as the channel input.<tyre> (m).
  std::vector<std::vector<double>> inputs(opt.rig ? model.tires.size() : 0);
  if (speed_channel) speeds.reserve(expected);
  for (auto& v : inputs) v.reserve(expected);
  t.reserve(expected);
  x.reserve(expected);
  for (auto& v : values) v.reserve(expected);
  const SampleSink sink = [&](double ti, double xi, std::span<const double> vals) {
    t.push_back(ti);
    x.push_back(xi);
    for (std::size_t k = 0; k < vals.size(); ++k) values[k].push_back(vals[k]);
  };
  SimulationSummary s;
  double compute_s = 0;
  std::optional<SketchMotionRecorder> motion;
  if (a.motion_frames > 0) motion.emplace(model, opt.rate, expected, a.motion_frames);
  {
    py::gil_scoped_release unlocked;
    const auto started = std::chrono::steady_clock::now();
    DetailedSampleSink detailed;
    if (ends) detailed = record_rig_ends(model, *ends, sink);
    if (motion || speed_channel || !inputs.empty())
      detailed = [&, inner = detailed](double ti, double xi, std::span<const double> v, const Workspace& ws) {
        if (speed_channel) speeds.push_back(ws.speed);
        for (std::size_t k = 0; k < inputs.size(); ++k) inputs[k].push_back(ws.road_elevation[Eigen::Index(k)]);
        if (inner)
          inner(ti, xi, v, ws);
        else
          sink(ti, xi, v);
        if (motion) motion->record(ti, xi, v, ws);
      };
    s = detailed ? simulate_detailed(model, &road, opt, detailed) : simulate(model, &road, opt, sink);
    compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  py::dict out;
  out["summary"] = to_python(simulation_summary_json(model, opt, s, compute_s));
  std::vector<std::string> names, units, quantities;
  if (speed_channel) {
    names.push_back("v");
    units.push_back("m/s");
    quantities.push_back("speed");
  }
  for (const std::string& tyre : inputs.empty() ? std::vector<std::string>{} : model.tire_names) {
    names.push_back("input." + tyre);
    units.push_back("m");
    quantities.push_back("displacement");
  }
  for (int i : ids) {
    names.push_back(model.channels[std::size_t(i)].name);
    units.push_back(model.channels[std::size_t(i)].unit);
    quantities.push_back(channel_quantity_name(model.channels[std::size_t(i)].quantity));
  }
  out["t"] = owned_array(std::move(t));
  out["x"] = owned_array(std::move(x));
  py::list arrays;
  if (speed_channel) arrays.append(owned_array(std::move(speeds)));
  for (auto& v : inputs) arrays.append(owned_array(std::move(v)));
  for (auto& v : values) arrays.append(owned_array(std::move(v)));
  out["names"] = names;
  out["units"] = units;
  out["quantities"] = quantities;
  out["values"] = arrays;
  if (motion) {
    const SketchMotion& mo = motion->motion();
    nlohmann::json strip;
    if (!opt.rig && !mo.x.empty()) {
      double behind = 0;
      for (const Tire& tire : model.tires) behind = std::max(behind, tire.offset);
      strip = road_strip_json(road, mo.x.front() - behind - 5.0, mo.x.back() + 5.0, 6000);
    }
    out["motion"] = to_python({{"model", model.name}, {"speed_kmh", speed * 3.6}, {"rig", opt.rig},
                               {"road_source", road.source}, {"sketch", sketch_json(model)},
                               {"motion", sketch_motion_json(model, mo, s.channels)}, {"road", strip}});
  }
  return out;
}


}  // namespace

void register_simulate(py::module_& m) {
  // The library's defaults, shown by help(): a run's and its road's.
  const SimulationOptions kSim;
  const RoadRequest kRoad;
  m.def(
      "simulate",
      [](const Model& model, py::object road, py::object speed, double length, double dx, std::uint64_t seed,
         int tracks, const std::string& coherence, double track_width, const std::string& units, bool strict,
         bool same_track, const std::vector<std::string>& add, double rate, const std::string& solver, double rtol,
         double atol, double step, double duration, double distance, py::object channels,
         const std::string& longitudinal, double wind, double bsfc, const std::vector<std::string>& forces,
         std::size_t motion_frames) {
        const std::vector<int> ids = channel_indices(model, channels, "channels");
        const std::vector<double> speeds = parse_speed_list_arg(speed);
        std::optional<RoadProfile> storage;
        const RoadProfile& profile = road_for_model(
            model, road, road_args(length, dx, seed, tracks, coherence, track_width, units, strict, same_track, add),
            storage);
        SimArgs a;
        a.rate = rate;
        a.solver = solver;
        a.rtol = rtol;
        a.atol = atol;
        a.step = step;
        a.duration = duration;
        a.distance = distance;
        a.longitudinal = longitudinal;
        a.wind_kmh = wind;
        a.bsfc = bsfc;
        a.forces = forces;
        a.motion_frames = motion_frames;
        py::list runs;
        for (double v : speeds) runs.append(run_once(model, profile, a, ids, v, length));
        return runs;
      },
      py::arg("model"), py::arg("road"), py::arg("speed"), py::arg("length") = kRoad.length, py::arg("dx") = kRoad.dx,
      py::arg("seed") = kRoad.seed, py::arg("tracks") = kRoad.tracks, py::arg("coherence") = kRoad.coherence,
      py::arg("track_width") = kRoad.track_width, py::arg("units") = kRoad.units, py::arg("strict") = kRoad.strict,
      py::arg("same_track") = kRoad.same_track,
      py::arg("add") = std::vector<std::string>{}, py::arg("rate") = kSim.rate, py::arg("solver") = "auto",
      py::arg("rtol") = kSim.rtol, py::arg("atol") = kSim.atol, py::arg("step") = 0.0, py::arg("duration") = 0.0,
      py::arg("distance") = 0.0, py::arg("channels") = py::none(), py::arg("longitudinal") = "constant",
      py::arg("wind") = 0.0, py::arg("bsfc") = kSim.bsfc, py::arg("forces") = std::vector<std::string>{},
      py::arg("motion_frames") = 0,
      "Low-level `roughride simulate`: a list of run dicts, one per speed (roughride.simulate wraps it).");

  m.def(
      "rig",
      [](const Model& model, const std::string& inputs, double rig_rate, double rate, const std::string& solver,
         double rtol, double atol, double duration, py::object channels, const std::vector<std::string>& forces) {
        const std::vector<int> ids = channel_indices(model, channels, "channels");
        const RoadProfile histories = load_rig_inputs(inputs, model, rig_rate);
        SimArgs a;
        a.rig = true;
        a.rate = rate;
        a.solver = solver;
        a.rtol = rtol;
        a.atol = atol;
        a.duration = duration;
        a.forces = forces;
        // The quasi-static load case: as simulate --rig ramp:… reports it.
        const bool ramp = inputs.rfind("ramp:", 0) == 0;
        RigEnds ends;
        py::dict run = run_once(model, histories, a, ids, 0.0, 0.0, ramp ? &ends : nullptr);
        run["rig"] = histories.source;
        if (ends.first) {  // in the summary, where simulate --json has it
          py::dict summary = run["summary"];
          summary["ramp_rates"] = to_python(rig_rates_json(model, rig_rates(model, *ends.first, ends.last)));
        }
        return run;
      },
      py::arg("model"), py::arg("inputs"), py::arg("rig_rate") = 1000.0, py::arg("rate") = 1000.0,
      py::arg("solver") = "auto", py::arg("rtol") = 1e-3, py::arg("atol") = 1e-6, py::arg("duration") = 0.0,
      py::arg("channels") = py::none(), py::arg("forces") = std::vector<std::string>{},
      "Low-level `roughride simulate --rig`: one run dict (roughride.rig wraps it).");

  const ImpactRequest kImpact;  // and an impact report's
  m.def(
      "impact",
      [](const Model& model, py::object road, py::object speed, double length, double dx, std::uint64_t seed,
         int tracks, const std::string& coherence, double track_width, const std::string& units, bool strict,
         bool same_track, const std::vector<std::string>& add, double segment, py::object exposure, double rate,
         const std::string& solver, const std::string& longitudinal, double bsfc, double damage_exponent,
         double sn_exponent, const std::string& seat_z, const std::string& seat_x, const std::string& seat_y,
         const std::string& seat_roll, const std::string& seat_pitch, bool distributions, bool shocks,
         double start_age, int exposure_years, int days_per_year) {
        std::optional<RoadProfile> storage;
        const RoadProfile& profile = road_for_model(
            model, road, road_args(length, dx, seed, tracks, coherence, track_width, units, strict, same_track, add),
            storage);
        ImpactRequest request =
            impact_request_arg(exposure, rate, solver, longitudinal, bsfc, damage_exponent, sn_exponent);
        request.report.segment_length = segment;
        request.report.seat_z = seat_z;
        request.report.seat_x = seat_x;
        request.report.seat_y = seat_y;
        request.report.seat_roll = seat_roll;
        request.report.seat_pitch = seat_pitch;
        request.report.distributions = distributions;
        request.report.features = add;
        request.report.shocks = shocks;
        request.report.shock_life.start_age_years = start_age;
        request.report.shock_life.exposure_years = exposure_years;
        request.report.shock_life.days_per_year = days_per_year;
        SimulationOptions sim;
        ImpactOptions opt;
        impact_run_options(request, parse_speed_arg(speed), length, profile, sim, opt);
        // The library's warnings (a short last IRI segment, …) as Python
        // warnings, as every other binding gives them.
        const ImpactReport r = with_python_warnings([&] {
          py::gil_scoped_release unlocked;
          return assess_impact(model, profile, sim, opt);
        });
        return to_python(impact_report_json(r, opt.segment_length, opt.exposure_s, opt.sn_exponent));
      },
      py::arg("model"), py::arg("road"), py::arg("speed"), py::arg("length") = kRoad.length, py::arg("dx") = kRoad.dx,
      py::arg("seed") = kRoad.seed, py::arg("tracks") = kRoad.tracks, py::arg("coherence") = kRoad.coherence,
      py::arg("track_width") = kRoad.track_width, py::arg("units") = kRoad.units, py::arg("strict") = kRoad.strict,
      py::arg("same_track") = kRoad.same_track,
      py::arg("add") = std::vector<std::string>{}, py::arg("segment") = kImpact.report.segment_length,
      py::arg("exposure") = kImpact.exposure, py::arg("rate") = kImpact.rate, py::arg("solver") = kImpact.solver,
      py::arg("longitudinal") = kImpact.forward.longitudinal, py::arg("bsfc") = kImpact.forward.bsfc,
      py::arg("damage_exponent") = kImpact.report.damage_exponent, py::arg("sn_exponent") = kImpact.report.sn_exponent,
      py::arg("seat_z") = "", py::arg("seat_x") = "", py::arg("seat_y") = "", py::arg("seat_roll") = "",
      py::arg("seat_pitch") = "", py::arg("distributions") = false, py::arg("shocks") = false,
      py::arg("start_age") = kImpact.report.shock_life.start_age_years,
      py::arg("exposure_years") = kImpact.report.shock_life.exposure_years,
      py::arg("days_per_year") = kImpact.report.shock_life.days_per_year,
      "`roughride impact`: the road-impact report as the dict `impact --json` prints (with distributions=True, "
      "as `impact --json --distributions` prints; shocks=True adds ISO 2631-5 per segment and in total, as "
      "`impact --shocks`).");
}

}  // namespace roughride::python
