// Pieces shared by the signal-toolkit verbs (signal, vibration, compare):
// reading a column, writing CSV results, the Welch segment option, and the
// `signal` operations, one function each (verb_signal_*.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "roughride/signal/statistics.hpp"
#include "roughride/signal/timeseries.hpp"

namespace roughride::cli {

void register_vibration_verb(CLI::App& app);  // verb_vibration.cpp
void register_compare_verb(CLI::App& app);    // verb_compare.cpp

nlohmann::json stats_json(const Statistics& s);
void print_stats_table(const Statistics& s);


// One column of a CSV file on its abscissa: time, or distance for a file
// with an 'x' column and no time (see table_abscissa).
struct SignalChannel {
  CsvTable table;
  Sampling sampling;
  std::string abscissa = "t";  // "t" or "x": the name output files give it
  std::string column;
  std::vector<double> values;
  std::vector<double> axis() const;  // the abscissa of every sample
};
SignalChannel load_channel(const std::string& file, const std::string& column, std::optional<double> rate);

// Writes columns as CSV, whole or not at all, and says so on stderr.
// `comments` ('#' lines, each ending in a newline) go above the header.
void write_columns(const std::string& path, const std::vector<std::string>& names,
                   const std::vector<std::span<const double>>& cols, const std::string& comments = "");
std::string fmt_duration(double s);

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
  std::optional<int> degree;  // distance: t -> x polynomial (2); refine: shift polynomial (5)
  double dx = 0, step = 0;
  // distance-domain low-pass (distance, refine, average, any op on an 'x' file)
  std::optional<double> lowpass_wavenumber;  // cycles/m
  // refine
  std::string reference, ref_column;
  double window_length = 20, window_step = 0, max_lag = 0.5, min_correlation = 0.5;
  double max_shift = 0;  // lag: the largest lag searched, s (m); 0 = a quarter of the shorter record
  std::string align;  // "": the file's abscissa (t, or x for a distance-domain file)
  double sn_exponent = 3, hysteresis = 0, n_equivalent = 0;
  // workbench: shared-bin densities, tables, cropping, cross-spectra
  std::string range, input, against, by;
  double confidence = 0.95, min_coherence = 0.5, shift = 0;
  std::optional<double> from, to;
  std::string onto;   // resample: the reference file whose abscissa FILE is resampled onto
  bool crop = false;  // resample --onto: keep the overlap instead of refusing
};

// What every operation works on: the pre-processed signal and the JSON
// object it adds its results to.
struct SignalRun {
  const SignalOptions& o;
  const SignalChannel& ch;
  std::vector<double> x;  // after --detrend and the filters
  std::vector<double> t;  // abscissa of each sample
  double fs = 0;          // samples per s (or per m)
  std::size_t n = 0;
  bool human = true;      // print the text report
  bool any_filter = false;
  nlohmann::json& j;
};

// verb_signal_spectra.cpp
void signal_stats(SignalRun& r);     // stats, filter
void signal_pdf(SignalRun& r);
void signal_spectrum(SignalRun& r);  // psd, periodogram, spectrum
void signal_bands(SignalRun& r);
// verb_signal_transform.cpp
void signal_smooth(SignalRun& r);
void signal_integrate(SignalRun& r);
void signal_resample(SignalRun& r);
void signal_distance(SignalRun& r);
void signal_average(SignalRun& r);
void signal_fatigue(SignalRun& r);
// verb_signal_cross.cpp: csd, coherence, frf (--input COL to --column)
void signal_cross(SignalRun& r);
// verb_signal_workbench.cpp: operations on whole files and several channels
void signal_table(const SignalOptions& o);
void signal_crop(const SignalOptions& o);
void signal_pdf_shared(const SignalOptions& o);
void signal_resample_onto(const SignalOptions& o);
// --detrend and the filters of verb_signal.cpp on one channel; steps gets
// what was done, in words.
std::vector<double> preprocess_signal(const SignalOptions& o, std::vector<double> x, double fs,
                                      const std::string& abscissa, std::vector<std::string>& steps);
// verb_signal_position.cpp
void signal_refine(SignalRun& r);
void signal_lag(SignalRun& r);  // the record's lag against --reference, by cross-correlation
// Reads FILE's distance column ('x', evenly spaced) and `column`, low-passed
// at --lowpass-wavenumber when given; InputError for a time-domain file.
struct DistanceChannel {
  std::vector<double> x, value;
  double dx = 0;
};
DistanceChannel load_distance_channel(const std::string& file, const std::string& column, const SignalOptions& o);

}  // namespace roughride::cli
