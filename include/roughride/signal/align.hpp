// Putting two recordings of the same channels on one abscissa before they
// are compared (roughride compare): by time, by distance, or sample by
// sample. Pure: columns in, aligned columns and the spans used out.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "roughride/signal/timeseries.hpp"

namespace roughride {

// The abscissa of a table for the signal toolkit: time (a 't' or 'time'
// column, or `rate` Hz) when there is one, else a uniformly spaced distance
// column 'x' (its "rate" then in samples per metre), so the distance-domain
// output of `signal distance` feeds the other operations as it is.
struct Abscissa {
  Sampling sampling;
  std::string name;  // "t" or "x"
};
// Throws InputError (file, line, column) when neither exists, or the 'x'
// column does not increase in steps within 1 % of the mean step.
Abscissa table_abscissa(const CsvTable& table, std::optional<double> rate);

enum class Alignment { time, distance, samples };
// "time" | "distance" | "samples"; throws InputError naming `option` otherwise.
Alignment parse_alignment(const std::string& text, const std::string& option = "--align");

// One recording: its time base (needed for time and sample alignment), its
// distance column (needed for distance alignment) and the columns to align,
// all of the same length `rows`.
struct AlignSource {
  std::string name;                     // for messages (the file)
  std::size_t rows = 0;
  std::optional<Sampling> sampling;     // time base
  std::span<const double> x;            // distance, m (increasing)
  std::vector<std::span<const double>> columns;
};

struct AlignedSignals {
  std::vector<double> base;            // common abscissa (s or m)
  double base_rate = 0;                // samples per unit of the abscissa
  std::string base_name;               // "t" or "x"
  std::vector<std::vector<double>> measured, simulated;  // per column, on the base
  // Rows [begin, end) of each source inside the common span (for spectra on
  // each source's own base).
  std::size_t measured_begin = 0, measured_end = 0, simulated_begin = 0, simulated_end = 0;
  std::vector<std::string> notes;      // what was done (resampled, truncated, …)
};

// Time: when the two time bases are the same, sample by sample; otherwise the
// simulated columns are interpolated (linearly) onto the measured times over
// the common span. Distance: both interpolated onto a common grid of step dx
// (0: the measured file's mean step) over the common distance span.
// Samples: index by index over the shorter record. Throws InputError when
// the records share no span, a distance column does not increase, or a
// needed time base is missing.
AlignedSignals align_signals(const AlignSource& measured, const AlignSource& simulated, Alignment how,
                             double dx = 0);

// The lag of one record against another on the same sampling (for
// aligning runs by time): the whole-sample lag k, |k| ≤ max_lag, that
// maximises the normalised correlation of a[i] with b[i + k] over their
// overlap (position_refine.hpp normalised_correlation), refined to a
// fraction of a sample by the parabola through the peak and its two
// neighbours. lag > 0: b's features come `lag` samples after a's. The
// overlap is kept to at least half the shorter record (max_lag is cut to
// it), so a lag is never found from a sliver. Throws InputError (field
// "max_lag") for a record too short or a max_lag < 1.
struct RecordLag {
  double lag = 0;           // samples
  double correlation = 0;   // at the whole-sample peak
  bool at_limit = false;    // the peak sits on ±max_lag: no maximum inside the search
};
RecordLag record_lag(std::span<const double> a, std::span<const double> b, long max_lag);

}  // namespace roughride
