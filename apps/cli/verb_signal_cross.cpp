// signal csd | coherence | frf: cross-spectral estimates from --input COL
// (x) to --column COL (y) of one file, and the check of a model FRF (a
// `roughride frf -o` file) against the estimate's bounds. The numbers come
// from roughride/signal/frf_estimate.hpp.
#include "verb_signal_common.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <iostream>

#include "cli_common.hpp"
#include "roughride/error.hpp"
#include "roughride/signal/frf_estimate.hpp"

namespace roughride::cli {

using nlohmann::json;

namespace {

double deg(std::complex<double> h) { return std::arg(h) * 180.0 / M_PI; }

json finite_or_null(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? json(x) : json(nullptr));
  return a;
}

}  // namespace

void signal_cross(SignalRun& r) {
  auto& [o, ch, y, t, fs, n, human, any_filter, j] = r;
  if (o.input.empty())
    throw InputError("", 0, "--input", fmt::format("{} needs --input COL, the input (reference) channel", o.operation));
  // The input gets the same pre-processing as the output, so a filter cancels in H.
  std::vector<std::string> steps;
  const std::vector<double> x = preprocess_signal(o, ch.table.column(o.input), fs, ch.abscissa, steps);
  const std::size_t seg = segment_samples(o.segment, fs, n);
  const CrossSpectra s = welch_cross_spectra(x, y, fs, seg);
  const std::string unit_f = ch.abscissa == "x" ? "cycles/m" : "Hz";
  j["input"] = o.input;
  j["segment"] = seg;
  j["segments"] = s.segments;
  j["equivalent_averages"] = s.equivalent_averages;
  j["window"] = "hann";
  j["overlap"] = 0.5;
  j["frequency_hz"] = s.frequency;
  if (human)
    std::cout << fmt::format("  input '{}' (x), output '{}' (y); Welch, Hann, 50 % overlap, segment {} samples "
                             "({:g} {}): {} segments, {:.1f} equivalent averages\n",
                             o.input, o.column, seg, double(seg) / fs, ch.abscissa == "x" ? "m" : "s", s.segments,
                             s.equivalent_averages);
  if (o.operation == "csd") {
    std::vector<double> re, im, mag, ph;
    for (const auto& p : s.pxy) re.push_back(p.real()), im.push_back(p.imag()), mag.push_back(std::abs(p)),
        ph.push_back(deg(p));
    j["pxx"] = s.pxx;
    j["pyy"] = s.pyy;
    j["csd_re"] = re;
    j["csd_im"] = im;
    if (human) std::cout << fmt::format("  densities per {} (x·y/{}); write them with -o FILE or --json\n", unit_f, unit_f);
    if (!o.output.empty())
      write_columns(o.output, {"f", "pxx", "pyy", "csd_re", "csd_im", "csd_magnitude", "csd_phase_deg"},
                    {s.frequency, s.pxx, s.pyy, re, im, mag, ph});
    return;
  }
  const FrfEstimate e = estimate_frf(s, o.confidence);
  j["confidence"] = e.confidence;
  j["coherence_threshold"] = e.coherence_threshold;
  j["coherence"] = e.coherence;
  j["coherence_lower"] = e.coherence_lower;
  j["coherence_upper"] = e.coherence_upper;
  if (o.operation == "coherence") {
    if (human)
      std::cout << fmt::format("  {:g} % bounds (Bendat & Piersol); uncorrelated signals exceed gamma^2 = {:.4f} in "
                               "{:g} % of bins\n",
                               100 * e.confidence, e.coherence_threshold, 100 * (1 - e.confidence));
    if (!o.output.empty())
      write_columns(o.output, {"f", "coherence", "coherence_lower", "coherence_upper"},
                    {e.frequency, e.coherence, e.coherence_lower, e.coherence_upper});
    return;
  }
  // frf
  const std::size_t m = e.frequency.size();
  std::vector<double> mag(m), ph(m), mag2(m), ph2(m);
  for (std::size_t k = 0; k < m; ++k) {
    mag[k] = std::abs(e.h1[k]);
    ph[k] = deg(e.h1[k]);
    mag2[k] = std::abs(e.h2[k]);
    ph2[k] = deg(e.h2[k]);
  }
  j["magnitude"] = finite_or_null(mag);
  j["phase_deg"] = finite_or_null(ph);
  j["magnitude_lower"] = finite_or_null(e.magnitude_lower);
  j["magnitude_upper"] = finite_or_null(e.magnitude_upper);
  j["phase_halfwidth_deg"] = e.phase_halfwidth_deg;
  j["h2_magnitude"] = finite_or_null(mag2);
  j["h2_phase_deg"] = finite_or_null(ph2);
  std::vector<std::string> names = {"f", "magnitude", "phase_deg", "magnitude_lower", "magnitude_upper",
                                    "phase_halfwidth_deg", "h2_magnitude", "h2_phase_deg", "coherence"};
  std::vector<std::span<const double>> cols = {e.frequency, mag, ph, e.magnitude_lower, e.magnitude_upper,
                                               e.phase_halfwidth_deg, mag2, ph2, e.coherence};
  FrfAgreement agree;
  if (!o.against.empty()) {
    const CsvTable model = read_csv_table(o.against);
    const auto& mf = model.column("f");
    const auto& mm = model.column("magnitude");
    const auto& mp = model.column("phase_deg");
    // Rows at f <= 0 (the DC row of an estimate) have no place on the log axis.
    std::vector<double> f;
    std::vector<std::complex<double>> mh;
    for (std::size_t i = 0; i < mf.size(); ++i) {
      if (!(mf[i] > 0)) continue;
      if (!f.empty() && !(mf[i] > f.back()))
        throw InputError(o.against, model.lines[i], "f", fmt::format("frequencies must ascend ({} after {})", mf[i],
                                                                     f.back()));
      f.push_back(mf[i]);
      mh.push_back(std::polar(mm[i], mp[i] * M_PI / 180.0));
    }
    const auto [lo, hi] = parse_range(o.band, "--band");
    agree = compare_frf(e, f, mh, lo, hi, o.min_coherence);
    j["model"] = {{"file", o.against},
                  {"band_hz", {lo, hi}},
                  {"min_coherence", o.min_coherence},
                  {"bins", agree.bins},
                  {"magnitude_within", agree.magnitude_within},
                  {"phase_within", agree.phase_within},
                  {"max_magnitude_error_db", agree.max_magnitude_error_db},
                  {"rms_magnitude_error_db", agree.rms_magnitude_error_db},
                  {"max_phase_error_deg", agree.max_phase_error_deg},
                  {"magnitude", finite_or_null(agree.model_magnitude)},
                  {"phase_deg", finite_or_null(agree.model_phase_deg)}};
  }
  if (human) {
    std::cout << fmt::format("  H1 = Pxy/Pxx and H2 = Pyy/Pyx in '{}' per unit of '{}'; {:g} % bounds of |H1| and "
                             "phase (Bendat & Piersol)\n",
                             o.column, o.input, 100 * e.confidence);
    std::size_t peak = 1;
    for (std::size_t k = 1; k < m; ++k)
      if (e.coherence[k] >= o.min_coherence && (!(mag[peak] == mag[peak]) || mag[k] > mag[peak])) peak = k;
    if (m > 1)
      std::cout << fmt::format("  largest |H1| where coherence >= {:g}: {:.5g} at {:.4g} {} (coherence {:.3f})\n",
                               o.min_coherence, mag[peak], e.frequency[peak], unit_f, e.coherence[peak]);
    if (!o.against.empty())
      std::cout << fmt::format("  model {}: {} bins in {} with coherence >= {:g}; |H| inside the bounds in {:.1f} %, "
                               "phase in {:.1f} %; magnitude error rms {:.3g} dB, max {:.3g} dB; phase error max "
                               "{:.3g} deg\n",
                               o.against, agree.bins, o.band, o.min_coherence, 100 * agree.magnitude_within,
                               100 * agree.phase_within, agree.rms_magnitude_error_db, agree.max_magnitude_error_db,
                               agree.max_phase_error_deg);
    if (o.output.empty()) std::cout << "  (write the estimate with -o FILE, or use --json)\n";
  }
  if (!o.output.empty()) {
    // Every row finite, so the file reads back (`--against`, `plot frf`):
    // bins where the input has no power (H undefined) are left out.
    std::vector<std::vector<double>> kept(cols.size());
    for (std::size_t k = 0; k < m; ++k) {
      bool finite = true;
      for (const auto& c : cols) finite = finite && std::isfinite(c[k]);
      if (!finite) continue;
      for (std::size_t c = 0; c < cols.size(); ++c) kept[c].push_back(cols[c][k]);
    }
    if (kept[0].size() < m)
      std::cerr << fmt::format("roughride: {} of {} frequencies left out of {} (the input has no power there)\n",
                               m - kept[0].size(), m, o.output);
    write_columns(o.output, names, std::vector<std::span<const double>>(kept.begin(), kept.end()));
  }
}

}  // namespace roughride::cli
