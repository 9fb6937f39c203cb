// simulate: time-domain response of a model over a road.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.hpp"
#include "python_module.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/model/channel_lookup.hpp"
#include "roughride/solve/motion.hpp"
#include "roughride/solve/motion_json.hpp"
#include "roughride/solve/simulate_json.hpp"
#include "roughride/study/features.hpp"
#include "roughride/study/unevenness.hpp"
#include "roughride/error.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/model/channel_units.hpp"
#include "roughride/model/model.hpp"
#include "roughride/road/load.hpp"
#include "roughride/solve/rig.hpp"
#include "roughride/solve/rig_rates.hpp"
#include "roughride/solve/rig_rates_json.hpp"
#include "roughride/signal/statistics.hpp"
#include "roughride/signal/timeseries.hpp"
#include "roughride/solve/simulate.hpp"

namespace roughride::cli {
namespace {

struct SimulateArgs {
  std::string model, speed, solver = "auto", channels, output, longitudinal = "constant", drive, rig, units = "si";
  std::string html;            // the animated page
  std::size_t frames = 1500;   // its most frames
  std::vector<std::string> sets, forces, measured;
  RoadCliOptions road;
  // The library's defaults (SimulationOptions).
  double rate = SimulationOptions{}.rate, rtol = SimulationOptions{}.rtol, atol = SimulationOptions{}.atol;
  double duration = 0, distance = 0, step = 0, wind_kmh = 0, bsfc = SimulationOptions{}.bsfc;
  double rig_rate = 1000;
  bool json = false, unevenness = false;
};

// --measured SPEED:FILE: a measured run at that speed, its channels' r.m.s.
// beside the simulated ones (r.m.s. against speed).
struct MeasuredRun {
  double speed = 0;  // m/s
  std::string file;
  CsvTable table;
};

std::vector<MeasuredRun> load_measured_runs(const std::vector<std::string>& specs) {
  std::vector<MeasuredRun> runs;
  for (const std::string& spec : specs) {
    const auto colon = spec.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == spec.size())
      throw InputError("", 0, "--measured", fmt::format("'{}': expected SPEED:FILE, e.g. 60:run60.csv", spec));
    MeasuredRun r;
    r.speed = parse_speed(spec.substr(0, colon), "--measured");
    r.file = spec.substr(colon + 1);
    r.table = read_csv_table(r.file);
    runs.push_back(std::move(r));
  }
  return runs;
}


// One simulation at `speed`: the JSON object and the text block (with a
// km/h column when `several`).
// `road` null: a standing vehicle under --force inputs, on a flat road.
// `forces`: --force's inputs, read once for every speed.
std::pair<nlohmann::json, std::string> run_once(const SimulateArgs& a, const Model& model, const RoadProfile* road,
                                                const std::vector<ForceInput>& forces, double speed, bool several) {
  SimulationOptions opt;
  opt.solver = parse_solver(a.solver);
  opt.longitudinal = parse_longitudinal(a.longitudinal);
  opt.wind = a.wind_kmh / 3.6;
  if (!(a.bsfc > 0) || !std::isfinite(a.bsfc)) throw InputError("", 0, "--bsfc", "must be a positive number of g/kWh");
  opt.bsfc = a.bsfc;
  if (opt.longitudinal == LongitudinalMode::drive) {
    if (a.drive.empty())
      throw InputError("", 0, "--drive",
                       "--longitudinal drive needs --drive FILE (a CSV: t in s or x in m, and force in N, torque in "
                       "N·m or power in W)");
    opt.drive = read_drive_history(a.drive);
  } else if (!a.drive.empty()) {
    throw InputError("", 0, "--drive", "--drive is the history of --longitudinal drive");
  }
  opt.speed = speed;
  opt.rig = !a.rig.empty();
  opt.rate = a.rate;
  opt.rtol = a.rtol;
  opt.atol = a.atol;
  opt.step = a.step;
  opt.duration = a.duration;
  // --length sizes a generated road and, for any road, is the distance to
  // travel (beyond a file's end the road continues flat); --distance too.
  opt.distance = opt.rig ? 0.0 : a.distance > 0 ? a.distance : a.road.length;
  opt.channels = require_channels(model, split_list(a.channels), "--channels");
  opt.forces = forces;
  // --units: each reported channel's factor from SI (accelerations in g).
  const OutputUnits units = parse_output_units(a.units, "--output-units");
  std::vector<int> reported = opt.channels;
  if (reported.empty())
    for (std::size_t i = 0; i < model.channels.size(); ++i) reported.push_back(int(i));
  std::vector<double> scale;
  for (int i : reported) scale.push_back(output_scale(model.channels[std::size_t(i)], units));

  std::optional<AtomicOutputFile> file;
  fmt::memory_buffer buffer;
  SampleSink sink;
  // A run whose speed is a state (coastdown, cruise, drive) writes it too: v in m/s, after x.
  const bool speed_column = opt.longitudinal != LongitudinalMode::constant && !opt.rig;
  double current_speed = 0;  // m/s, set per sample by the detailed sink below
  // A rig run writes each actuator's displacement beside the response
  // (input.<tyre>, m), so a transmissibility needs no input file of one's own.
  const bool input_columns = opt.rig;
  Eigen::VectorXd current_inputs = Eigen::VectorXd::Zero(Eigen::Index(model.tires.size()));
  if (!a.output.empty()) {
    file.emplace(a.output);
    std::vector<std::string> header{"t", "x"};
    if (speed_column) header.push_back("v");
    if (input_columns)
      for (const std::string& tyre : model.tire_names) header.push_back("input." + tyre);
    const auto& ids = opt.channels;
    if (ids.empty())
      for (const auto& ch : model.channels) header.push_back(ch.name);
    else
      for (int i : ids) header.push_back(model.channels[std::size_t(i)].name);
    file->stream() << fmt::format("{}\n", fmt::join(header, ","));
    sink = [&](double t, double x, std::span<const double> values) {
      fmt::format_to(std::back_inserter(buffer), "{:.6f},{:.6f}", t, x);
      if (speed_column) fmt::format_to(std::back_inserter(buffer), ",{:.9g}", current_speed);
      if (input_columns)
        for (Eigen::Index k = 0; k < current_inputs.size(); ++k)
          fmt::format_to(std::back_inserter(buffer), ",{:.9g}", current_inputs[k]);
      for (std::size_t k = 0; k < values.size(); ++k) fmt::format_to(std::back_inserter(buffer), ",{:.9g}", values[k] * scale[k]);
      buffer.push_back('\n');
      if (buffer.size() > (1 << 20)) {
        file->stream().write(buffer.data(), std::streamsize(buffer.size()));
        buffer.clear();
      }
    };
  }
  // Each --add feature: the peak responses while the vehicle meets it.
  std::optional<FeaturePeakAccumulator> features;
  if (road && !opt.rig && !a.road.add.empty()) {
    features.emplace(feature_windows(model, a.road.add, speed), reported.size());
    sink = [&, inner = sink](double t, double x, std::span<const double> v) {
      if (inner) inner(t, x, v);
      features->add(t, x, v);
    };
  }
  // The quasi-static load case (a ramp on the rig): the first and the last
  // sample's equilibria, for the rates at each wheel.
  const bool ramp = opt.rig && a.rig.rfind("ramp:", 0) == 0;
  RigEnds ends;
  // --html: the sketch points' motion, the road under the tyres and the
  // channels, every n-th sample so that the page holds at most --frames.
  std::optional<SketchMotionRecorder> motion;
  if (!a.html.empty()) {
    const double seconds = opt.duration > 0 ? opt.duration
                           : opt.rig        ? (road ? road->length() : 0.0)
                                            : (opt.distance > 0 ? opt.distance : road ? road->length() : 0.0) /
                                                  std::max(speed, 1e-9);
    motion.emplace(model, opt.rate, std::size_t(std::min(seconds * opt.rate, 1e9)) + 1, a.frames);
  }
  DetailedSampleSink detailed;
  if (ramp) detailed = record_rig_ends(model, ends, sink);
  if (motion || ((speed_column || input_columns) && sink))
    detailed = [&, inner = detailed](double t, double x, std::span<const double> v, const Workspace& ws) {
      current_speed = ws.speed;
      if (input_columns) current_inputs = ws.road_elevation;
      if (inner)
        inner(t, x, v, ws);
      else if (sink)
        sink(t, x, v);
      if (motion) motion->record(t, x, v, ws);
    };
  const auto started = std::chrono::steady_clock::now();
  const SimulationSummary s = !detailed ? simulate(model, road, opt, sink) : simulate_detailed(model, road, opt, detailed);
  const double compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (file) {
    file->stream().write(buffer.data(), std::streamsize(buffer.size()));
    file->commit();
  }
  for (std::size_t i = 0; i < model.tires.size(); ++i)
    if (s.tires[i].lift_off_events > 0)
      std::cerr << fmt::format("roughride: warning: tyre '{}' lost contact {} time(s), {:.2f} % of the time{}\n",
                               model.tire_names[i], s.tires[i].lift_off_events, 100 * s.tires[i].lift_off_share,
                               opt.rig ? std::string(" on the rig") : fmt::format(" at {:g} km/h", speed * 3.6));

  nlohmann::json json = simulation_summary_json(model, opt, s, compute_s);
  if (units != OutputUnits::si) {
    json["units"] = a.units;
    for (std::size_t k = 0; k < s.channels.size(); ++k) {
      const Channel& ch = model.channels[std::size_t(s.channels[k])];
      nlohmann::json& c = json["channels"][ch.name];
      for (const char* field : {"mean", "rms", "std", "min", "max"}) c[field] = c[field].get<double>() * scale[k];
      c["unit"] = output_unit(ch, units);
    }
  }
  if (opt.rig) json["rig"] = road->source;
  std::string rates_text;
  if (ramp && ends.first) {
    const nlohmann::json rates = rig_rates_json(model, rig_rates(model, *ends.first, ends.last));
    json["ramp_rates"] = rates;
    rates_text = fmt::format("quasi-static rates (from the first to the last sample; suspension travel against '{}'):\n"
                             "{:<12} {:>9} {:>10} {:>9} {:>11} {:>11} {:>11}\n",
                             rates["sprung_body"].get<std::string>(), "tyre", "pad mm", "load N", "susp mm", "ride N/m",
                             "wheel N/m", "geometry");
    const auto cell = [](const nlohmann::json& v) { return v.is_null() ? std::string("-") : fmt::format("{:.5g}", v.get<double>()); };
    for (const nlohmann::json& c : rates["corners"])
      rates_text += fmt::format("{:<12} {:>9.3f} {:>10.2f} {:>9.3f} {:>11} {:>11} {:>11}\n", c["tire"].get<std::string>(),
                                1e3 * c["pad_travel_m"].get<double>(), c["load_change_n"].get<double>(),
                                1e3 * c["suspension_travel_m"].get<double>(), cell(c["ride_rate_n_per_m"]),
                                cell(c["wheel_rate_n_per_m"]), cell(c["geometric_wheel_rate_n_per_m"]));
  }
  if (!a.forces.empty()) json["forces"] = a.forces;
  if (motion) {
    // The page's data: the model's sketch, the motion and the road strip it drives over.
    const SketchMotion& m = motion->motion();
    nlohmann::json strip;
    if (road && !opt.rig && !m.x.empty()) {
      double behind = 0;
      for (const Tire& t : model.tires) behind = std::max(behind, t.offset);
      strip = road_strip_json(*road, m.x.front() - behind - 5.0, m.x.back() + 5.0, 6000);
    }
    json["animation"] = {{"model", model.name}, {"speed_kmh", speed * 3.6}, {"rig", opt.rig},
                         {"road_source", road ? road->source : std::string("flat")},
                         {"sketch", sketch_json(model)}, {"motion", sketch_motion_json(model, m, s.channels)},
                         {"road", strip}};
  }
  const LongitudinalSummary& l = s.longitudinal;
  std::optional<UnevennessCost> uneven;
  if (a.unevenness) {
    if (!road) throw InputError("", 0, "--unevenness", "the unevenness cost needs a road");
    uneven = unevenness_cost(model, *road, opt, l);
    json["longitudinal"]["unevenness"] = {{"e_kg_smooth", uneven->smooth.e_kg}, {"e_kg", uneven->e_kg},
                                          {"share", uneven->share}, {"drive_energy_j", uneven->drive_energy}};
  }
  std::string text;
  if (!several) {
    if (opt.rig)
      text += fmt::format("{} on the rig {}: {:.2f} s, {} samples, solver {} ({} steps)\n", model.name, road->source,
                          s.duration, s.samples, s.solver, s.steps);
    else if (!road)
      text += fmt::format("{} standing: {:.2f} s, {} samples, solver {} ({} steps)\n", model.name, s.duration,
                          s.samples, s.solver, s.steps);
    else
      text += fmt::format("{} at {:.1f} km/h over {} ({:.1f} m): {:.2f} s, {} samples, solver {} ({} steps)\n",
                          model.name, opt.speed * 3.6, road->source, l.distance, s.duration, s.samples,
                          s.solver, s.steps);
    for (const std::string& spec : a.forces) text += fmt::format("force input {}\n", spec);
    if (opt.longitudinal != LongitudinalMode::constant) {
      text += fmt::format("{}: {:.2f} -> {:.2f} km/h over {:.1f} m{}; E_kg {:.3f} J/kg =", longitudinal_name(l.mode),
                          l.v_initial * 3.6, l.v_final * 3.6, l.distance, l.stopped ? " (stopped)" : "", l.e_kg);
      for (const auto& [cause, value] : l.causes)
        if (value != 0) text += fmt::format(" {} {:.3f}", cause, value);
      text += fmt::format(" (residual {:.2g})\n", l.residual);
      if (uneven)
        text += fmt::format("unevenness: E_kg {:.3f} J/kg on the profile smoothed over 30 m, so {:.3f} J/kg ({:.2f} %) "
                            "is the unevenness's{}\n",
                            uneven->smooth.e_kg, uneven->e_kg, 100 * uneven->share,
                            opt.longitudinal == LongitudinalMode::coastdown
                                ? ""
                                : fmt::format("; the drive's work {:+.1f} kJ", uneven->drive_energy / 1e3));
      if (opt.longitudinal == LongitudinalMode::cruise)
        text += fmt::format("drive: {:.1f} kJ, mean {:.1f} kW ({:.0f} N), speed within {:.3f} km/h; fuel {:.2f} L/100 km "
                            "at {:g} g/kWh\n",
                            l.drive_energy / 1e3, l.drive_power_mean / 1e3, l.drive_force_mean,
                            l.speed_deviation_max * 3.6, l.fuel_l_per_100km, opt.bsfc);
      if (opt.longitudinal == LongitudinalMode::drive)
        text += fmt::format("drive ({} against {}): {:.1f} kJ net, {:.1f} kJ of traction, mean {:.1f} kW ({:.0f} N); "
                            "fuel {:.2f} L/100 km at {:g} g/kWh\n",
                            drive_quantity_name(opt.drive.quantity),
                            opt.drive.abscissa == DriveHistory::Abscissa::time ? "t" : "x", l.drive_energy / 1e3,
                            l.traction_energy / 1e3, l.drive_power_mean / 1e3, l.drive_force_mean,
                            l.fuel_l_per_100km, opt.bsfc);
    }
    text += rates_text;
    text += fmt::format("{:<20} {:>12} {:>12} {:>12} {:>12} {:>12}\n", "channel", "mean", "rms", "std", "min", "max");
  }
  for (std::size_t k = 0; k < s.channels.size(); ++k) {
    const Statistics& st = s.channel_stats[k];
    const Channel& ch = model.channels[std::size_t(s.channels[k])];
    const double f = scale[k];
    if (several) text += fmt::format("{:>7.1f} ", opt.speed * 3.6);
    text += fmt::format("{:<20} {:>12.5g} {:>12.5g} {:>12.5g} {:>12.5g} {:>12.5g}  {}\n", ch.name, st.mean * f,
                        st.rms * f, st.std * f, st.min * f, st.max * f, output_unit(ch, units));
  }
  if (features) {
    nlohmann::json list = nlohmann::json::array();
    for (const FeaturePeaks& p : features->peaks()) {
      nlohmann::json peaks = nlohmann::json::object();
      const bool met = p.samples > 0;
      text += met ? fmt::format("feature {}: front tyre {:.2f} to {:.2f} m, t {:.3f} to {:.3f} s\n", p.window.spec,
                                p.window.from_m, p.window.to_m, p.t_from, p.t_to)
                  : fmt::format("feature {}: not reached by the run\n", p.window.spec);
      for (std::size_t k = 0; met && k < reported.size(); ++k) {
        const Channel& ch = model.channels[std::size_t(reported[k])];
        peaks[ch.name] = {{"max", p.max[k] * scale[k]}, {"min", p.min[k] * scale[k]},
                          {"unit", output_unit(ch, units)}};
        text += fmt::format("  {:<20} max {:>12.5g}  min {:>12.5g}  {}\n", ch.name, p.max[k] * scale[k],
                            p.min[k] * scale[k], output_unit(ch, units));
      }
      nlohmann::json j = {{"spec", p.window.spec}, {"start_m", p.window.start_m}, {"end_m", p.window.end_m},
                          {"window_m", {p.window.from_m, p.window.to_m}}, {"reached", met}, {"peaks", peaks}};
      if (met) j["window_s"] = {p.t_from, p.t_to};
      list.push_back(std::move(j));
    }
    json["features"] = list;
  }
  return {json, text};
}

}  // namespace

void register_simulate_verb(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate", "Time-domain response of a vehicle model driven over a road");
  cmd->add_option("MODEL", a->model, "Built-in model name or model file")->required();
  cmd->add_option("--set", a->sets, "Override a model parameter: NAME=VALUE (repeatable)");
  add_road_options(cmd, a->road, false);
  auto* speed = cmd->add_option("--speed", a->speed,
                                "Forward speed or comma-separated speeds: km/h (90, 90kmh) or m/s (25m/s), 0.01 to "
                                "1000 km/h (required with --road)");
  auto* rig = cmd->add_option(
      "--rig", a->rig,
      "Instead of a road: the vehicle stands on a rig, each tyre on an actuator whose vertical displacement follows "
      "a history (docs/engine.md, rig runs). A CSV file (t in s, evenly spaced, then one column per tyre named after "
      "it, m: a four-post rig; and a column per body post, a point on ground of the model whose elements are the "
      "actuator: a seven-post rig) or sine:f=HZ,amplitude=M[,duration=S][,phase=DEG][,tyres=A;B][,posts=P;Q], "
      "sweep:f0=HZ,f1=HZ,amplitude=M,duration=S, step:height=M[,at=S][,duration=S] or "
      "ramp:height=M,time=S[,duration=S] (the quasi-static load case: reports each wheel's ride and wheel rate); "
      "tyres not listed stay at 0 (tyres= empty: none), posts not listed too. Point tyres");
  rig->excludes(speed);
  cmd->add_option("--rig-rate", a->rig_rate, "Sampling rate of a generated --rig input, Hz")->capture_default_str();
  cmd->add_option("--force", a->forces,
                  "A force or moment applied over time, beside the road or the rig (repeatable; docs/engine.md, force "
                  "inputs): AT:AXIS=AMPLITUDE@HZ[,PHASE_DEG] (a harmonic, N or N·m: engine:z=450@60) or AT:AXIS=FILE "
                  "(a CSV history: t in s and force in N or moment in N·m, linear between rows, held beyond the ends). "
                  "AT: a model point or a body (its centre of gravity); AXIS: x, y, z (a force along the vehicle "
                  "frame's axis) or rx, ry, rz (a moment about it, right-handed). Constant speed; without --road and "
                  "--rig the vehicle stands (give --duration). Solved by dopri5 under --solver auto");
  cmd->add_option("--rate", a->rate, "Output sample rate, Hz")->capture_default_str();
  cmd->add_option("--solver", a->solver, "auto (exact where it applies, dopri5 otherwise; the JSON summary's `solver` says which ran), dopri5 "
                  "(adaptive Dormand-Prince 5(4)), rk4 (fixed step), implicit (CVODE BDF) or exact (linear models with "
                  "point tyres, constant speed: the exact solution between road knots; dopri5 while a tyre is off the "
                  "road, exact again once it has settled back)")
      ->capture_default_str();
  cmd->add_option("--rtol", a->rtol, "Relative tolerance (dopri5, implicit)")->capture_default_str();
  cmd->add_option("--atol", a->atol, "Absolute tolerance (dopri5, implicit)")->capture_default_str();
  cmd->add_option("--step", a->step, "Fixed step of rk4, s (default: 1/rate, at most one road sample interval)");
  cmd->add_option("--longitudinal", a->longitudinal,
                  "Forward motion: constant (held at --speed), coastdown (from --speed in neutral, slowed by the "
                  "model's road_load, the grades and the unevenness; ends at the road's end or when stopped), "
                  "cruise (--speed held by a PI controller on the drive force; reports the drive's work, power and "
                  "fuel) or drive (from --speed, pushed by the history of --drive, slowed as a coastdown)")
      ->capture_default_str();
  cmd->add_option("--drive", a->drive,
                  "Drive: a CSV history of the drive at the wheels, column t (s) or x (m travelled) and one of force "
                  "(N, total at the wheels), torque (N·m, total at the driven wheels, over the model's "
                  "road_load.drive_radius) or power (W, over max(v, 0.5 m/s)); linear between rows, held beyond the "
                  "ends; fuel from its positive work at --bsfc");
  cmd->add_option("--wind", a->wind_kmh, "Head wind along the road, km/h (negative: tail wind; coastdown, cruise, drive)");
  cmd->add_option("--bsfc", a->bsfc, "Cruise, drive: the engine's brake-specific fuel consumption, g/kWh (constant)")
      ->capture_default_str();
  cmd->add_option("--duration", a->duration, "Simulated time, s (default: until the front axle reaches the end)");
  cmd->add_option("--distance", a->distance,
                  "Distance to travel, m (default: --length, else the profile length; the road is flat beyond its end)");
  cmd->add_option("--channels", a->channels, "Channels to report, comma-separated (default: all the model's channels)");
  cmd->add_option("-o,--output", a->output, "Write the time series as CSV: t,x,<channels>");
  cmd->add_flag("--json", a->json, "Print one JSON object with the per-channel statistics");
  cmd->add_option("--html", a->html,
                  "Also write a self-contained page that animates the run: the model's sketch, its wheels and the road "
                  "under them (displacements scaled, said on the page), play, pause and a time slider, and the "
                  "channels' traces with a moving cursor; drawn by the Python package (docs/figures.md)");
  cmd->add_option("--frames", a->frames,
                  "--html: the most frames the page holds; a longer run is decimated to them, and the page says so")
      ->capture_default_str();
  cmd->add_option("--measured", a->measured,
                  "A measured run at one of the speeds, SPEED:FILE (repeatable, or comma-separated): the r.m.s. of "
                  "its columns named after the reported channels beside the simulated r.m.s. and the difference in % "
                  "(r.m.s. against speed from measured runs; the file in the output's units; JSON `measured`)")
      ->delimiter(',');
  cmd->add_option("--output-units", a->units,
                  "Units of the reported channels: si (m/s², the default) or g (translational accelerations in g = "
                  "9.80665 m/s², in the table, the JSON statistics, with each channel's \"unit\", and -o's CSV; "
                  "displacements, forces and rad/s² unchanged)")
      ->capture_default_str();
  cmd->add_flag("--unevenness", a->unevenness,
                "Forward runs: also run on the profile smoothed over 30 m (grades kept) and report the E_kg and drive "
                "work the unevenness costs (JSON longitudinal.unevenness)");
  cmd->footer(
      "Several speeds (--speed 15,30,50) run one simulation each: one table with a km/h column, and with --json\n"
      "{\"results\": [...]} (one object per speed, as `spectral`); -o takes a single speed.");
  cmd->callback([a] {
    const Model model = load_model(a->model, parse_set_options(a->sets));
    const bool on_rig = !a->rig.empty();
    // Standing under force inputs: no road, no rig, no speed.
    const bool standing = !on_rig && a->road.road.empty() && !a->forces.empty();
    if (on_rig && !a->road.road.empty()) throw InputError("", 0, "--rig", "--rig replaces the road: give one of them");
    if (standing && !a->speed.empty())
      throw InputError("", 0, "--speed", "--speed needs --road (without a road the vehicle stands under --force)");
    if (standing && !(a->duration > 0))
      throw InputError("", 0, "--duration", "a standing vehicle under --force needs --duration");
    if (!on_rig && !standing && a->road.road.empty())
      throw InputError("", 0, "--road", "give --road and --speed (or --rig, or --force and --duration)");
    if (!on_rig && !standing && a->speed.empty()) throw InputError("", 0, "--speed", "--road needs --speed");
    std::optional<RoadProfile> road;
    if (on_rig) road = load_rig_inputs(a->rig, model, a->rig_rate);
    else if (!standing) road = load_road_and_warn(model, a->road);
    const std::vector<double> speeds = on_rig || standing ? std::vector<double>{0.0} : parse_speed_list(a->speed);
    if (speeds.size() > 1 && !a->output.empty())
      throw InputError("", 0, "-o", "-o writes one run's time series: give one --speed (or run once per speed)");
    std::vector<ForceInput> forces;
    for (const std::string& spec : a->forces) forces.push_back(parse_force_input(spec));
    const std::vector<MeasuredRun> measured = load_measured_runs(a->measured);
    for (const MeasuredRun& m : measured)
      if (std::none_of(speeds.begin(), speeds.end(), [&](double v) { return std::abs(v - m.speed) < 1e-9 * v; }))
        throw InputError("", 0, "--measured",
                         fmt::format("{} is at {:g} km/h, which is not among --speed", m.file, m.speed * 3.6));
    if (!a->html.empty() && speeds.size() > 1)
      throw InputError("", 0, "--html", "--html animates one run: give one --speed (or run once per speed)");
    if (a->frames < 2 || a->frames > 100000)
      throw InputError("", 0, "--frames", "the page's frames must be between 2 and 100000");
    std::vector<nlohmann::json> results;
    std::vector<std::string> rows;
    std::string comparison;
    for (double speed : speeds) {
      auto [json, text] = run_once(*a, model, road ? &*road : nullptr, forces, speed, speeds.size() > 1);
      // The measured runs at this speed: the same channels' r.m.s. (in the
      // file's units, which must be the output's), and the simulation's
      // difference from them in %.
      for (const MeasuredRun& m : measured) {
        if (std::abs(m.speed - speed) >= 1e-9 * speed) continue;
        nlohmann::json channels = nlohmann::json::object();
        for (auto& [name, stats] : json["channels"].items()) {
          if (m.table.find(name) < 0) continue;
          const Statistics st = compute_statistics(m.table.column(name));
          const double sim = stats["rms"].get<double>();
          const double diff = st.rms != 0 ? 100.0 * (sim - st.rms) / st.rms : std::nan("");
          channels[name] = {{"rms", st.rms}, {"simulated_rms", sim}, {"diff_pct", std::isfinite(diff) ? nlohmann::json(diff) : nlohmann::json()}};
          comparison += fmt::format("{:>7.1f} {:<20} {:>12.5g} {:>12.5g} {:>9}  {}\n", speed * 3.6, name, sim, st.rms,
                                    std::isfinite(diff) ? fmt::format("{:.2f}", diff) : "-", m.file);
        }
        if (channels.empty())
          throw InputError(m.file, 0, "--measured", "the measured run has no column named after a reported channel");
        json["measured"].push_back({{"file", m.file}, {"channels", channels}});
      }
      results.push_back(json);
      rows.push_back(text);
    }
    if (!a->html.empty()) {
      write_html_report("simulate", results.front()["animation"],
                        {{"verb", "simulate"}, {"model", a->model}, {"model_source", model.source}, {"set", a->sets},
                         {"road", road_inputs_json(a->road)}, {"speed", a->speed}, {"solver", a->solver},
                         {"rate_hz", a->rate}},
                        a->html);
      results.front().erase("animation");
    }
    // With -o - the time histories hold standard output: the summary goes to
    // standard error, so `-o - | roughride signal /dev/stdin …` reads a clean CSV.
    std::ostream& report = a->output == "-" ? std::cerr : std::cout;
    if (a->json) {
      if (results.size() == 1)
        print_json(results.front(), report);
      else
        print_json({{"results", results}}, report);
      return;
    }
    if (speeds.size() > 1)
      report << fmt::format("{:>7} {:<20} {:>12} {:>12} {:>12} {:>12} {:>12}\n", "km/h", "channel", "mean", "rms",
                               "std", "min", "max");
    for (const auto& r : rows) report << r;
    if (!comparison.empty())
      report << fmt::format("\nr.m.s. against measured runs (difference: simulated from measured, %):\n"
                               "{:>7} {:<20} {:>12} {:>12} {:>9}  {}\n{}",
                               "km/h", "channel", "simulated", "measured", "diff %", "file", comparison);
    if (!a->output.empty() && a->output != "-") report << "wrote " << a->output << "\n";
  });
}

}  // namespace roughride::cli
