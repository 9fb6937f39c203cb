// Verb `signal`: the toolkit on one column of a CSV time series. This file
// reads the options, pre-processes the signal and hands it to the operation
// (verb_signal_spectra.cpp, verb_signal_transform.cpp); the numbers all come
// from the library (roughride/signal/*, roughride/assess/*).
#include <fmt/format.h>

#include <functional>
#include <iostream>
#include <map>
#include <memory>

#include "cli_common.hpp"
#include "roughride/error.hpp"
#include "roughride/signal/filter.hpp"
#include "verb_signal_common.hpp"

namespace roughride::cli {
namespace {

using nlohmann::json;

const std::map<std::string, std::function<void(SignalRun&)>>& operations() {
  static const std::map<std::string, std::function<void(SignalRun&)>> ops = {
      {"stats", signal_stats},       {"filter", signal_stats},      {"pdf", signal_pdf},
      {"psd", signal_spectrum},      {"periodogram", signal_spectrum}, {"spectrum", signal_spectrum},
      {"bands", signal_bands},       {"smooth", signal_smooth},     {"integrate", signal_integrate},
      {"resample", signal_resample}, {"distance", signal_distance}, {"average", signal_average},
      {"fatigue", signal_fatigue},   {"refine", signal_refine},     {"lag", signal_lag},     {"csd", signal_cross},
      {"coherence", signal_cross},   {"frf", signal_cross}};
  return ops;
}

}  // namespace

std::vector<double> preprocess_signal(const SignalOptions& o, std::vector<double> x, double fs,
                                      const std::string& abscissa, std::vector<std::string>& steps) {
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
      steps.push_back(fmt::format("low-pass {:.6g} Hz, order {}, zero-phase", *o.lowpass, o.order));
    } else if (o.highpass) {
      f = butterworth(o.order, FilterBand::highpass, *o.highpass, *o.highpass, fs);
      steps.push_back(fmt::format("high-pass {:.6g} Hz, order {}, zero-phase", *o.highpass, o.order));
    } else {
      const auto [lo, hi] = parse_range(o.bandpass, "--bandpass");
      f = butterworth(o.order, FilterBand::bandpass, lo, hi, fs);
      steps.push_back(fmt::format("band-pass {:.6g}-{:.6g} Hz, order {}, zero-phase", lo, hi, o.order));
    }
    x = sos_filtfilt(f, x);
  }
  // The distance-domain low-pass: distance applies it after the conversion
  // and average to every run; other operations need a distance-domain file.
  if (o.lowpass_wavenumber && o.operation != "distance" && o.operation != "average") {
    if (any_filter) throw InputError("", 0, "--lowpass-wavenumber", "give one of --lowpass, --lowpass-wavenumber");
    if (abscissa != "x")
      throw InputError(o.file, 0, "--lowpass-wavenumber",
                       "a wavenumber low-pass needs a distance-domain file (an evenly spaced 'x' column, e.g. the "
                       "output of `signal distance`), or the distance operation");
    x = lowpass_wavenumber(x, 1.0 / fs, *o.lowpass_wavenumber, o.order);
    steps.push_back(fmt::format("low-pass {:.6g} cycles/m, order {}, zero-phase", *o.lowpass_wavenumber, o.order));
  }
  return x;
}

namespace {

void run_signal(const SignalOptions& o) {
  // Operations on whole files or several files and channels (verb_signal_workbench.cpp).
  if (o.operation == "table") return signal_table(o);
  if (o.operation == "crop") return signal_crop(o);
  if (o.operation == "resample" && !o.onto.empty()) return signal_resample_onto(o);
  if (o.crop) throw InputError("", 0, "--crop", "--crop goes with resample --onto REF");
  if (o.operation == "pdf" && (!o.runs.empty() || o.column.find(',') != std::string::npos))
    return signal_pdf_shared(o);
  if (o.column.empty()) throw InputError("", 0, "--column", fmt::format("{} needs --column COL", o.operation));
  const SignalChannel ch = load_channel(o.file, o.column, o.rate);
  const double fs = ch.sampling.fs;
  std::vector<std::string> steps;
  const bool any_filter = o.lowpass || o.highpass || !o.bandpass.empty();
  std::vector<double> x = preprocess_signal(o, ch.values, fs, ch.abscissa, steps);
  const std::size_t n = x.size();
  const std::vector<double> t = ch.axis();
  json j = {{"file", o.file},      {"column", o.column},        {"operation", o.operation},
            {"samples", n},        {"rate_hz", fs},             {"duration_s", double(n) / fs},
            {"preprocessing", steps}, {"abscissa", ch.abscissa}};
  const bool human = !o.json;
  if (human) {
    if (ch.abscissa == "x")
      std::cout << fmt::format("roughride signal {}: {} '{}', {} samples at {:g} per m ({:g} m; distance domain, "
                               "frequencies in cycles/m)\n",
                               o.operation, o.file, o.column, n, fs, double(n) / fs);
    else
      std::cout << fmt::format("roughride signal {}: {} '{}', {} samples at {:g} Hz ({:g} s)\n", o.operation, o.file,
                               o.column, n, fs, double(n) / fs);
    for (const auto& s : steps) std::cout << "  preprocessing: " << s << "\n";
  }
  const auto op = operations().find(o.operation);
  if (op == operations().end()) throw InputError("", 0, "operation", fmt::format("unknown operation '{}'", o.operation));
  SignalRun run{o, ch, std::move(x), t, fs, n, human, any_filter, j};
  op->second(run);
  if (o.json) print_json(j);
}

}  // namespace

void register_signal_verbs(CLI::App& app) {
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
        "  pdf          histogram density vs the fitted Gaussian, distribution functions (--bins, --range\n"
        "               LO:HI); several --column C1,C2 and --with F2,F3 share the bins\n"
        "  psd          Welch PSD, Hann window, 50 % overlap (--segment N or --segment 4s)\n"
        "  periodogram  whole-record periodogram zero-padded to --pad samples (default next power of 2)\n"
        "  spectrum     single-sided FFT amplitude spectrum\n"
        "  bands        one-third-octave band r.m.s. (--band LO:HI) beside the ISO 2631 (1978) 8 h boundary\n"
        "  smooth       Savitzky-Golay (--window odd, --poly order, --deriv d)\n"
        "  integrate    acceleration -> velocity -> displacement, drift control by detrend and\n"
        "               zero-phase high-pass (--drift-hz, --drift-order) before and after each step\n"
        "  resample     to --to-rate HZ (anti-alias low-pass when reducing the rate; linear interpolation),\n"
        "               or --onto REF: every column linearly onto REF's abscissa (t, or x for distance-domain\n"
        "               files); output REF's abscissa, then FILE's columns. Exit 2 where REF's abscissa leaves\n"
        "               FILE's range, unless --crop (only the overlap is kept)\n"
        "  distance     time -> distance through a polynomial (--degree, default 2) fitted to --marks FILE\n"
        "               (t,x); output on a uniform distance grid (--dx), low-passed at --lowpass-wavenumber\n"
        "  refine       peak-alignment of a distance-domain FILE to --reference REF (another run, or a\n"
        "               simulated response on the same road): windowed cross-correlation (--window-length,\n"
        "               --window-step, --max-lag, --min-correlation), shift polynomial (--degree, default 5),\n"
        "               FILE resampled at x + shift(x); output x, COL, shift. Exit 2 when the run does not\n"
        "               correlate with the reference\n"
        "  average      mean and spread of this file and --runs FILE2,FILE3 aligned on --align t|COL\n"
        "  lag          the lag of FILE's --column against --reference REF's (--ref-column) on the same\n"
        "               sampling, by cross-correlation (sub-sample peak, within --max-shift, default a quarter\n"
        "               of the record); -o writes the column on its abscissa less the lag, aligned with REF\n"
        "  crop         rows with --from <= abscissa <= --to (t, x, or --by COL), every column; --shift S\n"
        "               adds S to that column (the study's \"first 65 m ignored\": crop --by x --from 65)\n"
        "  table        statistics of every --column C1,C2 of FILE and of --with F2,F3 side by side, with\n"
        "               differences in % from FILE (put the measured run first)\n"
        "  csd          Welch cross-spectral density of --input COL (x) and --column (y): conj(X)*Y\n"
        "  coherence    magnitude-squared coherence of --input and --column, with --confidence bounds\n"
        "  frf          H1 and H2 from --input to --column, coherence, Bendat & Piersol bounds of |H1|\n"
        "               and phase; --against FRF.csv (a `roughride frf -o` file) checks a model's FRF\n"
        "               against the bounds over --band where coherence >= --min-coherence\n"
        "  fatigue      rainflow cycle count (ASTM E1049) and Palmgren-Miner damage with a Basquin S-N\n"
        "               curve of exponent --sn-exponent (default 3, welded steel); pseudo-damage sum n*S^m\n"
        "               and the damage-equivalent range at --n-equivalent cycles (default: the count)\n"
        "Filters (--lowpass, --highpass, --bandpass, --detrend) pre-process the signal for any operation;\n"
        "--lowpass-wavenumber K (cycles/m) is the distance-domain low-pass: after the conversion (distance),\n"
        "on every run (average), on run and reference (refine), or on any distance-domain file.\n"
        "Study pipeline (docs/signal.md): distance --marks M --dx 0.01 --lowpass-wavenumber 2, then refine\n"
        "--reference REF, then average --runs; give the low-pass once (each use filters again).\n"
        "-o FILE writes the operation's result as CSV (written whole or not at all); --json prints one\n"
        "JSON object. Input: CSV with a header, '#' comments; time from a 't' column or --rate; a file\n"
        "with an evenly spaced 'x' column and no time (the output of `distance`) is read in the distance\n"
        "domain (rates per m, frequencies in cycles/m), and outputs name their abscissa as the input did.\n"
        "Example: roughride signal run.csv --column seat_az psd --segment 8s -o psd.csv");
    sub->add_option("file", o->file, "CSV time series")->required();
    sub->add_option("operation", o->operation, "stats | filter | pdf | psd | periodogram | spectrum | bands | smooth | "
                                               "integrate | resample | distance | refine | average | fatigue | "
                                               "crop | table | csd | coherence | frf | lag")
        ->check(CLI::IsMember({"stats", "filter", "pdf", "psd", "periodogram", "spectrum", "bands", "smooth",
                               "integrate", "resample", "distance", "average", "fatigue", "refine", "crop", "table",
                               "csd", "coherence", "frf", "lag"}));
    sub->add_option("--column,-c", o->column,
                  "column name (or 1-based number); table and pdf take several, C1,C2 (not needed by crop)");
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
    sub->add_option("--band", o->band, "bands, frf --against: LO:HI in Hz")->capture_default_str();
    sub->add_option("--window", o->window, "smooth: Savitzky-Golay window, odd number of samples")->capture_default_str();
    sub->add_option("--poly", o->poly, "smooth: polynomial order")->capture_default_str();
    sub->add_option("--deriv", o->deriv, "smooth: derivative order (0 = smoothing), output per s^d")->capture_default_str();
    sub->add_option("--drift-hz", o->drift_hz, "integrate: high-pass corner for drift control, Hz (0 = detrend only)")
        ->capture_default_str();
    sub->add_option("--drift-order", o->drift_order, "integrate: high-pass order per pass")->capture_default_str();
    sub->add_option("--to-rate", o->to_rate, "resample: new rate, Hz");
    sub->add_option("--marks", o->marks, "distance: CSV of timing marks with columns t (s) and x (m)");
    sub->add_option("--degree", o->degree,
                    "distance: t -> x polynomial degree (default 2); refine: shift polynomial degree (default 5)");
    sub->add_option("--dx", o->dx, "distance: output step, m (default: mean distance per sample)");
    sub->add_option("--lowpass-wavenumber", o->lowpass_wavenumber,
                    "zero-phase Butterworth low-pass in the distance domain, cycles/m (order --order per pass)");
    sub->add_option("--reference", o->reference, "refine: distance-domain CSV (x and the column) to align to");
    sub->add_option("--ref-column", o->ref_column, "refine, lag: the reference's column (default: --column)");
    sub->add_option("--max-shift", o->max_shift,
                    "lag: the largest lag searched either way, s (m for a distance-domain file; default a quarter of "
                    "the shorter record)");
    sub->add_option("--window-length", o->window_length, "refine: correlation window, m")->capture_default_str();
    sub->add_option("--window-step", o->window_step, "refine: spacing of window centres, m (default half a window)");
    sub->add_option("--max-lag", o->max_lag, "refine: largest shift searched either way, m")->capture_default_str();
    sub->add_option("--min-correlation", o->min_correlation,
                    "refine: windows with a lower peak correlation are dropped")
        ->capture_default_str();
    sub->add_option("--runs,--with", o->runs, "average, table, pdf: the other files, FILE2,FILE3,...");
  sub->add_option("--range", o->range, "pdf: bins over LO:HI (signal unit) instead of the data's extremes");
  sub->add_option("--input", o->input, "csd, coherence, frf: the input (reference) column x; --column is y");
  sub->add_option("--confidence", o->confidence, "coherence, frf: confidence level of the bounds")
      ->capture_default_str();
  sub->add_option("--against", o->against, "frf: a model FRF CSV (f, magnitude, phase_deg: `roughride frf -o`)");
  sub->add_option("--min-coherence", o->min_coherence, "frf --against: bins compared need this coherence")
      ->capture_default_str();
  sub->add_option("--onto", o->onto, "resample: a CSV whose abscissa (t, or x) FILE's columns are interpolated onto");
  sub->add_flag("--crop", o->crop, "resample --onto: keep the overlap where REF's abscissa leaves FILE's range");
  sub->add_option("--from", o->from, "crop: first abscissa kept (s or m)");
  sub->add_option("--to", o->to, "crop: last abscissa kept (s or m)");
  sub->add_option("--by", o->by, "crop: the abscissa column, t or x or any increasing column (default: the file's)");
  sub->add_option("--shift", o->shift, "crop: added to the --by column of the output (s or m)")->capture_default_str();
    sub->add_option("--align", o->align,
                    "average: common abscissa, 't' or a column such as 'x' (default: the file's own, t or x)");
    sub->add_option("--sn-exponent", o->sn_exponent, "fatigue: Basquin S-N exponent m (N ~ S^-m)")
        ->capture_default_str();
    sub->add_option("--hysteresis", o->hysteresis, "fatigue: rainflow gate, signal units (smaller reversals ignored)")
        ->capture_default_str();
    sub->add_option("--n-equivalent", o->n_equivalent,
                    "fatigue: cycles of the damage-equivalent range (0: the counted cycles)")
        ->capture_default_str();
    sub->add_option("--step", o->step, "average: grid step of the common abscissa (default: the first run's)");
    sub->callback([o] { run_signal(*o); });
  }
  register_vibration_verb(app);
  register_compare_verb(app);
}

}  // namespace roughride::cli
