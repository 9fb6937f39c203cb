// Verb `compare`: simulated against measured. The alignment of the two
// files is roughride/signal/align.hpp; the comparison roughride/signal/compare.hpp.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <tuple>

#include "cli_common.hpp"
#include "python_module.hpp"
#include "roughride/error.hpp"
#include "roughride/signal/align.hpp"
#include "roughride/signal/compare.hpp"
#include "roughride/signal/compare_json.hpp"
#include "verb_signal_common.hpp"

namespace roughride::cli {
namespace {

using nlohmann::json;

struct CompareCliOptions {
  std::string measured, simulated, columns, sim_columns, band = "0.5:30", align = "time", segment, html;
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
  const Alignment how = parse_alignment(o.align);

  // Each file's own time base (for spectra and for time alignment; distance
  // alignment does without).
  std::optional<Sampling> ms, ss;
  try {
    ms = table_sampling(mt, o.rate);
  } catch (const InputError&) {
    if (how != Alignment::distance) throw;
  }
  try {
    ss = table_sampling(st, o.sim_rate ? o.sim_rate : o.rate);
  } catch (const InputError&) {
    if (how != Alignment::distance) throw;
  }
  const auto source = [&](const CsvTable& t, const std::string& name, const std::optional<Sampling>& smp,
                          const std::vector<std::string>& cols) {
    AlignSource a;
    a.name = name;
    a.rows = t.rows();
    a.sampling = smp;
    if (how == Alignment::distance) a.x = t.column("x");
    for (const auto& c : cols) a.columns.emplace_back(t.column(c));
    return a;
  };
  const AlignSource msrc = source(mt, o.measured, ms, mcols), ssrc = source(st, o.simulated, ss, scols);
  AlignedSignals al = align_signals(msrc, ssrc, how, o.dx);
  const std::vector<double>& base = al.base;
  const double base_rate = al.base_rate;
  const std::string& base_name = al.base_name;
  const auto& m_on = al.measured;
  const auto& s_on = al.simulated;
  const std::size_t m0 = al.measured_begin, m1 = al.measured_end, s0 = al.simulated_begin, s1 = al.simulated_end;
  std::vector<std::string>& notes = al.notes;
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
    json cj = signal_comparison_json(r);
    cj["measured_column"] = mcols[c];
    cj["simulated_column"] = scols[c];
    channels[mcols[c]] = std::move(cj);
    results.emplace_back(mcols[c], std::move(r));
  }
  for (const auto& n : notes) std::cerr << "roughride: note: " << n << "\n";
  const json result = {{"measured", o.measured}, {"simulated", o.simulated}, {"alignment", o.align},
                       {"base", base_name},      {"samples", base.size()},   {"notes", notes},
                       {"channels", channels}};
  if (!o.html.empty()) {
    json inputs = {{"verb", "compare"},
                   {"measured", std::filesystem::absolute(o.measured).string()},
                   {"simulated", std::filesystem::absolute(o.simulated).string()},
                   {"columns", mcols},
                   {"sim_columns", scols},
                   {"band", o.band},
                   {"align", o.align}};
    if (o.rate) inputs["rate_hz"] = *o.rate;
    if (o.sim_rate) inputs["sim_rate_hz"] = *o.sim_rate;
    write_html_report("compare", result, inputs, o.html);
  }
  if (o.json) {
    print_json(result);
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

void register_compare_verb(CLI::App& app) {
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
    sub->add_option("--html", o->html,
                    "also write a self-contained HTML report (the statistics, time histories, PSDs and densities of "
                    "both, the inputs); drawn by the Python package (docs/figures.md)");
    sub->callback([o] { run_compare(*o); });
  }
}

}  // namespace roughride::cli
