// Verbs `signal` (toolkit on one channel), `vibration` (ISO 2631-1) and
// `compare` (simulated against measured). The numbers all come from the
// library (roughride/signal/*, roughride/assess/*); this file reads files,
// picks columns and prints.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "cli_common.hpp"
#include "roughride/assess/third_octave.hpp"
#include "roughride/assess/vibration.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/signal/compare.hpp"
#include "roughride/signal/density.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/signal/integrate.hpp"
#include "roughride/signal/resample.hpp"
#include "roughride/signal/smoothing.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/signal/statistics.hpp"
#include "roughride/signal/timeseries.hpp"

namespace roughride::cli {
namespace {

using nlohmann::json;

json stats_json(const Statistics& s) {
  return {{"count", s.count}, {"mean", s.mean}, {"ra", s.ra},       {"rq", s.rq},
          {"variance", s.variance}, {"std", s.std}, {"rms", s.rms}, {"skewness", s.skewness},
          {"kurtosis", s.kurtosis}, {"min", s.min}, {"max", s.max}, {"range", s.range}};
}

void print_stats_table(const Statistics& s, const std::string& unit_hint) {
  const auto row = [](const char* name, double v, const char* note) {
    std::cout << fmt::format("  {:<10} {:>14.6g}  {}\n", name, v, note);
  };
  row("mean", s.mean, "");
  row("Ra", s.ra, "mean |x - mean|");
  row("Rq (std)", s.rq, "r.m.s. deviation");
  row("variance", s.variance, "");
  row("RMS", s.rms, "of the raw values");
  row("skewness", s.skewness, "Rsk");
  row("kurtosis", s.kurtosis, "Rku, 3 for a Gaussian");
  row("min", s.min, "");
  row("max", s.max, "");
  row("range", s.range, "");
  (void)unit_hint;
}

// Welch segment as "1024" (samples) or "4s" (seconds).
struct SegmentSpec {
  std::size_t samples = 0;
  double seconds = 0;
};

SegmentSpec parse_segment_spec(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const std::string unit(end);
  if (end == text.c_str() || !(v > 0) || !std::isfinite(v) || !(unit.empty() || unit == "s"))
    throw InputError("", 0, "--segment", fmt::format("'{}' is not a segment length (samples, or seconds as 4s)", text));
  SegmentSpec s;
  if (unit == "s")
    s.seconds = v;
  else
    s.samples = std::size_t(std::lround(v));
  return s;
}

// Segment in samples at rate fs for a record of n samples; empty text gives
// about 8 segments (≈ 15 averages with 50 % overlap), a power of two.
std::size_t parse_segment(const std::string& text, double fs, std::size_t n) {
  if (text.empty()) {
    std::size_t seg = 16;
    while (seg * 2 <= n / 8) seg *= 2;
    return std::min(seg, n);
  }
  const SegmentSpec s = parse_segment_spec(text);
  const std::size_t seg = s.seconds > 0 ? std::size_t(std::lround(s.seconds * fs)) : s.samples;
  if (seg < 4) throw InputError("", 0, "--segment", "segment must hold at least 4 samples");
  return std::min(seg, n);
}

struct Channel {
  CsvTable table;
  Sampling sampling;
  std::string column;
  std::vector<double> values;
  std::vector<double> time() const {
    std::vector<double> t(values.size());
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = sampling.t0 + double(i) / sampling.fs;
    return t;
  }
};

Channel load_channel(const std::string& file, const std::string& column, std::optional<double> rate) {
  Channel c;
  c.table = read_csv_table(file);
  c.sampling = table_sampling(c.table, rate);
  c.column = column;
  c.values = c.table.column(column);
  return c;
}

void write_columns(const std::string& path, const std::vector<std::string>& names,
                   const std::vector<std::span<const double>>& cols) {
  AtomicOutputFile f(path);
  write_csv(f.stream(), names, cols);
  f.commit();
  std::cerr << fmt::format("roughride: wrote {} ({} rows)\n", path, cols.empty() ? 0 : cols.front().size());
}

std::string fmt_duration(double s) {
  if (s >= 3600 && std::fmod(s, 3600) == 0) return fmt::format("{:g} h", s / 3600);
  if (s >= 60 && std::fmod(s, 60) == 0) return fmt::format("{:g} min", s / 60);
  return fmt::format("{:g} s", s);
}

// ---------------------------------------------------------------------------
// signal

struct SignalOptions {
  std::string file, column, operation = "stats", output;
  std::optional<double> rate;
  bool json = false;
  // pre-processing
  bool detrend = false;
  std::optional<double> lowpass, highpass;
  std::string bandpass;
  int order = 4;
  // operations
  std::string segment;
  std::size_t pad = 0, bins = 0, window = 11;
  int poly = 3, deriv = 0;
  double drift_hz = 0.1;
  int drift_order = 2;
  std::optional<double> to_rate;
  std::string marks, runs, band = "0.5:80";
  int degree = 2;
  double dx = 0, step = 0;
  std::string align = "t";
};

void run_signal(const SignalOptions& o) {
  Channel ch = load_channel(o.file, o.column, o.rate);
  const double fs = ch.sampling.fs;
  std::vector<double> x = ch.values;
  std::vector<std::string> steps;
  if (o.detrend) {
    x = detrend_linear(x);
    steps.push_back("detrended");
  }
  const bool any_filter = o.lowpass || o.highpass || !o.bandpass.empty();
  if (any_filter) {
    if (o.order < 1 || o.order > 20) throw InputError("", 0, "--order", "filter order must be 1 to 20");
    if ((o.lowpass ? 1 : 0) + (o.highpass ? 1 : 0) + (o.bandpass.empty() ? 0 : 1) > 1)
      throw InputError("", 0, "--lowpass", "give one of --lowpass, --highpass, --bandpass");
    SosFilter f;
    if (o.lowpass) {
      f = butterworth(o.order, FilterBand::lowpass, *o.lowpass, *o.lowpass, fs);
      steps.push_back(fmt::format("low-pass {} Hz, order {}, zero-phase", *o.lowpass, o.order));
    } else if (o.highpass) {
      f = butterworth(o.order, FilterBand::highpass, *o.highpass, *o.highpass, fs);
      steps.push_back(fmt::format("high-pass {} Hz, order {}, zero-phase", *o.highpass, o.order));
    } else {
      const auto [lo, hi] = parse_range(o.bandpass, "--bandpass");
      f = butterworth(o.order, FilterBand::bandpass, lo, hi, fs);
      steps.push_back(fmt::format("band-pass {}-{} Hz, order {}, zero-phase", lo, hi, o.order));
    }
    x = sos_filtfilt(f, x);
  }
  const std::size_t n = x.size();
  const std::vector<double> t = ch.time();
  json j = {{"file", o.file},      {"column", o.column},        {"operation", o.operation},
            {"samples", n},        {"rate_hz", fs},             {"duration_s", double(n) / fs},
            {"preprocessing", steps}};
  const bool human = !o.json;
  if (human) {
    std::cout << fmt::format("roughride signal {}: {} '{}', {} samples at {:g} Hz ({:g} s)\n", o.operation, o.file,
                             o.column, n, fs, double(n) / fs);
    for (const auto& s : steps) std::cout << "  preprocessing: " << s << "\n";
  }
  const std::string& op = o.operation;

  if (op == "stats" || op == "filter") {
    const Statistics s = compute_statistics(x);
    j["stats"] = stats_json(s);
    if (human) print_stats_table(s, "");
    if (!o.output.empty()) write_columns(o.output, {"t", o.column}, {t, x});
  } else if (op == "pdf") {
    const DensityEstimate d = probability_density(x, o.bins);
    j["mean"] = d.mean;
    j["std"] = d.std;
    j["bin_width"] = d.bin_width;
    j["max_cdf_difference"] = d.max_cdf_difference;
    j["x"] = d.x;
    j["density"] = d.density;
    j["gaussian"] = d.gaussian;
    j["cdf"] = d.cdf;
    j["gaussian_cdf"] = d.gaussian_cdf;
    if (human) {
      std::cout << fmt::format("  fitted Gaussian: mean {:.6g}, std {:.6g}; {} bins of {:.4g}\n", d.mean, d.std,
                               d.x.size(), d.bin_width);
      std::cout << fmt::format("  largest |F_empirical - F_Gaussian| = {:.4f}\n", d.max_cdf_difference);
      std::cout << fmt::format("  {:>12} {:>12} {:>12} {:>8} {:>8}\n", "x", "density", "gaussian", "cdf", "gauss");
      for (std::size_t i = 0; i < d.x.size(); ++i)
        std::cout << fmt::format("  {:>12.5g} {:>12.5g} {:>12.5g} {:>8.4f} {:>8.4f}\n", d.x[i], d.density[i],
                                 d.gaussian[i], d.cdf[i], d.gaussian_cdf[i]);
    }
    if (!o.output.empty())
      write_columns(o.output, {"x", "density", "gaussian", "cdf", "gaussian_cdf"},
                    {d.x, d.density, d.gaussian, d.cdf, d.gaussian_cdf});
  } else if (op == "psd" || op == "periodogram" || op == "spectrum") {
    Spectrum s;
    std::string what;
    if (op == "psd") {
      const std::size_t seg = parse_segment(o.segment, fs, n);
      s = welch_psd(x, fs, seg);
      j["segment"] = seg;
      j["window"] = "hann";
      j["overlap"] = 0.5;
      what = fmt::format("Welch PSD, Hann, 50 % overlap, segment {} samples ({:g} s)", seg, double(seg) / fs);
    } else if (op == "periodogram") {
      std::size_t pad = o.pad;
      if (pad == 0) {
        pad = 1;
        while (pad < n) pad *= 2;
      }
      s = periodogram(x, fs, pad);
      j["pad_to"] = std::max(pad, n);
      what = fmt::format("periodogram, rectangular window, zero-padded to {} samples", std::max(pad, n));
    } else {
      s = amplitude_spectrum(x, fs);
      what = "single-sided amplitude spectrum (a sine of amplitude A shows A)";
    }
    const double df = s.frequency.size() > 1 ? s.frequency[1] - s.frequency[0] : 0.0;
    const double peak = spectral_peak(s.frequency, s.value, df * 0.5, fs / 2);
    j["frequency_resolution_hz"] = df;
    j["peak_hz"] = peak;
    if (op != "spectrum") j["rms"] = band_rms(s.frequency, s.value, 0.0, fs / 2);
    j["frequency_hz"] = s.frequency;
    j[op == "spectrum" ? "amplitude" : "psd"] = s.value;
    if (human) {
      std::cout << "  " << what << "\n";
      std::cout << fmt::format("  resolution {:.6g} Hz, {} frequencies, peak at {:.6g} Hz\n", df, s.frequency.size(), peak);
      if (op != "spectrum")
        std::cout << fmt::format("  r.m.s. from the PSD (square root of its integral): {:.6g}\n",
                                 j["rms"].get<double>());
      if (o.output.empty()) std::cout << "  (write the spectrum with -o FILE, or use --json)\n";
    }
    if (!o.output.empty())
      write_columns(o.output, {"f", op == "spectrum" ? "amplitude" : "psd"}, {s.frequency, s.value});
  } else if (op == "bands") {
    const auto [lo, hi] = parse_range(o.band, "--band");
    const std::size_t seg = parse_segment(o.segment, fs, n);
    const Spectrum s = welch_psd(x, fs, seg);
    const auto bands = third_octave_bands(lo, std::min(hi, fs / 2));
    const auto rms = third_octave_rms(s.frequency, s.value, bands);
    json arr = json::array();
    std::vector<double> fc, nom, r, b8;
    if (human)
      std::cout << fmt::format("  one-third-octave band r.m.s. from the Welch PSD (segment {} samples)\n"
                               "  {:>8} {:>8} {:>12} {:>14}\n",
                               seg, "fc Hz", "nominal", "rms", "ISO 1978 8h FDP");
    for (std::size_t i = 0; i < bands.size(); ++i) {
      const auto bnd = iso2631_1978_boundary(bands[i].nominal_hz, 8.0);
      arr.push_back({{"fc", bands[i].center_hz},
                     {"nominal", bands[i].nominal_hz},
                     {"lower", bands[i].lower_hz},
                     {"upper", bands[i].upper_hz},
                     {"rms", rms[i]},
                     {"boundary_1978_fdp_8h", bnd ? json(*bnd) : json(nullptr)}});
      fc.push_back(bands[i].center_hz);
      nom.push_back(bands[i].nominal_hz);
      r.push_back(rms[i]);
      b8.push_back(bnd ? *bnd : NAN);
      if (human)
        std::cout << fmt::format("  {:>8.4g} {:>8g} {:>12.5g} {:>14}\n", bands[i].center_hz, bands[i].nominal_hz, rms[i],
                                 bnd ? fmt::format("{:g}", *bnd) : "-");
    }
    j["segment"] = seg;
    j["third_octave"] = arr;
    if (!o.output.empty()) write_columns(o.output, {"fc", "nominal", "rms", "boundary_1978_fdp_8h"}, {fc, nom, r, b8});
  } else if (op == "smooth") {
    const auto y = savitzky_golay(x, o.window, o.poly, o.deriv, 1.0 / fs);
    j["window"] = o.window;
    j["poly"] = o.poly;
    j["derivative"] = o.deriv;
    j["stats"] = stats_json(compute_statistics(y));
    if (human) {
      std::cout << fmt::format("  Savitzky-Golay: window {} samples, polynomial order {}, derivative {}\n", o.window,
                               o.poly, o.deriv);
      print_stats_table(compute_statistics(y), "");
    }
    if (!o.output.empty()) write_columns(o.output, {"t", o.column + (o.deriv ? "_d" + std::to_string(o.deriv) : "_sg")}, {t, y});
  } else if (op == "integrate") {
    DriftControl d;
    d.highpass_hz = o.drift_hz;
    d.order = o.drift_order;
    const auto m = integrate_acceleration(x, fs, d);
    const Statistics sv = compute_statistics(m.velocity), sd = compute_statistics(m.displacement);
    j["drift_highpass_hz"] = d.highpass_hz;
    j["drift_order"] = d.order;
    j["velocity"] = stats_json(sv);
    j["displacement"] = stats_json(sd);
    if (human) {
      std::cout << fmt::format("  drift control: linear detrend + zero-phase high-pass {} Hz (order {}) before and "
                               "after each integration\n",
                               d.highpass_hz, d.order);
      std::cout << fmt::format("  velocity:     rms {:.6g}, min {:.6g}, max {:.6g}\n", sv.rms, sv.min, sv.max);
      std::cout << fmt::format("  displacement: rms {:.6g}, min {:.6g}, max {:.6g}\n", sd.rms, sd.min, sd.max);
    }
    if (!o.output.empty())
      write_columns(o.output, {"t", "acceleration", "velocity", "displacement"}, {t, x, m.velocity, m.displacement});
  } else if (op == "resample") {
    if (!o.to_rate) throw InputError("", 0, "--to-rate", "resample needs --to-rate HZ");
    const auto y = resample(x, fs, *o.to_rate);
    std::vector<double> tn(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) tn[i] = ch.sampling.t0 + double(i) / *o.to_rate;
    j["to_rate_hz"] = *o.to_rate;
    j["samples_out"] = y.size();
    j["stats"] = stats_json(compute_statistics(y));
    if (human)
      std::cout << fmt::format("  resampled to {:g} Hz: {} samples{}\n", *o.to_rate, y.size(),
                               *o.to_rate < fs ? " (anti-alias low-pass at 0.45 x new rate)" : "");
    if (!o.output.empty()) write_columns(o.output, {"t", o.column}, {tn, y});
  } else if (op == "distance") {
    if (o.marks.empty()) throw InputError("", 0, "--marks", "distance needs --marks FILE (columns t and x)");
    const CsvTable mk = read_csv_table(o.marks);
    const std::string xname = mk.find("x") >= 0 ? "x" : "distance";
    const auto fit = fit_distance_polynomial(mk.column("t"), mk.column(xname), o.degree);
    const auto ds = time_to_distance(t, x, fit, o.dx);
    j["degree"] = fit.degree;
    j["coefficients"] = fit.coefficients;
    j["t_mid"] = fit.t_mid;
    j["t_scale"] = fit.t_scale;
    j["marks"] = mk.rows();
    j["rms_residual_m"] = fit.rms_residual;
    j["max_residual_m"] = fit.max_residual;
    j["dx_m"] = ds.dx;
    j["samples_out"] = ds.x.size();
    j["start_m"] = ds.x.front();
    j["end_m"] = ds.x.back();
    if (human) {
      std::cout << fmt::format("  distance polynomial of degree {} through {} marks: residual rms {:.4g} m, max {:.4g} m\n",
                               fit.degree, mk.rows(), fit.rms_residual, fit.max_residual);
      std::cout << fmt::format("  {} samples from {:.3f} m to {:.3f} m, step {:.5g} m; speed {:.3f} to {:.3f} m/s\n",
                               ds.x.size(), ds.x.front(), ds.x.back(), ds.dx, fit.speed(t.front()), fit.speed(t.back()));
    }
    if (!o.output.empty()) write_columns(o.output, {"x", o.column}, {ds.x, ds.value});
  } else if (op == "average") {
    std::vector<std::vector<double>> axes, vals;
    std::vector<std::string> files = {o.file};
    for (const auto& f : split_list(o.runs)) files.push_back(f);
    if (files.size() < 2) throw InputError("", 0, "--runs", "average needs the other runs: --runs FILE2,FILE3");
    for (std::size_t k = 0; k < files.size(); ++k) {
      std::vector<double> v = k == 0 ? x : read_csv_table(files[k]).column(o.column);
      if (o.align == "t") {
        const Channel c = k == 0 ? ch : load_channel(files[k], o.column, o.rate);
        axes.push_back(c.time());
      } else {
        axes.push_back(read_csv_table(files[k]).column(o.align));
      }
      if (k > 0 && any_filter) throw InputError("", 0, "--lowpass", "filters are not applied to averaged runs");
      vals.push_back(std::move(v));
    }
    const double step = o.step > 0 ? o.step : (o.align == "t" ? 1.0 / fs : (axes[0].back() - axes[0].front()) / double(axes[0].size() - 1));
    const auto avg = average_runs(axes, vals, step);
    double spread = 0;
    for (double s : avg.std) spread = std::max(spread, s);
    j["runs"] = avg.runs;
    j["files"] = files;
    j["align"] = o.align;
    j["step"] = step;
    j["samples_out"] = avg.axis.size();
    j["mean_stats"] = stats_json(compute_statistics(avg.mean));
    j["max_std_between_runs"] = spread;
    if (human) {
      std::cout << fmt::format("  average of {} runs on '{}' from {:.6g} to {:.6g} (step {:.6g}), {} samples\n", avg.runs,
                               o.align, avg.axis.front(), avg.axis.back(), step, avg.axis.size());
      std::cout << fmt::format("  largest standard deviation between runs: {:.6g}\n", spread);
      print_stats_table(compute_statistics(avg.mean), "");
    }
    if (!o.output.empty()) write_columns(o.output, {o.align, o.column + "_mean", o.column + "_std"}, {avg.axis, avg.mean, avg.std});
  } else {
    throw InputError("", 0, "operation", fmt::format("unknown operation '{}'", op));
  }
  if (o.json) print_json(j);
}

// ---------------------------------------------------------------------------
// vibration

struct VibrationCliOptions {
  std::string file, x, y, z, rx, ry, rz, exposure = "8h", method = "fft", z_weighting = "Wk", output;
  std::optional<double> rate;
  double tau = 1.0;
  bool keep_mean = false, json = false;
};

json axis_json(const AxisVibration& a) {
  return {{"weighting", std::string(weighting_name(a.weighting))},
          {"aw", a.aw},
          {"vdv", a.vdv},
          {"mtvv", a.mtvv},
          {"mtvv_exponential", a.mtvv_exponential},
          {"crest_factor", a.crest_factor},
          {"peak", a.peak},
          {"mtvv_ratio", a.mtvv_ratio},
          {"vdv_ratio", a.vdv_ratio},
          {"mtvv_flag", a.mtvv_flag},
          {"vdv_flag", a.vdv_flag},
          {"crest_flag", a.crest_flag},
          {"additional_method_needed", a.mtvv_flag || a.vdv_flag}};
}

void run_vibration(const VibrationCliOptions& o) {
  const CsvTable table = read_csv_table(o.file);
  const Sampling smp = table_sampling(table, o.rate);
  VibrationOptions opt;
  opt.exposure_s = parse_duration(o.exposure, "--exposure");
  opt.tau_s = o.tau;
  opt.remove_mean = !o.keep_mean;
  opt.z_weighting = parse_weighting(o.z_weighting, "--z-weighting");
  if (o.method == "fft")
    opt.method = WeightingMethod::fft;
  else if (o.method == "iir")
    opt.method = WeightingMethod::iir;
  else
    throw InputError("", 0, "--method", fmt::format("unknown method '{}' (fft or iir)", o.method));
  WholeBodyInput in;
  in.fs = smp.fs;
  const auto col = [&](const std::string& name) -> std::span<const double> {
    return name.empty() ? std::span<const double>{} : std::span<const double>(table.column(name));
  };
  in.x = col(o.x);
  in.y = col(o.y);
  in.z = col(o.z);
  in.rx = col(o.rx);
  in.ry = col(o.ry);
  in.rz = col(o.rz);
  const WholeBodyVibration r = evaluate_whole_body(in, opt);

  json axes = json::object();
  for (const auto& a : r.axes) axes[a.axis] = axis_json(a);
  const auto& eu = r.eu;
  json j = {{"file", o.file},
            {"samples", table.rows()},
            {"rate_hz", smp.fs},
            {"duration_s", r.duration_s},
            {"exposure_s", r.exposure_s},
            {"weighting_method", o.method},
            {"tau_s", opt.tau_s},
            {"axes", axes},
            {"av_health", r.av_health},
            {"av_comfort", r.av_comfort},
            {"a8", r.a8},
            {"eu_directive",
             {{"a8", eu.a8},
              {"dominant_axis", eu.dominant_axis},
              {"action_value", EuDirectiveCheck::kActionA8},
              {"limit_value", EuDirectiveCheck::kLimitA8},
              {"action_exceeded", eu.action_exceeded},
              {"limit_exceeded", eu.limit_exceeded},
              {"vdv", eu.vdv},
              {"vdv_action_value", EuDirectiveCheck::kActionVdv},
              {"vdv_limit_value", EuDirectiveCheck::kLimitVdv},
              {"vdv_action_exceeded", eu.vdv_action_exceeded},
              {"vdv_limit_exceeded", eu.vdv_limit_exceeded}}},
            {"comfort", r.comfort},
            {"comfort_reactions", r.comfort_reactions},
            {"health_guidance", {{"aw", r.health_aw}, {"zone", r.health_zone}, {"zone_limits", {0.45, 0.9}}}},
            {"msdv_z", r.msdv_z ? json(*r.msdv_z) : json(nullptr)},
            {"warnings", r.warnings}};

  if (!o.output.empty()) {
    // The weighted signals and their running r.m.s., for plotting.
    std::vector<std::string> names = {"t"};
    std::vector<std::vector<double>> store;
    std::vector<double> t(table.rows());
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = smp.t0 + double(i) / smp.fs;
    for (const auto& a : r.axes) {
      const std::string& cname = a.axis == "x" ? o.x : a.axis == "y" ? o.y : a.axis == "z" ? o.z : a.axis == "rx" ? o.rx : a.axis == "ry" ? o.ry : o.rz;
      auto w = apply_weighting(table.column(cname), smp.fs, a.weighting, opt.method, opt.remove_mean);
      store.push_back(running_rms_linear(w, smp.fs, opt.tau_s));
      store.push_back(std::move(w));
      names.push_back(a.axis + "_w");
      names.push_back(a.axis + "_running_rms");
    }
    std::vector<std::span<const double>> cols = {t};
    for (std::size_t k = 0; k < store.size(); k += 2) {
      cols.emplace_back(store[k + 1]);
      cols.emplace_back(store[k]);
    }
    write_columns(o.output, names, cols);
  }
  if (o.json) {
    print_json(j);
    for (const auto& w : r.warnings) std::cerr << "roughride: warning: " << w << "\n";
    return;
  }
  for (const auto& w : r.warnings) std::cerr << "roughride: warning: " << w << "\n";
  std::cout << fmt::format("Whole-body vibration (ISO 2631-1), {}: {} samples at {:g} Hz, {:.1f} s; exposure {}\n\n",
                           o.file, table.rows(), smp.fs, r.duration_s, fmt_duration(r.exposure_s));
  std::cout << fmt::format("  {:<4} {:<4} {:>10} {:>11} {:>10} {:>7}  {}\n", "axis", "W", "a_w", "VDV", "MTVV", "crest",
                           "additional method");
  std::cout << fmt::format("  {:<4} {:<4} {:>10} {:>11} {:>10} {:>7}\n", "", "", "m/s2", "m/s^1.75", "m/s2", "");
  for (const auto& a : r.axes) {
    std::string flags;
    if (a.mtvv_flag) flags += fmt::format("MTVV/a_w={:.2f}>1.5 ", a.mtvv_ratio);
    if (a.vdv_flag) flags += fmt::format("VDV/(a_w T^1/4)={:.2f}>1.75", a.vdv_ratio);
    if (flags.empty()) flags = "not needed";
    std::cout << fmt::format("  {:<4} {:<4} {:>10.4f} {:>11.4f} {:>10.4f} {:>7.2f}  {}\n", a.axis,
                             weighting_name(a.weighting), a.aw, a.vdv, a.mtvv, a.crest_factor, flags);
  }
  std::cout << "\n";
  std::cout << fmt::format("  a_v health  (k 1.4, 1.4, 1):   {:.4f} m/s2\n", r.av_health);
  std::cout << fmt::format("  a_v comfort (k 1, 1, 1{}): {:.4f} m/s2  -> {}\n",
                           (in.rx.empty() && in.ry.empty() && in.rz.empty()) ? "" : "; rot 0.63, 0.4, 0.2", r.av_comfort,
                           r.comfort);
  std::cout << fmt::format("  A(8) (EU 2002/44/EC, {} axis): {:.4f} m/s2   action 0.5: {}   limit 1.15: {}\n",
                           eu.dominant_axis, eu.a8, eu.action_exceeded ? "EXCEEDED" : "below",
                           eu.limit_exceeded ? "EXCEEDED" : "below");
  std::cout << fmt::format("  VDV over {}: {:.3f} m/s^1.75   action 9.1: {}   limit 21: {}\n", fmt_duration(r.exposure_s),
                           eu.vdv, eu.vdv_action_exceeded ? "EXCEEDED" : "below",
                           eu.vdv_limit_exceeded ? "EXCEEDED" : "below");
  std::cout << fmt::format("  health guidance (4-8 h caution zone 0.45-0.9 m/s2): {:.4f} m/s2, {}\n", r.health_aw,
                           r.health_zone);
  if (r.msdv_z) std::cout << fmt::format("  MSDV_z (Wf, over the record): {:.4f} m/s^1.5\n", *r.msdv_z);
}

// ---------------------------------------------------------------------------
// compare

struct CompareCliOptions {
  std::string measured, simulated, columns, sim_columns, band = "0.5:30", align = "time", segment;
  std::optional<double> rate, sim_rate;
  double dx = 0;
  bool json = false;
};

void run_compare(const CompareCliOptions& o) {
  const CsvTable mt = read_csv_table(o.measured);
  const CsvTable st = read_csv_table(o.simulated);
  const auto mcols = split_list(o.columns);
  auto scols = o.sim_columns.empty() ? mcols : split_list(o.sim_columns);
  if (mcols.empty()) throw InputError("", 0, "--column", "no column given");
  if (scols.size() != mcols.size())
    throw InputError("", 0, "--sim-column", fmt::format("{} simulated columns for {} measured ones", scols.size(), mcols.size()));
  for (std::size_t i = 0; i < mcols.size(); ++i) {
    mt.column(mcols[i]);
    st.column(scols[i]);
  }
  CompareOptions copt;
  std::tie(copt.band_lo_hz, copt.band_hi_hz) = parse_range(o.band, "--band");
  std::vector<std::string> notes;

  // Each file's own time base (for spectra and for time alignment).
  std::optional<Sampling> ms, ss;
  try {
    ms = table_sampling(mt, o.rate);
  } catch (const InputError&) {
    if (o.align != "distance") throw;
  }
  try {
    ss = table_sampling(st, o.sim_rate ? o.sim_rate : o.rate);
  } catch (const InputError&) {
    if (o.align != "distance") throw;
  }
  const auto times = [](const Sampling& s, std::size_t n) {
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = s.t0 + double(i) / s.fs;
    return t;
  };

  // Common base: indices into the measured base plus simulated values on it.
  std::vector<double> base;  // abscissa of the common base
  double base_rate = 0;
  std::string base_name;
  std::vector<std::vector<double>> m_on, s_on;
  // Spans of each file used for spectra (the overlapping part).
  std::size_t m0 = 0, m1 = mt.rows(), s0 = 0, s1 = st.rows();
  if (o.align == "distance") {
    const auto& xm = mt.column("x");
    const auto& xs = st.column("x");
    for (const auto* xv : {&xm, &xs})
      for (std::size_t i = 1; i < xv->size(); ++i)
        if (!((*xv)[i] > (*xv)[i - 1]))
          throw InputError(xv == &xm ? o.measured : o.simulated, 0, "x", "distance column 'x' must increase");
    const double lo = std::max(xm.front(), xs.front()), hi = std::min(xm.back(), xs.back());
    if (!(hi > lo)) throw InputError("", 0, "--align", "the two files cover no common distance");
    const double dx = o.dx > 0 ? o.dx : (xm.back() - xm.front()) / double(xm.size() - 1);
    const std::size_t n = std::size_t(std::floor((hi - lo) / dx + 1e-9)) + 1;
    base.resize(n);
    for (std::size_t i = 0; i < n; ++i) base[i] = lo + double(i) * dx;
    base_rate = 1.0 / dx;
    base_name = "x";
    for (std::size_t c = 0; c < mcols.size(); ++c) {
      m_on.push_back(interpolate_linear(xm, mt.column(mcols[c]), base));
      s_on.push_back(interpolate_linear(xs, st.column(scols[c]), base));
    }
    notes.push_back(fmt::format("aligned by distance: both interpolated (linear) onto x = {:.3f} .. {:.3f} m, step {:.4g} m",
                                lo, hi, dx));
    m0 = std::size_t(std::lower_bound(xm.begin(), xm.end(), lo) - xm.begin());
    m1 = std::size_t(std::upper_bound(xm.begin(), xm.end(), hi) - xm.begin());
    s0 = std::size_t(std::lower_bound(xs.begin(), xs.end(), lo) - xs.begin());
    s1 = std::size_t(std::upper_bound(xs.begin(), xs.end(), hi) - xs.begin());
  } else if (o.align == "time" || o.align == "samples") {
    const std::vector<double> tm = times(*ms, mt.rows()), ts = times(*ss, st.rows());
    base_rate = ms->fs;
    base_name = "t";
    const bool same_base = mt.rows() == st.rows() && std::abs(ms->fs / ss->fs - 1) < 1e-9 &&
                           std::abs(ms->t0 - ss->t0) < 1e-6 / ms->fs;
    if (o.align == "samples" || same_base) {
      const std::size_t n = std::min(mt.rows(), st.rows());
      if (mt.rows() != st.rows())
        notes.push_back(fmt::format("compared sample by sample over the first {} samples", n));
      if (std::abs(ms->fs / ss->fs - 1) > 1e-9)
        notes.push_back(fmt::format("sample by sample although the rates differ ({:g} and {:g} Hz)", ms->fs, ss->fs));
      base.assign(tm.begin(), tm.begin() + std::ptrdiff_t(n));
      m1 = s1 = n;
      for (std::size_t c = 0; c < mcols.size(); ++c) {
        const auto& a = mt.column(mcols[c]);
        const auto& b = st.column(scols[c]);
        m_on.emplace_back(a.begin(), a.begin() + std::ptrdiff_t(n));
        s_on.emplace_back(b.begin(), b.begin() + std::ptrdiff_t(n));
      }
    } else {
      const double lo = std::max(tm.front(), ts.front()), hi = std::min(tm.back(), ts.back());
      if (!(hi > lo)) throw InputError("", 0, "--align", "the two files cover no common time span");
      m0 = std::size_t(std::lower_bound(tm.begin(), tm.end(), lo - 1e-9 / ms->fs) - tm.begin());
      m1 = std::size_t(std::upper_bound(tm.begin(), tm.end(), hi + 1e-9 / ms->fs) - tm.begin());
      s0 = std::size_t(std::lower_bound(ts.begin(), ts.end(), lo - 1e-9 / ss->fs) - ts.begin());
      s1 = std::size_t(std::upper_bound(ts.begin(), ts.end(), hi + 1e-9 / ss->fs) - ts.begin());
      base.assign(tm.begin() + std::ptrdiff_t(m0), tm.begin() + std::ptrdiff_t(m1));
      for (std::size_t c = 0; c < mcols.size(); ++c) {
        const auto& a = mt.column(mcols[c]);
        m_on.emplace_back(a.begin() + std::ptrdiff_t(m0), a.begin() + std::ptrdiff_t(m1));
        s_on.push_back(interpolate_linear(ts, st.column(scols[c]), base));
      }
      notes.push_back(fmt::format("time bases differ (measured {:g} Hz from {:g} s, {} samples; simulated {:g} Hz from {:g} "
                                  "s, {} samples): simulated resampled (linear) onto the measured times {:.4g} .. {:.4g} s",
                                  ms->fs, ms->t0, mt.rows(), ss->fs, ss->t0, st.rows(), lo, hi));
    }
  } else {
    throw InputError("", 0, "--align", fmt::format("unknown alignment '{}' (time, distance or samples)", o.align));
  }

  json channels = json::object();
  std::vector<std::pair<std::string, SignalComparison>> results;
  for (std::size_t c = 0; c < mcols.size(); ++c) {
    SignalComparison r = compare_pointwise(m_on[c], s_on[c]);
    if (!o.segment.empty()) {
      const SegmentSpec seg = parse_segment_spec(o.segment);
      copt.segment = seg.samples;
      copt.segment_s = seg.seconds;
    }
    if (ms && ss) {
      const auto& a = mt.column(mcols[c]);
      const auto& b = st.column(scols[c]);
      r.spectral = compare_spectra(std::span<const double>(a).subspan(m0, m1 - m0), ms->fs,
                                   std::span<const double>(b).subspan(s0, s1 - s0), ss->fs, copt);
    } else {
      r.spectral = compare_spectra(m_on[c], base_rate, s_on[c], base_rate, copt);
      if (c == 0) notes.push_back("no time base: spectra on the distance grid, frequencies in cycles/m");
    }
    const auto& sp = r.spectral;
    json bands = json::array();
    for (const auto& b : sp.bands)
      bands.push_back({{"fc", b.center_hz}, {"nominal", b.nominal_hz}, {"measured_rms", b.measured_rms},
                       {"simulated_rms", b.simulated_rms}, {"ratio", b.ratio}});
    channels[mcols[c]] = {
        {"measured_column", mcols[c]},
        {"simulated_column", scols[c]},
        {"samples", r.samples},
        {"measured", stats_json(r.measured)},
        {"simulated", stats_json(r.simulated)},
        {"rms_difference_pct", r.rms_difference_pct},
        {"rms_of_difference_pct", r.rms_of_difference_pct},
        {"r2", r.r2},
        {"correlation", r.correlation},
        {"psd",
         {{"band_hz", {sp.band_lo_hz, sp.band_hi_hz}},
          {"measured_rms", sp.measured_band_rms},
          {"simulated_rms", sp.simulated_band_rms},
          {"level_ratio", sp.level_ratio},
          {"measured_segment", sp.measured_segment},
          {"simulated_segment", sp.simulated_segment},
          {"bands", bands}}},
        {"peak_frequency",
         {{"measured_hz", sp.measured_peak_hz},
          {"simulated_hz", sp.simulated_peak_hz},
          {"relative_error", sp.peak_relative_error}}}};
    results.emplace_back(mcols[c], std::move(r));
  }
  for (const auto& n : notes) std::cerr << "roughride: note: " << n << "\n";
  if (o.json) {
    print_json({{"measured", o.measured},
                {"simulated", o.simulated},
                {"alignment", o.align},
                {"base", base_name},
                {"samples", base.size()},
                {"notes", notes},
                {"channels", channels}});
    return;
  }
  std::cout << fmt::format("Measured {} against simulated {} ({} common samples, aligned by {})\n", o.measured,
                           o.simulated, base.size(), o.align);
  for (const auto& [name, r] : results) {
    const auto& sp = r.spectral;
    std::cout << fmt::format("\nchannel {}\n", name);
    std::cout << fmt::format("  {:<10} {:>13} {:>13}\n", "", "measured", "simulated");
    const auto row = [](const char* label, double a, double b) {
      std::cout << fmt::format("  {:<10} {:>13.5g} {:>13.5g}\n", label, a, b);
    };
    row("mean", r.measured.mean, r.simulated.mean);
    row("Ra", r.measured.ra, r.simulated.ra);
    row("Rq (std)", r.measured.rq, r.simulated.rq);
    row("variance", r.measured.variance, r.simulated.variance);
    row("RMS", r.measured.rms, r.simulated.rms);
    row("skewness", r.measured.skewness, r.simulated.skewness);
    row("kurtosis", r.measured.kurtosis, r.simulated.kurtosis);
    row("min", r.measured.min, r.simulated.min);
    row("max", r.measured.max, r.simulated.max);
    row("range", r.measured.range, r.simulated.range);
    row("peak Hz", sp.measured_peak_hz, sp.simulated_peak_hz);
    std::cout << fmt::format("  RMS difference {:+.2f} % of measured (RMS of the difference {:.2f} %)\n",
                             r.rms_difference_pct, r.rms_of_difference_pct);
    std::cout << fmt::format("  R^2 = {:.4f}   correlation {:.4f}\n", r.r2, r.correlation);
    std::cout << fmt::format("  peak frequency error {:+.2f} %\n", 100 * sp.peak_relative_error);
    std::cout << fmt::format("  PSD {:g}-{:g} Hz: r.m.s. {:.5g} / {:.5g}, level ratio {:.3f}\n", sp.band_lo_hz,
                             sp.band_hi_hz, sp.measured_band_rms, sp.simulated_band_rms, sp.level_ratio);
    std::cout << fmt::format("  {:>8} {:>12} {:>12} {:>8}\n", "band Hz", "measured", "simulated", "ratio");
    for (const auto& b : sp.bands)
      std::cout << fmt::format("  {:>8g} {:>12.4g} {:>12.4g} {:>8.3f}\n", b.nominal_hz, b.measured_rms, b.simulated_rms,
                               b.ratio);
  }
}

}  // namespace

void register_signal_verbs(CLI::App& app) {
  // ---- signal
  {
    auto o = std::make_shared<SignalOptions>();
    auto* sub = app.add_subcommand(
        "signal",
        "Signal toolkit on one column of a CSV time series: statistics, amplitude density, spectra, filters, "
        "smoothing, integration, resampling, time-to-distance conversion, averaging of runs");
    sub->footer(
        "OPERATION (default stats):\n"
        "  stats        mean, Ra, Rq, variance, RMS, skewness, kurtosis, min, max, range\n"
        "  filter       apply --lowpass/--highpass/--bandpass and write the result (-o)\n"
        "  pdf          histogram density vs the fitted Gaussian, distribution functions (--bins)\n"
        "  psd          Welch PSD, Hann window, 50 % overlap (--segment N or --segment 4s)\n"
        "  periodogram  whole-record periodogram zero-padded to --pad samples (default next power of 2)\n"
        "  spectrum     single-sided FFT amplitude spectrum\n"
        "  bands        one-third-octave band r.m.s. (--band LO:HI) beside the ISO 2631 (1978) 8 h boundary\n"
        "  smooth       Savitzky-Golay (--window odd, --poly order, --deriv d)\n"
        "  integrate    acceleration -> velocity -> displacement, drift control by detrend and\n"
        "               zero-phase high-pass (--drift-hz, --drift-order) before and after each step\n"
        "  resample     to --to-rate HZ (anti-alias low-pass when reducing the rate; linear interpolation)\n"
        "  distance     time -> distance through a polynomial (--degree) fitted to --marks FILE (t,x);\n"
        "               output on a uniform distance grid (--dx)\n"
        "  average      mean and spread of this file and --runs FILE2,FILE3 aligned on --align t|COL\n"
        "Filters (--lowpass, --highpass, --bandpass, --detrend) pre-process the signal for any operation.\n"
        "-o FILE writes the operation's result as CSV (written whole or not at all); --json prints one\n"
        "JSON object. Input: CSV with a header, '#' comments; time from a 't' column or --rate.\n"
        "Example: roughride signal run.csv --column seat_az psd --segment 8s -o psd.csv");
    sub->add_option("file", o->file, "CSV time series")->required();
    sub->add_option("operation", o->operation, "stats | filter | pdf | psd | periodogram | spectrum | bands | smooth | "
                                               "integrate | resample | distance | average")
        ->check(CLI::IsMember({"stats", "filter", "pdf", "psd", "periodogram", "spectrum", "bands", "smooth",
                               "integrate", "resample", "distance", "average"}));
    sub->add_option("--column,-c", o->column, "column name (or 1-based number)")->required();
    sub->add_option("--rate", o->rate, "sampling rate in Hz when the file has no 't' column (overrides it)");
    sub->add_option("-o,--output", o->output, "write the result as CSV");
    sub->add_flag("--json", o->json, "print one JSON object");
    sub->add_flag("--detrend", o->detrend, "remove the least-squares line first");
    sub->add_option("--lowpass", o->lowpass, "zero-phase Butterworth low-pass corner, Hz");
    sub->add_option("--highpass", o->highpass, "zero-phase Butterworth high-pass corner, Hz");
    sub->add_option("--bandpass", o->bandpass, "zero-phase Butterworth band-pass LO:HI, Hz");
    sub->add_option("--order", o->order, "Butterworth order per pass (doubled by the forward-backward pass)")
        ->capture_default_str();
    sub->add_option("--segment", o->segment, "Welch segment: samples, or seconds with 's' (default ~n/8, power of 2)");
    sub->add_option("--pad", o->pad, "periodogram: zero-pad to this many samples");
    sub->add_option("--bins", o->bins, "pdf: number of bins (default Freedman-Diaconis)");
    sub->add_option("--band", o->band, "bands: LO:HI in Hz")->capture_default_str();
    sub->add_option("--window", o->window, "smooth: Savitzky-Golay window, odd number of samples")->capture_default_str();
    sub->add_option("--poly", o->poly, "smooth: polynomial order")->capture_default_str();
    sub->add_option("--deriv", o->deriv, "smooth: derivative order (0 = smoothing), output per s^d")->capture_default_str();
    sub->add_option("--drift-hz", o->drift_hz, "integrate: high-pass corner for drift control, Hz (0 = detrend only)")
        ->capture_default_str();
    sub->add_option("--drift-order", o->drift_order, "integrate: high-pass order per pass")->capture_default_str();
    sub->add_option("--to-rate", o->to_rate, "resample: new rate, Hz");
    sub->add_option("--marks", o->marks, "distance: CSV of timing marks with columns t (s) and x (m)");
    sub->add_option("--degree", o->degree, "distance: polynomial degree")->capture_default_str();
    sub->add_option("--dx", o->dx, "distance: output step, m (default: mean distance per sample)");
    sub->add_option("--runs", o->runs, "average: the other runs, FILE2,FILE3,...");
    sub->add_option("--align", o->align, "average: common abscissa, 't' or a column such as 'x'")->capture_default_str();
    sub->add_option("--step", o->step, "average: grid step of the common abscissa (default: the first run's)");
    sub->callback([o] { run_signal(*o); });
  }
  // ---- vibration
  {
    auto o = std::make_shared<VibrationCliOptions>();
    auto* sub = app.add_subcommand(
        "vibration",
        "Whole-body vibration per ISO 2631-1 of measured or simulated seat accelerations: a_w, VDV, MTVV, crest "
        "factor, a_v, A(8), EU 2002/44/EC checks, comfort, MSDV");
    sub->footer(
        "Weightings: z Wk (or --z-weighting Wb), x/y Wd, rotations rx/ry/rz We. Health a_v uses k = 1.4, 1.4, 1;\n"
        "comfort a_v k = 1, 1, 1 and 0.63, 0.4, 0.2 m/rad for rotations. A(8) = max(1.4 a_wx, 1.4 a_wy, a_wz)\n"
        "* sqrt(T/8h) for the --exposure T, checked against 0.5 (action) and 1.15 m/s2 (limit); VDV scaled to T\n"
        "by (T/T_record)^1/4 against 9.1 and 21 m/s^1.75. Running r.m.s. with --tau (linear: MTVV; exponential\n"
        "also reported). The additional method is flagged when MTVV/a_w > 1.5 or VDV/(a_w T^1/4) > 1.75.\n"
        "Weighting method: fft (default) applies the exact analog W(j2pi f) to every FFT bin of the zero-padded\n"
        "record at any rate; iir is a causal pre-warped biquad cascade, accurate to <1 % at 1 kHz and above.\n"
        "Units: accelerations m/s2, rotations rad/s2. -o FILE writes the weighted signals and running r.m.s.\n"
        "Example: roughride vibration seat.csv --z az --x ax --y ay --exposure 4h --json");
    sub->add_option("file", o->file, "CSV time series")->required();
    sub->add_option("--z", o->z, "column of the vertical seat acceleration, m/s2")->required();
    sub->add_option("--x", o->x, "column of the fore-aft seat acceleration, m/s2");
    sub->add_option("--y", o->y, "column of the lateral seat acceleration, m/s2");
    sub->add_option("--rx", o->rx, "column of the roll acceleration, rad/s2 (comfort)");
    sub->add_option("--ry", o->ry, "column of the pitch acceleration, rad/s2 (comfort)");
    sub->add_option("--rz", o->rz, "column of the yaw acceleration, rad/s2 (comfort)");
    sub->add_option("--rate", o->rate, "sampling rate in Hz when the file has no 't' column");
    sub->add_option("--exposure", o->exposure, "daily exposure time (8h, 30min, 90s)")->capture_default_str();
    sub->add_option("--tau", o->tau, "running r.m.s. integration time, s")->capture_default_str();
    sub->add_option("--method", o->method, "weighting filter: fft or iir")->capture_default_str();
    sub->add_option("--z-weighting", o->z_weighting, "weighting of the z axis: Wk or Wb")->capture_default_str();
    sub->add_flag("--keep-mean", o->keep_mean, "do not remove each channel's mean before weighting");
    sub->add_option("-o,--output", o->output, "write weighted signals and running r.m.s. as CSV");
    sub->add_flag("--json", o->json, "print one JSON object");
    sub->callback([o] { run_vibration(*o); });
  }
  // ---- compare
  {
    auto o = std::make_shared<CompareCliOptions>();
    auto* sub = app.add_subcommand(
        "compare",
        "Simulated against measured: statistics side by side, RMS difference, R^2, PSD levels per one-third-octave "
        "band, peak (natural) frequencies");
    sub->footer(
        "zeta = measured, eta = simulated. RMS difference = 100 (RMS eta - RMS zeta)/RMS zeta; also the RMS of\n"
        "eta - zeta in % of RMS zeta. R^2 = 1 - sum (zeta-eta)^2 / sum (zeta - mean zeta)^2.\n"
        "Alignment: time (default; when the time bases differ the simulated signal is resampled, linearly,\n"
        "onto the measured times over the common span, and a note says so), distance (both files need an 'x'\n"
        "column; both are interpolated onto a common distance grid, --dx), or samples (index by index).\n"
        "Spectra (Welch, Hann, 50 %) are taken on each file's own time base over the common span; the peak\n"
        "frequency is the PSD maximum in --band.\n"
        "Example: roughride compare measured.csv sim.csv --column az --sim-column seat_az --band 0.5:20");
    sub->add_option("measured", o->measured, "CSV of the measurement")->required();
    sub->add_option("simulated", o->simulated, "CSV of the simulation (e.g. from roughride simulate)")->required();
    sub->add_option("--column,-c", o->columns, "column(s) to compare, comma-separated")->required();
    sub->add_option("--sim-column", o->sim_columns, "the simulated file's column(s) when named differently");
    sub->add_option("--rate", o->rate, "rate in Hz for files without a 't' column");
    sub->add_option("--sim-rate", o->sim_rate, "rate in Hz of the simulated file when it differs");
    sub->add_option("--band", o->band, "PSD comparison and peak band FMIN:FMAX, Hz")->capture_default_str();
    sub->add_option("--segment", o->segment, "Welch segment (samples, or seconds as 8s); default automatic");
    sub->add_option("--align", o->align, "time, distance or samples")->capture_default_str();
    sub->add_option("--dx", o->dx, "distance alignment: grid step, m (default: the measured file's)");
    sub->add_flag("--json", o->json, "print one JSON object");
    sub->callback([o] { run_compare(*o); });
  }
}

}  // namespace roughride::cli
