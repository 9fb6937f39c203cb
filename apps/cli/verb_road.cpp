// `roughride road generate | analyze | filter`: synthetic profiles, profile
// indices (IRI, ISO 8608, statistics) and profile filtering (docs/roads.md).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.hpp"
#include "roughride/road/analysis_json.hpp"
#include "roughride/error.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/road/analysis.hpp"
#include "roughride/road/formats.hpp"
#include "roughride/road/load.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/signal/filter.hpp"

namespace roughride::cli {

void register_road_two_track_verbs(CLI::App* road);  // road coherence | roll (verb_road_two_track.cpp)
void register_road_infer_verb(CLI::App* road);       // road infer (verb_road_infer.cpp)
void register_road_merge_verb(CLI::App* road);       // road merge (verb_road_merge.cpp)
void register_road_iri_verb(CLI::App* road);         // road iri (verb_road_iri.cpp)

namespace {

struct GenerateArgs {
  std::string psd, coherence = "none", band, output, units = "m", method = "fft";
  double length = 1000, dx = 0.05, track_width = kDefaultTrackWidth;
  int tracks = 1;
  std::uint64_t seed = 1;
  std::vector<std::string> add;
  bool json = false;
};

struct AnalyzeArgs {
  std::string file, psd_out, psd_track, units, coherence = "none", density_range;
  std::optional<int> density_bins;
  double segment = 0, length = 0, dx = 0.05, track_width = kDefaultTrackWidth, resample_dx = 0;
  int tracks = 1, jobs = 0;
  std::uint64_t seed = 1;
  std::vector<double> offsets;
  std::vector<std::string> add;
  bool json = false, strict = false, no_detrend = false, density = false;
};

struct FilterArgs {
  std::string file, output, units, out_units = "m", bandpass;
  double moving_average = 0, highpass = 0, lowpass = 0, resample_dx = 0;
  int order = 2;
  bool detrend = false, strict = false, json = false;
};

void run_generate(const GenerateArgs& a) {
  RoadLoadOptions o;
  o.length = a.length;
  o.dx = a.dx;
  o.seed = a.seed;
  o.tracks = a.tracks;
  o.coherence = a.coherence;
  o.track_width = a.track_width;
  o.add_features = a.add;
  o.band = a.band;
  o.method = a.method;
  const std::string spec = generator_spec(a.psd);
  if (spec == "flat" && !(a.length > 0)) throw InputError("", 0, "--length", "length must be positive");
  const RoadProfile road = load_road(spec, o);
  write_profile(road, a.output, a.units);
  if (a.json) {
    nlohmann::json tracks = nlohmann::json::object();
    for (std::size_t t = 0; t < road.tracks.size(); ++t) {
      const Statistics s = compute_statistics(road.tracks[t]);
      tracks[road.track_names[t]] = {{"rms", s.rms}, {"min", s.min}, {"max", s.max}};
    }
    print_json({{"output", a.output}, {"psd", spec}, {"seed", a.seed}, {"samples", road.samples()},
                {"x0_m", road.x0}, {"length_m", road.length()}, {"dx_m", road.dx}, {"tracks", tracks}});
  } else {
    std::cerr << fmt::format("roughride: wrote {} ({} samples, {} track{}, {:.6g} m at {:.6g} m)\n", a.output,
                             road.samples(), road.tracks.size(), road.tracks.size() == 1 ? "" : "s", road.length(),
                             road.dx);
  }
}

// Always two columns n,gd, the form `--psd FILE` and `spectral --road-psd
// FILE` read back: one track's PSD, or on a two-track road the mean of the
// tracks' PSDs (the one PSD that generation and the spectral method assume
// for both tracks) unless --psd-track picks one.
void write_psd_csv(const RoadProfile& road, bool detrend, const std::string& track, const std::string& path) {
  std::vector<Spectrum> psd;
  for (const auto& t : road.tracks) psd.push_back(profile_psd(t, road.dx, 0, detrend));
  std::vector<double> gd = psd[0].value;
  if (!track.empty()) {
    const int i = road.track_index(track);
    if (i < 0)
      throw InputError("", 0, "--psd-track",
                       fmt::format("the road has no track '{}' (tracks: {})", track, fmt::join(road.track_names, ", ")));
    gd = psd[std::size_t(i)].value;
  } else if (psd.size() > 1) {
    for (std::size_t k = 0; k < gd.size(); ++k) {
      double sum = 0;
      for (const auto& p : psd) sum += p.value[k];
      gd[k] = sum / double(psd.size());
    }
  }
  AtomicOutputFile out(path);
  auto& os = out.stream();
  os << "n,gd\n";
  for (std::size_t k = 1; k < psd[0].frequency.size(); ++k)
    if (gd[k] > 0) os << fmt::format("{},{}\n", psd[0].frequency[k], gd[k]);  // log-log readers need gd > 0
  out.commit();
}

void run_analyze(const AnalyzeArgs& a) {
  RoadLoadOptions o;
  o.length = a.length;
  o.dx = a.dx;
  o.seed = a.seed;
  o.tracks = a.tracks;
  o.coherence = a.coherence;
  o.track_width = a.track_width;
  o.units = a.units;
  o.strict = a.strict;
  o.add_features = a.add;
  o.resample_dx = a.resample_dx;
  o.lateral_offsets = a.offsets;
  if (!a.offsets.empty()) o.tracks = int(a.offsets.size());
  if (a.segment < 0) throw InputError("", 0, "--segment", "segment length must be positive");
  // The density options are checked before the (possibly long) load. --bins
  // or --range alone ask for the density too: they mean nothing else here.
  AnalyzeOptions ao;
  ao.density = a.density || a.density_bins || !a.density_range.empty();
  if (a.density_bins) {
    check_count(double(*a.density_bins), "--bins", "bins");  // 0 is refused: leave --bins out for the default
    ao.density_bins = std::size_t(*a.density_bins);
  }
  if (!a.density_range.empty()) ao.density_range = parse_range(a.density_range, "--range");
  const RoadProfile road = load_road(a.file, o);
  ao.segment_length = a.segment;
  ao.detrend = !a.no_detrend;
  if (a.jobs < 0) throw InputError("", 0, "--jobs", "the number of jobs must be at least 1 (0: all hardware threads)");
  ao.jobs = a.jobs;
  const ProfileAnalysis r = analyze_profile(road, ao);
  if (!a.psd_out.empty()) write_psd_csv(road, ao.detrend, a.psd_track, a.psd_out);

  if (a.json) {
    print_json(profile_analysis_json(r, road.source, ao.detrend));
    return;
  }
  std::cout << fmt::format("profile {}: {} samples, dx {:.6g} m, length {:.2f} m{}\n", road.source, r.samples, r.dx_m,
                           r.length_m, ao.detrend ? " (statistics and PSD about the least-squares line)" : "");
  std::cout << fmt::format("{:<8} {:>9} {:>6} {:>12} {:>8} {:>9} {:>9} {:>9} {:>9}\n", "track", "IRI m/km", "class",
                           "Gd(n0) 1e-6", "w fit", "Rq mm", "Ra mm", "skew", "kurt");
  for (const auto& t : r.tracks) {
    std::cout << fmt::format("{:<8} {:>9.3f} {:>6} {:>12.2f} {:>8.2f} {:>9.3f} {:>9.3f} {:>9.3f} {:>9.3f}\n", t.name,
                             t.iri, t.iso8608_valid ? std::string(1, t.iso8608.cls) : "-",
                             t.iso8608_valid ? t.iso8608.gd_n0 * 1e6 : 0.0, t.iso8608_valid ? t.iso8608.w_fitted : 0.0,
                             t.stats.rq * 1e3, t.stats.ra * 1e3, t.stats.skewness, t.stats.kurtosis);
  }
  if (r.has_pair) std::cout << fmt::format("MRI {:.3f} m/km, HRI {:.3f} m/km\n", r.mri, r.hri);
  if (r.has_density) {
    std::cout << fmt::format("\namplitude density: {} shared bins of {:.4g} mm from {:.6g} to {:.6g} mm (the "
                             "densities with --json)\n",
                             r.tracks.front().density.x.size(), 1e3 * r.tracks.front().density.bin_width,
                             1e3 * r.density_bins.lo, 1e3 * r.density_bins.hi);
    std::cout << fmt::format("{:<8} {:>10} {:>10} {:>10} {:>9}\n", "track", "mean mm", "std mm", "max|dF|",
                             "outside");
    for (const auto& t : r.tracks)
      std::cout << fmt::format("{:<8} {:>10.3f} {:>10.3f} {:>10.4f} {:>9.4f}\n", t.name, 1e3 * t.density.mean,
                               1e3 * t.density.std, t.density.max_cdf_difference, t.density.outside);
  }
  if (!r.segments.empty()) {
    std::cout << fmt::format("\n{:>10} {:>10}", "start m", "end m");
    for (const auto& t : r.tracks) std::cout << fmt::format(" {:>10}", "IRI " + t.name);
    std::cout << "\n";
    for (const auto& s : r.segments) {
      std::cout << fmt::format("{:>10.1f} {:>10.1f}", s.start_m, s.end_m);
      for (double v : s.iri) std::cout << fmt::format(" {:>10.3f}", v);
      std::cout << "\n";
    }
  }
}

void run_filter(const FilterArgs& a) {
  RoadLoadOptions o;
  o.units = a.units;
  o.strict = a.strict;
  o.resample_dx = a.resample_dx;
  RoadProfile road = read_profile_file(a.file, o);
  const double fs = 1.0 / road.dx;  // samples per m
  for (auto& z : road.tracks) {
    if (a.detrend) z = detrend_linear(z);
    if (a.highpass > 0) z = sos_filtfilt(butterworth(a.order, FilterBand::highpass, 1.0 / a.highpass, 0, fs), z);
    if (a.lowpass > 0) z = sos_filtfilt(butterworth(a.order, FilterBand::lowpass, 0, 1.0 / a.lowpass, fs), z);
    if (!a.bandpass.empty()) {
      const auto [long_wl, short_wl] = parse_range(a.bandpass, "--bandpass");
      // LONG:SHORT wavelengths in m; accept either order.
      const double f1 = 1.0 / std::max(long_wl, short_wl), f2 = 1.0 / std::min(long_wl, short_wl);
      z = sos_filtfilt(butterworth(a.order, FilterBand::bandpass, f1, f2, fs), z);
    }
    if (a.moving_average > 0) {
      const std::size_t w = std::max<std::size_t>(1, std::size_t(std::llround(a.moving_average / road.dx)));
      z = moving_average(z, w);
    }
  }
  // No filter option: a format (and unit) conversion of the profile as read.
  if (a.highpass < 0 || a.lowpass < 0 || a.moving_average < 0)
    throw InputError("", 0, "filter", "wavelengths and lengths must be positive");
  write_profile(road, a.output, a.out_units);
  if (a.json)
    print_json({{"output", a.output}, {"samples", road.samples()}, {"dx_m", road.dx}, {"tracks", road.track_names}});
  else
    std::cerr << fmt::format("roughride: wrote {} ({} samples)\n", a.output, road.samples());
}

}  // namespace

void register_road_verbs(CLI::App& app) {
  auto* road = app.add_subcommand("road", "Road profiles: generate synthetic roads, analyse (IRI, ISO 8608, statistics), the IRI alone of a file of any length, filter, two-track coherence and roll, infer the road from a vehicle's measured response");
  road->require_subcommand(1);

  // ---- generate ----
  auto g = std::make_shared<GenerateArgs>();
  auto* gen = road->add_subcommand(
      "generate",
      "Generate a road profile from a PSD (sum of sinusoids with random phases, or the off-road shaping filter), "
      "optionally two tracks with a chosen coherence and deterministic features.\n"
      "PSD specs: iso8608:C (class mean, n0 = 0.1 cycles/m, w = 2), iso8608:Gd=2.56e-4[,w=2], "
      "powerlaw:G0=..,n0=..,w1=..[,w2=..], powerlaw:class=C, powerlaw:C=..,w=.., "
      "hac:mu1=..,mu2=..,mu3=..,mu4=..,mu5=.. (the off-road rational PSD), or a CSV file of n,gd. "
      "Without --psd the road is flat (features only).\n"
      "Features (--add, repeatable): bump:at=50,height=0.08,length=3.7[,shape=cosine|trapezoid|circular], "
      "pothole:at=..,depth=..,length=.., step:at=..,height=.., ramp:at=..,grade=..[,length=..], "
      "markers:from=20,every=2,height=0.045,length=0.1[,count=N|to=X], leadin:length=30,ramp=10, "
      "leadout:length=30,ramp=10; each takes track=left|right|both.\n"
      "Output format by extension: .csv (x,z or x,left,right), .erd, .txt/.dat (plain columns).");
  gen->add_option("--psd", g->psd, "PSD spec (see above); omit for a flat road");
  gen->add_option("--length", g->length, "Profile length, m")->capture_default_str();
  gen->add_option("--dx", g->dx, "Sample interval, m")->capture_default_str();
  gen->add_option("--tracks", g->tracks, "Number of tracks: 1 (z) or 2 (left, right)")->capture_default_str();
  gen->add_option("--coherence", g->coherence,
                  "Two-track coherence: none | full | piecewise:n1=N (cycles/m, n1 = f1/v) | piecewise:f1=HZ,speed=V | "
                  "parametric:class=A..E[,a=1][,w=2] | parametric:omega_p=..,p=.. | paper-fit[:speed=5kmh,units=hz] (the "
                  "forestry paper's rational fit at its design speed) | rational:e0=..,e1=..,e2=..,d0=..,d1=..,d2=..[,"
                  "speed=V]. Method filter takes none, full, paper-fit and rational.")
      ->capture_default_str();
  gen->add_option("--track-width", g->track_width, "Distance between the tracks, m (parametric coherence)")
      ->capture_default_str();
  gen->add_option("--band", g->band,
                  "Spatial frequency band NMIN:NMAX in cycles/m (default 0.011 to the Nyquist of --dx; hac and "
                  "tables: the whole record)");
  gen->add_option("--seed", g->seed, "Random seed (a fixed seed gives identical files on every machine)")
      ->capture_default_str();
  gen->add_option("--method", g->method, "fft (sum of sinusoids) or filter (hac shaping filter driven by white noise, exact discretisation)")
      ->capture_default_str();
  gen->add_option("--add", g->add, "Add a deterministic feature (repeatable; see above)");
  gen->add_option("--units", g->units, "Elevation units of the output file: m or mm")->capture_default_str();
  gen->add_option("-o,--output", g->output, "Output profile file (.csv, .erd, .txt)")->required();
  gen->add_flag("--json", g->json, "Print a JSON summary on stdout");
  gen->callback([g] { run_generate(*g); });

  // ---- analyze ----
  auto a = std::make_shared<AnalyzeArgs>();
  auto* an = road->add_subcommand(
      "analyze",
      "Analyse a profile: IRI per ASTM E1926 (250 mm moving average when dx < 0.25 m, 11 m initialisation, exact "
      "state transition) per track and per --segment, MRI and HRI for two tracks, statistics (mean, Ra, Rq, "
      "variance, RMS, skewness, kurtosis, min, max, range), Welch displacement PSD and ISO 8608 class (w = 2) with "
      "the free fit. Statistics and PSD are taken about the least-squares line (a measured grade is not roughness; "
      "--no-detrend keeps the raw values); IRI is unaffected by a grade.\n"
      "FILE: .csv, .erd, .crg, plain text (.txt/.dat), or a generator spec (with --length/--dx/--seed).");
  an->alias("analyse");
  an->add_option("FILE", a->file, "Profile file or generator spec")->required();
  an->add_option("--segment", a->segment, "Report the IRI per segment of this length, m");
  an->add_option("-o,--psd-output", a->psd_out,
                  "Write the displacement PSD as CSV n,gd, readable by `road generate --psd FILE` and `spectral "
                  "--road-psd FILE` (two tracks: the mean of their PSDs)");
  an->add_option("--psd-track", a->psd_track, "With -o on a two-track road: write this track's PSD (left or right)");
  an->add_flag("--json", a->json, "Print one JSON object on stdout");
  an->add_option("--units", a->units, "Elevation units of a file without unit information: m|mm");
  an->add_flag("--strict", a->strict, "Refuse irregularly spaced profiles instead of resampling them");
  an->add_option("--resample-dx", a->resample_dx, "Interval for resampling irregular files, m (default: mean spacing)");
  an->add_flag("--no-detrend", a->no_detrend, "Statistics and PSD of the raw elevations");
  an->add_option("--jobs", a->jobs,
                 "Threads for the per-track IRI, statistics, PSD and segments (default: the machine's; the result "
                 "is the same for any value)");
  an->add_flag("--density", a->density,
               "Amplitude probability density of each track's elevations (about the least-squares line unless "
               "--no-detrend) beside the Gaussian of the same mean and std, with the distribution functions and the "
               "fraction outside the bins; one set of bins for all tracks. Elevation in m, density in 1/m (JSON "
               "keys as `signal ... pdf --json`)");
  an->add_option("--bins", a->density_bins,
                 "--density: number of bins (default Freedman-Diaconis on the pooled tracks, 10-200 bins)");
  an->add_option("--range", a->density_range,
                 "--density: bins over LO:HI, m, instead of the pooled extremes (write --range=-0.01:0.01); "
                 "samples outside count in 'outside'");
  an->add_option("--offsets", a->offsets, "OpenCRG: lateral positions v of the profiles, m (positive left)")
      ->delimiter(',');
  an->add_option("--tracks", a->tracks, "Generator spec / OpenCRG: number of tracks")->capture_default_str();
  an->add_option("--track-width", a->track_width, "Generator / OpenCRG: distance between tracks, m")
      ->capture_default_str();
  an->add_option("--length", a->length, "Generator spec: length, m (default 1000)");
  an->add_option("--dx", a->dx, "Generator spec: sample interval, m")->capture_default_str();
  an->add_option("--seed", a->seed, "Generator spec: random seed")->capture_default_str();
  an->add_option("--coherence", a->coherence, "Generator spec: two-track coherence")->capture_default_str();
  an->add_option("--add", a->add, "Add a feature before analysing (repeatable)");
  an->callback([a] { run_analyze(*a); });

  // ---- filter ----
  auto f = std::make_shared<FilterArgs>();
  auto* fi = road->add_subcommand(
      "filter",
      "Filter a profile in distance and write it in any supported format: linear detrend, zero-phase Butterworth "
      "high-pass/low-pass/band-pass (forward-backward, so the magnitude is squared: -6 dB at the cut-off "
      "wavelength), then a centred moving average. Cut-offs are wavelengths in m, e.g. --highpass 91 removes "
      "wavelengths longer than 91 m as road agencies' profilers do. With no filter option it converts the "
      "profile to the output's format and units.");
  fi->add_option("FILE", f->file, "Profile file (.csv, .erd, .crg, plain text)")->required();
  fi->add_option("-o,--output", f->output, "Output profile file (.csv, .erd, .txt)")->required();
  fi->add_option("--highpass", f->highpass, "High-pass cut-off wavelength, m (e.g. 91)");
  fi->add_option("--lowpass", f->lowpass, "Low-pass cut-off wavelength, m");
  fi->add_option("--bandpass", f->bandpass, "Band-pass LONG:SHORT cut-off wavelengths, m");
  fi->add_option("--order", f->order, "Butterworth order (per pass; band-pass: per edge)")->capture_default_str();
  fi->add_option("--moving-average", f->moving_average, "Centred moving average over this base length, m (e.g. 0.25)");
  fi->add_flag("--detrend", f->detrend, "Remove the least-squares straight line");
  fi->add_option("--units", f->units, "Elevation units of a file without unit information: m|mm");
  fi->add_option("--out-units", f->out_units, "Elevation units of the output: m or mm")->capture_default_str();
  fi->add_flag("--strict", f->strict, "Refuse irregularly spaced profiles instead of resampling them");
  fi->add_option("--resample-dx", f->resample_dx, "Interval for resampling irregular files, m");
  fi->add_flag("--json", f->json, "Print a JSON summary on stdout");
  fi->callback([f] { run_filter(*f); });

  register_road_two_track_verbs(road);
  register_road_infer_verb(road);
  register_road_merge_verb(road);
  register_road_iri_verb(road);
}

}  // namespace roughride::cli
