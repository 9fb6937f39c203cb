// Descriptive statistics of a signal or profile (the usual profile statistics: mean, Ra, Rq,
// variance, RMS, skewness, kurtosis, min, max, range). RunningStatistics
// accumulates them in one pass without storing the samples, so long roads
// and long simulations stream.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

namespace roughride {

struct Statistics {
  std::size_t count = 0;
  double mean = 0;      // arithmetic mean
  double ra = 0;        // mean |x - mean|
  double rq = 0;        // root-mean-square deviation about the mean (population)
  double variance = 0;  // rq^2
  double std = 0;       // same as rq
  double rms = 0;       // root mean square of the raw values
  double skewness = 0;  // third standardised moment
  double kurtosis = 0;  // fourth standardised moment (3 for a Gaussian)
  double min = 0;
  double max = 0;
  double range = 0;     // max - min
};

// Single-pass accumulator. Ra cannot be had in one pass without the samples:
// result() reports the Gaussian value sqrt(2/pi)·Rq for it. Use
// compute_statistics() (two passes) where Ra must be exact.
//
// Samples are gathered in blocks of kBlock; each full block's central
// moments are taken in two passes over it and merged into the running ones
// (Pébay 2008, the pairwise update): the same stability as a per-sample
// update, without its division per sample — this runs for every channel of
// every output sample of a simulation.
class RunningStatistics {
 public:
  void add(double x) {
    block_[fill_] = x;
    if (++fill_ == kBlock) flush();
  }
  Statistics result() const;
  std::size_t count() const { return std::size_t(total_.n) + fill_; }

 private:
  static constexpr std::size_t kBlock = 128;
  struct Moments {
    double n = 0, mean = 0, m2 = 0, m3 = 0, m4 = 0;  // count and central moment sums
    double sum_sq = 0, min = 0, max = 0;
  };
  static Moments block_moments(const double* x, std::size_t count);
  static void merge(Moments& into, const Moments& part);
  void flush();

  Moments total_;
  std::size_t fill_ = 0;
  double block_[kBlock];
};

// Two passes: exact Ra, numerically stable moments.
Statistics compute_statistics(std::span<const double> x);

// The published set in its order (mean, Ra, Rq, variance, RMS, skewness,
// kurtosis, min, max, range): JSON key, table label and the member.
struct StatisticsField {
  std::string_view key, label;
  double Statistics::*member;
};
std::span<const StatisticsField> statistics_fields();

// 100·(value − reference)/|reference| for every field above (count and std
// copied from value): the "difference in %" of a simulated run from a
// measured one. NaN where the reference field is near zero, so that its
// percentage says nothing: 0 for the scale figures, below 5 % of the
// reference's r.m.s. for the mean, min and max, below 0.05 for the skewness.
// With near_zero = false only a reference of exactly 0 gives NaN (the raw
// figures, for a file that other tools read back).
Statistics percent_difference(const Statistics& reference, const Statistics& value, bool near_zero = true);

}  // namespace roughride
