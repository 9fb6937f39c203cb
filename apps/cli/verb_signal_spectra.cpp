// signal stats | filter | pdf | psd | periodogram | spectrum | bands.
#include "verb_signal_common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "cli_common.hpp"
#include "roughride/error.hpp"
#include "roughride/assess/third_octave.hpp"
#include "roughride/signal/compare.hpp"
#include "roughride/signal/density.hpp"
#include "roughride/signal/spectrum.hpp"

namespace roughride::cli {

using nlohmann::json;

void signal_stats(SignalRun& r) {
  auto& [o, ch, x, t, fs, n, human, any_filter, j] = r;
  const Statistics s = compute_statistics(x);
  j["stats"] = stats_json(s);
  if (human) print_stats_table(s);
  if (!o.output.empty()) write_columns(o.output, {r.ch.abscissa, o.column}, {t, x});
}

void signal_pdf(SignalRun& r) {
  auto& [o, ch, x, t, fs, n, human, any_filter, j] = r;
  if (o.bins > 0) check_count(double(o.bins), "--bins", "bins");
  std::optional<std::pair<double, double>> range;
  if (!o.range.empty()) range = parse_range(o.range, "--range");
  const std::span<const double> one[] = {x};
  const DensityEstimate d = probability_density(x, shared_bins(one, o.bins, range));
  j["mean"] = d.mean;
  j["outside"] = d.outside;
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
}

void signal_spectrum(SignalRun& r) {
  auto& [o, ch, x, t, fs, n, human, any_filter, j] = r;
  const std::string& op = o.operation;
  Spectrum s;
  std::string what;
  if (op == "psd") {
    const std::size_t seg = segment_samples(o.segment, fs, n);
    s = welch_psd(x, fs, seg);
    j["segment"] = seg;
    j["window"] = "hann";
    j["overlap"] = 0.5;
    what = fmt::format("Welch PSD, Hann, 50 % overlap, segment {} samples ({:g} s)", seg, double(seg) / fs);
  } else if (op == "periodogram") {
    if (o.pad > 0) check_count(double(o.pad), "--pad", "samples");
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
}

void signal_bands(SignalRun& run) {
  auto& [o, ch, x, t, fs, n, human, any_filter, j] = run;
  const auto [lo, hi] = parse_range(o.band, "--band");
  const std::size_t seg = segment_samples(o.segment, fs, n);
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
}

}  // namespace roughride::cli
