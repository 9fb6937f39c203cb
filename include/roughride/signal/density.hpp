// Amplitude distribution of a signal: histogram density against the fitted
// Gaussian, and the empirical distribution function against the Gaussian one.
// Several signals (files, channels) are compared on shared bins.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace roughride {

struct DensityEstimate {
  std::vector<double> x;             // bin centres (unit of the signal)
  std::vector<double> density;       // histogram density, 1/unit (integrates to 1 − outside)
  std::vector<double> gaussian;      // N(mean, std) density at x
  std::vector<double> cdf;           // empirical P(X <= x)
  std::vector<double> gaussian_cdf;  // Gaussian P(X <= x)
  double mean = 0, std = 0;          // the fit (population std)
  double bin_width = 0;
  // Largest |empirical − Gaussian| distribution difference at the bin
  // centres: a Kolmogorov–Smirnov-like distance from normality.
  double max_cdf_difference = 0;
  double outside = 0;  // fraction of the samples outside the bins (a --range narrower than the data)
};

// `count` bins of equal width (hi − lo)/count over [lo, hi]; a sample at hi
// falls in the last bin. lo == hi: one bin of width 1 centred on lo.
struct DensityBins {
  double lo = 0, hi = 0;
  std::size_t count = 0;
};

// Bins shared by several signals: over `range` (lo < hi, in the signals'
// unit) when given, else the pooled minimum to maximum; `bins` of them, or
// 0 for the Freedman–Diaconis width 2·IQR·n^(-1/3) of the pooled samples,
// clamped to 10–200 bins. InputError for a bad range or an empty signal.
DensityBins shared_bins(std::span<const std::span<const double>> signals, std::size_t bins = 0,
                        std::optional<std::pair<double, double>> range = std::nullopt);

// The density on given bins; samples outside them count in `outside`.
DensityEstimate probability_density(std::span<const double> x, const DensityBins& bins);

// On the signal's own bins: shared_bins of the one signal.
DensityEstimate probability_density(std::span<const double> x, std::size_t bins = 0);

}  // namespace roughride
