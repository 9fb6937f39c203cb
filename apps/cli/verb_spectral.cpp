// spectral, frf: frequency-domain ride analysis of a linearised model on a
// random road (docs/frequency-domain.md).
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.hpp"
#include "roughride/solve/spectral_json.hpp"
#include "roughride/assess/third_octave.hpp"
#include "roughride/error.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/model/channel_lookup.hpp"
#include "roughride/model/model.hpp"
#include "roughride/solve/spectral.hpp"

namespace roughride::cli {
namespace {

constexpr const char* kDefaultBand = "0.1:80";

// --points: a whole number from 2 to kMaxCount, refused before anything is allocated.
int check_points(double points) {
  check_count(points, "--points", "frequencies");
  if (points < 2 || points != std::floor(points))
    throw InputError("", 0, "--points", fmt::format("'{}' is not a whole number of at least 2", points));
  return int(points);
}

struct SpectralArgs {
  std::string model, road_psd, speed, band = kDefaultBand, coherence = "none", channels, seat, output;
  std::vector<std::string> sets, cases;
  double track_width = 0;
  double points = 2000;  // a count; double so 2e9 is read and refused by check_points
  int jobs = 0;
  bool json = false;
};

struct FrfArgs {
  std::string model, input, channel, speed, band = kDefaultBand, output;
  std::vector<std::string> sets;
  double points = 2000;  // a count; double so 2e9 is read and refused by check_points
  bool json = false;
};

// One --case: an optional "LABEL:" and NAME=VALUE pairs separated by commas.
struct LoadCase {
  std::string label;
  std::vector<std::pair<std::string, double>> set;
};

LoadCase parse_case(const std::string& text, int number) {
  LoadCase c;
  std::string body = text;
  const auto colon = text.find(':');
  if (colon != std::string::npos && colon < text.find('=')) {
    c.label = text.substr(0, colon);
    body = text.substr(colon + 1);
  }
  if (c.label.empty()) c.label = fmt::format("case{}", number);
  if (body != "-" && body != "base" && !body.empty()) {
    try {
      c.set = parse_set_options(split_list(body));
    } catch (const InputError&) {
      throw InputError("", 0, "--case", fmt::format("'{}' is not [LABEL:]NAME=VALUE[,NAME=VALUE…]", text));
    }
  }
  return c;
}



std::string fmt_speed(double v) { return fmt::format("{:g}", std::round(v * 3.6 * 1000) / 1000); }

nlohmann::json result_json(const Model& model, const SpectralResult& r, const SpectralArgs& a, const LoadCase* lc,
                           double track_width, bool two_tracks) {
  nlohmann::json j = spectral_result_json(model, r, a.road_psd, a.coherence, track_width, two_tracks);
  if (lc) {
    nlohmann::json set = nlohmann::json::object();
    for (const auto& [k, v] : lc->set) set[k] = v;
    j["case"] = {{"label", lc->label}, {"set", set}};
  }
  return j;
}

void register_spectral(CLI::App& app) {
  auto a = std::make_shared<SpectralArgs>();
  auto* cmd = app.add_subcommand(
      "spectral",
      "Output PSDs and standard deviations of a linearised model on a random road (frequency domain)");
  cmd->footer(
      "The model is linearised about static equilibrium (tyre lift-off and friction are ignored, with a\n"
      "warning). The road input spectral matrix has G(f) = Gd(f/v)/v on every tyre, the wheelbase delays\n"
      "offset/v between tyres of one track, and sqrt(coherence) between the left and right tracks.\n"
      "rms is the standard deviation sqrt(integral of the output PSD over --band) on a grid of --points\n"
      "log-spaced frequencies; acceleration channels also get the ISO 2631-1 weighted r.m.s. 'aw' (Wk\n"
      "vertical, Wd fore-aft/lateral, We rotational); the seat's one-third-octave r.m.s. is compared with\n"
      "the ISO 2631 (1978) fatigue-decreased proficiency boundaries for 1 h and 8 h.\n"
      "Sweeps: several --speed values and/or several --case options give one row per channel and one\n"
      "column per run, and with --json {\"results\": [...]} (one object per case and speed, cases outer).\n"
      "Example: roughride spectral truck-trailer-9dof --road-psd powerlaw:class=B --speed 60,75,90,100 \\\n"
      "           --case empty:cargo_tractor=0,cargo_trailer=0 --case full:cargo_tractor=12400,cargo_trailer=12400");
  cmd->add_option("MODEL", a->model, "Built-in model name or model file")->required();
  cmd->add_option("--set", a->sets, "Override a model parameter in every case: NAME=VALUE (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--case", a->cases,
                  "A load case: [LABEL:]NAME=VALUE[,NAME=VALUE...] applied on top of --set (repeatable; "
                  "'LABEL:base' for no override). Default: one case, the model as given")
      ->allow_extra_args(false);
  cmd->add_option("--road-psd", a->road_psd,
                  "Road PSD: iso8608:C, iso8608:Gd=2.56e-4, powerlaw:G0=..,n0=..,w1=..[,w2=..], "
                  "powerlaw:class=B (two-slope, the older ISO draft), hac:mu1=..,..,mu5=.., or a CSV file of n,gd")
      ->required();
  cmd->add_option("--speed", a->speed, "Speed or comma-separated speeds: km/h (90, 90kmh) or m/s (25m/s)")->required();
  cmd->add_option("--band", a->band, "Frequency band FMIN:FMAX in Hz for rms, aw and the bands")->capture_default_str();
  cmd->add_option("--points", a->points, "Log-spaced frequencies in the band (2 to 10 million)")->capture_default_str();
  cmd->add_option("--coherence", a->coherence,
                  "Coherence between the left and right tracks (two-track models): none, full, piecewise:n1=N "
                  "(cycles/m), parametric:class=A..E")
      ->capture_default_str();
  cmd->add_option("--track-width", a->track_width,
                  "Track width for parametric coherence, and where the two tracks lie (±width/2) for `surface` "
                  "tyres, m (default: the model's left-right tyre distance, else 1.8)");
  cmd->add_option("--channels", a->channels, "Channels to report, comma-separated (default: all)");
  cmd->add_option("--seat", a->seat,
                  "Channel compared with the 1978 boundaries (default: first vertical acceleration named seat*, "
                  "else the first vertical acceleration; 'none' to skip)");
  cmd->add_option("-o,--output", a->output,
                  "Write the PSDs as CSV: f (Hz), then one column per channel (unit²/Hz); with several runs the "
                  "columns are CHANNEL@RUN");
  cmd->add_flag("--json", a->json, "Print one JSON object (several runs: {\"results\": [...]})");
  cmd->add_option("--jobs", a->jobs,
                  "Analyses (load cases × speeds) run at once (default 0: the machine's hardware threads); the "
                  "results do not depend on it");
  cmd->callback([a] {
    if (a->jobs < 0) throw InputError("", 0, "--jobs", "the number of jobs must be at least 1 (0: all hardware threads)");
    const auto sets = parse_set_options(a->sets);
    const std::vector<double> speeds = parse_speed_list(a->speed);
    const auto [f_min, f_max] = parse_range(a->band, "--band");
    parse_psd_spec(a->road_psd);  // checked before the cases
    std::vector<LoadCase> cases;
    for (std::size_t i = 0; i < a->cases.size(); ++i) cases.push_back(parse_case(a->cases[i], int(i) + 1));
    const bool have_cases = !cases.empty();
    if (!have_cases) cases.push_back({"", {}});

    struct Run {
      const LoadCase* lc;
      double speed;
      SpectralResult result;
      nlohmann::json json;
      std::string label;
    };
    std::vector<Run> runs;
    std::vector<std::string> headers;
    const Model* first_model = nullptr;
    std::vector<Model> models;
    models.reserve(cases.size());
    std::vector<SpectralCase> jobs;  // one per load case × speed
    std::vector<const LoadCase*> job_case;
    std::vector<double> job_width;
    std::vector<bool> job_two;
    for (const LoadCase& lc : cases) {
      auto overrides = sets;
      for (const auto& kv : lc.set) overrides.push_back(kv);
      models.push_back(load_model(a->model, overrides));
      const Model& model = models.back();
      if (!first_model) first_model = &model;

      const bool two = model_reads_two_tracks(model);
      std::vector<std::string> warnings;
      const RoadInput road = spectral_road_for(model, a->road_psd, a->coherence, a->track_width, &warnings);
      const double width = road.track_width;
      if (&lc == &cases.front())
        for (const std::string& w : warnings) std::cerr << "roughride: warning: " << w << "\n";

      SpectralOptions opt;
      opt.f_min = f_min;
      opt.f_max = f_max;
      opt.points = check_points(a->points);
      for (const auto& name : split_list(a->channels)) opt.channels.push_back(require_channel(model, name, "--channels"));
      opt.weightings = acceleration_weightings(model);
      if (a->seat == "none") opt.seat_channel = -2;
      else if (!a->seat.empty()) opt.seat_channel = require_channel(model, a->seat, "--seat");
      opt.keep_psd = !a->output.empty();

      for (double v : speeds) {
        opt.speed = v;
        jobs.push_back({&model, road, opt});
        job_case.push_back(&lc);
        job_width.push_back(width);
        job_two.push_back(two);
      }
    }

    // The analyses run in parallel; warnings and results in the cases' order.
    const std::vector<SpectralResult> results = spectral_sweep(jobs, a->jobs);
    for (std::size_t j = 0; j < results.size(); ++j) {
      const LoadCase& lc = *job_case[j];
      const double v = jobs[j].options.speed;
      const Model& model = *jobs[j].model;
      if (j == 0 && !results[j].ignored.empty())
        std::cerr << fmt::format("roughride: warning: linearised about static equilibrium; ignored nonlinearities: {}\n",
                                 fmt::join(results[j].ignored, ", "));
      Run run{have_cases ? &lc : nullptr, v, results[j], {}, {}};
      for (const TyreLoadEstimate& t : run.result.tyres)
        if (t.lift_off_probability > 1e-3)
          std::cerr << fmt::format(
              "roughride: warning: {}{} km/h: tyre '{}' would lose contact {:.2g} % of the time (dynamic force "
              "σ {:.4g} N, static load {:.4g} N); the linear result does not hold there\n",
              have_cases ? lc.label + ", " : "", fmt_speed(v), t.name, 100 * t.lift_off_probability, t.dynamic_rms,
              t.static_load);
      run.json = result_json(model, run.result, *a, run.lc, job_width[j], job_two[j]);
      run.label = have_cases ? (speeds.size() > 1 ? fmt::format("{}@{}", lc.label, fmt_speed(v)) : lc.label)
                             : fmt::format("{}kmh", fmt_speed(v));
      runs.push_back(std::move(run));
    }

    if (!a->output.empty()) {
      AtomicOutputFile file(a->output);
      std::vector<std::string> header{"f"};
      for (const Run& r : runs)
        for (const ChannelSpectrum& c : r.result.channels)
          header.push_back(runs.size() == 1 ? c.name : fmt::format("{}@{}", c.name, r.label));
      file.stream() << fmt::format("{}\n", fmt::join(header, ","));
      const auto& f = runs.front().result.frequency;
      fmt::memory_buffer buf;
      for (std::size_t i = 0; i < f.size(); ++i) {
        fmt::format_to(std::back_inserter(buf), "{:.9g}", f[i]);
        for (const Run& r : runs)
          for (const ChannelSpectrum& c : r.result.channels) fmt::format_to(std::back_inserter(buf), ",{:.9g}", c.psd[i]);
        buf.push_back('\n');
      }
      file.stream().write(buf.data(), std::streamsize(buf.size()));
      file.commit();
    }

    if (a->json) {
      if (runs.size() == 1) {
        print_json(runs.front().json);
      } else {
        nlohmann::json arr = nlohmann::json::array();
        for (const Run& r : runs) arr.push_back(r.json);
        print_json({{"results", arr}});
      }
      return;
    }

    const Model& model = *first_model;
    std::cout << fmt::format("{} on {}, band {:g}–{:g} Hz ({} log-spaced points)\n", model.name, a->road_psd, f_min,
                             f_max, int(a->points));
    if (runs.size() == 1) {
      const SpectralResult& r = runs.front().result;
      std::cout << fmt::format("speed {} km/h{}\n", fmt_speed(r.speed),
                               runs.front().lc ? ", case " + runs.front().lc->label : "");
      std::cout << fmt::format("{:<20} {:>12} {:<8} {:>12} {}\n", "channel", "rms", "unit", "aw", "weighting");
      for (const ChannelSpectrum& c : r.channels)
        std::cout << fmt::format("{:<20} {:>12.5g} {:<8} {:>12} {}\n", c.name, c.rms, c.unit,
                                 c.weighting ? fmt::format("{:.5g}", c.aw) : "",
                                 c.weighting ? weighting_name(*c.weighting) : "");
      if (r.iso2631_1978) {
        const auto& b = *r.iso2631_1978;
        std::cout << fmt::format("\n{} one-third-octave r.m.s. against the ISO 2631 (1978) fatigue-decreased "
                                 "proficiency boundary\n",
                                 b.name);
        std::cout << fmt::format("{:>8} {:>12} {:>10} {:>10}\n", "fc (Hz)", "rms (m/s²)", "1 h", "8 h");
        for (const auto& x : b.bands)
          std::cout << fmt::format("{:>8g} {:>12.4g} {:>10.4g} {:>10.4g}{}\n", x.nominal_hz, x.rms, x.limit_1h,
                                   x.limit_8h, x.rms > x.limit_8h ? "  > 8 h" : "");
        std::cout << fmt::format("worst band {:g} Hz: {:.0f} % of the 8 h boundary, {:.0f} % of the 1 h boundary\n",
                                 b.worst_band_hz, 100 * b.ratio_8h, 100 * b.ratio_1h);
      }
    } else {
      for (std::size_t k = 0; k < runs.size(); ++k) {
        const Run& r = runs[k];
        std::string what = fmt::format("{} km/h", fmt_speed(r.speed));
        if (r.lc) {
          std::vector<std::string> kv;
          for (const auto& [n, v] : r.lc->set) kv.push_back(fmt::format("{}={:g}", n, v));
          what += fmt::format(", case {} ({})", r.lc->label, kv.empty() ? "as given" : fmt::format("{}", fmt::join(kv, ", ")));
        }
        std::cout << fmt::format("run {}: {} = {}\n", k + 1, r.label, what);
      }
      std::cout << fmt::format("{:<24}", "rms");
      for (const Run& r : runs) std::cout << fmt::format(" {:>12}", r.label.size() > 12 ? r.label.substr(0, 12) : r.label);
      std::cout << "\n";
      const auto& chs = runs.front().result.channels;
      for (std::size_t c = 0; c < chs.size(); ++c) {
        std::cout << fmt::format("{:<24}", fmt::format("{} ({})", chs[c].name, chs[c].unit));
        for (const Run& r : runs) std::cout << fmt::format(" {:>12.5g}", r.result.channels[c].rms);
        std::cout << "\n";
      }
      for (std::size_t c = 0; c < chs.size(); ++c) {
        if (!chs[c].weighting) continue;
        std::cout << fmt::format("{:<24}", fmt::format("{} aw ({})", chs[c].name, weighting_name(*chs[c].weighting)));
        for (const Run& r : runs) std::cout << fmt::format(" {:>12.5g}", r.result.channels[c].aw);
        std::cout << "\n";
      }
      if (runs.front().result.iso2631_1978) {
        std::cout << fmt::format("{:<24}", "1978 boundary 8 h (%)");
        for (const Run& r : runs)
          std::cout << fmt::format(" {:>12.0f}", r.result.iso2631_1978 ? 100 * r.result.iso2631_1978->ratio_8h : 0.0);
        std::cout << "\n";
      }
    }
    if (!a->output.empty()) std::cout << "wrote " << a->output << "\n";
  });
}

void register_frf(CLI::App& app) {
  auto a = std::make_shared<FrfArgs>();
  auto* cmd = app.add_subcommand("frf", "Frequency response function of one channel to road or force input (magnitude, phase)");
  cmd->footer(
      "The response of the linearised model to a unit road displacement at one tyre (--input TYRE), or\n"
      "to one road under every tyre with the wheelbase delays at --speed (--input road), or to a unit\n"
      "force or moment (--input force:AT:AXIS, as simulate --force: a point or body, x y z or rx ry rz).\n"
      "Magnitude is in the channel's unit per metre of road (per N, per N·m); phase in degrees in\n"
      "(-180, 180], positive leading the input. CSV columns: f,magnitude,phase_deg.");
  cmd->add_option("MODEL", a->model, "Built-in model name or model file")->required();
  cmd->add_option("--set", a->sets, "Override a model parameter: NAME=VALUE (repeatable)")->allow_extra_args(false);
  cmd->add_option("--input", a->input,
                  "Tyre name, 'road' (every tyre, delayed; needs --speed) or force:AT:AXIS (a unit force or moment)")
      ->required();
  cmd->add_option("--channel", a->channel, "Output channel name")->required();
  cmd->add_option("--speed", a->speed, "Speed for --input road: km/h (90, 90kmh) or m/s (25m/s)");
  cmd->add_option("--band", a->band, "Frequency band FMIN:FMAX in Hz")->capture_default_str();
  cmd->add_option("--points", a->points, "Log-spaced frequencies in the band (2 to 10 million)")->capture_default_str();
  cmd->add_option("-o,--output", a->output, "Write f,magnitude,phase_deg as CSV");
  cmd->add_flag("--json", a->json, "Print one JSON object with the whole curve");
  cmd->callback([a] {
    const Model model = load_model(a->model, parse_set_options(a->sets));
    const int channel = require_channel(model, a->channel, "--channel");
    int tyre = -1;
    double speed = 0;
    std::optional<ForceInput> force;
    if (a->input.rfind("force:", 0) == 0) {
      force = parse_force_input(a->input.substr(6) + "=1@0", "--input");
      force->source = "--input " + a->input;
      if (!a->speed.empty()) speed = parse_speed(a->speed);
    } else if (a->input == "road") {
      if (a->speed.empty()) throw InputError("", 0, "--speed", "--input road needs --speed");
      speed = parse_speed(a->speed);
    } else {
      tyre = model.find_tire(a->input);
      if (tyre < 0) {
        std::string names;
        for (const auto& t : model.tire_names) names += (names.empty() ? "" : ", ") + t;
        throw InputError("", 0, "--input",
                         fmt::format("model '{}' has no tyre '{}' (tyres: {}; or 'road')", model.name, a->input, names));
      }
    }
    const auto [f_min, f_max] = parse_range(a->band, "--band");
    const auto frf_at = [&](std::span<const double> f) {
      return force ? force_frf(model, channel, *force, speed, f) : channel_frf(model, channel, tyre, speed, f);
    };
    const std::vector<double> grid = log_frequency_grid(f_min, f_max, check_points(a->points));
    const FrfCurve curve = frf_at(grid);
    const auto phase = [](std::complex<double> h) { return std::arg(h) * 180.0 / M_PI; };
    std::size_t peak = 0;
    for (std::size_t i = 0; i < curve.response.size(); ++i)
      if (std::abs(curve.response[i]) > std::abs(curve.response[peak])) peak = i;
    const Channel& ch = model.channels[std::size_t(channel)];
    const std::string unit =
        fmt::format("{}/{}", ch.unit.empty() ? "1" : ch.unit, force ? (force->moment ? "(N·m)" : "N") : "m");

    if (!a->output.empty()) {
      AtomicOutputFile file(a->output);
      fmt::memory_buffer buf;
      fmt::format_to(std::back_inserter(buf), "f,magnitude,phase_deg\n");
      for (std::size_t i = 0; i < curve.frequency.size(); ++i)
        fmt::format_to(std::back_inserter(buf), "{:.9g},{:.9g},{:.6f}\n", curve.frequency[i],
                       std::abs(curve.response[i]), phase(curve.response[i]));
      file.stream().write(buf.data(), std::streamsize(buf.size()));
      file.commit();
    }
    if (a->json) {
      std::vector<double> mag, ph;
      for (const auto& h : curve.response) mag.push_back(std::abs(h)), ph.push_back(phase(h));
      nlohmann::json j = {{"model", model.name},
                          {"input", a->input},
                          {"channel", ch.name},
                          {"unit", unit},
                          {"band_hz", {f_min, f_max}},
                          {"peak", {{"f", curve.frequency[peak]}, {"magnitude", mag[peak]}, {"phase_deg", ph[peak]}}},
                          {"frequency_hz", curve.frequency},
                          {"magnitude", mag},
                          {"phase_deg", ph}};
      if (tyre < 0 && !force) j["speed_kmh"] = speed * 3.6;
      print_json(j);
      return;
    }
    if (force)
      std::cout << fmt::format("{}: {} per unit {} at {} along {}\n", model.name, ch.name,
                               force->moment ? "moment" : "force", force->at, a->input.substr(a->input.rfind(':') + 1));
    else
      std::cout << fmt::format("{}: {} per metre of road at {}{}\n", model.name, ch.name,
                               tyre >= 0 ? "tyre " + a->input : "every tyre",
                               tyre >= 0 ? "" : fmt::format(" (delayed, {} km/h)", fmt_speed(speed)));
    std::cout << fmt::format("{:>10} {:>14} {:>10}\n", "f (Hz)", fmt::format("|H| ({})", unit), "phase (°)");
    // A readable summary at the one-third-octave centres; the full curve goes to -o or --json.
    std::vector<double> centres;
    for (int k = third_octave_index(f_min); k <= third_octave_index(f_max); ++k) {
      const double c = std::pow(10.0, k / 10.0);
      if (c >= f_min * (1 - 1e-9) && c <= f_max * (1 + 1e-9)) centres.push_back(c);
    }
    if (!centres.empty()) {
      const FrfCurve at = frf_at(centres);
      for (std::size_t i = 0; i < centres.size(); ++i)
        std::cout << fmt::format("{:>10.4g} {:>14.5g} {:>10.1f}\n", centres[i], std::abs(at.response[i]),
                                 phase(at.response[i]));
    }
    std::cout << fmt::format("peak: {:.5g} {} at {:.4g} Hz\n", std::abs(curve.response[peak]), unit,
                             curve.frequency[peak]);
    if (!a->output.empty()) std::cout << "wrote " << a->output << "\n";
  });
}

}  // namespace

void register_spectral_verbs(CLI::App& app) {
  register_spectral(app);
  register_frf(app);
}

}  // namespace roughride::cli
